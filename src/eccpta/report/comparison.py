"""The comparison report: every headline number of the paper beside ours in each convention
preset, the difference, and its cause where an experiment of the pipeline measures one.

Causes are read from the pipeline's own tables: the convention study (each switch of the paper
preset on the same populations), the e0 decomposition (candidates and resolved sources per f_k
bin) and the Fisher degeneracy flags. A difference no experiment isolates is reported as such.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, replace

import numpy as np
import pandas as pd

from .. import paper
from ..arrays.pta import ARRAY_NAMES
from ..fisher.posterior_study import TRUST_TOLERANCE, fisher_within
from ..fisher.selection import E_CLASSES, e_class_label

__all__ = [
    "Claim",
    "PAPER_CLAIMS",
    "ROBUSTNESS_COLUMNS",
    "robustness_cause",
    "claim_e_class",
    "posterior_cause",
    "comparison_table",
    "comparison_summary",
    "comparison_markdown",
]


@dataclass(frozen=True)
class Claim:
    """One number the paper states.

    ``kind``: "interval" (median and 68% interval ``low``..``high``), "approx" (≈ value, agreeing
    within ``tolerance``, absolute, or for a fraction within twice its binomial error), "upper"
    (below value).
    """

    key: str
    text: str
    where: str
    quantity: str
    array: str
    e0: float
    selection: str
    value: float
    kind: str
    low: float = np.nan
    high: float = np.nan
    tolerance: float = np.nan


NAN = np.nan
_F = paper.FISHER_SKA


def _interval(array, e0):
    med, lo, hi = paper.NRES[(array, e0)]
    return med, "interval", lo, hi


#: the paper's headline numbers (values from :mod:`eccpta.paper`)
PAPER_CLAIMS = (
    Claim(
        "nres_mpta_0",
        "MPTA (SNR > 3) resolves 4 (+3/-2) sources",
        "Conclusions; Sect. 5.1",
        "n_res",
        "mpta",
        0.0,
        "",
        *_interval("mpta", 0.0),
    ),
    Claim(
        "nres_mpta_09",
        "MPTA: 4 sources, independent of e0",
        "Sect. 5.1",
        "n_res",
        "mpta",
        0.9,
        "",
        *_interval("mpta", 0.9),
    ),
    Claim(
        "nres_ska_0",
        "SKA (SNR > 5) resolves 30 (+11/-10) for circular populations",
        "Conclusions",
        "n_res",
        "ska",
        0.0,
        "",
        *_interval("ska", 0.0),
    ),
    Claim(
        "nres_ska_09", "SKA: 40 (+15/-15) at e0 = 0.9", "Conclusions", "n_res", "ska", 0.9, "", *_interval("ska", 0.9)
    ),
    Claim(
        "white_excess",
        "SKA with white noise only resolves ~30% more",
        "Sect. 5.1",
        "white_excess",
        "ska_white",
        NAN,
        "median over e0",
        paper.WHITE_EXCESS,
        "approx",
        tolerance=0.10,
    ),
    Claim(
        "snr15",
        "90% of the SKA detections have SNR < 15",
        "Sect. 5.1",
        "frac_snr_below_15",
        "ska",
        NAN,
        "",
        paper.FRAC_SNR_BELOW_15,
        "approx",
        tolerance=0.05,
    ),
    *(
        Claim(
            f"{q}_{array}",
            f"median {label} ~10^{np.log10(m[key]):g} {unit} ({array.upper()})",
            "Conclusions",
            f"median_log10_{key}",
            array,
            NAN,
            "",
            float(np.log10(m[key])),
            "approx",
            tolerance=0.25,
        )
        for array, m in paper.SOURCE_MEDIANS.items()
        for q, key, label, unit in (("mc", "mc", "chirp mass", "Msun"), ("f2", "f2", "f_2", "Hz"))
    ),
    *(
        Claim(
            f"z_peak_{array}",
            f"the redshift distribution of the {array.upper()} detections peaks at z < 0.25",
            "Sect. 5.2",
            "peak_z",
            array,
            NAN,
            "",
            paper.REDSHIFT_PEAK_BELOW,
            "upper",
        )
        for array in ("ska", "mpta")
    ),
    *(
        Claim(
            f"f2_below_T_{array}",
            f"up to half of the {array.upper()} detections at e0 = {e0:g} have f_2 < 1/T",
            "Sect. 5.2",
            "frac_f2_below_1_over_T",
            array,
            e0,
            "",
            v,
            "approx",
            tolerance=0.15,
        )
        for (array, e0), v in paper.FRAC_F2_BELOW_1_OVER_T.items()
    ),
    Claim(
        "dfk",
        "Δf_k/f_k always < 1% (SKA)",
        "Sect. 5.3",
        "fisher_d_fk_rel",
        "ska",
        NAN,
        "SNR 5-10",
        _F["d_fk_rel_max"],
        "upper",
    ),
    Claim(
        "zeta_15",
        "Δζ/ζ 0.2-0.3 at SNR > 15 (SKA)",
        "Sect. 5.3",
        "fisher_d_zeta_rel",
        "ska",
        NAN,
        "SNR > 15",
        _F["d_zeta_rel_snr15"],
        "approx",
        tolerance=0.05,
    ),
    Claim(
        "zeta_15_low_e",
        "Δζ/ζ ~30% at SNR > 15 for e < 0.1 (SKA)",
        "Sect. 5.3",
        "fisher_d_zeta_rel",
        "ska",
        NAN,
        "SNR > 15, e < 0.1",
        _F["d_zeta_rel_snr15_low_e"],
        "approx",
        tolerance=0.05,
    ),
    Claim(
        "zeta_15_high_e",
        "Δζ/ζ ~20% at SNR > 15 for high e (SKA; read as e > 0.6)",
        "Sect. 5.3",
        "fisher_d_zeta_rel",
        "ska",
        NAN,
        "SNR > 15, e > 0.6",
        _F["d_zeta_rel_snr15_high_e"],
        "approx",
        tolerance=0.05,
    ),
    Claim(
        "sky_5_10",
        "ΔΩ ~200 deg^2 at 5 < SNR < 10 (SKA)",
        "Sect. 5.3; Conclusions",
        "fisher_sky_area_deg2",
        "ska",
        NAN,
        "SNR 5-10",
        _F["sky_area_deg2_snr5_10"],
        "approx",
        tolerance=60,
    ),
    Claim(
        "sky_15",
        "ΔΩ ~20 deg^2 at SNR > 15 (SKA)",
        "Sect. 5.3; Conclusions",
        "fisher_sky_area_deg2",
        "ska",
        NAN,
        "SNR > 15",
        _F["sky_area_deg2_snr15"],
        "approx",
        tolerance=6,
    ),
    Claim(
        "l0_low_e",
        "Δl_0 ~10 deg at 10 < SNR < 15 for e < 0.2 (SKA)",
        "Sect. 5.3",
        "fisher_d_l0_deg",
        "ska",
        NAN,
        "SNR 10-15, e < 0.2",
        _F["d_l0_deg_low_e"],
        "approx",
        tolerance=3,
    ),
    Claim(
        "l0_high_e",
        "Δl_0 ~1 deg at 10 < SNR < 15 for e > 0.6 (SKA)",
        "Sect. 5.3",
        "fisher_d_l0_deg",
        "ska",
        NAN,
        "SNR 10-15, e > 0.6",
        _F["d_l0_deg_high_e"],
        "approx",
        tolerance=0.5,
    ),
    *(
        Claim(
            f"{quantity}_{sample}",
            f"{quantity} > 1 for {'< ' if sample == 'h_above_threshold' else ''}"
            f"{100 * v:g}% of the {'binaries with h > h_th' if sample == 'h_above_threshold' else 'SKA-resolved'}"
            + (" (the paper's printed γ'')" if quantity == "D_gamma_paper" else ""),
            "Sect. 6",
            f"frac_{quantity}_above_1",
            "ska" if sample == "ska_resolved" else "candidates",
            NAN,
            "",
            v,
            "upper" if sample == "h_above_threshold" else "approx",
            tolerance=v,
        )
        for (sample, quantity), v in paper.FRAC_DRIFT_ABOVE_1.items()
    ),
)


def _ours(headline, claim, preset):
    """Our row for a claim in a preset: its own population set if it resolved all, else the subsample."""
    h = headline[
        (headline["quantity"] == claim.quantity)
        & (headline["conventions"] == preset)
        & (headline["array"] == claim.array)
        & (headline["selection"] == claim.selection)
    ]
    h = h[h["e0"].isna()] if np.isnan(claim.e0) else h[np.isclose(h["e0"], claim.e0)]
    for pops in ("all", "subsample"):
        if (h["populations"] == pops).any():
            return h[h["populations"] == pops].iloc[0]
    return None


def _agrees(claim, row):
    if row is None or not np.isfinite(row["value"]):
        return "no value"
    v = float(row["value"])
    if claim.kind == "interval":
        inside = claim.low <= v <= claim.high and row["p16"] <= claim.value <= row["p84"]
        return "agrees" if inside else "differs"
    if claim.kind == "upper":
        return "agrees" if v < claim.value else "differs"
    if abs(v - claim.value) <= claim.tolerance:
        return "agrees"
    if claim.quantity.startswith("frac_") and np.isfinite(row["n"]):
        # a fraction of n objects: binomial standard error at the paper's value
        sigma = np.sqrt(claim.value * (1 - claim.value) / row["n"])
        if abs(v - claim.value) <= 2 * sigma:
            return f"agrees within statistics (2σ = {2 * sigma:.2g} for n = {int(row['n'])})"
    return "differs"


def _fmt(row):
    if row is None:
        return "–"
    v = float(row["value"])
    text = f"{v:.3g}"
    if np.isfinite(row["p16"]) and row["quantity"] == "n_res":
        text += f" [{row['p16']:.3g}, {row['p84']:.3g}]"
    return text + (
        f" ({row['populations']}, n = {int(row['n'])})" if np.isfinite(row["n"]) else f" ({row['populations']})"
    )


def _convention_cause(conventions, array):
    """The convention study's split of the presets for an array (mean N_res on the same populations):
    corrected -> paper by its two switches, corrected -> timing by its three steps."""
    c = conventions[conventions["array"] == array].set_index("convention")
    if not {"corrected", "paper"} <= set(c.index):
        return ""
    mean = {name: c.loc[name, "mean_n_res"] for name in c.index}
    text = (
        f"convention study (convention_summary.csv, {int(c.loc['paper', 'n_populations'])} populations, mean "
        f"N_res): corrected {mean['corrected']:.3g} → paper {mean['paper']:.3g}; each switch alone: the s(t0) "
        f"offset {mean.get('subtract_t0_only', np.nan):.3g}, the sub-band harmonics "
        f"{mean.get('harmonics_below_band_only', np.nan):.3g}"
    )
    if {"timing_quadratic", "timing"} <= set(c.index):
        text += (
            f"; corrected → timing {mean['timing']:.3g} in steps: the exact span with the spin-down fitted "
            f"(timing_quadratic) {mean['timing_quadratic']:.3g}, + the astrometric fit {mean['timing']:.3g}"
        )
    return text


def _e0_cause(decomposition, preset, array):
    """Change from e0 = 0 to 0.9 of the mean resolved sources per f_k bin and of the candidates."""
    d = decomposition[(decomposition["binning"] == "fk")]
    pops = "all" if ((d["conventions"] == preset) & (d["populations"] == "all")).any() else "subsample"
    out = []
    for who, sel in (
        ("resolved", (d["conventions"] == preset) & (d["array"] == array)),
        ("candidates", d["array"] == "candidates"),
    ):
        g = d[sel & (d["populations"] == pops)]
        lo, hi = g[np.isclose(g["e0"], 0.0)].set_index("bin"), g[np.isclose(g["e0"], 0.9)].set_index("bin")
        if lo.empty or hi.empty:
            return ""
        change = (hi["mean_per_population"] - lo["mean_per_population"]).reindex(lo.index)
        out.append(f"{who} " + ", ".join(f"{b.removeprefix('log10 f_k/Hz ')}: {v:+.3g}" for b, v in change.items()))
    return (
        "e0 trend: from e0 = 0 to 0.9 the mean number per population changes by log10 f_k bin "
        "(e0_decomposition.csv): " + "; ".join(out)
    )


def _conditional_cause(claim, headline, preset, quantity, label, unit=""):
    """The headline's conditional Fisher median for the claim's array and selection, set beside the
    paper's value."""
    row = _ours(headline, replace(claim, quantity=quantity), preset)
    if row is None:
        return ""
    v = float(row["value"])
    if abs(v - claim.value) <= claim.tolerance:
        verdict = f"within the paper's tolerance of its {claim.value:g}{unit}: the paper's number is that error"
    else:
        verdict = f"not the paper's {claim.value:g}{unit} either; the difference is not isolated"
    return f"{label} ({quantity}): median {v:.3g}{unit}, {verdict}"


def _white_cause(claim, headline, preset):
    """Median log10 f_2 of the same populations resolved by the SKA with white noise only, and of the
    MPTA (the paper's Sect. 5.2 calls the SKA's f_2 systematically higher than the MPTA's)."""

    def median(array):
        row = _ours(headline, replace(claim, array=array), preset)
        return np.nan if row is None else float(row["value"])

    ska, white, mpta = median("ska"), median("ska_white"), median("mpta")
    if not np.all(np.isfinite([ska, white, mpta])):
        return ""
    accounts = (
        "" if abs(white - claim.value) <= claim.tolerance else ", so the red noise does not account for the difference"
    )
    printed = {a: f"~10^{np.log10(m['f2']):g}" for a, m in paper.SOURCE_MEDIANS.items()}
    order = (
        f"above the MPTA's {mpta:.3g}, as Sect. 5.2 states ('systematically higher for SKA'); the conclusions' "
        f"{printed['ska']} for the SKA, below their {printed['mpta']} for the MPTA, contradicts Sect. 5.2"
        if ska > mpta
        else f"below the MPTA's {mpta:.3g}, as the conclusions' numbers have it (Sect. 5.2 says the opposite)"
    )
    return (
        f"red noise: the SKA with white noise only (same populations) gives median log10 f_2 {white:.3g} "
        f"against {ska:.3g} with red noise{accounts}; ours is {order}"
    )


