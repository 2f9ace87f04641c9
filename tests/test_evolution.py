"""Orbital evolution: Peters (1964) GW-only tracks, stellar-hardening chain rule (I26),
observer-frame rates (I27), signs (I28b) and the environment's trends."""

import numpy as np
import pytest
from helpers import approx

from eccpta.constants import PC, G
from eccpta.population.evolution import (
    chirp_mass,
    eccentricity_rate,
    evolve,
    gw_rates,
    hardening_radius,
    hardening_rate,
    influence_density,
    influence_radius,
    kepler_frequency,
    pairing_radius,
    separation,
    stellar_rates,
    velocity_dispersion,
)


def test_chirp_mass():
    """I24: Mc = M q^(3/5)/(1+q)^(6/5) = (m1 m2)^(3/5)/M^(1/5); 1.465078e9 Msun for 3e9 + 1e9."""
    assert chirp_mass(4e9, 1 / 3) == approx(1.465078e9, rel=1e-6)
    assert chirp_mass(4e9, 1 / 3) == approx((3e9 * 1e9) ** 0.6 / 4e9**0.2, rel=1e-12)


def test_stellar_environment_of_sesana2010():
    """r_i ~ 1.2 pc M6^(1/2) for gamma = 1.5, a_h ~ 0.2 pc M6^(1/2) q/(1+q) (Sesana 2010 eqs. 3, 19)."""
    m6 = np.array([1.0, 100.0, 1e4])
    np.testing.assert_allclose(influence_radius(m6 * 1e6) / PC, 1.2 * m6**0.5, rtol=0.01)
    np.testing.assert_allclose(hardening_radius(m6 * 1e6, 1.0) / PC, 0.2 * m6**0.5 * 0.5, rtol=0.01)
    assert velocity_dispersion(0.84e6) == approx(70e3, rel=1e-12)
    sigma, r = velocity_dispersion(1e8), influence_radius(1e8)
    assert influence_density(1e8) == approx(sigma**2 / (2 * np.pi * G * r**2), rel=1e-12)
    assert separation(kepler_frequency(3e16, 1e8), 1e8) == approx(3e16, rel=1e-12)


def test_scattering_fits():
    """H and K reproduce SHM06 at tabulated nodes; K = 0 at e = 0; K >= 0 everywhere."""
    # Table 1, 1/q = 1: H = 14.55 (1 + a/3.48)^-0.95
    assert hardening_rate(1.0, 1.0) == approx(14.55 * (1 + 1 / 3.48) ** -0.95, rel=1e-12)
    # Table 3, 1/q = 9, e = 0.45: K = 0.172 (1 + a/0.526)^-1.174 - 0.016
    assert eccentricity_rate(0.05, 1 / 9, 0.45) == approx(0.172 * (1 + 0.05 / 0.526) ** -1.174 - 0.016, rel=1e-12)
    assert eccentricity_rate(0.05, 0.5, 0.0) == 0.0
    grid = eccentricity_rate(np.logspace(-3, 1, 9)[:, None], 0.3, np.linspace(0, 0.99, 12)[None, :])
    assert grid.shape == (9, 12) and np.all(grid >= 0) and np.all(grid <= 0.4)


def test_stellar_rates_follow_the_chain_rule():
    """I26: df/dt from d(1/a)/dt = G H rho / sigma and de/dt = K dln(1/a)/dt."""
    m, q, C_norm, e = 3e8, 0.4, 1.0, 0.35
    a = 0.3 * hardening_radius(m, q)
    f = kepler_frequency(a, m)
    rho = C_norm * influence_density(m)
    sigma = velocity_dispersion(m)
    H = hardening_rate(a / hardening_radius(m, q), q)
    K = eccentricity_rate(a / hardening_radius(m, q), q, e)
    dadt = -(a**2) * G * rho * H / sigma
    dfdt, dedt = stellar_rates(f, e, m, q, C_norm)
    assert dfdt == approx(-1.5 * f / a * dadt, rel=1e-12)
    assert dedt == approx(K * (-dadt / a), rel=1e-12)


