"""The MPTA and SKA arrays (eccpta.arrays.pta.mpta, eccpta.arrays.pta.ska) and their hasasia curves."""

import csv
from importlib import resources
from pathlib import Path

import numpy as np
import pytest
import yaml
from helpers import approx

from eccpta.arrays.pta import (
    MPTA_DEFAULTS,
    PTA,
    SKA_DEFAULTS,
    SKA_POOL_DEFAULTS,
    mpta,
    read_mpta_table,
    red_noise_relation,
    ska,
    toas_per_epoch,
)
from eccpta.constants import DAY, YR

ROOT = Path(__file__).resolve().parents[1]


def _shipped_rows():
    text = (resources.files("eccpta") / "data" / "mpta_pulsars.csv").read_text()
    lines = text.splitlines()
    assert lines[0].startswith("# MPTA DR1"), "provenance lines must be kept"
    return list(csv.DictReader(ln for ln in lines if not ln.startswith("#")))


# ------------------------------------------------------------------------------------ MPTA


def test_mpta_78_pulsars_at_shipped_positions():
    rows = _shipped_rows()
    pta = mpta()
    assert pta.n_psr == 78 == len(rows)
    assert pta.names == [r["psr"] for r in rows]
    np.testing.assert_allclose(np.rad2deg(pta.psr_ra), [float(r["raj_deg"]) for r in rows], rtol=0, atol=1e-12)
    np.testing.assert_allclose(np.rad2deg(pta.psr_dec), [float(r["decj_deg"]) for r in rows], rtol=0, atol=1e-12)
    assert pta.span == approx(10 * YR)
    assert pta.cadence == approx(14 * DAY)


def test_mpta_known_positions():
    """Independent check: J0437-4715 (04h37m15.9s, -47d15m09s) and J1909-3744 (19h09m47.4s, -37d44m14s)."""
    pta = mpta()
    for name, ra_h, dec_d in (
        ("J0437-4715", (4, 37, 15.9), (-47, 15, 9)),
        ("J1909-3744", (19, 9, 47.4), (-37, 44, 14)),
    ):
        k = pta.names.index(name)
        ra = 15 * (ra_h[0] + ra_h[1] / 60 + ra_h[2] / 3600)
        dec = -(abs(dec_d[0]) + dec_d[1] / 60 + dec_d[2] / 3600)
        assert np.rad2deg(pta.psr_ra[k]) == approx(ra, abs=2e-3)
        assert np.rad2deg(pta.psr_dec[k]) == approx(dec, abs=2e-3)


def test_mpta_white_noise_options():
    table = read_mpta_table()
    tres = table["tres_us_par"].to_numpy() * 1e-6
    per_toa = mpta(epoch_average=False)
    np.testing.assert_allclose(per_toa.sigma_w, tres)
    wn = mpta(white_noise="efac_equad", epoch_average=False).sigma_w
    k = 0  # J0030+0451: EFAC 1.0423, log10 EQUAD -9.98
    assert wn[k] == approx(np.hypot(1.04232810218732 * tres[k], 10**-9.98460950158429), rel=1e-12)
    missing = table["wn_efac_mptagw"].isna().to_numpy()
    assert missing.sum() == 1
    np.testing.assert_allclose(wn[missing], tres[missing])
    ec = mpta(white_noise="efac_equad_ecorr", epoch_average=False).sigma_w
    assert np.all(ec >= wn) and np.any(ec > wn)
    with pytest.raises(ValueError, match="white_noise"):
        mpta(white_noise="tnequad")


