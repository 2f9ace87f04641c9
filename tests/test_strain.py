"""Strain normalisation and the threshold amplitude: identities I13-I16b."""

import numpy as np
import pytest
from helpers import approx
from scipy.special import jv

from eccpta.constants import MPC, MSUN, C, G
from eccpta.signal import polarisation_harmonics, strain
from eccpta.signal.amplitude import (
    hc2_harmonic,
    mean_square_strain,
    orientation_factor,
    threshold_amplitude,
)
from eccpta.signal.geometry import antenna_patterns, unit_vector
from eccpta.signal.harmonics import g_ne

GL_NODES, GL_WEIGHTS = np.polynomial.legendre.leggauss(16)
GAMMAS = np.arange(64) * 2 * np.pi / 64


def harmonic_mean_square(src, n):
    """Time average of h+^2 + hx^2 of harmonic n alone, from the waveform series."""
    t = np.arange(4 * n + 8) / (4 * n + 8) / src["fk"]  # one orbit, exact for the trig polynomial
    hp_hi, hx_hi = strain(t, src, nmax=n)
    hp_lo, hx_lo = strain(t, src, nmax=n - 1) if n > 1 else (0.0, 0.0)
    return np.mean((hp_hi - hp_lo) ** 2 + (hx_hi - hx_lo) ** 2)


@pytest.mark.parametrize("e, n", [(0.0, 2), (0.3, 1), (0.3, 3), (0.7, 2), (0.7, 5)])
def test_orientation_averaged_power(e, n):
    """I13: <h_n^2> over cos(inc) and gamma equals 32/5 zeta^2 omega^(4/3) g (2/n)^2."""
    src = dict(zeta=1.0, fk=1 / (2 * np.pi), e=e, inc=0.0, psi=0.0, l0=0.0, gamma=0.0, ra=0.0, dec=0.0)
    total = 0.0
    for c, w in zip(GL_NODES, GL_WEIGHTS):
        for g in GAMMAS:
            total += w / 2 * harmonic_mean_square(dict(src, inc=np.arccos(c), gamma=g), n) / GAMMAS.size
    assert total == approx(mean_square_strain(1.0, src["fk"], e, n), rel=1e-10)


def test_boxed_form_is_not_pointwise_exact():
    """I13b: edge-on (c = 0, h_x = 0), zeta = omega = 1, gamma-averaged <h_+,n^2> = (B_n^2 + (1-e^2) A_n^2)
    n^2/4 + 2 J_n^2 (docs/equations.md §1: the cos 2 gamma cross terms average out), 0.32735 at e = 0.5,
    n = 1; the boxed form gives 4 (1/2) g(1, e) (2/1)^2 = 8 g(1, e) = 0.22952."""
    e = 0.5
    src = dict(zeta=1.0, fk=1 / (2 * np.pi), e=e, inc=np.pi / 2, psi=0.0, l0=0.0, gamma=0.0, ra=0.0, dec=0.0)
    exact = np.mean([harmonic_mean_square(dict(src, gamma=g), 1) for g in GAMMAS])
    span = 10.0
    boxed = hc2_harmonic(1.0, src["fk"], e, np.pi / 2, 1, span) / (1 * src["fk"] * span)
    j = {k: jv(k, e) for k in (-1, 0, 1, 2, 3)}
    a1 = j[-1] - 2 * j[1] + j[3]
    b1 = j[-1] - 2 * e * j[0] + 2 * j[1] + 2 * e * j[2] - j[3]
    assert exact == approx((b1**2 + (1 - e**2) * a1**2) / 4 + 2 * j[1] ** 2, rel=1e-12)
    assert boxed == approx(8 * (b1**2 + (1 - e**2) * a1**2 + 4 / 3 * j[1] ** 2) / 32, rel=1e-12)
    assert exact == approx(0.32735, rel=1e-4) and boxed == approx(0.22952, rel=1e-4)


@pytest.mark.parametrize("c, value", [(0.0, 2.0), (0.5, 5.125), (1.0, 16.0)])
def test_boxed_form_exact_when_circular(c, value):
    """I13b: at e = 0 (n = 2) the boxed form equals the exact gamma-averaged power."""
    src = dict(zeta=1.0, fk=1 / (2 * np.pi), e=0.0, inc=np.arccos(c), psi=0.0, l0=0.0, gamma=0.0, ra=0.0, dec=0.0)
    exact = np.mean([harmonic_mean_square(dict(src, gamma=g), 2) for g in GAMMAS[:8]])
    boxed = hc2_harmonic(1.0, src["fk"], 0.0, src["inc"], 2, 1.0) / (2 * src["fk"])
    assert exact == approx(value, rel=1e-10)
    assert boxed == approx(value, rel=1e-10)


