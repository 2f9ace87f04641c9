"""A_yr, candidate enumeration, selection and the merger-rate density of a model."""

from pathlib import Path

import numpy as np
import pytest
import yaml
from astropy import constants as const
from astropy import units as u
from helpers import approx
from scipy.special import roots_legendre

from eccpta import settings
from eccpta.population import merger_rate as pop
from eccpta.population import model_library as ml
from eccpta.schema import schema_defaults

ROOT = Path(__file__).resolve().parents[1]
QUICK = {"n_z": 26, "n_log10_mstar": 40, "n_q_star": 12, "d_log10_mbh": 0.05, "n_bulge_fraction_nodes": 4}


def test_toy_merger_rate_matches_closed_form():
    # n_AB = N0 (1+z)^p on [0, Z], a single (m_A, m_B) pair (delta functions on grid nodes):
    # h_c^2 = 4 G^(5/3)/(3 pi^(1/3) c^2) f^(-4/3) N0 Mc^(5/3) int_0^Z (1+z)^(p-1/3) dz
    N0, p, Z = 3.0e-3, 1.7, 1.3  # [Mpc^-3], slope, z_max
    y = np.arange(5.0, 10.0 + 1e-9, 0.05)
    ia, ib = 70, 44  # log10 m = 8.5 and 7.2
    x, w = roots_legendre(40)
    z = 0.5 * Z * (x + 1)
    wz = 0.5 * Z * w
    dy = y[1] - y[0]
    nab = np.zeros((z.size, y.size, y.size))
    nab[:, ia, ib] = N0 * (1 + z) ** p / dy**2
    got = ml.gwb_amplitude_from_pair_density(z, wz, y, nab)

    G = const.G.si.value
    c = const.c.si.value
    msun = const.M_sun.si.value
    mpc = (1 * u.Mpc).to_value(u.m)
    f = 1.0 / (1 * u.yr).to_value(u.s)
    m1, m2 = 10 ** y[ia] * msun, 10 ** y[ib] * msun
    mc = (m1 * m2) ** 0.6 / (m1 + m2) ** 0.2
    zint = ((1 + Z) ** (p + 2 / 3) - 1) / (p + 2 / 3)
    hc2 = 4 * G ** (5 / 3) / (3 * np.pi ** (1 / 3) * c**2) * f ** (-4 / 3) * (N0 / mpc**3) * mc ** (5 / 3) * zint
    assert got == approx(np.sqrt(hc2), rel=1e-10)


def test_chirp_mass_identity():
    lm, q = 9.0, 0.3
    M = 10**lm
    m1, m2 = M / (1 + q), q * M / (1 + q)
    mc = M * q**0.6 / (1 + q) ** 1.2  # docs/equations.md §8
    assert ml.chirp_mass_53(np.log10(m1), np.log10(m2)) == approx(mc ** (5 / 3), rel=1e-12)


def test_a_yr_scaling_and_bad_input():
    a1 = ml.a_yr_from_moment(1e10)
    assert ml.a_yr_from_moment(4e10) == approx(2 * a1, rel=1e-14)
    assert ml.a_yr_from_moment(1e10, f_hz=8 / (365.25 * 86400)) == approx(a1 / 4, rel=1e-10)
    with pytest.raises(ValueError, match="moment"):
        ml.a_yr_from_moment(-1.0)
    with pytest.raises(ValueError, match="n_ab"):
        ml.gwb_amplitude_from_pair_density([0.1], [0.1], [1.0, 2.0], np.zeros((2, 2, 2)))


def test_library_fast_path_equals_pair_density():
    m = pop.PopulationModel("muzzin2013", "upper", "deravel2009", "kitzbichler_white_2008", "graham_scott_2013")
    cfg = settings.population_models_settings(QUICK)
    a_fast = ml.candidate_a_yr([m], cfg)[0]
    d = pop.MergerRateDensity(m, cfg)
    a_grid = ml.gwb_amplitude_from_pair_density(d.grids.z, d.grids.dz, d.grids.y, d.pair_density(d.grids.z))
    assert a_fast == approx(a_grid, rel=1e-10)


