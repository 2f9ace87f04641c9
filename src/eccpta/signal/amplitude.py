"""Characteristic strain per harmonic and the threshold amplitude (docs/equations.md §5a, 5d).

    h_c,n^2 = 4 (A^2 + B^2)/2 zeta^2 (2 pi f_k)^(4/3) g(n, e) / (n/2)^2 * n f_k T,
    A = 1 + cos^2 i,  B = -2 cos i

(the paper's Eq. 22 with its misprints corrected). Its orientation average is
``<h_n^2> f_n T`` with ``<h_n^2> = 32/5 zeta^2 (2 pi f_k)^(4/3) g(n, e) (2/n)^2``.
"""

from __future__ import annotations

import numpy as np

from ..constants import MSUN, G
from ..constants import C as C_LIGHT
from ..validation import require_eccentricity, require_finite, require_positive
from .harmonics import g_ne

#: the threshold-amplitude definitions of docs/equations.md §5d, as multiples of zeta f_k^(2/3)
THRESHOLD_DEFINITIONS = {
    "zeta_pi_fk": 2 * np.pi ** (2 / 3),  # 2 zeta (pi f_k)^(2/3)          (default)
    "zeta_pi_f2": 2 * (2 * np.pi) ** (2 / 3),  # 2 zeta (pi f_2)^(2/3), f_2 = 2 f_k
    "h_s": np.sqrt(32 / 5) * (2 * np.pi) ** (2 / 3),  # sqrt(32/5) zeta (2 pi f_k)^(2/3)
}


def amplitude_parameter(mc, z, dl):
    """zeta = (G Mc (1 + z))^(5/3) / (c^4 D_L) [s^(2/3)] (docs/equations.md §1).

    Parameters
    ----------
    mc : array_like
        Rest-frame chirp mass [Msun].
    z : array_like
        Redshift (Mc_z = Mc (1 + z)).
    dl : array_like
        Luminosity distance [m].
    """
    return (G * mc * MSUN * (1 + z)) ** (5 / 3) / (C_LIGHT**4 * dl)


def threshold_amplitude(zeta, fk, definition="zeta_pi_fk"):
    """Amplitude h compared with h_th to pick SNR candidates (dimensionless).

    Parameters
    ----------
    zeta : array_like
        Amplitude parameter [s^(2/3)].
    fk : array_like
        Observed Keplerian frequency [Hz].
    definition : {"zeta_pi_fk", "zeta_pi_f2", "h_s"}
        ``2 zeta (pi fk)^(2/3)`` (default, docs/equations.md §5d option 2), ``2 zeta (2 pi fk)^(2/3)``
        or the sky-averaged ``h_s = sqrt(32/5) zeta (2 pi fk)^(2/3)``.
    """
    if definition not in THRESHOLD_DEFINITIONS:
        raise ValueError(f"threshold definition must be one of {sorted(THRESHOLD_DEFINITIONS)}, got {definition!r}")
    require_positive(zeta=zeta, fk=fk)
    return THRESHOLD_DEFINITIONS[definition] * np.asarray(zeta) * np.asarray(fk) ** (2 / 3)


def orientation_factor(inc):
    """(A^2 + B^2)/2 with A = 1 + cos^2 i, B = -2 cos i; its average over cos i is 8/5."""
    require_finite(inc=inc)
    c2 = np.cos(np.asarray(inc, dtype=float)) ** 2
    return ((1 + c2) ** 2 + 4 * c2) / 2


def mean_square_strain(zeta, fk, e, n):
    """Orientation-averaged mean-square strain of harmonic n, <h_n^2> (dimensionless).

    ``32/5 zeta^2 (2 pi fk)^(4/3) g(n, e) (2/n)^2``; all arguments broadcast together.
    """
    require_positive(zeta=zeta, fk=fk)
    require_eccentricity(e)
    return _mean_square_from_power(zeta, fk, np.asarray(n), g_ne(n, e))


def _mean_square_from_power(zeta, fk, n, g):
    """<h_n^2> of :func:`mean_square_strain` from g = g(n, e)."""
    return 32 / 5 * np.asarray(zeta) ** 2 * (2 * np.pi * np.asarray(fk)) ** (4 / 3) * g * (2.0 / n) ** 2


def hc2_harmonic(zeta, fk, e, inc, n, span):
    """Characteristic strain squared h_c,n^2 of harmonic n (boxed form of docs/equations.md §5a).

    Parameters
    ----------
    zeta, fk, e, inc : array_like
        Source amplitude [s^(2/3)], observed Keplerian frequency [Hz], eccentricity, inclination [rad].
    n : array_like of int
        Harmonic numbers; all arguments broadcast together.
    span : float
        Observing span T [s] (the frequency resolution is 1/T).
    """
    require_eccentricity(e)
    return hc2_from_power(zeta, fk, inc, n, g_ne(n, e), span)


def hc2_from_power(zeta, fk, inc, n, g, span):
    """:func:`hc2_harmonic` from a precomputed relative power ``g`` = g(n, e) (same broadcasting)."""
    require_positive(span=span, zeta=zeta, fk=fk)
    ratio = orientation_factor(inc) / (8 / 5)  # (A^2+B^2)/2 relative to its orientation average
    n = np.asarray(n)
    return ratio * _mean_square_from_power(zeta, fk, n, g) * n * np.asarray(fk) * span
