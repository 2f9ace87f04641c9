"""Sky geometry and Earth-term antenna patterns (docs/equations.md §3).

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
    """The source direction n and polarisation vectors u, v.

    Parameters
    ----------
    ra, dec : float or array_like, shape (m,)
        Source right ascension and declination [rad].
    psi : float or array_like, shape (m,)
        Polarisation angle [rad].

    Returns
    -------
    n, u, v : ndarray, shape (3,) or (m, 3)
    """
    if np.ndim(ra) == np.ndim(dec) == np.ndim(psi) == 0:  # one source: the same operations on scalars
        theta = np.pi / 2 - float(dec)
        st, ct, sp, cp = (float(f(x)) for f, x in ((np.sin, theta), (np.cos, theta), (np.sin, ra), (np.cos, ra)))
        cs, ss = float(np.cos(psi)), float(np.sin(psi))
        u0, v0 = (ct * cp, ct * sp, -st), (sp, -cp, 0.0)
        u = [cs * a - ss * b for a, b in zip(u0, v0)]
        v = [ss * a + cs * b for a, b in zip(u0, v0)]
        return np.array([st * cp, st * sp, ct]), np.array(u), np.array(v)
    ra, dec, psi = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (ra, dec, psi)))
    theta = np.pi / 2 - dec
    st, ct, sp, cp = np.sin(theta), np.cos(theta), np.sin(ra), np.cos(ra)
    n = np.stack([st * cp, st * sp, ct], axis=-1)
    u0 = np.stack([ct * cp, ct * sp, -st], axis=-1)
    v0 = np.stack([sp, -cp, np.zeros_like(sp)], axis=-1)
    cs, ss = np.cos(psi)[..., None], np.sin(psi)[..., None]
    return n, cs * u0 - ss * v0, ss * u0 + cs * v0


def antenna_patterns(ra, dec, psi, psr_unit_vectors):
    """Earth-term antenna patterns F+ and Fx of each pulsar for one or several sources.

    ``F+ = (1/2) [(u.p)^2 - (v.p)^2] / (1 - n.p)``, ``Fx = (u.p)(v.p) / (1 - n.p)``.
    For a pulsar at the source position (1 - n.p < COINCIDENT_EPS) the Earth-term limit
    depends on the direction of approach; there the full response (Earth plus pulsar term)
    vanishes, and both patterns are set to 0.

    Parameters
    ----------
    ra, dec, psi : float or array_like, shape (m,)
        Source positions and polarisation angles [rad].
    psr_unit_vectors : array_like, shape (n_psr, 3)

    Returns
    -------
    fplus, fcross : ndarray, shape (n_psr,) or (m, n_psr)
    """
    n, u, v = polarisation_basis(ra, dec, psi)
    p = np.asarray(psr_unit_vectors, dtype=float)
    up, vp = u @ p.T, v @ p.T
    denom = 1.0 - n @ p.T
    ok = denom > COINCIDENT_EPS
    safe = np.where(ok, denom, 1.0)
    fplus = np.where(ok, 0.5 * (up**2 - vp**2) / safe, 0.0)
    fcross = np.where(ok, up * vp / safe, 0.0)
    return fplus, fcross
