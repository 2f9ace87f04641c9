"""Binary evolution by stellar hardening and GW emission (docs/equations.md §8; Sesana 2010).

Rest-frame Keplerian frequency f and eccentricity e evolve as

    df/dt = 3 G^(4/3) M^(1/3) H rho / (2 (2 pi)^(2/3) sigma) f^(1/3)
            + 96/5 (G Mc)^(5/3) / c^5 (2 pi)^(8/3) f^(11/3) F(e)
    de/dt = G^(4/3) M^(1/3) rho H K / ((2 pi)^(2/3) sigma) f^(-2/3)
            - 1/15 (G Mc)^(5/3) / c^5 (2 pi f)^(8/3) G(e)

with rho = C rho_i the density of the stars the binary scatters, H(a/a_h, q) and
K(a/a_h, q, e) the Sesana, Haardt & Madau (2006) fits (Tables 1 and 3), and the stellar
environment of Sesana (2010): sigma from M6 = 0.84 (sigma / 70 km/s)^4 (M6 = M / 1e6 Msun, M the
total binary mass), r_i = (3 - gamma) G M / sigma^2 (~1.2 pc M6^(1/2) for gamma = 1.5),
rho_i = sigma^2 / (2 pi G r_i^2), a_h = G m2 / (4 sigma^2). Binaries start at the pairing
separation a0 = r_i (q / (1 + q))^(1 / (3 - gamma)) (Sesana 2010 eq. 5) with e = e0.

Interpolation of the fits (documented choices; the paper gives none): H's parameters linearly
in log10(1/q) between the tabulated 1/q = 1..243 (clipped outside); K's values bilinearly in
(log10(1/q), e) on the tabulated 1/q = 1..27 and e = 0.15..0.9, with K = 0 at e = 0 and K
falling linearly to 0 at e = 1, q clipped to [1/27, 1], and K clipped to [0, 0.4] (holodeck's
bounds).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..constants import MSUN, G
from ..constants import C as C_LIGHT
from ..validation import require_eccentricity, require_finite, require_positive
from .galaxies import load_literature

CUSP_GAMMA = 1.5  #: inner density slope gamma of rho ~ r^-gamma (paper)
SIGMA_NORM = 70e3  #: sigma normalisation of the Sesana (2010) M-sigma relation [m/s]
M6_NORM = 0.84  #: M6 = 0.84 (sigma / 70 km/s)^4 (Sesana 2010 eq. 4)
K_MAX = 0.4  #: upper clip of K (holodeck)


def chirp_mass(m_tot, q):
    """Chirp mass M q^(3/5) / (1 + q)^(6/5) (docs/equations.md §8), same units as ``m_tot``."""
    return np.asarray(m_tot) * np.asarray(q) ** 0.6 / (1 + np.asarray(q)) ** 1.2


def velocity_dispersion(m_tot):
    """Stellar velocity dispersion sigma [m/s] of a host with MBH binary mass ``m_tot`` [Msun]."""
    return SIGMA_NORM * (np.asarray(m_tot) / 1e6 / M6_NORM) ** 0.25


def influence_radius(m_tot):
    """Influence radius r_i = (3 - gamma) G M / sigma^2 [m]; about 1.2 pc M6^(1/2)."""
    return (3 - CUSP_GAMMA) * G * np.asarray(m_tot) * MSUN / velocity_dispersion(m_tot) ** 2


def influence_density(m_tot):
    """Stellar density at the influence radius, rho_i = sigma^2 / (2 pi G r_i^2) [kg/m^3]."""
    return velocity_dispersion(m_tot) ** 2 / (2 * np.pi * G * influence_radius(m_tot) ** 2)


def hardening_radius(m_tot, q):
    """a_h = G m2 / (4 sigma^2) [m], m2 = M q / (1 + q) the secondary mass."""
    m2 = np.asarray(m_tot) * MSUN * np.asarray(q) / (1 + np.asarray(q))
    return G * m2 / (4 * velocity_dispersion(m_tot) ** 2)


def pairing_radius(m_tot, q):
    """Separation a0 = r_i (q / (1 + q))^(1 / (3 - gamma)) where three-body scattering starts [m]."""
    return influence_radius(m_tot) * (np.asarray(q) / (1 + np.asarray(q))) ** (1 / (3 - CUSP_GAMMA))


def kepler_frequency(a, m_tot):
    """Keplerian orbital frequency (1/2 pi) sqrt(G M / a^3) [Hz] for separation ``a`` [m]."""
    return np.sqrt(G * np.asarray(m_tot) * MSUN / np.asarray(a) ** 3) / (2 * np.pi)


def separation(f, m_tot):
    """Separation [m] of a binary with Keplerian frequency ``f`` [Hz] and mass ``m_tot`` [Msun]."""
    return (G * np.asarray(m_tot) * MSUN / (2 * np.pi * np.asarray(f)) ** 2) ** (1 / 3)


@lru_cache(maxsize=1)
def _scattering_tables():
    """SHM06 fit parameters: H rows [1/q, A, a0, gamma] (Table 1); the 1/q nodes of K and
    K rows [e, A, a0, gamma, B] per (q, e) node (Table 3), with K = 0 rows added at e = 0, 1."""
    lit = load_literature()["sesana2006_scattering"]
    h = np.array(lit["H_table1"], dtype=float)
    k = np.array([lit["K_table3"][key] for key in ("q1", "q1_3", "q1_9", "q1_27")], dtype=float)
    edge = np.zeros((k.shape[0], 1, 5))
    edge[..., 2] = 1.0  # a0 = 1, A = B = 0: K = 0 whatever the separation
    low, high = edge.copy(), edge.copy()
    high[..., 0] = 1.0
    return h, np.array([1.0, 3.0, 9.0, 27.0]), np.concatenate([low, k, high], axis=1)


def _h_parameters(q):
    """A, a0, gamma of H for mass ratios q, linear in log10(1/q) between Table 1 rows."""
    h, _, _ = _scattering_tables()
    x = np.log10(1 / np.clip(np.asarray(q, dtype=float), 1 / 243, 1.0))
    nodes = np.log10(h[:, 0])
    return tuple(np.interp(x, nodes, h[:, col]) for col in (1, 2, 3))


def hardening_rate(a_over_ah, q):
    """Dimensionless hardening rate H(a / a_h, q) of circular binaries (SHM06 Table 1 fits)."""
    A, a0, gam = _h_parameters(q)
    return A * (1 + np.asarray(a_over_ah) / a0) ** gam


def _k_q_weights(q):
    """Lower q-node index and weight of K's bilinear interpolation, for mass ratios q."""
    _, inv_q_nodes, _ = _scattering_tables()
    xq = np.log10(1 / np.clip(np.asarray(q, dtype=float), 1 / 27, 1.0))
    q_nodes = np.log10(inv_q_nodes)
    iq = np.clip(np.searchsorted(q_nodes, xq, side="right") - 1, 0, q_nodes.size - 2)
    return iq, (xq - q_nodes[iq]) / (q_nodes[iq + 1] - q_nodes[iq])