def test_merger_rate_density_integrates_to_pair_density():
    m = pop.PopulationModel.from_key("tomczak2014.best+xu2012+lotz2010+kormendy_ho_2013")
    d = pop.MergerRateDensity(m, settings.population_models_settings(QUICK))
    z0 = 0.6
    lM = np.linspace(3.0, 12.5, 951)
    q = np.linspace(0.0, 1.0, 2001)[1:]
    val = d(z0, lM[:, None], q[None, :])
    assert val.shape == (lM.size, q.size)
    assert np.all(val >= 0)
    tot = np.trapezoid(np.trapezoid(val, q, axis=1), lM)
    nab = d.pair_density([z0])[0]
    assert tot == approx(nab.sum() * d.grids.dy**2, rel=1e-3)
    assert np.all(d(z0, 9.0, np.array([1.2, -0.1])) == 0.0)
    # the function form agrees with the class
    assert pop.merger_rate_density(m, z0, 9.0, 0.5, config=settings.population_models_settings(QUICK)) == approx(
        float(d(z0, 9.0, 0.5))
    )
    with pytest.raises(ValueError, match="z"):
        d.pair_density([1.5])


def test_galaxy_merger_rate_units():
    m = "drory2009.best+bundy2009+kitzbichler_white_2008+mcconnell_ma_2013"
    per_dex = pop.galaxy_merger_rate(m, 0.5, 11.0, 0.5, per="log10_mstar")
    per_m = pop.galaxy_merger_rate(m, 0.5, 11.0, 0.5, per="mstar")
    assert per_dex == approx(per_m * 1e11 * np.log(10), rel=1e-12)
    assert pop.galaxy_merger_rate(m, 0.5, 9.5, 0.5) == 0.0  # below M* = 1e10
    assert pop.galaxy_merger_rate(m, 0.5, 11.0, 0.1) == 0.0  # below q_min
    with pytest.raises(ValueError, match="per"):
        pop.galaxy_merger_rate(m, 0.5, 11.0, 0.5, per="dex")


def test_model_keys_and_bad_models():
    cands = ml.enumerate_candidates()
    assert len(cands) == 5 * 3 * 4 * 2 * 3
    assert len({c.key for c in cands}) == len(cands)
    for c in cands[::37]:
        assert pop.PopulationModel.from_key(c.key) == c
    with pytest.raises(ValueError, match="gsmf_variant"):
        pop.PopulationModel("tomczak2014", "median", "xu2012", "lotz2010", "kormendy_ho_2013")
    with pytest.raises(ValueError, match="model key"):
        pop.PopulationModel.from_key("tomczak2014+xu2012")


def test_selection_picks_n_spread_over_range():
    rng_free = np.linspace(-15.6, -14.2, 1000)  # deterministic, 357 in [-15, -14.5]
    la = rng_free[np.argsort(np.sin(np.arange(1000)))]  # shuffled deterministically
    sel, info = ml.select_models(la, (-15.0, -14.5), 108)
    assert info["n_in_range"] == np.sum((la >= -15) & (la <= -14.5))
    assert sel.size == 108 and np.unique(sel).size == 108
    assert np.all((la[sel] >= -15.0) & (la[sel] <= -14.5))
    assert np.all(np.diff(la[sel]) >= 0)
    # spread: both ends of the range are reached
    assert la[sel].min() < -14.99 and la[sel].max() > -14.51
    # each selected model sits next to its target (evenly spaced in log10 A_yr)
    assert np.max(np.abs(la[sel] - np.linspace(-15.0, -14.5, 108))) < 0.002
    sel2, _ = ml.select_models(la, (-15.0, -14.5), 108)
    np.testing.assert_array_equal(sel, sel2)