def test_mpta_noise_is_averaged_over_the_toas_of_an_epoch():
    """The white PSD of N TOAs per epoch is 2 dt sigma_TOA^2 / N = 2 sigma_TOA^2 span / ntoa."""
    table = read_mpta_table()
    tres = table["tres_us_par"].to_numpy() * 1e-6
    n = toas_per_epoch(table)
    ok = table["ntoa_par"].notna().to_numpy()
    rate = (table["ntoa_par"] / (table["span_yr"] * 365.25 / 14)).to_numpy()
    np.testing.assert_allclose(n[ok], rate[ok])
    assert n[~ok] == approx(np.median(rate[ok]))
    assert np.median(n) == approx(13.3, abs=0.05)  # docs/equations.md §7: median 13.3 TOAs per epoch
    pta = mpta()
    span_s = table["span_yr"].to_numpy()[ok] * YR
    np.testing.assert_allclose(pta.white_psd[ok], 2 * tres[ok] ** 2 * span_s / table["ntoa_par"][ok], rtol=1e-12)
    # the same TOA rate at another cadence gives the same PSD
    np.testing.assert_allclose(mpta(cadence_days=7.0).white_psd, pta.white_psd, rtol=1e-12)
    # ECORR does not average down: sigma_ep^2 = sigma_TOA^2 / N + ECORR^2
    ecorr = 10.0 ** table["wn_log10_ecorr_mptagw"].to_numpy()
    ec = mpta(white_noise="efac_equad_ecorr").sigma_w
    wn = mpta(white_noise="efac_equad").sigma_w
    np.testing.assert_allclose(ec**2, wn**2 + np.where(np.isfinite(ecorr), ecorr**2, 0.0), rtol=1e-12)
    # sigma_w from the table's columns; below 1 us Miles et al. 2023 report 67 of 78 pulsars (frequency-averaged
    # data, docs/arrays.md): more than our per-TOA rms, fewer than our epoch averages
    efac, equad = table["wn_efac_mptagw"].to_numpy(), 10.0 ** table["wn_log10_tnequad_mptagw"].to_numpy()
    var_toa = np.where(np.isfinite(efac) & np.isfinite(equad), (efac * tres) ** 2 + equad**2, tres**2)
    rate = np.where(ok, rate, np.median(rate[ok]))
    expected = {
        "per_toa": tres,
        "epoch": tres / np.sqrt(rate),
        "epoch_ecorr": np.sqrt(var_toa / rate + np.where(np.isfinite(ecorr), ecorr**2, 0.0)),
    }
    for name, sigma in (("per_toa", mpta(epoch_average=False).sigma_w), ("epoch", pta.sigma_w), ("epoch_ecorr", ec)):
        np.testing.assert_allclose(sigma, expected[name], rtol=1e-12)
    assert (pta.sigma_w < 1e-6).sum() > 67 > (tres < 1e-6).sum()


def test_mpta_has_no_invented_red_noise():
    table = read_mpta_table()
    assert (table["tableA1_values"] == "not_found").all()
    assert table[["red_log10_A", "red_gamma", "dm_log10_A", "dm_gamma"]].isna().all().all()
    pta = mpta()
    assert not pta.has_red_noise.any() and not np.isfinite(pta.dm_log10_A).any()


# ------------------------------------------------------------------------------------ SKA


def test_red_noise_relation_uses_substitute_rows_with_gamma_above_3():
    rel = red_noise_relation()
    assert rel["source"] == ["PPTA_DR3_substitute"]
    assert rel["n"] == 17
    # the fitted line gives gamma > 3 over the whole drawn range -15 < log10 A < -14
    for a in (-15.0, -14.0):
        assert rel["slope"] * a + rel["intercept"] > 3
    with pytest.raises(ValueError, match="gamma_min"):
        red_noise_relation(gamma_min=10.0)


def test_ska_draw_reproducible_and_seed_dependent():
    a = ska(7)
    b = ska(7)
    c = ska(8)
    d = ska([20240917, 7])
    e = ska(np.array([20240917, 7]))
    assert a.n_psr == 200
    np.testing.assert_array_equal(a.psr_ra, b.psr_ra)
    np.testing.assert_array_equal(a.red_log10_A, b.red_log10_A)
    np.testing.assert_array_equal(d.psr_ra, e.psr_ra)
    for other in (c, d):
        assert len(set(a.names) & set(other.names)) < 20  # ~200^2/1e5 = 0.4 expected
        assert not np.array_equal(a.psr_ra, other.psr_ra)
    assert a.span == approx(30 * YR) and a.cadence == approx(14 * DAY)
    np.testing.assert_allclose(a.sigma_w, 1e-7)


def test_ska_red_noise_fraction_and_white_only_variant():
    rel = red_noise_relation()
    for seed in (0, 1, [3, 4]):
        pta = ska(seed)
        n_red = int(pta.has_red_noise.sum())
        assert abs(n_red - 0.3 * pta.n_psr) <= 1
        a = pta.red_log10_A[pta.has_red_noise]
        g = pta.red_gamma[pta.has_red_noise]
        assert np.all((a >= -15) & (a <= -14))
        assert np.all(g > 3)
        np.testing.assert_allclose(g, rel["slope"] * a + rel["intercept"], rtol=1e-14)
        white = ska(seed, red_noise=False)
        assert white.names == pta.names
        np.testing.assert_array_equal(white.psr_dec, pta.psr_dec)
        assert not white.has_red_noise.any()


