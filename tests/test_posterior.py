"""The posterior check of the Fisher errors: the likelihood against the dense time-domain GLS and
the timing-preset Fisher matrix, the sampler on a known Gaussian, and posteriors against Fisher."""

import numpy as np
import pandas as pd
import pytest
from helpers import approx
from test_timing import dense_projectors, powerlaw_background, small_pta, source

from eccpta.fisher import PARAMETERS, fisher_errors, fisher_matrix, posterior_errors
from eccpta.fisher.likelihood import TimingLikelihood
from eccpta.fisher.posterior import CREDIBLE, SourcePrior, run_sampler, summarise
from eccpta.fisher.posterior_study import WIDTHS, median_table, trust_limits
from eccpta.fisher.selection import e_class_label, select_sources
from eccpta.signal.timing_snr import signal_harmonics
from eccpta.signal.waveform import residuals

pytest.importorskip("dynesty", reason="the posterior check needs the 'posterior' extra (dynesty)")

TIMING = "astrometric"


def theta_of(src):
    """Fisher-order parameter vector of a source mapping."""
    return np.array([src[k] for k in PARAMETERS[:7]] + [src["ra"], np.pi / 2 - src["dec"]])


def loud(pta, bg, snr, fk_t=6.3, e=0.3, **over):
    """The test source of ``test_timing`` scaled to the given timing-preset SNR."""
    src = source(fk_t, e, **over)
    return dict(src, zeta=src["zeta"] * snr / fisher_errors(src, pta, bg, timing_model=TIMING)["snr"])


@pytest.mark.parametrize("e", [0.05, 0.6])
def test_likelihood_equals_the_dense_time_domain_gls(e):
    pta = small_pta()
    bg = powerlaw_background(pta)
    truth = loud(pta, bg, 10.0, e=e)
    trial = dict(truth, zeta=1.1 * truth["zeta"], fk=truth["fk"] * 1.002, e=e + 0.03, psi=0.5, dec=-0.4, gamma=1.0)
    t, proj = dense_projectors(pta, bg, TIMING)

    def res(s):
        return residuals(t, s, pta.psr_ra, pta.psr_dec, nmax=signal_harmonics(s["fk"], s["e"], pta.span, pta.cadence))

    d = res(trial) - res(truth)
    dense = float(np.einsum("kt,kts,ks->", d, proj, d))
    assert TimingLikelihood(truth, pta, bg, timing_model=TIMING).chi2(trial) == approx(dense, rel=1e-9)


@pytest.mark.parametrize("e", [0.1, 0.5])
def test_hessian_at_the_truth_is_the_timing_fisher_matrix(e):
    pta = small_pta(n=8)
    bg = powerlaw_background(pta)
    truth = loud(pta, bg, 20.0, e=e)
    like = TimingLikelihood(truth, pta, bg, timing_model=TIMING)
    gamma = fisher_matrix(truth, pta, bg, timing_model=TIMING)[0]
    th0 = theta_of(truth)
    assert like(th0) == approx(0.0, abs=1e-9)
    h = 0.01 / np.sqrt(np.diag(gamma))
    hess = np.zeros((9, 9))
    for i in range(9):
        for j in range(i, 9):
            vals = []
            for a, b in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
                th = th0.copy()
                th[i] += a * h[i]
                th[j] += b * h[j]
                vals.append(like(th))
            hess[i, j] = hess[j, i] = (vals[0] - vals[1] - vals[2] + vals[3]) / (4 * h[i] * h[j])
    scale = np.sqrt(np.outer(np.diag(gamma), np.diag(gamma)))
    assert np.max(np.abs(-hess - gamma) / scale) < 0.01


