"""Waveform and residual series: identities I1-I4b and the public residuals() API."""

import numpy as np
import pytest
from helpers import approx
from scipy.optimize import brentq
from scipy.special import jv

from eccpta.signal import (
    harmonic_coefficients,
    harmonic_series,
    polarisation_harmonics,
    residual_polarisations,
    residuals,
    strain,
)
from eccpta.signal.geometry import unit_vector
from eccpta.signal.harmonics import n_max


def kepler_quadrupole_waveform(t, e, inc, gamma, l0):
    """Direct quadrupole h+, hx of a Kepler orbit, independent of the harmonic series.

    Units G = c = M = 1, a = 1 (omega = 1), D = 1, symmetric mass ratio 1/4, so that
    zeta omega^(2/3) = 1/4. The orbit's frame: cos(inc) = L.n; x = (Omega + L cos inc)/sin inc
    with Omega = -n; pericentre at angle gamma from x, counter-clockwise about L.
    """
    n_hat = np.array([0.0, 0.0, 1.0])
    L = np.array([np.sin(inc), 0.0, np.cos(inc)])
    x_hat = (-n_hat + L * np.cos(inc)) / np.sin(inc)
    y_hat = np.cross(L, x_hat)
    p_hat = np.cos(gamma) * x_hat + np.sin(gamma) * y_hat
    q_hat = np.cross(L, p_hat)
    ell = l0 + t
    E = np.array([brentq(lambda E, m=m: E - e * np.sin(E) - m, m - 1, m + 1, xtol=1e-15, rtol=1e-15) for m in ell])
    Edot = 1 / (1 - e * np.cos(E))
    X, Y = np.cos(E) - e, np.sqrt(1 - e**2) * np.sin(E)
    VX, VY = -np.sin(E) * Edot, np.sqrt(1 - e**2) * np.cos(E) * Edot
    x = X[:, None] * p_hat + Y[:, None] * q_hat
    v = VX[:, None] * p_hat + VY[:, None] * q_hat
    acc = -x / np.linalg.norm(x, axis=1)[:, None] ** 3
    mu = 0.25
    hij = (
        2 * mu * (2 * v[:, :, None] * v[:, None, :] + x[:, :, None] * acc[:, None, :] + acc[:, :, None] * x[:, None, :])
    )
    u_hat = np.cross(n_hat, L) / np.linalg.norm(np.cross(n_hat, L))
    v_hat = np.cross(u_hat, n_hat)
    e_plus = np.outer(u_hat, u_hat) - np.outer(v_hat, v_hat)
    e_cross = np.outer(u_hat, v_hat) + np.outer(v_hat, u_hat)
    return 0.5 * np.einsum("ij,tij->t", e_plus, hij), 0.5 * np.einsum("ij,tij->t", e_cross, hij)


@pytest.mark.parametrize("e", [0.0, 0.3, 0.6, 0.8])
def test_series_equals_direct_quadrupole(e):
    """I1: the corrected harmonic series equals the direct quadrupole waveform (nmax = 300)."""
    inc, gamma, l0 = 0.9, 0.7, 0.4
    t = np.linspace(0, 4 * np.pi, 301)
    src = dict(zeta=0.25, fk=1 / (2 * np.pi), e=e, inc=inc, psi=0.0, l0=l0, gamma=gamma, ra=0.0, dec=0.0)
    hp, hx = strain(t, src, nmax=300)
    hp_ref, hx_ref = kepler_quadrupole_waveform(t, e, inc, gamma, l0)
    scale = np.abs(np.concatenate([hp_ref, hx_ref])).max()
    assert np.abs(hp - hp_ref).max() / scale < 1e-10
    assert np.abs(hx - hx_ref).max() / scale < 1e-10


