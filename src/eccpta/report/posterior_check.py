"""The comparison report's section on the posterior check of the Fisher errors (docs/fisher.md,
"Posterior check"): per parameter, the SNR above which the Fisher error can be quoted and the share of
the resolved sources above it, and the median ratios per SNR bin."""

from __future__ import annotations

import numpy as np

from ..fisher.posterior_study import TRUST_TOLERANCE, WIDTHS, trust_limits
from ..fisher.selection import e_class_label

__all__ = ["WIDTH_LABELS", "posterior_section"]

#: Markdown names of the compared widths (:data:`eccpta.fisher.posterior_study.WIDTHS`)
WIDTH_LABELS = {
    "d_zeta_rel": "Δζ/ζ",
    "d_fk_rel": "Δf_k/f_k",
    "d_e": "Δe",
    "d_inc": "Δι",
    "d_psi": "Δψ",
    "d_l0": "Δl_0",
    "d_gamma": "Δγ",
    "sky_area_deg2": "ΔΩ",
}


def _share_above(fisher, array, snr):
    """'p% of n' of the Fisher table's ``array`` sources with SNR > ``snr``; '–' without a table."""
    if fisher is None:
        return "–"
    s = fisher.loc[fisher["array"] == array, "snr"].to_numpy(float)
    if not s.size:
        return "–"
    return f"{np.mean(s > snr):.0%} of {s.size}"


def _by_e_lines(by_e, tolerance):
    """The trust limits per array and e class (``by_e``: posterior_medians_by_e.csv), as Markdown lines."""
    limits = trust_limits(by_e, tolerance)
    groups = list(dict.fromkeys(zip(limits["array"], limits["e_class"])))
    lines = [
        "",
        "Trusted above SNR, per e class (the same test on the medians of each class's sources per bin):",
        "",
        "| parameter | " + " | ".join(f"{a.upper()}, {e_class_label(c)}" for a, c in groups) + " |",
        "|---|" + "---|" * len(groups),
    ]
    for w in WIDTHS:
        above = limits[limits["width"] == w].set_index(["array", "e_class"])["snr_above"]
        cells = [f"{above[g]:g}" if np.isfinite(above[g]) else "never" for g in groups]
        lines.append(f"| {WIDTH_LABELS[w]} | " + " | ".join(cells) + " |")
    return lines


def posterior_section(medians, fisher=None, preset="timing", tolerance=TRUST_TOLERANCE, by_e=None):
    """Markdown lines of the posterior check.

    Parameters
    ----------
    medians : pandas.DataFrame
        posterior_medians.csv (:func:`eccpta.fisher.posterior_study.median_table`).
    fisher : pandas.DataFrame, optional
        The per-source Fisher table of ``preset`` (columns array, snr): the share of its sources above
        each trust limit.
    preset : str
        The preset of the check.
    tolerance : float
        A Fisher error is trusted within this fraction of the posterior width.
    by_e : pandas.DataFrame, optional
        posterior_medians_by_e.csv (the medians per array, e class and SNR bin): adds the trust limits
        per e class.

    Returns
    -------
    list of str
    """
    title = [f"## The posterior check of the Fisher errors ({preset} preset)", ""]
    if medians.empty:
        return title + ["The check's selection holds no resolved source."]
    limits = trust_limits(medians, tolerance)
    arrays = list(dict.fromkeys(medians["array"]))
    lines = [
        *title,
        "Posterior 68% half-widths of a seeded sample of resolved sources (two dynesty runs each, the likelihood "
        'whose curvature is the Fisher matrix; docs/fisher.md, "Posterior check") against their Fisher 1σ. '
        f"*Trusted above SNR*: the lowest SNR bin edge from which every sampled bin's median posterior width / "
        f"Fisher error has the Fisher error within {tolerance:.0%} of the posterior width ('never': not even "
        "the highest bin). *Share*: the resolved sources of the Fisher tables above that SNR, whose Fisher error "
        "of this parameter can be quoted.",
        "",
        "| parameter | " + " | ".join(f"{a.upper()}: trusted above SNR | {a.upper()}: share" for a in arrays) + " |",
        "|---|" + "---|---|" * len(arrays),
    ]
    for w in WIDTHS:
        cells = []
        for a in arrays:
            above = limits.loc[(limits["array"] == a) & (limits["width"] == w), "snr_above"].iloc[0]
            cells += ["never", "0%"] if not np.isfinite(above) else [f"{above:g}", _share_above(fisher, a, above)]
        lines.append(f"| {WIDTH_LABELS[w]} | " + " | ".join(cells) + " |")
    if by_e is not None and not by_e.empty:
        lines += _by_e_lines(by_e, tolerance)
    lines += [
        "",
        "Median posterior width / Fisher error per SNR bin (n: sources; *runs differ*: the largest, over the "
        "widths, of the median relative difference between a source's two runs):",
        "",
        "| array | SNR | n | " + " | ".join(WIDTH_LABELS[w] for w in WIDTHS) + " | runs differ |",
        "|---|---|---|" + "---|" * len(WIDTHS) + "---|",
    ]
    for r in medians.to_dict("records"):
        ratios = " | ".join(f"{r[f'ratio_{w}']:.2g}" for w in WIDTHS)
        agree = np.array([r[f"agree_{w}"] for w in WIDTHS], dtype=float)
        differ = f"{np.max(agree[np.isfinite(agree)]):.0%}" if np.isfinite(agree).any() else "–"
        lines.append(f"| {r['array'].upper()} | {r['snr_bin']} | {int(r['n'])} | {ratios} | {differ} |")
    return lines
