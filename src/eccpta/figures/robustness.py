"""The robustness figure: each headline claim's value under every variant beside the paper's."""

from __future__ import annotations

import numpy as np

from .. import paper
from .style import SKA_COLOUR, pyplot, save

__all__ = ["CLAIM_COLUMNS", "plot_robustness"]

#: (robustness.csv column, label, the paper's value, kind) of each claim drawn; kind "upper": the
#: paper states an upper bound (the redshifts by their median, as the comparison report cites them)
CLAIM_COLUMNS = (
    ("nres_median_ska_e0_0", "SKA N_res, e0 = 0 (median)", paper.NRES[("ska", 0.0)][0], "value"),
    ("nres_median_ska_e0_0.9", "SKA N_res, e0 = 0.9 (median)", paper.NRES[("ska", 0.9)][0], "value"),
    (
        "e0_ratio_ska",
        "SKA N_res(e0 max) / N_res(e0 min) (means)",
        paper.NRES[("ska", 0.9)][0] / paper.NRES[("ska", 0.0)][0],
        "value",
    ),
    ("nres_median_mpta_e0_0", "MPTA N_res, e0 = 0 (median)", paper.NRES[("mpta", 0.0)][0], "value"),
    ("median_log10_f2_ska", "SKA median log10 f_2 [Hz]", np.log10(paper.SOURCE_MEDIANS["ska"]["f2"]), "value"),
    ("median_log10_f2_mpta", "MPTA median log10 f_2 [Hz]", np.log10(paper.SOURCE_MEDIANS["mpta"]["f2"]), "value"),
    ("median_log10_mc_ska", "SKA median log10 Mc [Msun]", np.log10(paper.SOURCE_MEDIANS["ska"]["mc"]), "value"),
    ("median_z_ska", "SKA median z (paper: peak < 0.25)", paper.REDSHIFT_PEAK_BELOW, "upper"),
    ("median_z_mpta", "MPTA median z (paper: peak < 0.25)", paper.REDSHIFT_PEAK_BELOW, "upper"),
    ("frac_D_f_above_1_ska", "SKA-resolved with D_f > 1", paper.FRAC_DRIFT_ABOVE_1[("ska_resolved", "D_f")], "value"),
)


def plot_robustness(table, png, pdf, preset):
    """One panel per claim of :data:`CLAIM_COLUMNS`: its value in each variant (rows of
    ``table``, robustness.csv, for ``preset``; the e0 ratio with its standard error), the
    baseline's as a dotted line and the paper's as a dashed one (an upper bound shaded above)."""
    plt = pyplot()
    t = table[table["preset"] == preset].reset_index(drop=True)
    names = list(t["variant"])
    y = np.arange(len(names))
    ncol = 5
    nrow = int(np.ceil(len(CLAIM_COLUMNS) / ncol))
    height = nrow * max(1.8, 0.8 + 0.2 * len(names))
    fig, axes = plt.subplots(nrow, ncol, figsize=(3.2 * ncol, height), sharey=True, squeeze=False)
    for ax, (col, label, value, kind) in zip(axes.flat, CLAIM_COLUMNS):
        v = t[col].to_numpy(float)
        err = t[col.replace("e0_ratio_", "e0_ratio_se_")].to_numpy(float) if col.startswith("e0_ratio_") else None
        ax.errorbar(v, y, xerr=err, fmt="o", ms=4, color=SKA_COLOUR if "ska" in col else "tab:blue")
        base = v[names.index("baseline")] if "baseline" in names else np.nan
        if np.isfinite(base):
            ax.axvline(base, color="0.5", ls=":", lw=1)
        ax.axvline(value, color="k", ls="--", lw=1)
        if kind == "upper":
            ax.axvspan(value, max(np.nanmax(np.append(v, value)), value) * 1.05, color="0.9", zorder=0)
        ax.set_title(label, fontsize=8)
        ax.tick_params(labelsize=7)
    for ax in axes.flat[len(CLAIM_COLUMNS) :]:
        ax.set_visible(False)
    for ax in axes[:, 0]:
        ax.set_yticks(y, names, fontsize=7)
    axes[0, 0].invert_yaxis()
    fig.suptitle(f"Headline claims per variant ({preset} preset): dashed = paper, dotted = baseline", fontsize=9)
    fig.tight_layout()
    save(fig, png, pdf)