def test_selection_when_too_few_qualify():
    la = np.concatenate([np.linspace(-14.9, -14.6, 5), np.linspace(-16, -15.2, 20), [-14.3, -14.45]])
    sel, info = ml.select_models(la, (-15.0, -14.5), 10)
    assert info == {"n_in_range": 5, "n_selected": 10, "n_completed": 5}
    chosen_out = sorted(set(sel.tolist()) - set(range(5)))
    # nearest outside: -14.45 (0.05 dex), -15.2 (0.2), then -14.3 (0.2, higher index loses) ...
    assert 26 in chosen_out and 5 + 19 in chosen_out
    sel, info = ml.select_models(la, (-15.0, -14.5), 10, complete_if_short=False)
    assert sel.size == 5 and info["n_completed"] == 0
    with pytest.raises(ValueError, match="n_models"):
        ml.select_models(la, (-15.0, -14.5), 100)


def test_most_likely_selection_and_calibration_to_the_measured_amplitude():
    measured = {"median": 2.4e-15, "low": 1.8e-15, "high": 3.1e-15, "credible": 0.9}
    # the split normal puts low/high at the 5/95% quantiles and the median at 50%
    q = ml.measured_log10_quantiles(measured, [0.05, 0.5, 0.95])
    np.testing.assert_allclose(10**q, [1.8e-15, 2.4e-15, 3.1e-15], rtol=1e-12)
    la = np.log10([1e-15, 2.3e-15, 2.5e-15, 5e-15, 1.9e-15, 2.4e-15])
    sel, info = ml.select_most_likely(la, measured, 3)
    np.testing.assert_array_equal(sel, [1, 5, 2])  # nearest in sigma units, ordered by A_yr
    assert info["n_in_range"] == 4 and info["n_selected"] == 3
    # calibrated amplitudes are the posterior quantiles in rank order; A^2 scales with the density
    scales = ml.calibration_scales(la[sel], measured)
    target = 10 ** ml.measured_log10_quantiles(measured, (np.arange(3) + 0.5) / 3)
    np.testing.assert_allclose(10 ** la[sel] * np.sqrt(scales), target, rtol=1e-12)
    with pytest.raises(ValueError, match="ordered"):
        ml.calibration_scales(la[sel][::-1], measured)


def test_calibrated_library_has_the_measured_median_and_the_as_built_one_is_kept():
    rows, models, summary = ml.build_library(settings.population_models_settings(QUICK))
    a = np.array([float(m["A_yr"]) for m in models])
    built = np.array([float(m["A_yr_built"]) for m in models])
    scale = np.array([float(m["density_scale"]) for m in models])
    np.testing.assert_allclose(a, built * np.sqrt(scale), rtol=1e-6)
    assert 1.9e-15 <= np.median(a) <= 3.0e-15 and np.median(a) == approx(2.4e-15, rel=0.01)
    assert np.all(np.diff(a) > 0) and summary["calibration"] == "measured"
    _, as_built, _ = ml.build_library(settings.population_models_settings({**QUICK, "calibration": "none"}))
    assert all(float(m["density_scale"]) == 1.0 and m["A_yr"] == m["A_yr_built"] for m in as_built)
    assert [m["model_key"] for m in as_built] == [m["model_key"] for m in models]


