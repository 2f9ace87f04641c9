"""Background cosmology of the population models (flat Lambda-CDM through astropy).

The paper uses Planck 2013 values, H0 = 67.3 km/s/Mpc, Omega_m = 0.315, Omega_b = 0.045
(flat, so Omega_Lambda = 0.685; radiation ignored, Tcmb0 = 0).
"""

from __future__ import annotations

import functools
from typing import TYPE_CHECKING

import numpy as np
from astropy import units as u

if TYPE_CHECKING:
    from astropy.cosmology import FlatLambdaCDM

__all__ = ["make_cosmology", "dt_dz_gyr", "hubble_time_gyr"]


@functools.lru_cache(maxsize=16)
def make_cosmology(H0: float = 67.3, Om0: float = 0.315, Ob0: float = 0.045) -> FlatLambdaCDM:
    """A flat Lambda-CDM cosmology.

    Parameters
    ----------
    H0 : float
        Hubble constant [km s^-1 Mpc^-1], > 0.
    Om0 : float
        Matter density parameter today, in (0, 1].
    Ob0 : float
        Baryon density parameter today, in [0, Om0].

    Returns
    -------
    astropy.cosmology.FlatLambdaCDM
    """
    from astropy.cosmology import FlatLambdaCDM  # imported here: it takes seconds, and most jobs never need it

    if not np.isfinite(H0) or H0 <= 0:
        raise ValueError(f"H0 must be a positive number, got {H0!r}")
    if not (0 < Om0 <= 1):
        raise ValueError(f"Om0 must lie in (0, 1], got {Om0!r}")
    if not (0 <= Ob0 <= Om0):
        raise ValueError(f"Ob0 must lie in [0, Om0], got {Ob0!r}")
    return FlatLambdaCDM(H0=H0, Om0=Om0, Ob0=Ob0)


def hubble_time_gyr(cosmo: FlatLambdaCDM) -> float:
    """1/H0 [Gyr]."""
    return float((1.0 / cosmo.H0).to_value(u.Gyr))


def dt_dz_gyr(z, cosmo: FlatLambdaCDM) -> np.ndarray:
    """|dt/dz| = 1 / [(1+z) H(z)], the cosmic time per unit redshift.

    Parameters
    ----------
    z : array_like
        Redshift, any shape, >= 0.
    cosmo : FlatLambdaCDM

    Returns
    -------
    numpy.ndarray
        |dt/dz| [Gyr], same shape as ``z``.
    """
    z = np.asarray(z, dtype=float)
    if np.any(~np.isfinite(z)) or np.any(z < 0):
        raise ValueError("z must be finite and >= 0")
    return hubble_time_gyr(cosmo) / ((1.0 + z) * cosmo.efunc(z))
