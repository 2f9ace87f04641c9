"""g(n, e), F(e), G(e), n_peak: identities I9-I11 (docs/equations.md, "Identities") and Peters (1964)."""

import numpy as np
import pytest
from helpers import approx
from scipy.special import jv

from eccpta.constants import MSUN, C, G
from eccpta.signal.harmonics import F_e, G_e, bessel_terms, g_ne, n_max, n_peak


@pytest.mark.parametrize("e", [0.0, 1e-8, 1e-3, 0.1, 0.3, 0.5, 0.7, 0.9, 0.95])
def test_bessel_terms_match_direct_evaluation(e):
    n = np.arange(1, n_max(e) + 3)
    A, B, J = bessel_terms(n, e)
    x = n * e
    direct_A = jv(n - 2, x) - 2 * jv(n, x) + jv(n + 2, x)
    direct_B = jv(n - 2, x) - 2 * e * jv(n - 1, x) + 2 / n * jv(n, x) + 2 * e * jv(n + 1, x) - jv(n + 2, x)
    np.testing.assert_allclose(A, direct_A, rtol=1e-12, atol=1e-14 * np.abs(direct_A).max())
    np.testing.assert_allclose(B, direct_B, rtol=1e-12, atol=1e-14 * np.abs(direct_B).max())
    np.testing.assert_allclose(J, jv(n, x), rtol=1e-12, atol=1e-300)


@pytest.mark.parametrize(
    "e, expected", [(0.5, 4.8843119995), (0.7, 27.265989221), (0.9, 1243.1134786), (0.3, None), (0.95, None)]
)
def test_sum_of_g_is_F(e, expected):
    """I9: sum_n g(n, e) = F(e) for n up to max(50, 40 n_peak)."""
    n = np.arange(1, max(50, int(np.ceil(40 * n_peak(e)))) + 1)
    total = g_ne(n, e).sum()
    assert total == approx(F_e(e), rel=1e-10)
    if expected is not None:
        assert F_e(e) == approx(expected, rel=1e-10)


@pytest.mark.parametrize("e", [0.0, 0.1, 0.5, 0.9, 0.95])
def test_residual_power_sums_are_two_and_e_squared(e):
    """The residual coefficients' sums over all harmonics (Parseval over one orbit): the Kapteyn series
    sum_n 4 J_n(ne)^2 / n^2 = e^2, and sum_n [B_n^2 + (1 - e^2) A_n^2 + 4 J_n(ne)^2 / n^2] = 2 for every e."""
    n = np.arange(1, max(50, int(np.ceil(40 * n_peak(e)))) + 1)
    A, B, J = bessel_terms(n, e)
    kapteyn = np.sum(4 * J**2 / n**2)
    assert kapteyn == approx(e**2, rel=1e-10, abs=1e-14)
    assert np.sum(B**2 + (1 - e**2) * A**2) + kapteyn == approx(2.0, rel=1e-10)


def test_paper_misprint_of_F_fails_the_sum():
    """I9: the paper's (1 - e)^(7/2) denominator gives 20.19 at e = 0.5, not sum g = 4.884."""
    e = 0.5
    literal = (1 + 73 / 24 * e**2 + 37 / 96 * e**4) / (1 - e) ** 3.5
    total = g_ne(np.arange(1, 200), e).sum()
    assert literal == approx(20.189, rel=1e-4)
    assert abs(total / literal - 1) > 0.5


def test_circular_limit_of_g():
    """I9b: g(2, 0) = 1 and g(n != 2, 0) = 0 exactly."""
    g = g_ne(np.arange(1, 12), 0.0)
    assert g[1] == 1.0
    assert np.all(np.delete(g, 1) == 0.0)


@pytest.mark.parametrize(
    "e, argmax, fit",
    [
        (0.3, 3, 2.48),
        (0.5, 4, 4.23),
        (0.7, 10, 9.52),
        (0.8, 18, 17.79),
        (0.9, 51, 51.03),
        (0.95, 145, 145.34),
        (0.99, 1634, 1634.41),
    ],
)
def test_n_peak_fit(e, argmax, fit):
    """I10: the Hamers fit against the integer argmax of g(n, e)."""
    n = np.arange(1, 4 * argmax + 10)
    assert n[np.argmax(g_ne(n, e))] == argmax
    assert n_peak(e) == approx(fit, abs=0.01)
    if e <= 0.8:
        assert abs(n_peak(e) - argmax) <= 0.6
    else:
        assert n_peak(e) == approx(argmax, rel=5e-3)


def test_n_peak_circular_and_nmax():
    """I10b: n_peak(0) = 2 exactly; n_max = ceil(4 n_peak) (8 at e = 0, 205 at e = 0.9)."""
    assert n_peak(0.0) == 2.0
    assert n_max(0.0) == 8
    assert n_max(0.9) == 205
    np.testing.assert_array_equal(n_max(np.array([0.0, 0.9])), [8, 205])


@pytest.mark.parametrize("e, minimum", [(0.4, 0.9999), (0.9, 0.9986), (0.99, 0.9982), (0.6, 0.998), (0.8, 0.998)])
def test_power_captured_by_nmax(e, minimum):
    """I11: harmonics n <= ceil(4 n_peak) carry >= 99.8% of the power."""
    frac = g_ne(np.arange(1, n_max(e) + 1), e).sum() / F_e(e)
    assert frac >= minimum - 5e-5
    assert frac >= 0.998


def test_peters_rates_from_F_and_G():
    """I25: the (f, e) forms with F(e), G(e) equal Peters' (a, e) da/dt and de/dt."""
    m1, m2, a, e = 3e9 * MSUN, 1e9 * MSUN, 1e15, 0.6
    M = m1 + m2
    mc = (m1 * m2) ** 0.6 / M**0.2
    f = np.sqrt(G * M / a**3) / (2 * np.pi)
    dadt = -64 / 5 * G**3 * m1 * m2 * M / (C**5 * a**3 * (1 - e**2) ** 3.5) * (1 + 73 / 24 * e**2 + 37 / 96 * e**4)
    dedt = -304 / 15 * e * G**3 * m1 * m2 * M / (C**5 * a**4 * (1 - e**2) ** 2.5) * (1 + 121 / 304 * e**2)
    dfdt = 96 / 5 * (G * mc) ** (5 / 3) / C**5 * (2 * np.pi) ** (8 / 3) * f ** (11 / 3) * F_e(e)
    dedt_f = -1 / 15 * (G * mc) ** (5 / 3) / C**5 * (2 * np.pi * f) ** (8 / 3) * G_e(e)
    assert dfdt == approx(-1.5 * f / a * dadt, rel=1e-12)
    assert dedt_f == approx(dedt, rel=1e-12)
    assert G_e(0.0) == 0.0


@pytest.mark.parametrize("bad", [-0.1, 1.0, 1.2, np.nan, np.inf])
def test_bad_eccentricity_is_rejected(bad):
    with pytest.raises(ValueError, match="e must"):
        g_ne(2, bad)
    with pytest.raises(ValueError, match="e must"):
        n_peak(bad)


def test_bad_harmonic_number_is_rejected():
    with pytest.raises(ValueError, match="n must be >= 1"):
        bessel_terms(np.array([0, 1]), 0.3)