def test_man2012_library_swaps_the_substituted_pair_fractions_and_reaches_the_same_amplitudes():
    """pair_fraction_substitutes = man2012 builds its candidates from the Man et al. 2012 slots
    (keys <slot>~man2012 where a value was substituted), changes their A_yr and, calibrated, reaches
    the same measured amplitudes."""
    rows, models, _ = ml.build_library(settings.population_models_settings(QUICK))
    alt_rows, alt, _ = ml.build_library(
        settings.population_models_settings({**QUICK, "pair_fraction_substitutes": "man2012"})
    )
    pairs = {r["pair_fraction"] for r in alt_rows}
    assert pairs == {"bundy2009~man2012", "deravel2009", "lopezsanjuan2012~man2012", "xu2012~man2012"}
    a = {r["model_key"].replace("~man2012", ""): float(r["A_yr"]) for r in alt_rows}
    base = {r["model_key"]: float(r["A_yr"]) for r in rows}
    xu = [k for k in base if "+xu2012+" in k]
    assert len(xu) == len(base) // 4
    # Xu's f0 0.028 -> 0.07: the pair density, so A_yr^2, scales by 0.07 / 0.028
    assert all(a[k] == approx(base[k] * np.sqrt(0.07 / 0.028), rel=1e-5) for k in xu)  # rows: 7 digits
    assert all(a[k] == approx(base[k], rel=1e-12) for k in base if "+deravel2009+" in k)
    np.testing.assert_allclose([float(m["A_yr"]) for m in alt], [float(m["A_yr"]) for m in models], rtol=1e-6)


def test_chen2019_local_library_changes_only_the_binned_surveys_and_reaches_the_same_amplitudes():
    """local_gsmf = chen2019 rekeys and changes the A_yr of exactly the models of the binned surveys
    (more massive local galaxies: A_yr rises), leaves Chen's and Leja's slots alone and, calibrated,
    reaches the same measured amplitudes."""
    rows, models, _ = ml.build_library(settings.population_models_settings(QUICK))
    alt_rows, alt, _ = ml.build_library(settings.population_models_settings({**QUICK, "local_gsmf": "chen2019"}))
    assert {r["gsmf"] for r in alt_rows} == {
        "borch2006",
        "drory2009",
        "ilbert2010~local_chen2019",
        "muzzin2013~local_chen2019",
        "tomczak2014~local_chen2019",
    }
    a = {r["model_key"].replace("~local_chen2019", ""): float(r["A_yr"]) for r in alt_rows}
    base = {r["model_key"]: float(r["A_yr"]) for r in rows}
    assert a.keys() == base.keys()
    for k, v in base.items():
        if k.startswith(("borch2006.", "drory2009.")):
            assert a[k] == v
        else:
            assert a[k] > v
    np.testing.assert_allclose([float(m["A_yr"]) for m in alt], [float(m["A_yr"]) for m in models], rtol=1e-6)


def test_shifted_relation_raises_every_mass_and_keeps_the_number_density():
    """A shift s of the MBH-bulge normalisation moves the pair density by s dex in both masses
    (exactly, on a grid multiple of the spacing) and keeps its integral; the key round-trips."""
    cfg = settings.population_models_settings(QUICK)
    for rel in ("kormendy_ho_2013", "graham_scott_2013"):
        m = pop.PopulationModel("tomczak2014", "best", "xu2012", "lotz2010", rel)
        shifted = pop.PopulationModel("tomczak2014", "best", "xu2012", "lotz2010", rel, 0.25)
        assert pop.PopulationModel.from_key(shifted.key) == shifted and shifted.key.endswith("+mbh_shift_dex=0.250000")
        d0, d1 = pop.MergerRateDensity(m, cfg), pop.MergerRateDensity(shifted, cfg)
        n0, n1 = d0.pair_density([0.4])[0], d1.pair_density([0.4])[0]
        assert n1.sum() == approx(n0.sum(), rel=1e-9)  # the merger-rate density is unchanged
        k = 5  # 0.25 dex = 5 cells of 0.05 dex
        np.testing.assert_allclose(n1[k:, k:], n0[:-k, :-k], rtol=1e-9, atol=1e-12 * n0.max())
        # A_yr rises by 5/6 of the shift (no mass leaves the grid), fast path = pair density
        a0, a1 = ml.candidate_a_yr([m, shifted], cfg)
        assert a1 / a0 == approx(10 ** (0.25 * 5 / 6), rel=1e-6)
    with pytest.raises(ValueError, match="mbh_shift_dex"):
        pop.PopulationModel("tomczak2014", "best", "xu2012", "lotz2010", rel, float("nan"))


