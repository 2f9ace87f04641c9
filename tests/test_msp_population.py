"""Galactic MSP population synthesis, SKA survey and the comparison with known MSPs."""

import dataclasses
from pathlib import Path

import numpy as np
import pytest
import yaml
from helpers import approx
from scipy.stats import kstest

from eccpta.arrays import msp_population as mp
from eccpta.arrays.dm_grid import DMGrid

ROOT = Path(__file__).resolve().parents[1]
KS_TOLERANCE = yaml.safe_load((ROOT / "workflow/schemas/arrays.schema.yaml").read_text())["properties"]["comparison"][
    "properties"
]["ks_tolerance"]["default"]


@pytest.fixture(scope="module")
def dm_grid():
    return DMGrid()


def test_radial_distribution_follows_surface_density():
    model = mp.MSPModel()
    r = mp.sample_radius(np.random.default_rng(1), 50_000, model)
    grid = np.linspace(0, model.r_max, 20001)
    pdf = grid * (grid / 8.5) ** model.radial_a * np.exp(-model.radial_b * (grid - 8.5) / 8.5)
    cdf = np.cumsum(pdf)
    cdf /= cdf[-1]
    res = kstest(r, lambda x: np.interp(x, grid, cdf))
    assert res.statistic < 0.01
    # mode of R rho(R) at (a + 1) R0 / b
    assert grid[np.argmax(pdf)] == approx((model.radial_a + 1) * 8.5 / model.radial_b, abs=0.01)


def test_height_period_luminosity_distributions():
    pop = mp.simulate_msps(np.random.default_rng(2), 200_000)
    assert np.mean(np.abs(pop["z"])) == approx(0.5, rel=0.01)
    logp = np.log10(pop["period_ms"])
    counts, _ = np.histogram(logp, bins=np.linspace(0, 1.5, 10))
    w = np.array([1, 3, 5, 16, 9, 5, 5, 3, 2], float)
    np.testing.assert_allclose(counts / counts.sum(), w / w.sum(), atol=0.004)
    assert np.mean(np.log10(pop["lum_mjy_kpc2"])) == approx(-1.1, abs=0.01)
    assert np.std(np.log10(pop["lum_mjy_kpc2"])) == approx(0.9, abs=0.01)
    assert np.mean(pop["spindex"]) == approx(-1.4, abs=0.01)
    np.testing.assert_allclose(pop["s1400_mjy"], pop["lum_mjy_kpc2"] / pop["d_kpc"] ** 2)


def test_galactic_geometry():
    l, b, d = mp.galactocentric_to_sky([0.0, 1.0, 0.0], [0.0, 8.5, 8.5], [0.0, 0.0, 1.0])
    np.testing.assert_allclose(l[:2], [0.0, 90.0], atol=1e-12)
    np.testing.assert_allclose(b, [0.0, 0.0, 90.0], atol=1e-12)
    np.testing.assert_allclose(d, [8.5, 1.0, 1.0])
    # the Galactic centre in ICRS: RA 266.405, Dec -28.936 (astropy)
    ra, dec = mp.galactic_to_icrs(0.0, 0.0)
    assert ra == approx(266.405, abs=1e-3) and dec == approx(-28.936, abs=1e-3)


def test_scattering_and_radiometer():
    # Bhat et al. 2004 at 1 GHz, DM = 100: log10 tau = -6.46 + 0.308 + 4.28
    assert mp.scattering_time_ms(100.0, 1000.0) == approx(10 ** (-6.46 + 0.154 * 2 + 1.07 * 4))
    assert mp.scattering_time_ms(100.0, 2000.0) == approx(mp.scattering_time_ms(100.0, 1000.0) * 2**-3.86)
    n = 40_000
    pop = {
        "period_ms": np.full(n, 5.0),
        "width_ms": np.full(n, 0.25),
        "s1400_mjy": np.full(n, 0.01),
        "spindex": np.zeros(n),
        "l_deg": np.zeros(n),
        "b_deg": np.full(n, 45.0),
    }
    model = dataclasses.replace(mp.MSPModel(), scatter_tau_dex=0.0)
    dm = np.full(n, 10.0)
    snr, w_eff = mp.survey_snr(pop, dm, rng=np.random.default_rng(3), model=model)
    t_dm = 8.3e6 * 10.0 * 0.5 / 1374.0**3
    w = np.sqrt(0.25**2 + 0.05**2 + t_dm**2 + mp.scattering_time_ms(10.0, 1374.0) ** 2)
    np.testing.assert_allclose(w_eff, w)
    delta = w / 5.0
    peak = 0.01 * 140 * np.sqrt(2 * 2100 * 512) / ((25 + mp.T_CMB_K) * np.sqrt(delta / (1 - delta)))
    ratio = snr / peak
    edge = np.exp(-2.7726 / 4)  # Gaussian beam at offset FWHM/2 (= 1/2 up to rounding of 4 ln 2)
    assert ratio.min() >= edge - 1e-12 and ratio.max() <= 1.0 + 1e-12
    # mean beam factor for offsets uniform in area inside FWHM/2: (1 - edge) / (2.7726/4)
    assert ratio.mean() == approx((1 - edge) / (2.7726 / 4), rel=5e-3)
    # pulses broader than the period are smeared out
    smeared = dict(pop, width_ms=np.full(n, 6.0))
    assert np.all(mp.survey_snr(smeared, dm, rng=np.random.default_rng(3))[0] == -1)


