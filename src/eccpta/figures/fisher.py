"""Figures of the parameter estimation: Fig. 8 (SKA) and Fig. A1 (MPTA), the 1-sigma errors of the
resolved sources against their eccentricity in SNR bins."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..resolve.statistics import fisher_snr_bins
from .style import array_label, pyplot

__all__ = ["ERROR_PANELS", "snr_bins", "error_medians", "plot_fisher_errors"]

#: the panels of Figs 8 and A1: column, axis label, scale to the plotted unit
ERROR_PANELS = (
    ("d_zeta_rel", r"$\Delta\zeta/\zeta$", 1.0),
    ("d_fk_rel", r"$\Delta f_k/f_k$", 1.0),
    ("d_e", r"$\Delta e$", 1.0),
    ("d_inc", r"$\Delta\iota$ [deg]", 180 / np.pi),
    ("d_l0", r"$\Delta l_0$ [deg]", 180 / np.pi),
    ("sky_area_deg2", r"$\Delta\Omega$ [deg$^2$]", 1.0),
)
#: eccentricity bins of the figures (source eccentricity e_rs)
E_EDGES = (0.0, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0)


def snr_bins(array, snr_threshold=None):
    """SNR bin edges of an array's figure: (5 or 3, 10, 15, inf) (paper Fig. 8 / A1), from
    ``snr_threshold`` for a custom array (:func:`eccpta.resolve.statistics.fisher_snr_bins`)."""
    return fisher_snr_bins(array, snr_threshold)


def _label(lo, hi):
    return f"SNR {lo:g}-{hi:g}" if np.isfinite(hi) else f"SNR > {lo:g}"


def error_medians(table, array, snr_threshold=None):
    """Median and 16/84 percentiles of each error of :data:`ERROR_PANELS` per (SNR bin, e bin).

    Parameters
    ----------
    table : pandas.DataFrame
        :func:`eccpta.fisher.study.fisher_chunk` rows.
    array : str
    snr_threshold : float, optional
        The lowest SNR bin's edge of a custom array (:func:`snr_bins`).

    Returns
    -------
    pandas.DataFrame
        Columns snr_bin, e_lo, e_hi, n_sources, and ``<error>_p16/_median/_p84`` (plotted units:
        angles in degrees, areas in deg^2).
    """
    t = table[table["array"] == array]
    edges = snr_bins(array, snr_threshold)
    rows = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        in_snr = t[(t["snr"] >= lo) & (t["snr"] < hi)]
        for elo, ehi in zip(E_EDGES[:-1], E_EDGES[1:]):
            g = in_snr[(in_snr["e"] >= elo) & (in_snr["e"] < ehi)]
            row = {"snr_bin": _label(lo, hi), "e_lo": elo, "e_hi": ehi, "n_sources": len(g)}
            for col, _, scale in ERROR_PANELS:
                v = g[col].to_numpy(float) * scale
                v = v[np.isfinite(v)]
                q = np.percentile(v, [16, 50, 84]) if v.size else [np.nan] * 3
                row.update({f"{col}_p16": q[0], f"{col}_median": q[1], f"{col}_p84": q[2]})
            rows.append(row)
    return pd.DataFrame(rows)


def plot_fisher_errors(medians, array, title=""):
    """Fig. 8 / A1: median (16-84% band) of each error against e_rs, one line per SNR bin (e bins
    with fewer than 5 sources are not drawn)."""
    plt = pyplot()
    fig, axes = plt.subplots(2, 3, figsize=(11, 6.4))
    colours = ("tab:blue", "tab:orange", "tab:green")
    for ax, (col, label, _) in zip(axes.ravel(), ERROR_PANELS):
        for colour, (name, g) in zip(colours, medians.groupby("snr_bin", sort=False)):
            g = g[g["n_sources"] >= 5]
            if g.empty:
                continue
            x = 0.5 * (g["e_lo"] + g["e_hi"])
            ax.plot(x, g[f"{col}_median"], "o-", color=colour, ms=3, label=f"{name} ({int(g['n_sources'].sum())})")
            ax.fill_between(x, g[f"{col}_p16"], g[f"{col}_p84"], color=colour, alpha=0.15)
        ax.set_yscale("log")
        ax.set_xlabel("$e_{rs}$")
        ax.set_ylabel(label)
    axes[0][0].legend(fontsize=7)
    fig.suptitle(title or f"Fisher 1-sigma errors of the sources resolved by the {array_label(array)}", fontsize=10)
    fig.tight_layout()
    return fig
