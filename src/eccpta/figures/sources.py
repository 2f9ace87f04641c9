"""Figures of the resolved sources: Fig. 5 (SNR distribution of the SKA detections) and Fig. 6
(chirp mass, redshift, f_2 and inclination of the sources the SKA and the MPTA resolve).

The data preparation (:func:`snr_distribution`, :func:`property_histograms`,
:func:`property_summary`) takes the resolved-source table of
:func:`eccpta.resolve.catalogue.read_resolved` (columns array, e0, snr, mc, z, f2, e, inc, ...)
and returns tables; the plotting functions draw only what those tables hold.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .. import paper
from ..constants import YR
from ..resolve.statistics import E_SPLIT, SNR_SPLIT, source_statistics
from .style import E0_COLOURS, array_label, pyplot

__all__ = [
    "REFERENCE_E0",
    "SNR_SPLIT",
    "E_SPLIT",
    "PROPERTY_PANELS",
    "nearest_values",
    "snr_edges",
    "snr_distribution",
    "property_histograms",
    "source_statistics",
    "property_summary",
    "plot_snr_distribution",
    "plot_source_properties",
]

#: the initial eccentricities the paper's Figs 5-7 compare
REFERENCE_E0 = (0.0, 0.5, 0.9)
#: the panels of Fig. 6: quantity, axis label, bin width (bins span the data in steps of it)
PROPERTY_PANELS = (
    ("log10_mc", r"$\log_{10}(\mathcal{M}/M_\odot)$", 0.1),
    ("z", "$z$", 0.05),
    ("log10_f2", r"$\log_{10}(f_2/\mathrm{Hz})$", 0.1),
    ("inc_deg", r"inclination $\iota$ [deg]", 10.0),
)


def nearest_values(available, targets=REFERENCE_E0):
    """The entries of ``available`` nearest to each target, without repeats, in target order.

    Parameters
    ----------
    available : sequence of float
        E.g. the configured e0 values.
    targets : sequence of float

    Returns
    -------
    list of float
    """
    available = np.asarray(available, dtype=float)
    if available.size == 0:
        raise ValueError("no values to choose from")
    picked = [float(available[np.argmin(np.abs(available - t))]) for t in targets]
    return list(dict.fromkeys(picked))


def _select(sources, array, e0):
    return sources[(sources["array"] == array) & np.isclose(sources["e0"].to_numpy(float), e0)]


def snr_edges(threshold, snr_max, per_dex=10):
    """Log-spaced SNR bin edges threshold * 10^(k / per_dex) up to the first edge >= ``snr_max``."""
    if not (threshold > 0 and per_dex > 0):
        raise ValueError(f"threshold and per_dex must be > 0, got {threshold!r}, {per_dex!r}")
    n = max(1, int(np.ceil(per_dex * np.log10(max(snr_max, threshold) / threshold) - 1e-9)))
    return threshold * 10.0 ** (np.arange(n + 1) / per_dex)


def snr_distribution(sources, e0_values, edges, array="ska"):
    """Fig. 5: the SNR distribution of ``array``'s resolved sources per e0.

    Parameters
    ----------
    sources : pandas.DataFrame
        Resolved sources (columns array, e0, snr).
    e0_values : sequence of float
        The e0 compared; the first is the reference of the ratios (the paper: e0 = 0).
    edges : array_like, shape (n_bins + 1,)
        SNR bin edges (:func:`snr_edges`); sources outside them are an error.
    array : str

    Returns
    -------
    pandas.DataFrame
        One row per (e0, bin): e0, snr_lo, snr_hi, n_bin, cdf (fraction of the e0's sources with
        SNR < snr_hi), ratio (n_bin over the reference e0's n_bin; NaN where that is 0),
        n_sources, frac_snr_below_15 and the paper's paper_frac_snr_below_15.
    """
    edges = np.asarray(edges, dtype=float)
    counts = {}
    rows = []
    for e0 in e0_values:
        snr = _select(sources, array, e0)["snr"].to_numpy(float)
        if np.any((snr < edges[0]) | (snr > edges[-1])):
            raise ValueError(f"{array} e0 = {e0:g}: SNR outside the bin edges [{edges[0]:g}, {edges[-1]:g}]")
        counts[e0] = np.histogram(snr, edges)[0]
        with np.errstate(invalid="ignore", divide="ignore"):
            cdf = np.cumsum(counts[e0]) / snr.size
            ratio = counts[e0] / counts[e0_values[0]]
        frac = float(np.mean(snr < SNR_SPLIT)) if snr.size else np.nan
        rows.append(
            pd.DataFrame(
                {
                    "e0": float(e0),
                    "snr_lo": edges[:-1],
                    "snr_hi": edges[1:],
                    "n_bin": counts[e0],
                    "cdf": cdf,
                    "ratio": np.where(counts[e0_values[0]] > 0, ratio, np.nan),
                    "n_sources": snr.size,
                    "frac_snr_below_15": frac,
                    "paper_frac_snr_below_15": paper.FRAC_SNR_BELOW_15,
                }
            )
        )
    return pd.concat(rows, ignore_index=True)


def _property_values(sources):
    """The Fig. 6 quantities of a source table: {quantity: ndarray}."""
    return {
        "log10_mc": np.log10(sources["mc"].to_numpy(float)),
        "z": sources["z"].to_numpy(float),
        "log10_f2": np.log10(sources["f2"].to_numpy(float)),
        "inc_deg": np.degrees(sources["inc"].to_numpy(float)),
    }


def property_histograms(sources, e0_values, arrays=("ska", "mpta")):
    """Fig. 6: histograms of :data:`PROPERTY_PANELS` per (array, e0), bins shared by all of them.

    Returns
    -------
    pandas.DataFrame
        One row per (array, e0, quantity, bin): array, e0, quantity, lo, hi, n_bin, n_total,
        fraction (= n_bin / n_total, the paper's N_bin/N_tot).
    """
    every = _property_values(sources[sources["array"].isin(arrays)])
    rows = []
    for quantity, _, width in PROPERTY_PANELS:
        v = every[quantity]
        lo, hi = (np.floor(v.min() / width), np.ceil(v.max() / width)) if v.size else (0.0, 1.0)
        edges = width * np.arange(lo, max(hi, lo + 1) + 1)
        for array in arrays:
            for e0 in e0_values:
                x = _property_values(_select(sources, array, e0))[quantity]
                n = np.histogram(x, edges)[0]
                with np.errstate(invalid="ignore"):
                    fraction = n / x.size
                rows.append(
                    pd.DataFrame(
                        {
                            "array": array,
                            "e0": float(e0),
                            "quantity": quantity,
                            "lo": edges[:-1],
                            "hi": edges[1:],
                            "n_bin": n,
                            "n_total": x.size,
                            "fraction": fraction,
                        }
                    )
                )
    return pd.concat(rows, ignore_index=True)


def property_summary(sources, e0_values, spans, arrays=("ska", "mpta")):
    """The numbers of Fig. 6 the paper quotes, per (array, e0).

    Parameters
    ----------
    sources : pandas.DataFrame
        Resolved sources (columns array, e0, mc [Msun], z, f2 [Hz], e).
    e0_values : sequence of float
    spans : dict
        ``{array: T [s]}``.
    arrays : sequence of str

    Returns
    -------
    pandas.DataFrame
        Columns array, e0, then those of :func:`source_statistics` but ``frac_snr_below_15``
        (Fig. 5 has it; T the array's span);
        the paper's ``paper_mc_median``, ``paper_f2_median``, ``paper_frac_f2_below_1_over_T``
        (NaN where the paper quotes none).
    """
    rows = []
    for array in arrays:
        for e0 in e0_values:
            row = {"array": array, "e0": float(e0), **source_statistics(_select(sources, array, e0), spans[array])}
            row.pop("frac_snr_below_15")
            quoted = paper.SOURCE_MEDIANS.get(array, {})
            row["paper_mc_median"] = quoted.get("mc", np.nan)
            row["paper_f2_median"] = quoted.get("f2", np.nan)
            row["paper_frac_f2_below_1_over_T"] = paper.FRAC_F2_BELOW_1_OVER_T.get((array, float(e0)), np.nan)
            rows.append(row)
    return pd.DataFrame(rows)


def plot_snr_distribution(table, title=""):
    """Fig. 5 from :func:`snr_distribution`: the CDF of the SNR per e0 (upper panel, at the bin
    edges) and each e0's count per SNR bin over the reference e0's (lower panel)."""
    plt = pyplot()
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(6.0, 6.0), sharex=True, gridspec_kw={"height_ratios": (2, 1)})
    groups = list(table.groupby("e0", sort=False))
    for k, (e0, g) in enumerate(groups):
        colour = E0_COLOURS[k % len(E0_COLOURS)]
        x = np.concatenate([[g["snr_lo"].iloc[0]], g["snr_hi"]])
        top.plot(
            x,
            np.concatenate([[0.0], g["cdf"]]),
            "-",
            color=colour,
            label=f"$e_0 = {e0:g}$ ({int(g['n_sources'].iloc[0])} sources; "
            f"{100 * g['frac_snr_below_15'].iloc[0]:.0f}% below SNR 15)",
        )
        if k:
            bottom.stairs(g["ratio"].to_numpy(), x, baseline=None, color=colour, lw=1.4, label=f"$e_0 = {e0:g}$")
    top.axvline(SNR_SPLIT, color="k", ls=":", lw=0.9)
    top.axhline(paper.FRAC_SNR_BELOW_15, color="k", ls="--", lw=0.8, label="paper: 90% below SNR 15")
    top.set_xscale("log")
    top.set_ylabel("CDF")
    top.set_ylim(0, 1.02)
    top.legend(fontsize=7, loc="lower right")
    bottom.axhline(1.0, color="k", lw=0.8)
    bottom.set_xlabel("SNR")
    bottom.set_ylabel(f"$N / N(e_0 = {groups[0][0]:g})$")
    bottom.legend(fontsize=7)
    for ax in (top, bottom):
        ax.grid(True, which="both", lw=0.3, alpha=0.5)
    if title:
        top.set_title(title, fontsize=10)
    fig.tight_layout()
    return fig


def plot_source_properties(histograms, spans, title=""):
    """Fig. 6 from :func:`property_histograms`: one row per array, one panel per quantity of
    :data:`PROPERTY_PANELS`, one line per e0; dashed on the f_2 panel: 1/T of the row's array
    (``spans``: ``{array: T [s]}``)."""
    plt = pyplot()
    arrays = list(dict.fromkeys(histograms["array"]))
    fig, axes = plt.subplots(len(arrays), len(PROPERTY_PANELS), figsize=(13, 3.2 * len(arrays)), squeeze=False)
    for row, array in zip(axes, arrays):
        h = histograms[histograms["array"] == array]
        for ax, (quantity, label, _) in zip(row, PROPERTY_PANELS):
            for k, (e0, g) in enumerate(h[h["quantity"] == quantity].groupby("e0", sort=False)):
                ax.stairs(
                    g["fraction"].fillna(0).to_numpy(),
                    np.concatenate([g["lo"], g["hi"].iloc[-1:]]),
                    color=E0_COLOURS[k % len(E0_COLOURS)],
                    lw=1.3,
                    label=f"$e_0 = {e0:g}$ ($N_{{tot}}$ = {int(g['n_total'].iloc[0])})",
                )
            if quantity == "log10_f2":
                ax.axvline(
                    np.log10(1 / spans[array]), color="k", ls="--", lw=0.9, label=f"1/T ({spans[array] / YR:.0f} yr)"
                )
            ax.set_xlabel(label)
            ax.set_ylabel("$N_{bin}/N_{tot}$")
            ax.grid(True, lw=0.3, alpha=0.5)
        row[0].set_title(array_label(array), fontsize=10, loc="left")
        row[2].legend(fontsize=7, loc="best")
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig
