"""Sky geometry and Earth-term antenna patterns (equations.md Sect. 3).

Convention: colatitude theta = pi/2 - DEC, phi = RA. The source direction n (Earth to
source) and the polarisation basis are

    n  = (sin th cos ph, sin th sin ph, cos th)
    u0 = (cos th cos ph, cos th sin ph, -sin th),   v0 = (sin ph, -cos ph, 0)
    u  = cos psi u0 - sin psi v0,                   v  = sin psi u0 + cos psi v0 (= u x n)

and the GW propagates along Omega = -n.
"""

from __future__ import annotations

import numpy as np

#: below this value of 1 - n.p a pulsar counts as lying at the source position
COINCIDENT_EPS = 1e-12


def unit_vector(ra, dec):
    """Unit vector towards (RA, DEC) [rad]; shape ``np.shape(ra) + (3,)``."""
    ra = np.asarray(ra, dtype=float)
    dec = np.asarray(dec, dtype=float)
    cd = np.cos(dec)
    return np.stack([cd * np.cos(ra), cd * np.sin(ra), np.sin(dec)], axis=-1)


def polarisation_basis(ra, dec, psi):
    """The source direction n and polarisation vectors u, v (each of shape (3,)).

    Parameters
    ----------
    ra, dec : float
        Source right ascension and declination [rad].
    psi : float
        Polarisation angle [rad].
    """
    theta = np.pi / 2 - dec
    st, ct, sp, cp = np.sin(theta), np.cos(theta), np.sin(ra), np.cos(ra)
    n = np.array([st * cp, st * sp, ct])
    u0 = np.array([ct * cp, ct * sp, -st])
    v0 = np.array([sp, -cp, 0.0])
    u = np.cos(psi) * u0 - np.sin(psi) * v0
    v = np.sin(psi) * u0 + np.cos(psi) * v0
    return n, u, v


def antenna_patterns(ra, dec, psi, psr_unit_vectors):
    """Earth-term antenna patterns F+ and Fx of each pulsar for one source.

    ``F+ = (1/2) [(u.p)^2 - (v.p)^2] / (1 - n.p)``, ``Fx = (u.p)(v.p) / (1 - n.p)``.
    For a pulsar at the source position (1 - n.p < COINCIDENT_EPS) the Earth-term limit
    depends on the direction of approach; there the full response (Earth plus pulsar term)
    vanishes, and both patterns are set to 0.

    Parameters
    ----------
    ra, dec, psi : float
        Source position and polarisation angle [rad].
    psr_unit_vectors : array_like, shape (n_psr, 3)

    Returns
    -------
    fplus, fcross : ndarray, shape (n_psr,)
    """
    n, u, v = polarisation_basis(ra, dec, psi)
    p = np.asarray(psr_unit_vectors, dtype=float)
    up, vp = p @ u, p @ v
    denom = 1.0 - p @ n
    ok = denom > COINCIDENT_EPS
    safe = np.where(ok, denom, 1.0)
    fplus = np.where(ok, 0.5 * (up**2 - vp**2) / safe, 0.0)
    fcross = np.where(ok, up * vp / safe, 0.0)
    return fplus, fcross
