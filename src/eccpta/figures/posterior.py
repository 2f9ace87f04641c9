"""The posterior check's figure: posterior width / Fisher error against SNR per parameter, coloured by e,
SKA and MPTA (docs/fisher.md, "Posterior check")."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from ..fisher.posterior_study import WIDTHS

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


def plot_posterior_ratios(table):
    """One panel per width of :data:`eccpta.fisher.posterior_study.WIDTHS`: ratio_<w> against the SNR
    (log-log), SKA circles and MPTA triangles coloured by e; the band 0.8-1.2 shaded."""
    fig, axes = plt.subplots(2, 4, figsize=(13, 6), sharex=True, constrained_layout=True)
    sc = None
    for ax, w in zip(axes.flat, WIDTHS):
        ax.axhspan(0.8, 1.2, color="0.9", zorder=0)
        ax.axhline(1.0, color="0.5", lw=0.8)
        for array, marker in (("ska", "o"), ("mpta", "^")) if not table.empty else ():
            part = table[(table["array"] == array) & np.isfinite(table[f"ratio_{w}"])]
            sc = ax.scatter(
                part["snr"], part[f"ratio_{w}"], c=part["e"], vmin=0, vmax=1, cmap="viridis", marker=marker,
                s=22, label=array.upper(),
            )  # fmt: skip
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(LABELS[w])
    for ax in axes[1]:
        ax.set_xlabel("SNR")
    for ax in axes[:, 0]:
        ax.set_ylabel("posterior / Fisher")
    axes.flat[0].legend(loc="best", fontsize=8)
    if sc is not None:
        fig.colorbar(sc, ax=axes, label="e", shrink=0.8)
    return fig
