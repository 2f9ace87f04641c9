"""The posterior check's figure: posterior width / Fisher error against SNR per parameter, coloured by e,
SKA and MPTA, hollow at a prior edge (docs/fisher.md, "Posterior check")."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.cm import ScalarMappable
from matplotlib.colors import Normalize
from matplotlib.ticker import FixedLocator, NullFormatter, ScalarFormatter

from ..fisher.posterior_study import TRUST_TOLERANCE, WIDTH_PARAMETER, WIDTHS

__all__ = ["LABELS", "plot_posterior_ratios"]

#: panel titles of the widths
LABELS = {
    "d_zeta_rel": r"$\Delta\zeta/\zeta$",
    "d_fk_rel": r"$\Delta f_k/f_k$",
    "d_e": r"$\Delta e$",
    "d_inc": r"$\Delta\iota$",
    "d_psi": r"$\Delta\psi$",
    "d_l0": r"$\Delta l_0$",
    "d_gamma": r"$\Delta\gamma$",
    "sky_area_deg2": r"$\Delta\Omega_{68}$",
}


def plot_posterior_ratios(table, tolerance=TRUST_TOLERANCE):
    """One panel per width of :data:`eccpta.fisher.posterior_study.WIDTHS`: ratio_<w> against the SNR
    (log-log), SKA circles and MPTA triangles coloured by e, hollow where that parameter's posterior
    reaches a prior edge (``prior_bounded``); shaded: the ratios at which the Fisher error lies within
    ``tolerance`` of the posterior width (:func:`eccpta.fisher.posterior_study.fisher_within`)."""
    fig, axes = plt.subplots(2, 4, figsize=(13, 6), sharex=True, constrained_layout=True)
    cmap, norm = plt.get_cmap("viridis"), Normalize(0.0, 1.0)
    bounded = table["prior_bounded"].fillna("").astype(str).str.split(";") if not table.empty else None
    for ax, w in zip(axes.flat, WIDTHS):
        ax.axhspan(1 / (1 + tolerance), 1 / (1 - tolerance), color="0.9", zorder=0)
        ax.axhline(1.0, color="0.5", lw=0.8)
        at_edge = np.array([WIDTH_PARAMETER[w] in names for names in bounded]) if bounded is not None else None
        for array, marker in (("ska", "o"), ("mpta", "^")) if not table.empty else ():
            for edge in (False, True):
                part = table[(table["array"] == array) & np.isfinite(table[f"ratio_{w}"]) & (at_edge == edge)]
                colours = cmap(norm(part["e"].to_numpy(float)))
                ax.scatter(
                    part["snr"], part[f"ratio_{w}"], marker=marker, s=24, edgecolors=colours,
                    facecolors="none" if edge else colours, label=None if edge else array.upper(),
                )  # fmt: skip
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.xaxis.set_major_locator(FixedLocator([3, 5, 10, 20, 50, 100]))
        ax.xaxis.set_major_formatter(ScalarFormatter())
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.yaxis.set_minor_formatter(NullFormatter())
        ax.set_title(LABELS[w])
    for ax in axes[1]:
        ax.set_xlabel("SNR")
    for ax in axes[:, 0]:
        ax.set_ylabel("posterior / Fisher")
    if not table.empty:
        axes.flat[0].legend(loc="best", fontsize=8, title="hollow: at a prior edge", title_fontsize=7)
    fig.colorbar(ScalarMappable(norm, cmap), ax=axes, label="e", shrink=0.8)
    return fig
