"""Eccentric-binary strain and Earth-term timing residuals as harmonic sums (docs/equations.md §1-2b).

A source is a mapping with keys (all observed-frame, SI):

    zeta  [s^(2/3)]  (G Mc_z)^(5/3) / (c^4 D_L)
    fk    [Hz]       Keplerian orbital frequency (omega = 2 pi fk)
    e                eccentricity in [0, 1)
    inc   [rad]      inclination, cos(inc) = L.n with n from Earth to source
    psi   [rad]      polarisation angle
    l0    [rad]      mean anomaly at the start of the data t0
    gamma [rad]      argument of pericentre, measured from the projection of -n
    ra, dec [rad]    sky position

Residual harmonic n of pulsar k is ``s_n(t) = P_n sin(n l) + Q_n cos(n l)`` with
``l(t) = l0 + 2 pi fk t`` and (c = cos inc)

    P_n = F+ [-(1+c^2) alpha_n cos 2gamma + (1-c^2) kappa_n] + Fx 2c alpha_n sin 2gamma
    Q_n = beta_n [F+ (1+c^2) sin 2gamma + 2c Fx cos 2gamma]
    alpha_n = -zeta omega^(-1/3) B_n,  beta_n = zeta omega^(-1/3) sqrt(1-e^2) A_n,
    kappa_n = (2/n) zeta omega^(-1/3) J_n(ne).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..validation import check_source, require_finite
from .geometry import antenna_patterns, unit_vector
from .harmonics import bessel_table, bessel_terms, n_max


@dataclass(frozen=True)
class PolarisationHarmonics:
    """Per-harmonic residual coefficients of one source, before the antenna patterns.

    ``P_n = F+ p_plus[n] + Fx p_cross[n]`` and ``Q_n = F+ q_plus[n] + Fx q_cross[n]``;
    all arrays have shape (n_h,) and units of seconds.
    """

    n: np.ndarray
    p_plus: np.ndarray
    p_cross: np.ndarray
    q_plus: np.ndarray
    q_cross: np.ndarray

    def combine(self, fplus, fcross):
        """P and Q for pulsars with patterns ``fplus, fcross`` (n_psr,): each (n_psr, n_h)."""
        fp = np.asarray(fplus)[:, None]
        fx = np.asarray(fcross)[:, None]
        return fp * self.p_plus + fx * self.p_cross, fp * self.q_plus + fx * self.q_cross


def harmonic_numbers(e, nmax=None, nmax_factor=4.0):
    """Harmonics 1..nmax as an int array; ``nmax=None`` means ceil(nmax_factor * n_peak(e))."""
    if nmax is None:
        nmax = n_max(e, nmax_factor)
    nmax = int(nmax)
    if nmax < 1:
        raise ValueError(f"nmax must be >= 1, got {nmax}")
    return np.arange(1, nmax + 1)


def polarisation_coefficients(zeta, fk, e, inc, gamma, n, A, B, J):
    """p_plus, p_cross, q_plus, q_cross of harmonics n (module docstring), broadcast over arrays.

    Parameters
    ----------
    zeta, fk, e, inc, gamma : array_like
        Source parameters (one entry per harmonic, or broadcastable).
    n : array_like of int
        Harmonic numbers.
    A, B, J : array_like
        :func:`eccpta.signal.harmonics.bessel_terms` of (n, e).

    Returns
    -------
    tuple of 4 ndarray
        Coefficients [s].
    """
    amp = zeta * (2 * np.pi * fk) ** (-1.0 / 3.0)
    alpha = -amp * B
    beta = amp * np.sqrt(1 - e**2) * A
    kappa = (2.0 / n) * amp * J
    c = np.cos(inc)
    c2g, s2g = np.cos(2 * gamma), np.sin(2 * gamma)
    return (
        -(1 + c**2) * alpha * c2g + (1 - c**2) * kappa,
        2 * c * alpha * s2g,
        beta * (1 + c**2) * s2g,
        2 * c * beta * c2g,
    )


def polarisation_harmonics(source, n) -> PolarisationHarmonics:
    """Residual coefficients of the harmonics ``n`` (int array, >= 1) of ``source``."""
    src = check_source(source)
    n = np.atleast_1d(np.asarray(n))
    A, B, J = (v[n - 1] for v in bessel_table(src["e"], int(n.max())))
    coeffs = polarisation_coefficients(src["zeta"], src["fk"], src["e"], src["inc"], src["gamma"], n, A, B, J)
    return PolarisationHarmonics(n, *coeffs)


def harmonic_coefficients(source, psr_unit_vectors, n):
    """Residual coefficients P_n, Q_n of every pulsar for the harmonics ``n``.

    Parameters
    ----------
    source : mapping
        See the module docstring.
    psr_unit_vectors : array_like, shape (n_psr, 3)
    n : array_like of int, shape (n_h,)

    Returns
    -------
    P, Q : ndarray, shape (n_psr, n_h)
        Coefficients of sin(n l) and cos(n l) [s].
    """
    src = check_source(source)
    fplus, fcross = antenna_patterns(src["ra"], src["dec"], src["psi"], psr_unit_vectors)
    return polarisation_harmonics(src, n).combine(fplus, fcross)


def harmonic_series(phase, sin_coeffs, cos_coeffs):
    """Trigonometric sums sum_n a_n sin(n l) + b_n cos(n l) over n = 1..nmax.

    Parameters
    ----------
    phase : array_like, shape (n_t,)
        l [rad].
    sin_coeffs, cos_coeffs : array_like, shape (n_series, nmax)
        a_n and b_n for each series.

    Returns
    -------
    ndarray, shape (n_series, n_t)

    Writing n = mB + k (block size B ~ sqrt(nmax)) and w_n = a_n + i b_n, the sum is
    Im sum_m e^(i mB l) [sum_k w_(mB+k) e^(i k l)]: one small matrix product, one complex
    exponential per sample and B + nmax/B products of n_t phase factors (the powers e^(i k l) and
    e^(i mB l) by repeated multiplication, each a relative rounding of a few (B + nmax/B) x 1e-16)
    instead of 2 nmax n_t trigonometric evaluations.
    """
    phase = np.asarray(phase, dtype=float)
    w = np.atleast_2d(sin_coeffs) + 1j * np.atleast_2d(cos_coeffs)
    n_series, nmax = w.shape
    block = max(1, int(np.ceil(np.sqrt(nmax + 1))))
    n_blocks = -(-(nmax + 1) // block)
    padded = np.zeros((n_series, n_blocks * block), dtype=complex)
    padded[:, 1 : nmax + 1] = w  # index = n; n = 0 carries no power
    z = np.exp(1j * phase)
    e_k = _powers(z, block)  # (B, n_t): e^(i k l)
    e_m = _powers(e_k[-1] * z, n_blocks)  # (M, n_t): e^(i mB l)
    inner = padded.reshape(n_series * n_blocks, block) @ e_k  # (n_series * M, n_t)
    return (inner.reshape(n_series, n_blocks, -1) * e_m[None]).sum(axis=1).imag


def _powers(z, count):
    """z^0 .. z^(count - 1) of the complex samples ``z`` (n_t,), shape (count, n_t)."""
    out = np.empty((count, z.size), dtype=complex)
    out[0] = 1.0
    for k in range(1, count):
        np.multiply(out[k - 1], z, out=out[k])
    return out


def residuals(t, source, psr_ra, psr_dec, *, subtract_t0=False, nmax=None):
    """Earth-term timing residuals of an eccentric binary in each pulsar.

    Parameters
    ----------
    t : array_like, shape (n_t,)
        Times since the start of the data t0 [s]; l(t) = l0 + 2 pi fk t.
    source : mapping
        Source parameters (module docstring).
    psr_ra, psr_dec : array_like, shape (n_psr,)
        Pulsar positions [rad].
    subtract_t0 : bool
        Subtract s(t0) (the paper's literal form; default off, docs/equations.md §2b).
    nmax : int, optional
        Highest harmonic; None means ceil(4 n_peak(e)).

    Returns
    -------
    ndarray, shape (n_psr, n_t)
        Residuals [s].
    """
    src = check_source(source)
    t = np.atleast_1d(np.asarray(t, dtype=float))
    require_finite(t=t, psr_ra=psr_ra, psr_dec=psr_dec)
    splus, scross = residual_polarisations(t, src, nmax=nmax, subtract_t0=subtract_t0)
    p = unit_vector(np.atleast_1d(psr_ra), np.atleast_1d(psr_dec))
    fplus, fcross = antenna_patterns(src["ra"], src["dec"], src["psi"], p)
    return np.stack([fplus, fcross], axis=1) @ np.stack([splus, scross])


def strain(t, source, *, nmax=None):
    """The polarisations h+ and hx (docs/equations.md §1) in the (u, v) frame of the orbit.

    Parameters
    ----------
    t : array_like, shape (n_t,)
        Times since t0 [s].
    source : mapping
        Source parameters; only zeta, fk, e, inc, l0, gamma are used.

    Returns
    -------
    hplus, hcross : ndarray, shape (n_t,)
        Dimensionless strain; ``d s_{+,x} / dt = h_{+,x}`` for the residual polarisations.
    """
    src = check_source(source)
    t = np.atleast_1d(np.asarray(t, dtype=float))
    n = harmonic_numbers(src["e"], nmax)
    e = src["e"]
    A, B, J = bessel_terms(n, e)
    omega = 2 * np.pi * src["fk"]
    amp = src["zeta"] * omega ** (2.0 / 3.0)
    x = np.outer(n, src["l0"] + omega * t)
    a = (-n * amp * B)[:, None] * np.cos(x)
    b = (-n * amp * np.sqrt(1 - e**2) * A)[:, None] * np.sin(x)
    cn = (2 * amp * J)[:, None] * np.cos(x)
    c = np.cos(src["inc"])
    c2g, s2g = np.cos(2 * src["gamma"]), np.sin(2 * src["gamma"])
    hplus = (-(1 + c**2) * (a * c2g - b * s2g) + (1 - c**2) * cn).sum(axis=0)
    hcross = (2 * c * (b * c2g + a * s2g)).sum(axis=0)
    return hplus, hcross


def residual_polarisations(t, source, *, nmax=None, subtract_t0=False):
    """The residual polarisations s+ and sx (docs/equations.md §2), each of shape (n_t,) [s].

    The residual of pulsar k is ``F+_k s+(t) + Fx_k sx(t)``; ``subtract_t0`` removes the value
    at t = 0 (the paper's s(t0) offset).
    """
    src = check_source(source)
    t = np.atleast_1d(np.asarray(t, dtype=float))
    ph = polarisation_harmonics(src, harmonic_numbers(src["e"], nmax))
    splus, scross = harmonic_series(
        src["l0"] + 2 * np.pi * src["fk"] * t,
        np.stack([ph.p_plus, ph.p_cross]),
        np.stack([ph.q_plus, ph.q_cross]),
    )
    if subtract_t0:
        x0 = ph.n * src["l0"]
        splus -= ph.p_plus @ np.sin(x0) + ph.q_plus @ np.cos(x0)
        scross -= ph.p_cross @ np.sin(x0) + ph.q_cross @ np.cos(x0)
    return splus, scross
