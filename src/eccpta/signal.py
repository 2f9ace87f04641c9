"""Eccentric-binary strain and Earth-term timing residuals as harmonic sums (equations.md 1-2b).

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

from .geometry import antenna_patterns, unit_vector
from .harmonics import bessel_terms, n_max
from .validation import check_source, require_finite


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


def polarisation_harmonics(source, n) -> PolarisationHarmonics:
    """Residual coefficients of the harmonics ``n`` (int array, >= 1) of ``source``."""
    src = check_source(source)
    n = np.atleast_1d(np.asarray(n))
    e = src["e"]
    A, B, J = bessel_terms(n, e)
    amp = src["zeta"] * (2 * np.pi * src["fk"]) ** (-1.0 / 3.0)
    alpha = -amp * B
    beta = amp * np.sqrt(1 - e**2) * A
    kappa = (2.0 / n) * amp * J
    c = np.cos(src["inc"])
    c2g, s2g = np.cos(2 * src["gamma"]), np.sin(2 * src["gamma"])
    return PolarisationHarmonics(
        n=n,
        p_plus=-(1 + c**2) * alpha * c2g + (1 - c**2) * kappa,
        p_cross=2 * c * alpha * s2g,
        q_plus=beta * (1 + c**2) * s2g,
        q_cross=2 * c * beta * c2g,
    )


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


def harmonic_phasors(phase, nmax, block=16):
    """cos(n l) and sin(n l) for n = 1..nmax, each of shape (nmax, n_t).

    Harmonics n = mB + k (k = 1..B) use the angle-addition formula from directly evaluated
    cos/sin(k l) and cos/sin(mB l): about (B + 2 nmax / B) n_t trigonometric evaluations
    instead of 2 nmax n_t. Rounding errors do not accumulate; they are those of evaluating
    cos(n l) directly (about |n l| * 1e-16).
    """
    phase = np.asarray(phase, dtype=float)
    block = min(block, nmax)
    x = np.outer(np.arange(1, block + 1), phase)
    cb, sb = np.cos(x), np.sin(x)
    n_blocks = -(-nmax // block)
    cos_nl = np.empty((n_blocks * block, phase.size))
    sin_nl = np.empty_like(cos_nl)
    cos_nl[:block], sin_nl[:block] = cb, sb
    for m in range(1, n_blocks):
        cm, sm = np.cos(m * block * phase), np.sin(m * block * phase)
        rows = slice(m * block, (m + 1) * block)
        np.subtract(cm * cb, sm * sb, out=cos_nl[rows])
        np.add(sm * cb, cm * sb, out=sin_nl[rows])
    return cos_nl[:nmax], sin_nl[:nmax]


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
        Subtract s(t0) (the paper's literal form; default off, equations.md 2b).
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
    return np.outer(fplus, splus) + np.outer(fcross, scross)


def strain(t, source, *, nmax=None):
    """The polarisations h+ and hx (equations.md Sect. 1) in the (u, v) frame of the orbit.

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
    """The residual polarisations s+ and sx (equations.md Sect. 2), each of shape (n_t,) [s].

    The residual of pulsar k is ``F+_k s+(t) + Fx_k sx(t)``; ``subtract_t0`` removes the value
    at t = 0 (the paper's s(t0) offset).
    """
    src = check_source(source)
    t = np.atleast_1d(np.asarray(t, dtype=float))
    ph = polarisation_harmonics(src, harmonic_numbers(src["e"], nmax))
    cos_nl, sin_nl = harmonic_phasors(src["l0"] + 2 * np.pi * src["fk"] * t, ph.n.size)
    splus = ph.p_plus @ sin_nl + ph.q_plus @ cos_nl
    scross = ph.p_cross @ sin_nl + ph.q_cross @ cos_nl
    if subtract_t0:
        x0 = ph.n * src["l0"]
        splus -= ph.p_plus @ np.sin(x0) + ph.q_plus @ np.cos(x0)
        scross -= ph.p_cross @ np.sin(x0) + ph.q_cross @ np.cos(x0)
    return splus, scross