def test_observer_frame_gw_rate():
    """I27: df_k,r/dt_r / (1+z)^2 equals the GW formula with Mc_z and f_k = f_k,r/(1+z)."""
    m, q, e, z, fr = 2e9, 0.5, 0.4, 0.7, 3e-8
    dfdt_r, _ = gw_rates(fr, e, m, q)
    dfdt_obs, _ = gw_rates(fr / (1 + z), e, m * (1 + z), q)
    assert dfdt_r / (1 + z) ** 2 == approx(dfdt_obs, rel=1e-12)


def test_signs():
    """I28b: stellar df/dt, de/dt > 0; GW df/dt > 0, de/dt < 0; GW de/dt = 0 at e = 0."""
    fs, es = stellar_rates(1e-10, 0.5, 1e9, 0.3, 1.0)
    fg, eg = gw_rates(1e-10, 0.5, 1e9, 0.3)
    assert fs > 0 and es > 0 and fg > 0 and eg < 0
    assert gw_rates(1e-10, 0.0, 1e9, 0.3)[1] == 0.0


def peters_g(e):
    return e ** (12 / 19) / (1 - e**2) * (1 + 121 / 304 * e**2) ** (870 / 2299)


def test_gw_only_tracks_follow_peters():
    """GW-only evolution (C = 0): a ~ e^(12/19)/(1-e^2) (1 + 121/304 e^2)^(870/2299), f ~ a^-3/2."""
    m, q, e0 = np.array([1e8, 3e9]), np.array([1.0, 0.2]), 0.9
    tracks = evolve(m, q, 0.0, e0, step=0.02)
    f = np.exp(tracks.ln_f)
    f0 = kepler_frequency(pairing_radius(m, q), m)
    for j in range(2):
        ok = np.isfinite(tracks.e[:, j]) & (tracks.e[:, j] > 1e-3)
        predicted = (peters_g(tracks.e[ok, j]) / peters_g(e0)) ** -1.5
        np.testing.assert_allclose(f[ok] / f0[j], predicted, rtol=1e-6)


def test_stellar_hardening_raises_e_and_density_moves_the_transition():
    """With stars, e grows in the scattering phase; larger C moves the stellar/GW transition up."""
    m, q = np.array([1e9]), np.array([0.5])
    tracks = {c: evolve(m, q, c, 0.3, step=0.02) for c in (0.1, 1.0, 10.0)}
    e = tracks[1.0].e[:, 0]
    start = np.flatnonzero(np.isfinite(e))[0]
    assert np.nanmax(e) > 0.3 + 0.05 and e[start] == approx(0.3)
    f = np.exp(tracks[1.0].ln_f)
    transition = {}
    for c, tr in tracks.items():
        ok = np.isfinite(tr.e[:, 0])
        fs, _ = stellar_rates(f[ok], tr.e[ok, 0], m, q, c)
        fg, _ = gw_rates(f[ok], tr.e[ok, 0], m, q)
        transition[c] = f[ok][np.argmax(fg > fs)]
    assert transition[0.1] < transition[1.0] < transition[10.0]
    # the residence time is f / (df/dt) of the evolving binary
    ok = np.isfinite(tracks[1.0].e[:, 0])
    dfdt = stellar_rates(f[ok], tracks[1.0].e[ok, 0], m, q, 1.0)[0] + gw_rates(f[ok], tracks[1.0].e[ok, 0], m, q)[0]
    np.testing.assert_allclose(tracks[1.0].residence[ok, 0], f[ok] / dfdt, rtol=1e-12)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(e0=1.0), "e0 must"),
        (dict(density_norm=-1.0), "density_norm must"),
        (dict(q=2.0), "q must be <= 1"),
        (dict(m_tot=-1.0), "m_tot must"),
    ],
)
def test_evolve_validation(kwargs, match):
    args = dict(m_tot=1e9, q=0.5, density_norm=1.0, e0=0.3)
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        evolve(**args)
