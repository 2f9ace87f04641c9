"""Fourier-Bessel harmonics of an eccentric Kepler orbit (docs/equations.md §1, 4).

    B_n = J_{n-2}(ne) - 2e J_{n-1}(ne) + (2/n) J_n(ne) + 2e J_{n+1}(ne) - J_{n+2}(ne)
    A_n = J_{n-2}(ne) - 2 J_n(ne) + J_{n+2}(ne)
    g(n, e) = n^4/32 [B_n^2 + (1 - e^2) A_n^2 + 4/(3 n^2) J_n(ne)^2]      (Peters & Mathews 1963)
    F(e) = sum_n g(n, e) = (1 + 73/24 e^2 + 37/96 e^4) / (1 - e^2)^(7/2)
    G(e) = (304 e + 121 e^3) / (1 - e^2)^(5/2)                            (Peters 1964)
    n_peak(e) = 2 (1 + sum_k c_k e^k) (1 - e^2)^(-3/2)                    (Hamers 2021)

Bessel functions: ``scipy.special.jv`` gives J_{n+1}(ne) and J_{n+2}(ne); the three lower
orders follow from the backward recurrence J_{m-1}(x) = (2m/x) J_m(x) - J_{m+1}(x), which is
stable in that direction (x = ne < n). At e = 0 (x = 0) the recurrence is undefined and all
five orders are evaluated directly, which is exact: J_k(0) = delta_k0.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from scipy.special import jv

from ..validation import require_eccentricity

#: Hamers (2021) fit coefficients c_1..c_4 of n_peak(e)
HAMERS_COEFFS = (-1.01678, 5.57372, -4.9271, 1.68506)


def bessel_terms(n, e):
    """The combinations A_n(e), B_n(e) and J_n(ne).

    Parameters
    ----------
    n : array_like of int, >= 1
        Harmonic numbers.
    e : array_like
        Eccentricities in [0, 1); broadcast against ``n``.

    Returns
    -------
    A, B, J : ndarray
        Arrays of the broadcast shape of ``n`` and ``e`` (dimensionless).
    """
    n = np.asarray(n)
    if np.any(n < 1):
        raise ValueError("harmonic numbers n must be >= 1")
    require_eccentricity(e)
    return unchecked_bessel_terms(n, e)


def unchecked_bessel_terms(n, e):
    """:func:`bessel_terms` without the checks of its arguments (integers n >= 1, 0 <= e < 1), for
    the inner loop of a sampler whose prior already bounds them."""
    n, e = np.broadcast_arrays(np.asarray(n).astype(float), np.asarray(e, dtype=float))
    x = n * e
    jp2, jp1 = jv(n + 2, x), jv(n + 1, x)
    with np.errstate(divide="ignore", invalid="ignore"):
        j0 = 2 * (n + 1) / x * jp1 - jp2
        jm1 = 2 * n / x * j0 - jp1
        jm2 = 2 * (n - 1) / x * jm1 - j0
    at_zero = x == 0
    if np.any(at_zero):
        nz = n[at_zero]
        j0, jm1, jm2 = (np.where(at_zero, 0.0, v) for v in (j0, jm1, jm2))
        j0[at_zero] = jv(nz, 0.0)
        jm1[at_zero] = jv(nz - 1, 0.0)
        jm2[at_zero] = jv(nz - 2, 0.0)
    A = jm2 - 2 * j0 + jp2
    B = jm2 - 2 * e * jm1 + (2 / n) * j0 + 2 * e * jp1 - jp2
    return A, B, j0


@lru_cache(maxsize=4096)
def bessel_table(e, nmax):
    """A_n, B_n, J_n(ne) for n = 1..nmax at one eccentricity, cached (read-only arrays).

    A source's SNR is evaluated many times with the same e (iterative subtraction, several
    arrays), so its Bessel terms are computed once.
    """
    terms = bessel_terms(np.arange(1, int(nmax) + 1), float(e))
    for arr in terms:
        arr.flags.writeable = False
    return terms


def g_ne(n, e):
    """Relative GW power of harmonic n, g(n, e) (Peters & Mathews 1963); sum_n g = F(e)."""
    return power_from_terms(n, e, *bessel_terms(n, e))


def power_from_terms(n, e, A, B, J):
    """g(n, e) from the :func:`bessel_terms` A_n, B_n, J_n(ne) (same broadcasting)."""
    n = np.asarray(n, dtype=float)
    e = np.asarray(e, dtype=float)
    return n**4 / 32 * (B**2 + (1 - e**2) * A**2 + 4 / (3 * n**2) * J**2)


def F_e(e):
    """Peters-Mathews enhancement F(e) = (1 + 73/24 e^2 + 37/96 e^4)/(1 - e^2)^(7/2)."""
    require_eccentricity(e)
    e2 = np.asarray(e, dtype=float) ** 2
    return (1 + 73 / 24 * e2 + 37 / 96 * e2**2) / (1 - e2) ** 3.5


def G_e(e):
    """Eccentricity-decay factor G(e) = (304 e + 121 e^3)/(1 - e^2)^(5/2) (Peters 1964)."""
    require_eccentricity(e)
    e = np.asarray(e, dtype=float)
    return (304 * e + 121 * e**3) / (1 - e**2) ** 2.5


def n_peak(e):
    """Harmonic of peak GW power, Hamers (2021) fit; n_peak(0) = 2 exactly."""
    require_eccentricity(e)
    return unchecked_n_peak(np.asarray(e, dtype=float))


def unchecked_n_peak(e):
    """:func:`n_peak` without the check of ``e`` (a float or an array in [0, 1)), for the inner loop
    of a sampler whose prior already bounds it."""
    poly = 1 + sum(c * e ** (k + 1) for k, c in enumerate(HAMERS_COEFFS))
    return 2 * poly * (1 - e**2) ** -1.5


def n_max(e, factor=4.0):
    """Highest harmonic kept, ceil(factor * n_peak(e)) (int or int array); n_max(0) = 8."""
    nm = np.ceil(factor * n_peak(e) - 1e-9).astype(int)
    return int(nm) if nm.ndim == 0 else nm