def test_ska_bad_input():
    with pytest.raises(ValueError, match="seed"):
        ska(-1)
    with pytest.raises(ValueError, match="seed"):
        ska(1.5)
    with pytest.raises(ValueError, match="n_psr"):
        ska(0, n_psr=0)
    with pytest.raises(ValueError, match="red_fraction"):
        ska(0, red_fraction=1.5)
    with pytest.raises(ValueError, match="red_log10_A_range"):
        ska(0, red_log10_A_range=(-14, -15))


def test_schema_and_config_defaults_match_the_library():
    schema = yaml.safe_load((ROOT / "workflow/schemas/arrays.schema.yaml").read_text())["properties"]
    config = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    for section, defaults in (("mpta", MPTA_DEFAULTS), ("ska", SKA_DEFAULTS)):
        for key, value in defaults.items():
            assert schema[section]["properties"][key]["default"] == value, (section, key)
            assert config["arrays"][section][key] == value, (section, key)
    for key in ("size", "chunk"):
        assert schema["ska_pool"]["properties"][key]["default"] == SKA_POOL_DEFAULTS[key]
        assert config["arrays"]["ska_pool"][key] == SKA_POOL_DEFAULTS[key]
    assert config["seed"] == SKA_POOL_DEFAULTS["base_seed"]


# ------------------------------------------------------------------------------ sensitivity


def test_hasasia_curves_white_and_red():
    from eccpta.arrays.sensitivity import array_curves

    rng = np.random.default_rng(5)
    n = 6
    ra, dec = rng.uniform(0, 2 * np.pi, n), np.arcsin(rng.uniform(-1, 1, n))
    red = PTA(ra, dec, 10 * YR, 14 * DAY, 1e-7, red_log10_A=np.full(n, -13.5), red_gamma=np.full(n, 4.0))
    c = array_curves(red, n_freq=40)
    assert c["red_noise_available"] and c["n_red"] == n
    assert np.all(c["red"]["hc_gwb"] >= c["white"]["hc_gwb"] * (1 - 1e-9))
    assert c["red"]["hc_gwb"][0] > 3 * c["white"]["hc_gwb"][0]  # red noise dominates at 1/(5T)
    assert c["freqs"][-1] == approx(red.f_nyquist)
    # white-noise curve rises with frequency like h_c ~ f^(3/2) well above 1/T
    f, hc = c["freqs"], c["white"]["hc_gwb"]
    hi = f > 2e-8
    slope = np.polyfit(np.log(f[hi]), np.log(hc[hi]), 1)[0]
    assert slope == approx(1.5, abs=0.1)
    w = array_curves(red.white_only(), n_freq=40)
    assert not w["red_noise_available"]
    np.testing.assert_array_equal(w["white"]["hc_gwb"], w["red"]["hc_gwb"])


def test_figures_draw_curves_lines_and_optional_background():
    from eccpta.figures.arrays import fig1_sky, fig2_sensitivity

    f = np.geomspace(1e-9, 1e-7, 20)
    one = {"freqs": f, "white": {"hc_gwb": f, "hc_det": f}, "red": {"hc_gwb": 2 * f, "hc_det": 2 * f}}
    curves = {
        "mpta": dict(one, attrs={"span_yr": 10.0, "red_noise_available": False}),
        "ska": dict(one, attrs={"span_yr": 30.0, "red_noise_available": True}),
    }
    fig = fig2_sensitivity(curves)
    ax = fig.axes[0]
    assert len(ax.get_lines()) == 6  # 2 curves + 1/T line per array
    vlines = [ln.get_xdata()[0] for ln in ax.get_lines() if ln.get_linestyle() == "--"]
    np.testing.assert_allclose(sorted(vlines), sorted([1 / (30 * YR), 1 / (10 * YR)]))
    bg = {"freqs": f, "e0": np.array([0.0, 0.5]), "hc_mean": np.vstack([f, f])}
    assert len(fig2_sensitivity(curves, background=bg).axes[0].get_lines()) == 8
    with pytest.raises(ValueError, match="curve"):
        fig2_sensitivity(curves, curve="x")
    sky = fig1_sky(np.zeros(3), np.zeros(3), np.ones(5), np.zeros(5), np.ones(2), np.zeros(2))
    assert len(sky.axes) == 3  # two maps and the colour bar of the pool density
    assert sky.axes[1].collections[0].get_array().sum() == 5  # every pool pulsar in the density
    assert sky.axes[1].collections[1].get_offsets().shape == (2, 2)  # the SKA draw on top