#: the robustness.csv column (:mod:`eccpta.resolve.robustness`) of each claim it measures (the
#: redshift claims by the median z: the histogram peak of a near-flat distribution jumps between
#: bins from one subsample to the next)
ROBUSTNESS_COLUMNS = {
    "nres_mpta_0": "nres_median_mpta_e0_0",
    "nres_mpta_09": "e0_ratio_mpta",
    "nres_ska_0": "nres_median_ska_e0_0",
    "nres_ska_09": "e0_ratio_ska",
    "mc_ska": "median_log10_mc_ska",
    "mc_mpta": "median_log10_mc_mpta",
    "f2_ska": "median_log10_f2_ska",
    "f2_mpta": "median_log10_f2_mpta",
    "z_peak_ska": "median_z_ska",
    "z_peak_mpta": "median_z_mpta",
    "D_f_ska_resolved": "frac_D_f_above_1_ska",
}


def robustness_cause(claim_key, robustness, preset, min_fraction=0.25):
    """The variant of the robustness study (robustness.csv) that moves a claim's value most from
    the baseline, and by how much ('' where the table has no such column or value). Variants with
    fewer than ``min_fraction`` of the baseline's populations (a small split of the library) are
    left out: their statistics are dominated by their few models."""
    col = ROBUSTNESS_COLUMNS.get(claim_key)
    t = robustness[robustness["preset"] == preset]
    if t.empty:
        t = robustness[robustness["preset"] == robustness["preset"].iloc[0]]
    if col is None or col not in t or not (t["variant"] == "baseline").any():
        return ""
    t = t.set_index("variant")
    base = float(t.loc["baseline", col])
    t = t[t["n_populations"] >= min_fraction * t.loc["baseline", "n_populations"]]
    change = (t[col].astype(float) - base).drop("baseline").dropna()
    if not np.isfinite(base) or change.empty:
        return ""
    top = change.abs().idxmax()
    se = ""
    if col.startswith("e0_ratio_"):
        err = col.replace("e0_ratio_", "e0_ratio_se_")
        se = f" (± {float(t.loc['baseline', err]):.2g} → ± {float(t.loc[top, err]):.2g})"
    return (
        f"robustness study (robustness.csv, {t['preset'].iloc[0]} preset, {int(t.loc['baseline', 'n_populations'])} "
        f"populations in the baseline): {col} {base:.3g} in the baseline; the variant that moves it most (of those "
        f"with at least {min_fraction:.0%} of its populations) is {top} ({t.loc[top, 'config_diff']}, "
        f"{int(t.loc[top, 'n_populations'])} populations): {float(t.loc[top, col]):.3g} ({change[top]:+.3g}){se}"
    )