def _k_interpolate(iq, wq, a_over_ah, e):
    """K from precomputed q weights (arrays broadcast to one shape), bilinear in (log10 1/q, e)."""
    _, _, k = _scattering_tables()
    e_nodes = k[0, :, 0]
    ie = np.clip(np.searchsorted(e_nodes, e, side="right") - 1, 0, e_nodes.size - 2)
    we = (e - e_nodes[ie]) / (e_nodes[ie + 1] - e_nodes[ie])

    def fit(i, j):
        A, a0, gam, B = np.moveaxis(k[i, j], -1, 0)[1:]
        return A * (1 + a_over_ah / a0) ** gam + B

    value = (1 - wq) * ((1 - we) * fit(iq, ie) + we * fit(iq, ie + 1)) + wq * (
        (1 - we) * fit(iq + 1, ie) + we * fit(iq + 1, ie + 1)
    )
    return np.clip(value, 0.0, K_MAX)


def eccentricity_rate(a_over_ah, q, e):
    """Dimensionless eccentricity growth K(a / a_h, q, e) = de / dln(1/a) (SHM06 Table 3 fits),
    bilinear in (log10(1/q), e) between the fits evaluated at ``a_over_ah``."""
    a, q, e = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (a_over_ah, q, e)))
    iq, wq = _k_q_weights(q)
    return _k_interpolate(iq, wq, a, e)