def test_correction_of_the_paper_circular_strain():
    """I14: corrected h_c,2^2 / paper-literal h_c,2^2 = 4 * 2^(4/3) at e = 0."""
    zeta, fk, inc, span = 1e-12, 5e-9, 0.7, 3e8
    A, B = 1 + np.cos(inc) ** 2, -2 * np.cos(inc)
    literal = (A**2 + B**2) / 2 * zeta**2 * (2 * np.pi * fk / 2) ** (4 / 3) * g_ne(2, 0.0) / 1.0 * 2 * fk * span
    assert hc2_harmonic(zeta, fk, 0.0, inc, 2, span) / literal == approx(4 * 2 ** (4 / 3), rel=1e-12)


def test_circular_strain_matches_sky_averaged_amplitude():
    """I15: orientation-averaged h_c,2^2(e = 0) = h_s^2 f_2 T; <(1+c^2)^2 + 4c^2> = 16/5."""
    mc, dl, fk, span = 1e9 * MSUN, 100 * MPC, 5e-9, 3e8
    zeta = (G * mc) ** (5 / 3) / (C**4 * dl)
    hs = np.sqrt(32 / 5) * (G * mc) ** (5 / 3) * (np.pi * 2 * fk) ** (2 / 3) / (C**4 * dl)
    avg = sum(w / 2 * hc2_harmonic(zeta, fk, 0.0, np.arccos(c), 2, span) for c, w in zip(GL_NODES, GL_WEIGHTS))
    assert avg == approx(hs**2 * 2 * fk * span, rel=1e-12)
    assert sum(w / 2 * 2 * orientation_factor(np.arccos(c)) for c, w in zip(GL_NODES, GL_WEIGHTS)) == approx(
        16 / 5, rel=1e-12
    )


@pytest.mark.parametrize("e", [0.0, 0.5, 0.8])
def test_residual_power_matches_strain(e, rng):
    """I16: <(P_n^2 + Q_n^2)/2> over sky, psi, cos(inc), gamma = h_n^2 / (24 pi^2 f_n^2)."""
    m = 400_000
    p = unit_vector(rng.uniform(0, 2 * np.pi, m), np.arcsin(rng.uniform(-1, 1, m)))
    fp, fx = antenna_patterns(0.3, 0.2, 0.0, p)
    rot = rng.uniform(0, np.pi, m)
    fp, fx = fp * np.cos(2 * rot) + fx * np.sin(2 * rot), -fp * np.sin(2 * rot) + fx * np.cos(2 * rot)
    mpp, mpx, mxx = np.mean(fp**2), np.mean(fp * fx), np.mean(fx**2)
    n = np.array([1, 2, 3, 5])
    zeta, fk = 1e-12, 4e-9
    power = np.zeros(n.size)
    for c, w in zip(GL_NODES, GL_WEIGHTS):
        for g in GAMMAS[::4]:
            ph = polarisation_harmonics(
                dict(zeta=zeta, fk=fk, e=e, inc=np.arccos(c), psi=0.0, l0=0.0, gamma=g, ra=0.0, dec=0.0), n
            )
            pq2 = (
                mpp * (ph.p_plus**2 + ph.q_plus**2)
                + 2 * mpx * (ph.p_plus * ph.p_cross + ph.q_plus * ph.q_cross)
                + mxx * (ph.p_cross**2 + ph.q_cross**2)
            )
            power += w / 2 * pq2 / 2 / (GAMMAS.size // 4)
    expected = mean_square_strain(zeta, fk, e, n) / (24 * np.pi**2 * (n * fk) ** 2)
    live = expected > 0
    np.testing.assert_allclose(power[live], expected[live], rtol=1e-2)
    assert np.all(power[~live] < 1e-12 * expected.max())


def test_threshold_amplitude_definitions():
    """I16b (docs/equations.md §5d): Mc = 1e9 Msun, D_L = 100 Mpc, f_k = 5 nHz: h = 2 zeta (pi f_k)^(2/3);
    the other definitions are 2^(2/3) = 1.5874 and sqrt(32/5) 2^(2/3) / 2 = 2.0079 times larger."""
    zeta = (G * 1e9 * MSUN) ** (5 / 3) / (C**4 * 100 * MPC)
    h = threshold_amplitude(zeta, 5e-9)
    assert h == approx(2 * zeta * (np.pi * 5e-9) ** (2 / 3), rel=1e-12)
    assert h == approx(1.738e-15, rel=1e-3)
    assert threshold_amplitude(zeta, 5e-9, "zeta_pi_f2") / h == approx(2 ** (2 / 3), rel=1e-12)
    assert threshold_amplitude(zeta, 5e-9, "h_s") / h == approx(np.sqrt(32 / 5) * 2 ** (2 / 3) / 2, rel=1e-12)
    with pytest.raises(ValueError, match="threshold definition"):
        threshold_amplitude(zeta, 5e-9, "literal")
    with pytest.raises(ValueError, match="fk must"):
        threshold_amplitude(zeta, -1.0)


def test_strain_validation():
    with pytest.raises(ValueError, match="span must"):
        hc2_harmonic(1e-12, 1e-9, 0.1, 0.3, 2, 0.0)
    with pytest.raises(ValueError, match="e must"):
        mean_square_strain(1e-12, 1e-9, 1.5, 2)