def _trend_differs(claim, robustness, preset):
    """Whether the robustness baseline's e0 ratio of an e0 = 0.9 N_res claim, mean N_res(0.9) /
    N_res(0), lies more than twice its standard error from the published ratio of medians (an
    N_res that agrees at e0 = 0.9 can still miss the paper's trend with e0)."""
    if claim.quantity != "n_res" or claim.e0 != 0.9:
        return False
    t = robustness[(robustness["variant"] == "baseline") & (robustness["preset"] == preset)]
    if t.empty:
        return False
    ratio, se = (float(t[f"{k}_{claim.array}"].iloc[0]) for k in ("e0_ratio", "e0_ratio_se"))
    published = paper.NRES[(claim.array, 0.9)][0] / paper.NRES[(claim.array, 0.0)][0]
    return bool(abs(ratio - published) > 2 * se)


#: the Fisher claims' quantity -> the posterior check's width (eccpta.fisher.posterior_study.WIDTHS)
_POSTERIOR_WIDTH = {
    "fisher_d_fk_rel": "d_fk_rel",
    "fisher_d_zeta_rel": "d_zeta_rel",
    "fisher_sky_area_deg2": "sky_area_deg2",
    "fisher_d_l0_deg": "d_l0",
}


def claim_e_class(selection):
    """The posterior check's e class (:data:`eccpta.fisher.selection.E_CLASSES`) that holds the e range
    of a claim's ``selection`` ("SNR > 15, e < 0.1": low_e; "..., e > 0.6": high_e), or None."""
    match = re.search(r"\be ([<>]) ([0-9.]+)", selection)
    if match is None:
        return None
    below, bound = match.group(1) == "<", float(match.group(2))
    for name, (lo, hi) in E_CLASSES.items():
        if (below and lo == 0.0 and bound <= hi) or (not below and hi == 1.0 and bound >= lo):
            return name
    return None