def test_mass_calibration_reaches_the_target_with_the_density_unchanged():
    """calibration_by: mbh_mass gives every model the density calibration's target A_yr (within
    2%, measured independently on its pair density) with density_scale 1 and the as-built number
    of mergers."""
    dens = ml.build_library(settings.population_models_settings(QUICK))[1]
    _, mass, summary = ml.build_library(settings.population_models_settings({**QUICK, "calibration_by": "mbh_mass"}))
    target = np.array([float(m["A_yr"]) for m in dens])
    assert [m["candidate_id"] for m in mass] == [m["candidate_id"] for m in dens]
    assert all(float(m["density_scale"]) == 1.0 for m in mass)
    np.testing.assert_allclose([float(m["A_yr"]) for m in mass], target, rtol=1e-4)
    assert summary["mbh_shift_dex"]["p50"] == approx(
        1.2 * np.log10(np.median(target / summary["selected_A_yr_built"]["p50"])), abs=0.1
    )
    cfg = settings.population_models_settings(QUICK)
    for j in (0, 50, 107):
        m = pop.PopulationModel.from_key(mass[j]["model_key"])
        base = pop.PopulationModel.from_key(dens[j]["model_key"])
        assert m.mbh_shift_dex != 0 and base.mbh_shift_dex == 0
        d, d0 = pop.MergerRateDensity(m, cfg), pop.MergerRateDensity(base, cfg)
        nab = d.pair_density(d.grids.z)
        a = ml.gwb_amplitude_from_pair_density(d.grids.z, d.grids.dz, d.grids.y, nab)
        assert a == approx(target[j], rel=0.02)
        assert nab.sum() == approx(d0.pair_density(d.grids.z).sum(), rel=1e-3)


def test_build_library_selects_108_in_range_and_is_deterministic():
    band = settings.population_models_settings({**QUICK, "selection": "band", "calibration": "none"})
    rows, models, summary = ml.build_library(band)
    assert summary["n_candidates"] == len(rows) == 360
    assert len(models) == 108
    if summary["n_in_range"] >= 108:
        assert all(m["in_range"] for m in models)
        assert summary["n_completed"] == 0
    else:  # documented completion
        assert summary["n_completed"] == 108 - summary["n_in_range"]
    a = np.array([float(m["A_yr"]) for m in models])
    assert np.all(np.diff(a) >= 0)
    assert sum(r["selected"] for r in rows) == 108
    rows2, models2, _ = ml.build_library(band)
    assert ml.table_csv(models) == ml.table_csv(models2)
    assert ml.table_csv(rows) == ml.table_csv(rows2)
    # every model that relies on a not_found source records the substitute
    for r in rows:
        if r["gsmf"] in ("borch2006", "drory2009", "ilbert2010"):
            assert "gsmf:" in r["substitutes"]
        if r["merger_timescale"] == "lotz2010":
            assert "timescale:" in r["substitutes"]
        if r["mbh_relation"] == "graham_scott_2013":
            assert "relation:" in r["substitutes"]


def test_study_config_is_the_schema_defaults():
    cfg = yaml.safe_load((ROOT / "config/config.yaml").read_text())["population_models"]
    assert cfg == schema_defaults("population_models")
    assert settings.population_models_settings(cfg) == settings.population_models_settings()


def test_resolve_config_names_bad_keys():
    with pytest.raises(ValueError, match="unknown population_models keys"):
        settings.population_models_settings({"n_zz": 3})
    with pytest.raises(ValueError, match="n_z"):
        settings.population_models_settings({"n_z": 0})
    with pytest.raises(ValueError, match="log10_a_yr_range"):
        settings.population_models_settings({"log10_a_yr_range": [-14.5, -15.0]})
    with pytest.raises(ValueError, match="H0"):
        settings.population_models_settings({"cosmology": {"H0": -1.0}})
    # a full config is accepted too
    assert settings.population_models_settings({"population_models": {"n_z": 10}}).n_z == 10
