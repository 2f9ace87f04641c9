"""How far a binary evolves during the observation: frequency drift D_f and pericentre precession
D_gamma (paper Sect. 6.1-6.2, Figs 9 and 10; docs/equations.md §8).

All quantities are observer-frame and GW-driven only (the paper's choice): with Mc_z = Mc (1 + z),
M_z = M (1 + z) and the observed Keplerian frequency f_k,

    df_k/dt = 96/5 (2 pi)^(8/3) (G Mc_z)^(5/3) f_k^(11/3) F(e) / c^5    (= df_k,r/dt_r / (1+z)^2)
    de/dt   = -1/15 (2 pi f_k)^(8/3) (G Mc_z)^(5/3) G(e) / c^5          (= de/dt_r / (1+z))
    gamma'  = 6 pi f_k (2 pi f_k G M_z)^(2/3) / ((1 - e^2) c^2)
    gamma'' = d(gamma')/dt = gamma' [5/3 (df_k/dt)/f_k + 2 e (de/dt)/(1 - e^2)]
            = (paper's gamma'') F(e) + gamma' 2 e (de/dt)/(1 - e^2),
    paper's gamma'' = 96 (2 pi)^(13/3) M_z^(2/3) Mc_z^(5/3) G^(7/3) f_k^(13/3) / ((1 - e^2) c^7),

the printed gamma'' being the circular part only: it is low by F(e) - e G(e)/(240 (1 - e^2)),
1.61, 7.74 and 789 at e = 0.3, 0.6, 0.9. The drifts over a span T are D_f = (df_k/dt) T^2 (the
change of f_k over T in units of the frequency resolution 1/T) and D_gamma = gamma'' T^2 [rad]
(the paper's gamma'' T / Delta f with Delta f = 1/T).

Arguments broadcast together: ``mc`` rest-frame chirp mass [Msun], ``q`` mass ratio (> 0; the
total mass M = Mc (1 + q)^(6/5) / q^(3/5) is symmetric in q <-> 1/q), ``z`` redshift, ``fk``
observed Keplerian frequency [Hz], ``e`` eccentricity in [0, 1), ``span`` T [s].
"""

from __future__ import annotations

import numpy as np

from ..constants import MSUN, G
from ..constants import C as C_LIGHT
from ..validation import require_eccentricity, require_finite, require_positive
from .evolution import peters_rates

__all__ = [
    "PRECESSION_FORMS",
    "total_mass",
    "observed_gw_rates",
    "frequency_drift",
    "precession_rate",
    "precession_acceleration",
    "precession_drift",
]

#: the forms of gamma'': ``full`` the time derivative of gamma' along the GW-driven orbit,
#: ``paper`` the circular part the paper prints (Sect. 6.2)
PRECESSION_FORMS = ("full", "paper")


def total_mass(mc, q):
    """Total mass M = Mc (1 + q)^(6/5) / q^(3/5), in the units of ``mc``; shape of the broadcast."""
    require_positive(mc=mc, q=q)
    q = np.asarray(q, dtype=float)
    return np.asarray(mc, dtype=float) * (1 + q) ** 1.2 / q**0.6


def _check(mc, z, fk, e):
    require_positive(mc=mc, fk=fk)
    require_finite(z=z)
    if np.any(np.asarray(z, dtype=float) < 0):
        raise ValueError(f"z must be >= 0, got {z!r}")
    require_eccentricity(e)


def observed_gw_rates(mc, z, fk, e):
    """GW-driven observer-frame df_k/dt [Hz/s] and de/dt [1/s] (module docstring), each of the
    broadcast shape of the arguments."""
    _check(mc, z, fk, e)
    gmc_z = G * np.asarray(mc, dtype=float) * MSUN * (1 + np.asarray(z, dtype=float))
    return peters_rates(gmc_z ** (5 / 3) / C_LIGHT**5, np.asarray(fk, dtype=float), np.asarray(e, dtype=float))


def frequency_drift(mc, z, fk, e, span):
    """D_f = (df_k/dt) T^2, the GW-driven change of f_k over the span T in units of 1/T
    (dimensionless, broadcast shape)."""
    require_positive(span=span)
    return observed_gw_rates(mc, z, fk, e)[0] * np.asarray(span, dtype=float) ** 2


def precession_rate(mc, q, z, fk, e):
    """Observer-frame pericentre precession rate gamma' = 6 pi f_k (2 pi f_k G M_z)^(2/3) /
    ((1 - e^2) c^2) [rad/s] (paper Eq. of Sect. 6.2), broadcast shape."""
    _check(mc, z, fk, e)
    gm_z = G * total_mass(mc, q) * MSUN * (1 + np.asarray(z, dtype=float))
    fk, e = np.asarray(fk, dtype=float), np.asarray(e, dtype=float)
    return 6 * np.pi * fk * (2 * np.pi * fk * gm_z) ** (2 / 3) / ((1 - e**2) * C_LIGHT**2)


def precession_acceleration(mc, q, z, fk, e, form="full"):
    """gamma'' [rad/s^2], broadcast shape.

    Parameters
    ----------
    form : {"full", "paper"}
        ``full`` (default): d(gamma')/dt along the GW-driven evolution of f_k and e; ``paper``: the
        paper's printed 96 (2 pi)^(13/3) M_z^(2/3) Mc_z^(5/3) G^(7/3) f_k^(13/3) / ((1 - e^2) c^7),
        equal to ``full`` only at e = 0 (module docstring).
    """
    if form not in PRECESSION_FORMS:
        raise ValueError(f"form must be one of {PRECESSION_FORMS}, got {form!r}")
    if form == "paper":
        _check(mc, z, fk, e)
        zp1, e = 1 + np.asarray(z, dtype=float), np.asarray(e, dtype=float)
        m_z, mc_z = total_mass(mc, q) * MSUN * zp1, np.asarray(mc, dtype=float) * MSUN * zp1
        return (
            96
            * (2 * np.pi) ** (13 / 3)
            * m_z ** (2 / 3)
            * mc_z ** (5 / 3)
            * G ** (7 / 3)
            * np.asarray(fk, dtype=float) ** (13 / 3)
            / ((1 - e**2) * C_LIGHT**7)
        )
    rate = precession_rate(mc, q, z, fk, e)
    dfdt, dedt = observed_gw_rates(mc, z, fk, e)
    e = np.asarray(e, dtype=float)
    return rate * (5 / 3 * dfdt / np.asarray(fk, dtype=float) + 2 * e * dedt / (1 - e**2))


def precession_drift(mc, q, z, fk, e, span, form="full"):
    """D_gamma = gamma'' T^2 [rad] over the span T [s] (``form`` as :func:`precession_acceleration`),
    broadcast shape."""
    require_positive(span=span)
    return precession_acceleration(mc, q, z, fk, e, form) * np.asarray(span, dtype=float) ** 2