def peters_rates(gw_norm, f, e):
    """GW-emission df/dt [Hz/s] and de/dt [1/s] (Peters 1964; docs/equations.md §8) at Keplerian
    frequency f [Hz] and eccentricity e, for ``gw_norm`` = (G Mc)^(5/3) / c^5 [s^(5/3)]; in the
    observer frame with Mc -> Mc (1 + z) and f the observed f_k (I27). Broadcast shape."""
    e2 = e**2
    F = (1 + 73 / 24 * e2 + 37 / 96 * e2**2) / (1 - e2) ** 3.5
    Ge = (304 * e + 121 * e * e2) / (1 - e2) ** 2.5
    x = (2 * np.pi * f) ** (8 / 3) * gw_norm
    return 96 / 5 * x * f * F, -x / 15 * Ge


class BinaryRates:
    """Rest-frame df/dt [Hz/s] and de/dt [1/s] of binaries with fixed mass, ratio and environment.

    Parameters
    ----------
    m_tot, q : array_like
        Total mass [Msun] and mass ratio q = m2/m1 <= 1 (broadcast together).
    density_norm : float or array_like
        C, with rho = C rho_i (0 switches stellar hardening off).

    The per-binary constants (sigma, rho, a_h, the H parameters and K's q weights) are computed
    once, so evaluating the rates along a track costs only the (f, e) dependence.
    """

    def __init__(self, m_tot, q, density_norm):
        m_tot, q = np.broadcast_arrays(np.asarray(m_tot, dtype=float), np.asarray(q, dtype=float))
        self.gm = G * m_tot * MSUN
        self.a_h = hardening_radius(m_tot, q)
        rho = np.asarray(density_norm, dtype=float) * influence_density(m_tot)
        self.stellar_norm = (
            G ** (4 / 3) * (m_tot * MSUN) ** (1 / 3) * rho / ((2 * np.pi) ** (2 / 3) * velocity_dispersion(m_tot))
        )
        self.gw_norm = (G * chirp_mass(m_tot, q) * MSUN) ** (5 / 3) / C_LIGHT**5
        self.h_params = _h_parameters(q)
        self.k_weights = _k_q_weights(q)

    def stellar(self, f, e):
        """Stellar-hardening (df/dt, de/dt)."""
        a_over_ah = (self.gm / (2 * np.pi * f) ** 2) ** (1 / 3) / self.a_h
        A, a0, gam = self.h_params
        common = self.stellar_norm * A * (1 + a_over_ah / a0) ** gam
        K = _k_interpolate(*self.k_weights, a_over_ah, e)
        return 1.5 * common * f ** (1 / 3), common * K * f ** (-2 / 3)

    def gw(self, f, e):
        """GW-emission (df/dt, de/dt) (Peters 1964, with F(e) and G(e))."""
        return peters_rates(self.gw_norm, f, e)

    def total(self, f, e):
        """Stellar plus GW (df/dt, de/dt)."""
        fs, es = self.stellar(f, e)
        fg, eg = self.gw(f, e)
        return fs + fg, es + eg


def stellar_rates(f, e, m_tot, q, density_norm):
    """Stellar-hardening df/dt [Hz/s] and de/dt [1/s] at rest-frame frequency f [Hz] and
    eccentricity e, for total mass ``m_tot`` [Msun], ratio ``q`` and C = ``density_norm``."""
    require_eccentricity(e)
    return BinaryRates(m_tot, q, density_norm).stellar(np.asarray(f, dtype=float), np.asarray(e, dtype=float))