def test_sampler_recovers_a_known_gaussian():
    """A correlated Gaussian in the sampled coordinates (flat priors there): widths within 5 %,
    the credible sky area within 10 % of the Gaussian's. An effective sample size of 1500 estimates a
    width to 1/sqrt(2 ESS) = 1.8 %, so 5 % is 2.7 standard errors."""
    truth = dict(zeta=1e-10, fk=5.5 / (10 * 3.15576e7), e=0.4, inc=1.0, psi=1.2, l0=3.0, gamma=1.5, ra=2.0, dec=0.3)
    prior = SourcePrior(truth, 10 * 3.15576e7)
    x0 = prior.coordinates(theta_of(truth))
    rng = np.random.default_rng(np.random.SeedSequence([21, 1]))
    sigma = 0.01 * (prior.upper - prior.lower) * rng.uniform(0.5, 2.0, 9)
    a = rng.normal(size=(9, 9))
    s = a @ a.T + 9 * np.eye(9)
    corr = s / np.sqrt(np.outer(np.diag(s), np.diag(s)))
    cov = corr * np.outer(sigma, sigma)
    inv = np.linalg.inv(cov)
    per = prior.periodic

    def loglike(theta):
        d = prior.coordinates(theta) - x0
        d[per] = np.mod(d[per] + prior.upper[per] / 2, prior.upper[per]) - prior.upper[per] / 2
        return -0.5 * d @ inv @ d

    run = run_sampler(loglike, prior, seed=3)
    out = summarise(run, truth, prior)
    expected = {
        "d_zeta_rel": sigma[0],
        "d_fk_rel": sigma[1],
        "d_e": sigma[2],
        "d_inc": sigma[3] / np.sin(truth["inc"]),
        "d_psi": sigma[4],
        "d_l0": sigma[5],
        "d_gamma": sigma[6],
    }
    for key, value in expected.items():
        assert out[key] == approx(value, rel=0.05), key
    area = -2 * np.log(1 - CREDIBLE) * np.pi * np.sqrt(np.linalg.det(cov[7:, 7:])) * (180 / np.pi) ** 2
    assert out["sky_area_deg2"] == approx(area, rel=0.10)
    assert out["n_modes"] == 1 and out["prior_bounded"] == ()
    assert run["converged"] and run["ess"] >= 1500


def test_high_snr_posterior_widths_equal_the_fisher_errors():
    """SNR 60, mid-band (f_k T = 6.3, e = 0.3): every width within 10 % of the Fisher error and
    the credible sky area within 10 % of the Fisher ellipse's 68.27 % area."""
    pta = small_pta(n=20)
    bg = powerlaw_background(pta)
    truth = loud(pta, bg, 60.0)
    fisher = fisher_errors(truth, pta, bg, timing_model=TIMING)
    post = posterior_errors(truth, pta, bg, timing_model=TIMING, seed=1, nlive=400, fisher_box=10.0)
    for key in ("d_zeta_rel", "d_fk_rel", "d_e", "d_inc", "d_psi", "d_l0", "d_gamma"):
        assert post[key] == approx(fisher[key], rel=0.10), key
    assert post["sky_area_deg2"] == approx(-np.log(1 - CREDIBLE) * fisher["sky_area_deg2"], rel=0.10)
    assert post["n_modes"] == 1 and post["prior_bounded"] == () and post["converged"]


def test_nearly_circular_source_gives_flagged_wide_l0_and_gamma():
    """e = 0.01 at SNR 12: gamma fills its period and is flagged, l0 is wide, l0 + gamma is narrower, e
    reaches its prior edge at 0 (a local prior, 4 Fisher errors, keeps the run short; l0 and gamma keep
    their full periods, their Fisher errors exceeding them). The slices explore the ridge
    l0 + gamma = const only in part: l0's interval is 68 % of a flat posterior's here (docs/fisher.md)."""
    pta = small_pta(n=5)
    bg = powerlaw_background(pta)
    truth = loud(pta, bg, 12.0, e=0.01)
    post = posterior_errors(truth, pta, bg, timing_model=TIMING, seed=2, fisher_box=4.0)
    assert post["converged"] and {"gamma", "e"} <= set(post["prior_bounded"])
    assert post["d_l0"] > 0.6 * CREDIBLE * np.pi and post["d_gamma"] > 0.9 * CREDIBLE * np.pi / 2
    assert post["d_l0_plus_gamma"] < 0.5 * post["d_l0"]


def test_same_seed_same_numbers():
    truth = dict(zeta=1e-10, fk=5.5 / (10 * 3.15576e7), e=0.4, inc=1.0, psi=1.2, l0=3.0, gamma=1.5, ra=2.0, dec=0.3)
    prior = SourcePrior(truth, 10 * 3.15576e7)
    x0 = prior.coordinates(theta_of(truth))
    scale = 0.02 * (prior.upper - prior.lower)

    def loglike(theta):
        return -0.5 * np.sum(((prior.coordinates(theta) - x0) / scale) ** 2)

    one, two = (summarise(run_sampler(loglike, prior, seed=5, nlive=50), truth, prior, seed=5) for _ in range(2))
    other = summarise(run_sampler(loglike, prior, seed=6, nlive=50), truth, prior, seed=6)
    assert one == two and one["d_e"] != other["d_e"]


