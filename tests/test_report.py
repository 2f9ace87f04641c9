"""The headline table and the comparison with the paper, on small tables with known answers."""

import numpy as np
import pandas as pd
from helpers import approx

from eccpta.report.comparison import PAPER_CLAIMS, _e0_cause, comparison_markdown, comparison_summary, comparison_table
from eccpta.report.headline import headline_table, nres_rows, source_rows

T = {"mpta": 10.0, "ska": 30.0, "ska_white": 30.0}


def _presets():
    rows = []
    for preset, pops, scale in (("paper", "all", 1.0), ("paper", "subsample", 1.0), ("corrected", "subsample", 0.5)):
        for e0 in (0.0, 0.9):
            for array, med in (("mpta", 4), ("ska", 30 if e0 == 0 else 40), ("ska_white", 39 if e0 == 0 else 52)):
                m = med * scale
                rows.append(
                    {
                        "conventions": preset,
                        "populations": pops,
                        "array": array,
                        "e0": e0,
                        "n_populations": 10,
                        "median": m,
                        "p16": m * 0.6,
                        "p84": m * 1.4,
                        "mean": m,
                    }
                )
    return pd.DataFrame(rows)


def _sources(n=200, seed=1):
    rng = np.random.default_rng(seed)
    return pd.DataFrame(
        {
            "array": np.repeat(["ska", "mpta"], n // 2),
            "e0": np.tile([0.0, 0.9], n // 2),
            "draw": np.arange(n) % 2,
            "mc": 10 ** rng.uniform(8.5, 10, n),
            "z": rng.uniform(0, 1, n),
            "f2": np.tile([0.05, 0.2], n // 2),
            "e": np.linspace(0, 0.99, n),
            "snr": np.tile([6.0, 20.0, 7.0, 8.0], n // 4),
        }
    )


def test_nres_rows_and_white_excess():
    rows = pd.DataFrame(nres_rows(_presets()))
    n = rows[(rows["quantity"] == "n_res") & (rows["conventions"] == "paper") & (rows["populations"] == "all")]
    assert len(n) == 6 and n[(n["array"] == "ska") & (n["e0"] == 0.9)]["value"].item() == 40
    white = rows[
        (rows["quantity"] == "white_excess") & (rows["conventions"] == "paper") & (rows["populations"] == "all")
    ]
    assert white[white["e0"] == 0.0]["value"].item() == approx(39 / 30 - 1)
    assert white[white["e0"].isna()]["value"].item() == approx(np.median([39 / 30, 52 / 40]) - 1)


def test_source_rows_fractions_and_medians():
    src = _sources()
    rows = pd.DataFrame(source_rows(src, "paper", "all", T))
    ska_all = rows[(rows["array"] == "ska") & rows["e0"].isna()].set_index("quantity")
    assert ska_all.loc["frac_snr_below_15", "value"] == approx(0.75)  # 3 of every 4 SNR values
    g = src[src["array"] == "ska"]
    assert ska_all.loc["median_log10_mc", "value"] == approx(np.log10(np.median(g["mc"])))
    assert ska_all.loc["frac_e_below_0.6", "value"] == approx((g["e"] < 0.6).mean())
    # f_2 T < 1: 0.05 * 30 = 1.5 and 0.2 * 30 = 6 for the SKA (none); 0.05 * 10 = 0.5 for the MPTA (half)
    assert ska_all.loc["frac_f2_below_1_over_T", "value"] == 0.0
    mpta = rows[(rows["array"] == "mpta") & rows["e0"].isna()].set_index("quantity")
    assert mpta.loc["frac_f2_below_1_over_T", "value"] == approx(0.5)
    # z uniform on [0, 1): the peak is the centre of the fullest 0.05-wide bin
    counts = np.bincount(np.floor(g["z"] / 0.05).astype(int))
    assert ska_all.loc["peak_z", "value"] == approx((np.argmax(counts) + 0.5) * 0.05)


def test_redshift_peak_is_the_fullest_bin():
    from eccpta.report.headline import redshift_peak

    assert redshift_peak([0.01, 0.12, 0.13, 0.14, 0.6]) == approx(0.125)
    assert redshift_peak([0.31]) == approx(0.325)


def _fisher(n=400, seed=2):
    rng = np.random.default_rng(seed)
    return pd.DataFrame(
        {
            "array": "ska",
            "snr": rng.uniform(5, 30, n),
            "e": rng.uniform(0, 0.9, n),
            "d_fk_rel": rng.uniform(1e-3, 5e-3, n),
            "sky_area_deg2": rng.uniform(10, 300, n),
            "d_zeta_rel": rng.uniform(0.1, 0.4, n),
            "d_l0": np.deg2rad(rng.uniform(0.5, 20, n)),
            "d_e": rng.uniform(0.01, 0.05, n),
            "flags": "",
            "d_zeta_rel_inc_known": rng.uniform(0.02, 0.1, n),
            "d_l0_gamma_known": np.deg2rad(rng.uniform(5, 15, n)),
        }
    )


def test_comparison_verdicts_follow_the_numbers():
    src, fisher = _sources(), _fisher()
    headline = headline_table(
        _presets(), {"paper": src, "corrected": src[src["draw"] == 0]}, {"paper": fisher}, T, subsample_draws=[0]
    )
    table = comparison_table(headline, {"headline_preset": "paper"}, ("paper", "corrected")).set_index("key")
    assert set(table.index) == {c.key for c in PAPER_CLAIMS}
    assert table.loc["nres_ska_0", "verdict_paper"] == "agrees"  # 30 [18, 42] against the paper's 30 [20, 41]
    assert table.loc["nres_ska_0", "verdict_corrected"] == "differs"  # 15 [9, 21]
    assert table.loc["dfk", "verdict_paper"] == "agrees"  # all below 1%
    assert table.loc["snr15", "verdict_paper"] == "differs"  # 0.75 against ~0.90
    assert table.loc["snr15", "cause"] == "not isolated by an experiment of the pipeline"
    assert table.loc["nres_ska_0", "ours_corrected"].startswith("15 [9, 21] (subsample")
    md = comparison_markdown(
        table.reset_index(),
        headline_preset="paper",
        sources=["tables/headline.csv"],
        summary=comparison_summary(headline, ("paper", "corrected")),
    )
    assert md.count("\n| ") == len(PAPER_CLAIMS) + 1 and "`tables/headline.csv`" in md
    assert "| published | ours: paper preset | ours: corrected preset |" in md
    assert "- **published** (Truant et al.): MPTA 4 [2, 7] → 4 [2, 7]" in md
    assert (
        "- **ours, corrected preset** (subsample populations): MPTA 2 [1.2, 2.8] → 2 [1.2, 2.8]; SKA 15 [9, 21]" in md
    )


def test_convention_study_is_the_cause_of_the_preset_gap():
    headline = headline_table(_presets(), {"paper": _sources()}, {}, T, subsample_draws=[0])
    conventions = pd.DataFrame(
        {
            "array": "ska",
            "convention": [
                "corrected",
                "subtract_t0_only",
                "harmonics_below_band_only",
                "paper",
                "timing_quadratic",
                "timing",
            ],
            "n_populations": 200,
            "mean_n_res": [14.0, 31.0, 14.2, 31.4, 12.5, 12.0],
        }
    )
    table = comparison_table(headline, {"headline_preset": "paper", "conventions": conventions}).set_index("key")
    cause = table.loc["nres_ska_0", "cause"]
    assert "corrected 14 → paper 31.4; each switch alone: the s(t0) offset 31, the sub-band harmonics 14.2" in cause
    assert (
        "corrected → timing 12 in steps: the exact span with the spin-down fitted (timing_quadratic) 12.5, "
        "+ the astrometric fit 12"
    ) in cause
    summary = comparison_summary(headline, ("paper",), conventions)
    assert summary[-1].startswith("Measured causes, on the same populations: SKA: convention study (")


def test_drift_fractions_enter_the_headline_and_are_compared():
    drift = pd.DataFrame(
        {
            "sample": ["h_above_threshold", "ska_resolved", "ska_resolved"],
            "quantity": ["D_f", "D_f", "D_gamma"],
            "n_total": [1000, 50, 50],
            "frac_above_1": [0.0004, 0.02, 0.0],
        }
    )
    headline = headline_table(_presets(), {"paper": _sources()}, {}, T, subsample_draws=[0], drift={"paper": drift})
    rows = headline[headline["quantity"].str.startswith("frac_D")].set_index(["quantity", "array"])
    assert rows.loc[("frac_D_f_above_1", "candidates"), "populations"] == "subsample"
    assert rows.loc[("frac_D_f_above_1", "ska"), "populations"] == "all"  # the preset resolved every population
    table = comparison_table(headline, {"headline_preset": "paper"}).set_index("key")
    assert table.loc["D_f_h_above_threshold", "verdict_paper"] == "agrees"  # 0.04% < 0.1%
    assert table.loc["D_f_ska_resolved", "verdict_paper"] == "differs"  # 2% against ~0.1%
    assert table.loc["D_gamma_ska_resolved", "verdict_paper"] == "agrees"  # 0 within 0.1% of 0.1%


def test_a_fraction_of_few_objects_agrees_within_its_binomial_error():
    drift = pd.DataFrame({"sample": ["ska_resolved"], "quantity": ["D_f"], "n_total": [200], "frac_above_1": [0.005]})
    headline = headline_table(_presets(), {"paper": _sources()}, {}, T, subsample_draws=[0], drift={"paper": drift})
    verdict = (
        comparison_table(headline, {"headline_preset": "paper"})
        .set_index("key")
        .loc["D_f_ska_resolved", "verdict_paper"]
    )
    assert verdict.startswith("agrees within statistics")  # 1 of 200 against 0.1%: 2 sigma = 0.0045


def test_conditional_fisher_errors_and_white_noise_f2_enter_the_causes():
    """The conditional Fisher medians (γ known, inclination known) are set beside the paper's Δl_0
    and Δζ/ζ, and the SKA's median f_2 beside the same populations' white-noise-only one."""
    src = _sources()
    white = src[src["array"] == "ska"].assign(array="ska_white", f2=0.1)
    headline = headline_table(
        _presets(), {"paper": pd.concat([src, white])}, {"paper": _fisher()}, T, subsample_draws=[0]
    )
    known = headline[headline["quantity"] == "fisher_d_l0_gamma_known_deg"].set_index("selection")["value"]
    assert 5 < known["SNR 10-15, e < 0.2"] < 15
    table = comparison_table(headline, {"headline_preset": "paper"}).set_index("key")
    assert "with γ known (fisher_d_l0_gamma_known_deg): median" in table.loc["l0_low_e", "cause"]
    assert (
        "within the paper's tolerance of its 10 deg: the paper's number is that error" in table.loc["l0_low_e", "cause"]
    )
    assert "the difference is not isolated" in table.loc["zeta_15", "cause"]  # 0.06 with ι known, not ~0.25
    for key in ("zeta_15", "zeta_15_low_e", "zeta_15_high_e"):
        assert "with the inclination known (fisher_d_zeta_rel_inc_known)" in table.loc[key, "cause"]
    ska = np.log10(np.median(src.loc[src["array"] == "ska", "f2"]))
    cause = table.loc["f2_ska", "cause"]
    assert f"white noise only (same populations) gives median log10 f_2 {np.log10(0.1):.3g}" in cause
    assert f"against {ska:.3g} with red noise" in cause


def test_posterior_check_enters_the_fisher_claims_causes():
    """With the posterior check's medians, each Fisher claim of the SKA names the median posterior
    width / Fisher error of its SNR bin and whether the Fisher error is within 20% of it; other claims
    and unsampled bins get nothing."""
    from eccpta.fisher.posterior_study import WIDTHS
    from eccpta.report.comparison import PAPER_CLAIMS, posterior_cause

    medians = pd.DataFrame({"array": "ska", "snr_bin": ["5-10", "10-15", ">15"], "n": [16, 16, 16]})
    for w in WIDTHS:
        medians[f"ratio_{w}"] = [0.5, 1.1, 0.95]
    claims = {c.key: c for c in PAPER_CLAIMS}
    assert "1.1 (median of 16 SKA sources at SNR 10-15" in posterior_cause(claims["l0_low_e"], medians)
    assert posterior_cause(claims["dfk"], medians).endswith("not within 20%")  # SNR 5-10: 0.5
    assert posterior_cause(claims["sky_15"], medians).endswith("within 20% of the posterior width")
    assert posterior_cause(claims["nres_ska_0"], medians) == ""
    assert posterior_cause(claims["dfk"], medians.iloc[1:]) == ""  # the bin was not sampled
    assert posterior_cause(claims["dfk"], medians.assign(ratio_d_fk_rel=0.0)).endswith("not within 20%")
    headline = headline_table(_presets(), {"paper": _sources()}, {"paper": _fisher()}, T, subsample_draws=[0])
    table = comparison_table(headline, {"headline_preset": "paper", "posterior": medians}).set_index("key")
    assert "posterior check (timing preset): posterior width / Fisher error 0.95" in table.loc["zeta_15", "cause"]
    # a claim on an e range takes the median of the e class that holds it, where the table is given
    by_e = pd.concat([medians.assign(e_class="low_e", n=8), medians.assign(e_class="high_e", n=8)], ignore_index=True)
    by_e.loc[by_e["e_class"] == "high_e", "ratio_d_l0"] = 0.3
    low = posterior_cause(claims["l0_low_e"], medians, by_e=by_e)
    assert "1.1 (median of 8 SKA sources at SNR 10-15, e < 0.2)" in low
    high = posterior_cause(claims["l0_high_e"], medians, by_e=by_e)
    assert "0.3 (median of 8 SKA sources at SNR 10-15, e ≥ 0.5)" in high and high.endswith("not within 20%")
    assert "e < 0.2" in posterior_cause(claims["zeta_15_low_e"], medians, by_e=by_e)  # e < 0.1 lies in e < 0.2
    assert "16 SKA sources at SNR 5-10, every e" in posterior_cause(claims["dfk"], medians, by_e=by_e)
    context = {"headline_preset": "paper", "posterior": medians, "posterior_by_e": by_e}
    table = comparison_table(headline, context).set_index("key")
    assert "Fisher error 0.3 (median of 8 SKA sources at SNR 10-15, e ≥ 0.5)" in table.loc["l0_high_e", "cause"]


def test_claim_e_class_is_the_posterior_class_that_holds_the_claims_e_range():
    from eccpta.report.comparison import claim_e_class

    assert claim_e_class("SNR > 15, e < 0.1") == "low_e" and claim_e_class("SNR 10-15, e < 0.2") == "low_e"
    assert claim_e_class("SNR 10-15, e > 0.6") == "high_e" and claim_e_class("SNR > 15, e > 0.5") == "high_e"
    assert claim_e_class("SNR 5-10") is None and claim_e_class("SNR > 15, e < 0.3") is None
    assert claim_e_class("SNR > 15, e > 0.4") is None


def test_posterior_section_states_each_parameters_trust_limit_and_the_share_of_sources_above_it():
    """The report's posterior section: per parameter and array, the SNR above which the Fisher error is
    trusted (the lowest bin edge from which every median ratio passes), the share of the Fisher table's
    sources above it, 'never' where the highest bin fails, and the medians per bin."""
    from eccpta.fisher.posterior_study import WIDTHS
    from eccpta.report.posterior_check import posterior_section

    medians = pd.DataFrame({"array": "ska", "snr_bin": ["5-10", "10-15", ">15"], "n": [8, 8, 8]})
    for w in WIDTHS:
        medians[f"ratio_{w}"] = [0.5, 1.1, 0.95]
    medians["ratio_d_e"] = [1.0, 1.05, 2.0]  # the highest bin fails: never
    medians["ratio_d_inc"] = [0.9, 1.0, 1.0]  # every bin passes: from the threshold
    for w in WIDTHS:
        medians[f"agree_{w}"] = [0.1, 0.05, 0.02]
    medians["agree_d_psi"] = [0.4, np.nan, 0.03]  # the largest width's difference, NaN ignored
    fisher = pd.DataFrame({"array": ["ska"] * 4 + ["mpta"], "snr": [6.0, 8.0, 12.0, 30.0, 4.0]})
    lines = posterior_section(medians, fisher, "timing")
    rows = {line.split(" | ")[0].lstrip("| "): line for line in lines if line.startswith("| Δ")}
    assert rows["Δf_k/f_k"] == "| Δf_k/f_k | 10 | 50% of 4 |"
    assert rows["Δe"] == "| Δe | never | 0% |"
    assert rows["Δι"] == "| Δι | 5 | 100% of 4 |"
    assert "| SKA | >15 | 8 | 0.95 | 0.95 | 2 | 1 | 0.95 | 0.95 | 0.95 | 0.95 | 3% |" in lines
    assert "| SKA | 5-10 | 8 | 0.5 | 0.5 | 1 | 0.9 | 0.5 | 0.5 | 0.5 | 0.5 | 40% |" in lines
    assert "| SKA | 10-15 | 8 | 1.1 | 1.1 | 1.1 | 1 | 1.1 | 1.1 | 1.1 | 1.1 | 5% |" in lines
    no_runs = posterior_section(medians.assign(**{f"agree_{w}": np.nan for w in WIDTHS}))
    assert "| SKA | >15 | 8 | 0.95 | 0.95 | 2 | 1 | 0.95 | 0.95 | 0.95 | 0.95 | – |" in no_runs
    assert "| Δf_k/f_k | 10 | – |" in posterior_section(medians)  # no Fisher table: no share
    assert posterior_section(medians.iloc[:0])[-1] == "The check's selection holds no resolved source."
    # with the medians per e class: a table of the limits per array and class
    high = medians.assign(e_class="high_e", ratio_d_inc=[0.9, 1.0, 0.5])  # the highest bin fails: never
    by_e = pd.concat([medians.assign(e_class="low_e"), high], ignore_index=True)
    lines = posterior_section(medians, fisher, "timing", by_e=by_e)
    assert "| parameter | SKA, e < 0.2 | SKA, e ≥ 0.5 |" in lines
    assert "| Δι | 5 | never |" in lines and "| Δe | never | never |" in lines and "| Δf_k/f_k | 10 | 10 |" in lines
    assert not any("e < 0.2" in line for line in posterior_section(medians, fisher, "timing"))


def _decomposition(populations):
    """e0_decomposition rows: the paper preset's SKA and the candidates in two log10 f_k bins."""
    rows = []
    for array, conventions, means in (
        ("ska", "paper", {0.0: (3.0, 5.0), 0.9: (5.0, 4.0)}),
        ("candidates", "", {0.0: (100.0, 50.0), 0.9: (110.0, 55.5)}),
    ):
        for e0, values in means.items():
            for b, v in zip(("log10 f_k/Hz -8.5", "log10 f_k/Hz -8"), values):
                rows.append(
                    {
                        "binning": "fk",
                        "conventions": conventions,
                        "populations": populations,
                        "array": array,
                        "e0": e0,
                        "bin": b,
                        "mean_per_population": v,
                    }
                )
    rows.append(dict(rows[0], binning="mc", mean_per_population=99.0))  # another binning: ignored
    return pd.DataFrame(rows)


def test_e0_cause_states_the_change_per_frequency_bin():
    """The change from e0 = 0 to 0.9 of the mean per population, per f_k bin, resolved then candidates."""
    expected = (
        "e0 trend: from e0 = 0 to 0.9 the mean number per population changes by log10 f_k bin "
        "(e0_decomposition.csv): resolved -8.5: +2, -8: -1; candidates -8.5: +10, -8: +5.5"
    )
    for populations in ("all", "subsample"):
        assert _e0_cause(_decomposition(populations), "paper", "ska") == expected
    no_high_e0 = _decomposition("all")
    assert _e0_cause(no_high_e0[no_high_e0["e0"] == 0.0], "paper", "ska") == ""


def test_robustness_cause_names_the_variant_that_moves_a_claim_most():
    """The largest change from the baseline among the variants with at least a quarter of its
    populations (a small library split is left out), with the e0 ratio's standard errors."""
    from eccpta.report.comparison import robustness_cause

    t = pd.DataFrame(
        {
            "variant": ["baseline", "a", "b", "small"],
            "preset": "paper",
            "config_diff": ["{}", '{"x": [0, 1]}', '{"y": [0, 1]}', '{"z": [0, 1]}'],
            "n_populations": [100, 100, 40, 10],
            "median_log10_f2_ska": [-8.0, -8.1, -7.7, -8.5],
            "e0_ratio_ska": [1.0, 1.2, 0.9, 2.0],
            "e0_ratio_se_ska": [0.05, 0.06, 0.1, 0.3],
        }
    )
    text = robustness_cause("f2_ska", t, "paper")
    assert "median_log10_f2_ska -8 in the baseline" in text and "is b (" in text and "-7.7 (+0.3)" in text
    text = robustness_cause("nres_ska_09", t, "paper")
    assert "is a (" in text and "1.2 (+0.2) (± 0.05 → ± 0.06)" in text
    assert robustness_cause("snr15", t, "paper") == ""  # no robustness column for the claim
    assert "is small (" in robustness_cause("f2_ska", t, "paper", min_fraction=0.05)


def test_an_agreeing_n_res_at_high_e0_cites_the_robustness_study_when_the_e0_trend_differs():
    """SKA: 40 at e0 = 0.9 can agree while the published rise 40/30 does not: the cause then cites
    the variant that moves the e0 ratio most; a ratio within 2 standard errors of 4/3 does not."""
    from eccpta.report.comparison import PAPER_CLAIMS, _cause, _trend_differs

    claim = next(c for c in PAPER_CLAIMS if c.key == "nres_ska_09")
    t = pd.DataFrame(
        {
            "variant": ["baseline", "C_10"],
            "preset": "paper",
            "config_diff": ["{}", '{"C_values": [[0.1, 1.0, 10.0], [10.0]]}'],
            "n_populations": [972, 324],
            "e0_ratio_ska": [1.03, 1.39],
            "e0_ratio_se_ska": [0.03, 0.05],
        }
    )
    context = {"headline_preset": "paper", "robustness": t}
    assert _trend_differs(claim, t, "paper")
    assert "is C_10 (" in _cause(claim, "agrees", context)
    near = t.assign(e0_ratio_ska=[1.30, 1.39])
    assert not _trend_differs(claim, near, "paper")
    assert _cause(claim, "agrees", {**context, "robustness": near}) == ""
    assert not _trend_differs(next(c for c in PAPER_CLAIMS if c.key == "nres_ska_0"), t, "paper")