def posterior_cause(claim, medians, preset="timing", tolerance=TRUST_TOLERANCE, by_e=None):
    """The posterior check of a Fisher claim: the median posterior width / Fisher error of the claim's
    array in its SNR bin (``medians``: posterior_medians.csv of
    :func:`eccpta.fisher.posterior_study.median_table`, both in ``preset``) and whether the Fisher error
    lies within ``tolerance`` of the posterior width (:func:`eccpta.fisher.posterior_study.fisher_within`);
    '' for other claims or a bin the check did not sample. A claim on an e range that an e class holds
    (:func:`claim_e_class`) takes that class's median from ``by_e`` (posterior_medians_by_e.csv), if given."""
    width = _POSTERIOR_WIDTH.get(claim.quantity)
    if width is None:
        return ""
    snr = claim.selection.split(",")[0].replace("SNR", "").replace(" ", "")  # "5-10", ">15"
    e_class = claim_e_class(claim.selection) if by_e is not None else None
    if e_class is None:
        table, which = medians, "every e"
    else:
        table, which = by_e[by_e["e_class"] == e_class], e_class_label(e_class)
    row = table[(table["array"] == claim.array) & (table["snr_bin"] == snr)]
    if row.empty or not np.isfinite(row[f"ratio_{width}"].iloc[0]):
        return ""
    r = float(row[f"ratio_{width}"].iloc[0])
    within = bool(fisher_within(r, tolerance))
    return (
        f"posterior check ({preset} preset): posterior width / Fisher error {r:.2g} (median of {int(row['n'].iloc[0])} "
        f"{claim.array.upper()} sources at SNR {snr}, {which}), so the Fisher error is "
        + (f"within {tolerance:.0%} of the posterior width" if within else f"not within {tolerance:.0%}")
    )