def test_selection_is_seeded_per_bin_and_class():
    """At most per_bin sources per SNR bin and e class, each inside its bin and class; the same seed
    gives the same rows whatever the table's row order, another seed other rows."""
    rng = np.random.default_rng(np.random.SeedSequence([21, 2]))
    n = 400
    table = pd.DataFrame(
        {
            "model": rng.integers(0, 50, n),
            "e0": rng.choice([0.0, 0.5, 0.9], n),
            "C": 1.0,
            "draw": 0,
            "array": rng.choice(["ska", "mpta"], n),
            "fk": rng.uniform(1e-9, 1e-8, n),
            "zeta": rng.uniform(1e-11, 1e-10, n),
            "snr": rng.uniform(5, 40, n),
            "e": rng.uniform(0, 0.95, n),
        }
    )
    one = select_sources(table, "ska", [5, 10, 15], 8, seed=7)
    again = select_sources(table.sample(frac=1.0, random_state=1), "ska", [5, 10, 15], 8, seed=7)
    pd.testing.assert_frame_equal(one, again)
    assert not one.equals(select_sources(table, "ska", [5, 10, 15], 8, seed=8))
    assert (one["array"] == "ska").all() and one.groupby(["snr_bin", "e_class"]).size().max() <= 8
    assert set(one["snr_bin"]) == {"5-10", "10-15", ">15"}
    low = one[one["e_class"] == "low_e"]
    assert (low["e"] < 0.2).all() and (one[one["e_class"] == "high_e"]["e"] >= 0.5).all()
    top = one[one["snr_bin"] == ">15"]
    assert (top["snr"] >= 15).all()


def test_e_class_label_states_each_class_range():
    assert e_class_label("low_e") == "e < 0.2" and e_class_label("high_e") == "e ≥ 0.5"
    assert e_class_label("mid", {"mid": (0.2, 0.5)}) == "0.2 ≤ e < 0.5"


def test_median_table_gives_each_bins_median_ratio_and_run_difference():
    """Per array and SNR bin (in the table's order): the sources, the median of every ratio_<w> and
    agree_<w>."""
    table = pd.DataFrame({"array": ["ska", "ska", "ska", "mpta"], "snr_bin": ["5-10", "5-10", "5-10", "3-10"]})
    for k, w in enumerate(WIDTHS):
        table[f"ratio_{w}"] = [1.0 + k, 3.0 + k, 2.0 + k, 0.5]
        table[f"agree_{w}"] = [0.3, 0.1, np.nan, 0.2]
    med = median_table(table).set_index(["array", "snr_bin"])
    assert list(med.index) == [("ska", "5-10"), ("mpta", "3-10")] and list(med["n"]) == [3, 1]
    assert med.loc[("ska", "5-10"), "ratio_d_e"] == 4.0 and med.loc[("ska", "5-10"), "agree_d_e"] == approx(0.2)
    assert med.loc[("mpta", "3-10"), "agree_sky_area_deg2"] == 0.2
    assert list(median_table(table.iloc[:0]).columns) == list(med.reset_index().columns)
    # split by e class: each class of a bin on its own
    table["e_class"] = ["low_e", "high_e", "low_e", "low_e"]
    by_e = median_table(table, by=("array", "e_class", "snr_bin")).set_index(["array", "e_class", "snr_bin"])
    assert list(by_e.index) == [("ska", "low_e", "5-10"), ("ska", "high_e", "5-10"), ("mpta", "low_e", "3-10")]
    assert list(by_e["n"]) == [2, 1, 1] and by_e.loc[("ska", "low_e", "5-10"), "ratio_d_e"] == 3.5
    assert by_e.loc[("ska", "high_e", "5-10"), "ratio_d_e"] == 5.0