def gw_rates(f, e, m_tot, q):
    """GW-emission df/dt [Hz/s] and de/dt [1/s] in the rest frame (Peters 1964)."""
    require_eccentricity(e)
    return BinaryRates(m_tot, q, 0.0).gw(np.asarray(f, dtype=float), np.asarray(e, dtype=float))


def total_rates(f, e, m_tot, q, density_norm):
    """Stellar plus GW df/dt [Hz/s] and de/dt [1/s]."""
    require_eccentricity(e)
    return BinaryRates(m_tot, q, density_norm).total(np.asarray(f, dtype=float), np.asarray(e, dtype=float))


@dataclass(frozen=True)
class Tracks:
    """Evolutionary tracks on a common grid of rest-frame frequencies.

    Attributes
    ----------
    ln_f : ndarray, shape (n_f,)
        ln of the rest-frame Keplerian frequency [ln Hz].
    e : ndarray, shape (n_f,) + grid shape
        Eccentricity (NaN below the binary's starting frequency).
    residence : ndarray, shape (n_f,) + grid shape
        f / (df/dt) [s] (NaN below the starting frequency).
    """

    ln_f: np.ndarray
    e: np.ndarray
    residence: np.ndarray


def evolve(m_tot, q, density_norm, e0, *, f_min=1e-14, f_max=1e-5, step=0.01):
    """Integrate e(f) from the pairing separation with classical RK4 in ln f.

    Parameters
    ----------
    m_tot, q : array_like
        Total mass [Msun] and mass ratio (any broadcastable grid shape).
    density_norm : float
        C (rho = C rho_i); 0 gives pure GW evolution.
    e0 : float
        Eccentricity at the pairing separation, in [0, 1).
    f_min, f_max : float
        Rest-frame frequency range of the common grid [Hz].
    step : float
        Grid spacing in ln f.

    Returns
    -------
    Tracks
    """
    require_positive(m_tot=m_tot, q=q, f_min=f_min, f_max=f_max, step=step)
    require_finite(density_norm=density_norm)
    if density_norm < 0:
        raise ValueError(f"density_norm must be >= 0, got {density_norm!r}")
    require_eccentricity(e0, "e0")
    m_tot, q = np.broadcast_arrays(np.asarray(m_tot, dtype=float), np.asarray(q, dtype=float))
    if np.any(q > 1):
        raise ValueError("q must be <= 1 (q = m2/m1)")
    ln_f = np.arange(np.log(f_min), np.log(f_max) + step / 2, step)
    x_start = np.log(kepler_frequency(pairing_radius(m_tot, q), m_tot))
    rates = BinaryRates(m_tot, q, density_norm)

    def slope(x, e):
        f = np.exp(x)
        dfdt, dedt = rates.total(f, np.clip(e, 0.0, 1 - 1e-12))
        return dedt * f / dfdt

    e = np.full(m_tot.shape, float(e0))
    out_e = np.full((ln_f.size,) + m_tot.shape, np.nan)
    for i, x in enumerate(ln_f):
        if i > 0:
            x0 = np.maximum(ln_f[i - 1], x_start)
            h = np.clip(x - x0, 0.0, None)
            k1 = slope(x0, e)
            k2 = slope(x0 + h / 2, e + h / 2 * k1)
            k3 = slope(x0 + h / 2, e + h / 2 * k2)
            k4 = slope(x0 + h, e + h * k3)
            e = np.clip(e + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4), 0.0, 1 - 1e-12)
        out_e[i] = np.where(x >= x_start, e, np.nan)
    f = np.exp(ln_f).reshape((-1,) + (1,) * m_tot.ndim)
    valid = np.isfinite(out_e)
    dfdt, _ = rates.total(f, np.where(valid, out_e, 0.0))
    residence = np.where(valid, f / dfdt, np.nan)
    return Tracks(ln_f=ln_f, e=out_e, residence=residence)