def _cause(claim, verdict, context):
    """Cause of a difference, from the experiments in ``context``; '' where none applies."""
    notes = []
    headline, preset = context.get("headline"), context["headline_preset"]
    if claim.quantity == "n_res":
        if "conventions" in context:
            notes.append(_convention_cause(context["conventions"], claim.array))
        if claim.e0 == 0.9 and "decomposition" in context:
            notes.append(_e0_cause(context["decomposition"], context["headline_preset"], claim.array))
    if claim.key == "l0_low_e" and "fisher" in context:
        f = context["fisher"]
        g = f[(f["array"] == claim.array) & (f["e"] < 0.2) & (f["snr"] > 10) & (f["snr"] <= 15)]
        if len(g):
            flagged = g["flags"].fillna("").str.contains("degenerate").mean()
            notes.append(
                f"e → 0 degeneracy: {flagged:.0%} of these {len(g)} sources are flagged (only l_0 + γ is "
                "measured; docs/fisher.md; their Δl_0 is the error on l_0 + γ)"
            )
    if headline is not None and claim.key == "l0_low_e":
        notes.append(
            _conditional_cause(
                claim, headline, preset, "fisher_d_l0_gamma_known_deg", "l_0-γ correlation: with γ known", " deg"
            )
        )
    if headline is not None and claim.key.startswith("zeta_15"):
        notes.append(
            _conditional_cause(
                claim, headline, preset, "fisher_d_zeta_rel_inc_known", "ζ-ι correlation: with the inclination known"
            )
        )
    if headline is not None and claim.key == "f2_ska":
        notes.append(_white_cause(claim, headline, preset))
    checked = (
        posterior_cause(
            claim, context["posterior"], context.get("posterior_preset", "timing"), by_e=context.get("posterior_by_e")
        )
        if "posterior" in context
        else ""
    )
    if checked:
        notes.append(checked)
    moved = robustness_cause(claim.key, context["robustness"], preset) if "robustness" in context else ""
    if moved and (not verdict.startswith("agrees") or _trend_differs(claim, context["robustness"], preset)):
        notes.append(moved)
    if verdict == "differs" and not notes:
        notes.append("not isolated by an experiment of the pipeline")
    return "; ".join(n for n in notes if n)


def comparison_table(headline, context, presets=("paper", "timing")):
    """One row per :data:`PAPER_CLAIMS` entry: the published value, ours in each preset, the verdict
    in each preset, the difference (headline preset minus published) and the cause.

    Parameters
    ----------
    headline : pandas.DataFrame
        :func:`eccpta.report.headline.headline_table`.
    context : dict
        ``headline_preset`` (str) and optionally ``conventions`` (convention_summary.csv),
        ``decomposition`` (e0_decomposition.csv), ``fisher`` (the headline preset's per-source
        Fisher errors), ``robustness`` (robustness.csv), ``posterior`` (posterior_medians.csv),
        ``posterior_by_e`` (posterior_medians_by_e.csv) and ``posterior_preset`` (their preset, default
        "timing").
    presets : sequence of str

    Returns
    -------
    pandas.DataFrame
        Columns key, claim, where, published, ``ours_<preset>`` and ``verdict_<preset>`` per preset,
        difference, cause.
    """
    context = {**context, "headline": headline}
    rows = []
    for claim in PAPER_CLAIMS:
        ours = {p: _ours(headline, claim, p) for p in presets}
        main = ours.get(context["headline_preset"])
        verdicts = {p: _agrees(claim, ours[p]) for p in presets}
        published = f"{claim.value:g}" + (f" [{claim.low:g}, {claim.high:g}]" if claim.kind == "interval" else "")
        published = ("< " if claim.kind == "upper" else ("~" if claim.kind == "approx" else "")) + published
        rows.append(
            {
                "key": claim.key,
                "claim": claim.text,
                "where": claim.where,
                "published": published,
                **{f"ours_{p}": _fmt(ours[p]) for p in presets},
                **{f"verdict_{p}": verdicts[p] for p in presets},
                "difference": (f"{float(main['value']) - claim.value:+.3g}" if main is not None else "–"),
                "cause": _cause(claim, verdicts.get(context["headline_preset"], "no value"), context),
            }
        )
    return pd.DataFrame(rows)


