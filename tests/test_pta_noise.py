"""Noise PSD normalisation of eccpta.arrays.pta (docs/equations.md §7)."""

import numpy as np
import pytest
from helpers import approx

from eccpta.arrays.pta import PTA, powerlaw_psd
from eccpta.constants import DAY, F_YR, YR


def _pta(**kw):
    ra = np.array([0.1, 2.0, 4.0])
    dec = np.array([-0.5, 0.2, 1.0])
    return PTA(ra, dec, 10 * YR, 14 * DAY, np.array([1e-7, 3e-7, 2e-6]), **kw)


def test_white_psd_integrates_to_variance():
    pta = _pta()
    # integrate the PSD returned by noise_psd (not the closed form) over [0, f_Nyq]
    f = np.linspace(1e-3, 1.0, 2001) * pta.f_nyquist
    psd = pta.noise_psd(f)
    integral = np.trapezoid(psd, f, axis=1) + psd[:, 0] * f[0]  # constant PSD below f[0]
    np.testing.assert_allclose(integral, pta.sigma_w**2, rtol=1e-12)
    # S_w = 2 dt sigma^2, the SKA value of docs/equations.md §7 (2.419e-8 s^3 for 100 ns)
    ska_like = PTA([0.0], [0.0], 30 * YR, 14 * DAY, 1e-7)
    assert ska_like.white_psd[0] == approx(2.419e-8, rel=1e-3)


def test_red_noise_13_3_reproduces_background_psd():
    """gamma = 13/3 red noise equals S_h of h_c = A (f/f_yr)^(-2/3): S_h = h_c^2/(12 pi^2 f^3)."""
    log10_a = -14.7
    f = np.geomspace(1e-10, 1e-6, 57)
    red = powerlaw_psd(f, [log10_a], [13.0 / 3.0])[0]
    hc = 10.0**log10_a * (f / F_YR) ** (-2.0 / 3.0)
    s_h = hc**2 / (12 * np.pi**2 * f**3)
    np.testing.assert_allclose(red, s_h, rtol=1e-13)
    # the same through a PTA (white + red minus white)
    pta = _pta(red_log10_A=[log10_a, np.nan, log10_a], red_gamma=[13 / 3, np.nan, 13 / 3])
    total = pta.noise_psd(f)
    np.testing.assert_allclose(total[0], pta.white_psd[0] + s_h, rtol=1e-13)
    np.testing.assert_allclose(total[1], pta.white_psd[1], rtol=0)


def test_red_noise_yr3_factor_present():
    """Without the yr^3 factor the red noise would be 3e22 times smaller (docs/equations.md §7)."""
    psd = powerlaw_psd([F_YR], [-14.0], [4.0])[0, 0]
    assert psd == approx(1e-28 / (12 * np.pi**2) * YR**3, rel=1e-13)


def test_dm_noise_adds_its_power_law():
    """DM noise at the reference frequency is the same power law, added to white and red noise
    (docs/equations.md §7): S = S_w + A_red^2/(12 pi^2) (f/f_yr)^-g_red yr^3 + the same for DM."""
    f = np.geomspace(1e-9, 1e-7, 5)
    pta = _pta(
        red_log10_A=[-14.0, np.nan, np.nan],
        red_gamma=[4.0, np.nan, np.nan],
        dm_log10_A=[-13.5, -13.0, np.nan],
        dm_gamma=[2.0, 3.0, np.nan],
    )

    def law(log10_a, gamma):
        return 10 ** (2 * log10_a) / (12 * np.pi**2) * (f * YR) ** -gamma * YR**3

    total = pta.noise_psd(f)
    np.testing.assert_allclose(total[0], pta.white_psd[0] + law(-14.0, 4.0) + law(-13.5, 2.0), rtol=1e-13)
    np.testing.assert_allclose(total[1], pta.white_psd[1] + law(-13.0, 3.0), rtol=1e-13)
    np.testing.assert_allclose(total[2], pta.white_psd[2], rtol=0)


def test_noise_psd_rejects_bad_frequencies():
    with pytest.raises(ValueError, match="f > 0"):
        _pta().noise_psd([0.0, 1e-8])