def test_trust_limits_are_the_lowest_bin_from_which_every_median_is_within_the_tolerance():
    """|Fisher / posterior - 1| <= 0.2 in every bin from the limit up (posterior / Fisher in
    [1/1.2, 1/0.8]); a last bin outside gives NaN; the bins' order in the table does not matter."""
    bins = [">15", "5-10", "10-15"]
    ratios = {  # per width, the medians of the bins above
        "d_zeta_rel": [1.1, 0.5, 0.9],  # within from 10
        "d_fk_rel": [0.7, 1.0, 1.0],  # the last bin outside: never
        "d_e": [1.0, 1 / 1.2 + 1e-9, 1 / 0.8 - 1e-9],  # all within (edges): from 5
        "d_inc": [1.0, 1.0, 0.5],  # a gap below the last: from 15
    }
    medians = pd.DataFrame({"array": "ska", "snr_bin": bins, "n": 8})
    for w in WIDTHS:
        medians[f"ratio_{w}"] = ratios.get(w, [np.nan] * 3)
    trust = trust_limits(medians).set_index("width")
    assert trust.loc["d_zeta_rel", "snr_above"] == 10 and trust.loc["d_e", "snr_above"] == 5
    assert trust.loc["d_inc", "snr_above"] == 15 and np.isnan(trust.loc["d_fk_rel", "snr_above"])
    assert np.isnan(trust.loc["d_psi", "snr_above"]) and trust.loc["d_inc", "bins_within"] == "2 of 3"
    assert trust_limits(medians.iloc[:0]).empty
    # with an e class, each (array, class) has its own limits
    high = medians.assign(e_class="high_e", ratio_d_zeta_rel=[0.5, 1.0, 1.0])
    by_e = trust_limits(pd.concat([medians.assign(e_class="low_e"), high], ignore_index=True))
    assert list(by_e.columns) == ["array", "e_class", "width", "snr_above", "bins_within"] and len(by_e) == 16
    limit = by_e.set_index(["e_class", "width"])["snr_above"]
    assert limit["low_e", "d_zeta_rel"] == 10 and np.isnan(limit["high_e", "d_zeta_rel"])
    assert limit["high_e", "d_e"] == 5
    assert list(trust_limits(medians.iloc[:0].assign(e_class=[])).columns)[1] == "e_class"


def test_figure_draws_every_source_hollow_where_its_parameter_reaches_a_prior_edge():
    """Each panel shows every source with a finite ratio once: filled, or hollow where that panel's
    parameter is in ``prior_bounded``; the shaded band is the trust tolerance's range of ratios."""
    from eccpta.figures.posterior import plot_posterior_ratios

    table = pd.DataFrame(
        {
            "array": ["ska", "ska", "mpta"],
            "snr": [6.0, 20.0, 4.0],
            "e": [0.1, 0.7, 0.0],
            "prior_bounded": ["e;sky", "", "e"],
        }
    )
    for w in WIDTHS:
        table[f"ratio_{w}"] = [0.5, 1.0, 2.0]
    axes = plot_posterior_ratios(table).axes
    panel = axes[WIDTHS.index("d_e")]
    points = [
        (c.get_offsets().shape[0], len(c.get_facecolors()) == 0) for c in panel.collections if len(c.get_offsets())
    ]
    assert sorted(points) == [(1, False), (1, True), (1, True)]  # the two e-bounded sources hollow
    zeta = axes[WIDTHS.index("d_zeta_rel")]
    assert sum(len(c.get_offsets()) for c in zeta.collections if len(c.get_facecolors())) == 3  # none bounded
    band = zeta.patches[0]
    assert [band.get_y(), band.get_y() + band.get_height()] == approx([1 / 1.2, 1 / 0.8], rel=1e-12)


def test_source_mask_picks_the_one_source_of_its_row_among_its_populations_sources():
    """f_k and zeta (~1e-9 Hz, ~1e-10) are matched to a relative 1e-5 with no absolute tolerance:
    numpy's default atol of 1e-8 would match every source of the population."""
    from eccpta.fisher.posterior_study import source_mask

    pop = {"model": 52, "draw": 0, "array": "ska", "e0": 0.8, "C": 10.0}
    sources = pd.DataFrame(
        [dict(pop, fk=8.013897e-09, zeta=7.612273e-11), dict(pop, fk=3.946684e-10, zeta=1.125939e-10)]
        + [
            dict(pop, fk=3.946684e-10, zeta=1.125939e-10, array="mpta"),
            dict(pop, fk=3.946684e-10, zeta=1.126e-10, C=1.0),
        ]
    )
    row = dict(pop, fk=3.9466841e-10, zeta=1.1259392e-10)  # as a Fisher table prints them
    assert source_mask(sources, row).tolist() == [False, True, False, False]
    assert not source_mask(sources, dict(row, fk=3.9467e-10 * 1.001)).any()