def _nres_text(headline, preset, array):
    """'median [p16, p84] at e0 = 0 → median [p16, p84] at e0 = 0.9' of a preset, or '–'."""
    parts = []
    for e0 in (0.0, 0.9):
        row = _ours(headline, Claim("", "", "", "n_res", array, e0, "", NAN, "interval"), preset)
        if row is None:
            return "–"
        parts.append(f"{row['value']:.3g} [{row['p16']:.3g}, {row['p84']:.3g}]")
    return " → ".join(parts)


def comparison_summary(headline, presets, conventions=None):
    """The report's opening lines: N_res at e0 = 0 and 0.9 per array as published, in each of our
    presets (and of each custom array in the headline table), and the measured steps between the
    presets (Markdown lines)."""
    arrays = ("mpta", "ska")
    published = {
        a: " → ".join(
            f"{paper.NRES[(a, e0)][0]:g} [{paper.NRES[(a, e0)][1]:g}, {paper.NRES[(a, e0)][2]:g}]" for e0 in (0.0, 0.9)
        )
        for a in arrays
    }
    lines = [
        "N_res, median [16-84%] at e0 = 0 → e0 = 0.9:",
        "",
        "- **published** (Truant et al.): " + "; ".join(f"{a.upper()} {published[a]}" for a in arrays),
    ]
    for p in presets:
        pops = next(
            (
                r["populations"]
                for r in [_ours(headline, Claim("", "", "", "n_res", "ska", 0.0, "", NAN, "interval"), p)]
                if r is not None
            ),
            "",
        )
        lines.append(
            f"- **ours, {p} preset** ({pops} populations): "
            + "; ".join(f"{a.upper()} {_nres_text(headline, p, a)}" for a in arrays)
        )
    n_res = headline[headline["quantity"] == "n_res"]
    for own in (a for a in dict.fromkeys(n_res["array"]) if a not in ARRAY_NAMES):
        lines.append(
            f"- **{own}** (your array, not in the paper): "
            + "; ".join(f"{p} preset {_nres_text(headline, p, own)}" for p in presets)
        )
    causes = {a: _convention_cause(conventions, a) for a in arrays} if conventions is not None else {}
    causes = {a: c for a, c in causes.items() if c}
    if causes:
        lines += [
            "",
            "Measured causes, on the same populations: " + " ".join(f"{a.upper()}: {c}." for a, c in causes.items()),
        ]
    return lines


def comparison_markdown(table, *, headline_preset, sources, summary=(), sections=()):
    """The comparison as Markdown: the summary lines, a table, further ``sections`` (Markdown lines) and the
    files each line can be checked against."""
    presets = [c.removeprefix("ours_") for c in table.columns if c.startswith("ours_")]
    lines = [
        "# Headline numbers: the paper beside this run",
        "",
        *summary,
        "",
        "In the table, *published* is the paper's value and *ours: X preset* our value in convention preset X "
        "(docs/conventions.md). Verdicts compare the published value with ours (N_res: the published median "
        "inside our 16-84% and ours inside the published 68% interval; ≈ values: within the stated tolerance, "
        "fractions also within twice their binomial error). "
        f"Difference: ours in the `{headline_preset}` preset minus the published value. Every number comes from the "
        "files listed at the end.",
        "",
        "| claim (where) | published | "
        + " | ".join(f"ours: {p} preset" for p in presets)
        + " | "
        + " | ".join(f"verdict ({p} preset)" for p in presets)
        + " | difference | cause |",
        "|---|---|" + "---|" * (2 * len(presets)) + "---|---|",
    ]
    for r in table.to_dict("records"):
        ours = " | ".join(r[f"ours_{p}"] for p in presets)
        verdicts = " | ".join(r[f"verdict_{p}"] for p in presets)
        lines.append(
            f"| {r['claim']} ({r['where']}) | {r['published']} | {ours} | {verdicts} | {r['difference']} | "
            f"{r['cause'] or '–'} |"
        )
    if sections:
        lines += ["", *sections]
    lines += ["", "## Files", ""] + [f"- `{s}`" for s in sources] + [""]
    return "\n".join(lines)