def test_residual_derivative_is_strain():
    """I2: d s_{+,x}/dt = h_{+,x} (central difference, dt = 1e-4/omega, e = 0.5, nmax = 200)."""
    src = dict(zeta=2e-12, fk=3e-9, e=0.5, inc=0.6, psi=0.0, l0=0.3, gamma=1.9, ra=0.0, dec=0.0)
    omega = 2 * np.pi * src["fk"]
    t = np.linspace(0, 3 / src["fk"], 97)
    dt = 1e-4 / omega
    sp1, sx1 = residual_polarisations(t + dt, src, nmax=200)
    sp0, sx0 = residual_polarisations(t - dt, src, nmax=200)
    hp, hx = strain(t, src, nmax=200)
    scale = np.abs(np.concatenate([hp, hx])).max()
    assert np.abs((sp1 - sp0) / (2 * dt) - hp).max() / scale < 1e-6
    assert np.abs((sx1 - sx0) / (2 * dt) - hx).max() / scale < 1e-6


def test_circular_limit():
    """I3: at e = 0 the residual is the standard circular Earth-term signal."""
    src = dict(zeta=1e-12, fk=5e-9, e=0.0, inc=0.8, psi=0.0, l0=0.5, gamma=1.3, ra=0.0, dec=0.0)
    t = np.linspace(0, 5e8, 400)
    amp = src["zeta"] * (2 * np.pi * src["fk"]) ** (-1 / 3)
    sp, sx = residual_polarisations(t, src)
    c = np.cos(src["inc"])
    phase = 2 * (src["l0"] + 2 * np.pi * src["fk"] * t) + 2 * src["gamma"]
    np.testing.assert_allclose(sp / amp, (1 + c**2) * np.sin(phase), atol=1e-12)
    np.testing.assert_allclose(sx / amp, 2 * c * np.cos(phase), atol=1e-12)


def _single_harmonic(t, src, n):
    """Residual polarisations of harmonic n alone (difference of truncations)."""
    hi = residual_polarisations(t, src, nmax=n)
    lo = residual_polarisations(t, src, nmax=n - 1) if n > 1 else (0.0, 0.0)
    return hi[0] - lo[0], hi[1] - lo[1]


def test_circular_limit_harmonics_vanish():
    """I3: every harmonic but n = 2 has exactly zero coefficients at e = 0."""
    src = dict(zeta=1e-12, fk=5e-9, e=0.0, inc=0.8, psi=0.0, l0=0.5, gamma=1.3, ra=0.0, dec=0.0)
    ph = polarisation_harmonics(src, np.arange(1, 9))
    coeffs = np.stack([ph.p_plus, ph.p_cross, ph.q_plus, ph.q_cross])
    assert np.all(np.delete(coeffs, 1, axis=1) == 0.0)
    assert np.all(coeffs[:, 1] != 0.0)


def test_first_and_third_harmonics_are_linear_in_e():
    """I4: max|s_1|/e and max|s_3|/e do not depend on e as e -> 0."""
    t = np.linspace(0, 1 / 5e-9, 2001)
    ratios = []
    for e in (1e-2, 1e-3):
        src = dict(zeta=1.0, fk=5e-9, e=e, inc=0.8, psi=0.0, l0=0.5, gamma=1.3, ra=0.0, dec=0.0)
        amp = (2 * np.pi * src["fk"]) ** (-1 / 3)
        ratios.append([np.abs(_single_harmonic(t, src, n)[0]).max() / amp / e for n in (1, 3)])
    np.testing.assert_allclose(ratios[0], ratios[1], rtol=1e-3)
    assert min(ratios[0]) > 0.1


def test_paper_literal_residual_coefficient_fails():
    """I4b: the paper's a~_n (missing '+') is not the integral of a_n; the corrected one is."""
    e, n, zeta, fk = 0.5, 3, 1.0, 1 / (2 * np.pi)  # omega = 1
    x = n * e
    B = jv(n - 2, x) - 2 * e * jv(n - 1, x) + 2 / n * jv(n, x) + 2 * e * jv(n + 1, x) - jv(n + 2, x)
    literal = jv(n - 2, x) - 2 * e * jv(n - 1, x) * (2 / n) * jv(n, x) + 2 * e * jv(n + 1, x) - jv(n + 2, x)
    # a_n = -n zeta B_n cos(n l); its integral over t is -zeta B_n sin(n l) (omega = 1):
    # amplitude of a~_n must be zeta B_n; the literal bracket gives a different amplitude.
    assert abs(literal / B - 1) == approx(0.48, abs=0.01)
    # and the library's e=0.5 series integrates its strain exactly (I2 checks dt; here the level)
    src = dict(zeta=zeta, fk=fk, e=e, inc=0.0, psi=0.0, l0=0.0, gamma=0.0, ra=0.0, dec=0.0)
    sp, _ = _single_harmonic(np.array([np.pi / (2 * n)]), src, n)
    # face-on, gamma = 0: s+_n = -2 a~_n = 2 zeta B_n sin(n l) at sin(n l) = 1
    assert sp[0] == approx(2 * zeta * B, rel=1e-12)