def test_dm_grid_against_ne2001p(dm_grid):
    # psrpoppy.md: mwprop NE2001p gives DM 36.97 for J1909-3744 (l 359.731, b -19.596) at 1.16 kpc
    assert dm_grid(359.731, -19.596, 1.16) == approx(36.97, rel=0.03)
    assert dm_grid(10.0, 30.0, 0.0) == 0.0
    d = np.linspace(0, 30, 50)
    assert np.all(np.diff(dm_grid(np.full(50, 45.0), np.full(50, 2.0), d)) >= -1e-6)  # float32 table
    with pytest.raises(ValueError, match="b_deg"):
        dm_grid(0.0, 91.0, 1.0)
    with pytest.raises(ValueError, match="d_kpc"):
        dm_grid(0.0, 0.0, -1.0)


def test_dm_grid_live_mwprop(dm_grid):
    """A fresh NE2001p line of sight between grid nodes (needs the optional mwprop)."""
    pytest.importorskip("mwprop")
    import warnings

    from mwprop.nemod.NE2001 import ne2001

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        out = ne2001(142.0, -41.0, 2.3, -1, classic=False, dmd_only=True)
    live = float(out[1]["DM"])
    assert dm_grid(142.0, -41.0, 2.3) == approx(live, rel=0.05)


def test_pool_is_reproducible_and_detected(dm_grid):
    a = mp.build_pool(3000, 11, chunk=4000, dm_model=dm_grid)
    b = mp.build_pool(3000, 11, chunk=4000, dm_model=dm_grid)
    c = mp.build_pool(3000, 12, chunk=4000, dm_model=dm_grid)
    assert len(a) == 3000 and a.meta["n_chunks"] >= 1
    for col in mp.POOL_COLUMNS:
        np.testing.assert_array_equal(a[col], b[col])
    assert not np.array_equal(a["ra_deg"], c["ra_deg"])
    assert np.all(a["snr"] > 9.0)
    assert np.all(a["w_eff_ms"] < a["period_ms"])
    # ICRS positions agree with the Galactic ones
    from astropy import units as u
    from astropy.coordinates import SkyCoord

    g = SkyCoord(ra=a["ra_deg"][:50] * u.deg, dec=a["dec_deg"][:50] * u.deg).galactic
    np.testing.assert_allclose(g.b.deg, a["b_deg"][:50], atol=1e-8)


def test_pool_hdf5_round_trip(tmp_path, dm_grid):
    a = mp.build_pool(500, 3, chunk=2000, dm_model=dm_grid)
    a.to_hdf5(tmp_path / "p.h5", provenance={"x": 1})
    b = mp.MSPPool.from_hdf5(tmp_path / "p.h5")
    for col in mp.POOL_COLUMNS:
        np.testing.assert_array_equal(a[col], b[col])
    assert b.meta["size"] == 500


def test_population_model_matches_known_msps(dm_grid):
    """The model observed at a fitted effective depth reproduces the catalogue's |b| and DM.

    Tolerance: KS distance <= arrays.comparison.ks_tolerance (schema default) for both |b|
    (the fitted quantity) and log10 DM (not fitted). The 140 K/Jy SKA pool itself is expected
    to be far more concentrated to the plane (paper Sect. 4.2) than the known MSPs.
    """
    cat = mp.read_galmsps()
    assert cat["dm"].size == 230
    gains = np.logspace(-3, 0, 16)
    fit = mp.catalogue_like_survey(5, 300_000, gains, dm_model=dm_grid, catalogue=cat)
    assert fit["best"]["abs_b"]["ks"] <= KS_TOLERANCE
    assert fit["best"]["log10_dm"]["ks"] <= KS_TOLERANCE
    pool = mp.build_pool(5000, 5, chunk=10_000, dm_model=dm_grid)
    deep = mp.compare_with_catalogue(pool["b_deg"], pool["dm"], cat)
    assert deep["abs_b"]["median_pool"] < deep["abs_b"]["median_catalogue"]
    assert deep["log10_dm"]["median_pool"] > deep["log10_dm"]["median_catalogue"]
    assert deep["abs_b"]["ks"] > KS_TOLERANCE


def test_bad_input():
    with pytest.raises(ValueError, match="gain"):
        mp.Survey(gain=0.0)
    with pytest.raises(ValueError, match="z_scale"):
        mp.MSPModel(z_scale=-1.0)
    with pytest.raises(ValueError, match="size"):
        mp.build_pool(0, 1)
    with pytest.raises(ValueError, match="gains"):
        mp.catalogue_like_survey(1, 1000, [])