@pytest.mark.parametrize("nmax", [1, 2, 8, 205, 213])
def test_harmonic_series_matches_direct_sum(nmax, rng):
    phase = rng.uniform(0, 50, 300)
    a, b = rng.normal(size=(3, nmax)), rng.normal(size=(3, nmax))
    n = np.arange(1, nmax + 1)[:, None]
    direct = a @ np.sin(n * phase) + b @ np.cos(n * phase)
    np.testing.assert_allclose(harmonic_series(phase, a, b), direct, rtol=0, atol=1e-11 * np.abs(direct).max())


def test_residuals_api(source, rng):
    """residuals(): shape (n_psr, n_t), equal to the per-pulsar harmonic sum
    sum_n P_n sin(n l) + Q_n cos(n l), and the s(t0) switch."""
    ra, dec = rng.uniform(0, 2 * np.pi, 7), np.arcsin(rng.uniform(-1, 1, 7))
    t = np.linspace(0, 3e8, 150)
    s = residuals(t, source, ra, dec)
    assert s.shape == (7, 150)
    n = np.arange(1, n_max(source["e"]) + 1)
    P, Q = harmonic_coefficients(source, unit_vector(ra, dec), n)
    phase = n[:, None] * (source["l0"] + 2 * np.pi * source["fk"] * t)
    literal = np.array(
        [[np.sum(P[k] * np.sin(phase[:, i]) + Q[k] * np.cos(phase[:, i])) for i in range(t.size)] for k in range(7)]
    )
    np.testing.assert_allclose(s, literal, rtol=1e-10, atol=1e-12 * np.abs(s).max())
    s0 = residuals(t, source, ra, dec, subtract_t0=True)
    np.testing.assert_allclose(s0[:, 0], 0, atol=1e-12 * np.abs(s).max())
    np.testing.assert_allclose(s0, s - s[:, :1], atol=1e-12 * np.abs(s).max())
    # amplitude scales with zeta, and nmax truncates
    np.testing.assert_allclose(residuals(t, dict(source, zeta=2 * source["zeta"]), ra, dec), 2 * s, rtol=1e-12)
    assert not np.allclose(residuals(t, source, ra, dec, nmax=2), s, rtol=1e-3, atol=0)


@pytest.mark.parametrize(
    "key, value, match",
    [
        ("e", 1.0, "e must"),
        ("e", -0.2, "e must"),
        ("fk", 0.0, "fk must"),
        ("zeta", -1.0, "zeta must"),
        ("inc", np.nan, "inc must"),
        ("dec", 2.0, "dec must"),
    ],
)
def test_bad_source_is_rejected(source, key, value, match):
    with pytest.raises(ValueError, match=match):
        residuals(np.linspace(0, 1e8, 5), dict(source, **{key: value}), [0.0], [0.0])


def test_pulsar_positions_must_be_finite(source):
    for ra, dec, name in (([np.nan], [0.0], "psr_ra"), ([0.0], [np.inf], "psr_dec")):
        with pytest.raises(ValueError, match=f"{name} must be finite"):
            residuals(np.linspace(0, 1e8, 5), source, ra, dec)


def test_strain_sums_the_harmonics_up_to_n_max_by_default(source):
    t = np.linspace(0, 1e8, 40)
    full = strain(t, source, nmax=n_max(source["e"]))
    np.testing.assert_array_equal(strain(t, source), full)
    assert not np.allclose(strain(t, source, nmax=n_max(source["e"]) - 3)[0], full[0], rtol=1e-12, atol=0)


def test_missing_source_key_is_named(source):
    bad = dict(source)
    del bad["gamma"]
    with pytest.raises(ValueError, match="gamma"):
        residuals(np.linspace(0, 1e8, 5), bad, [0.0], [0.0])
