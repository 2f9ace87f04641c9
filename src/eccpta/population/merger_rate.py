"""MBH-binary merger-rate density of a population model (paper Sect. 4.1).

A model is one combination of the paper's ingredients (:class:`PopulationModel`): a GSMF and its
variant (best / upper / lower), a pair fraction, a merger timescale and an MBH-bulge relation.

Galaxy merger rate (paper eq. Galaxy_and_MBH_Merger_ratio and its footnote)::

    d3n_G / (dz dM* dq*) = phi(M*, z) / (M* ln10) * F(z, M*, q*) / tau(z, M*, q*) * |dt/dz|

for z < z_max (1.3) and M* > 1e10 Msun, computed per galaxy type (early/late; the companion is
taken to be of the primary's type).  Each galaxy of the pair gets an MBH through its bulge fraction
and the MBH-bulge relation; the intrinsic scatter is a convolution (independent for the two MBHs),
evaluated on a regular grid in log10 M_BH.  This gives the density of MBH pairs in
(z, log10 m_A, log10 m_B) (A: MBH of the primary galaxy, B: of the companion).  The binary density
in total mass M = m1 + m2 and mass ratio q = m2/m1 <= 1 is then::

    d3n / (dz dlog10 M dq) = [n_AB(y1, y2) + n_AB(y2, y1)] / (q ln10),
    y1 = log10(M / (1+q)),  y2 = log10(q M / (1+q)),

(the Jacobian of (y1, y2) -> (log10 M, q) is 1/(q ln10); both orderings of A/B contribute because the
scatter can make the companion's MBH the heavier one).  **M is the total mass.**  Units: Mpc^-3
(comoving number of mergers per unit z, per dex of M, per unit q).  No merger delay is applied:
the pair at redshift z merges at z, as in the paper's equation.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from scipy.ndimage import map_coordinates

from ..cosmology import dt_dz_gyr, make_cosmology
from .galaxies import (
    GALAXY_TYPES,
    LN10,
    VARIANTS,
    find_gsmf,
    find_pair_fraction,
    merger_timescale_library,
)
from .mbh_relations import mbh_mass_kernel, mbh_relation_library
from .parameters import PopulationModelsSettings

#: tag of a shifted MBH-bulge normalisation in a model key (:attr:`PopulationModel.key`)
SHIFT_TAG = "mbh_shift_dex="

__all__ = [
    "SHIFT_TAG",
    "Grids",
    "make_grids",
    "PopulationModel",
    "galaxy_merger_rate",
    "galaxy_merger_rate_grid",
    "MergerRateDensity",
    "merger_rate_density",
]


@dataclass(frozen=True)
class Grids:
    """Quadrature grids (cell centres and widths).

    Attributes
    ----------
    z, dz : ndarray (Nz,)
        Redshift cell centres and widths on [0, z_max].
    x, dx : ndarray (Nx,)
        log10 M* [Msun] cell centres and widths on [log10_mstar_min, log10_mstar_max].
    q, dq : ndarray (Nq,)
        Stellar mass ratio cells, log-spaced on [q_min, 1] (geometric centres, linear widths).
    y : ndarray (Ny,)
        Regular nodes in log10 M_BH [Msun]; spacing ``dy``.
    """

    z: np.ndarray
    dz: np.ndarray
    x: np.ndarray
    dx: np.ndarray
    q: np.ndarray
    dq: np.ndarray
    y: np.ndarray
    dy: float
    q_min: float


def make_grids(cfg: PopulationModelsSettings, q_min: float) -> Grids:
    """Build the grids of the library settings for pair counts with minimum ratio ``q_min``."""
    if not (0 < q_min < 1):
        raise ValueError(f"q_min must lie in (0, 1), got {q_min!r}")
    ze = np.linspace(0.0, cfg.z_max, int(cfg.n_z) + 1)
    xe = np.linspace(cfg.log10_mstar_min, cfg.log10_mstar_max, int(cfg.n_log10_mstar) + 1)
    qe = np.geomspace(q_min, 1.0, int(cfg.n_q_star) + 1)
    dy = float(cfg.d_log10_mbh)
    ny = int(round((cfg.log10_mbh_max - cfg.log10_mbh_min) / dy)) + 1
    y = cfg.log10_mbh_min + dy * np.arange(ny)
    return Grids(
        0.5 * (ze[1:] + ze[:-1]),
        np.diff(ze),
        0.5 * (xe[1:] + xe[:-1]),
        np.diff(xe),
        np.sqrt(qe[1:] * qe[:-1]),
        np.diff(qe),
        y,
        dy,
        float(q_min),
    )


@dataclass(frozen=True)
class PopulationModel:
    """One population model: a combination of the paper's ingredients (keys of the libraries).

    Attributes
    ----------
    gsmf : str
        borch2006, drory2009, ilbert2010, muzzin2013 or tomczak2014 (the paper's slots; with
        ``~local_chen2019`` where Chen et al. 2019 fills z < 0.2: :func:`eccpta.population.galaxies.gsmf_library`).
    gsmf_variant : str
        best, upper or lower.
    pair_fraction : str
        bundy2009, deravel2009, lopezsanjuan2012 or xu2012 (with ``~man2012`` where Man et al.
        2012's values fill its substituted ones: :func:`eccpta.population.galaxies.pair_fraction_library`).
    merger_timescale : str
        kitzbichler_white_2008 or lotz2010.
    mbh_relation : str
        kormendy_ho_2013, mcconnell_ma_2013 or graham_scott_2013.
    mbh_shift_dex : float
        Shift of the MBH-bulge relation's normalisation [dex] (every M_BH x 10^shift; 0: the
        relation as published). The mass calibration of the library sets it
        (``population_models.calibration_by: mbh_mass``).
    """

    gsmf: str
    gsmf_variant: str
    pair_fraction: str
    merger_timescale: str
    mbh_relation: str
    mbh_shift_dex: float = 0.0

    def __post_init__(self):
        if not np.isfinite(self.mbh_shift_dex):
            raise ValueError(f"mbh_shift_dex must be finite, got {self.mbh_shift_dex!r}")
        checks = (
            ("gsmf_variant", VARIANTS),
            ("merger_timescale", merger_timescale_library()),
            ("mbh_relation", mbh_relation_library()),
        )
        find_gsmf(self.gsmf)  # validates
        find_pair_fraction(self.pair_fraction)
        for name, allowed in checks:
            if getattr(self, name) not in allowed:
                raise ValueError(f"{name} must be one of {list(allowed)}, got {getattr(self, name)!r}")

    @property
    def key(self) -> str:
        """Unique text key, e.g. ``tomczak2014.upper+xu2012+lotz2010+kormendy_ho_2013``; a shifted
        relation adds ``+mbh_shift_dex=<shift, 6 decimals>``."""
        key = f"{self.gsmf}.{self.gsmf_variant}+{self.pair_fraction}+{self.merger_timescale}+{self.mbh_relation}"
        return key + (f"+{SHIFT_TAG}{self.mbh_shift_dex:.6f}" if self.mbh_shift_dex else "")

    @classmethod
    def from_key(cls, key: str) -> PopulationModel:
        """Inverse of :attr:`key`."""
        parts = key.split("+")
        shift = 0.0
        try:
            if len(parts) == 5 and parts[4].startswith(SHIFT_TAG):
                shift = float(parts.pop()[len(SHIFT_TAG) :])
            g, p, t, r = parts
            gsmf, variant = g.split(".")
        except ValueError:
            raise ValueError(
                f"model key must look like 'gsmf.variant+pair+timescale+relation[+{SHIFT_TAG}<dex>]', got {key!r}"
            ) from None
        return cls(gsmf, variant, p, t, r, shift)

    @property
    def ingredients(self):
        """(GSMF, PairFraction, MergerTimescale, MBHBulgeRelation) objects."""
        rel = mbh_relation_library()[self.mbh_relation]
        return (
            find_gsmf(self.gsmf),
            find_pair_fraction(self.pair_fraction),
            merger_timescale_library()[self.merger_timescale],
            rel.shifted(self.mbh_shift_dex) if self.mbh_shift_dex else rel,
        )

    @property
    def substitutes(self) -> tuple:
        """Every flagged substitute this model relies on, in ingredient order."""
        out = []
        for ing in self.ingredients:
            out.extend(ing.substitutes)
        return tuple(out)


def _as_model(model) -> PopulationModel:
    if isinstance(model, PopulationModel):
        return model
    if isinstance(model, str):
        return PopulationModel.from_key(model)
    if isinstance(model, dict):
        return PopulationModel(
            *(model[k] for k in ("gsmf", "gsmf_variant", "pair_fraction", "merger_timescale", "mbh_relation")),
            float(model.get("mbh_shift_dex", 0.0)),
        )
    raise ValueError(f"model must be a PopulationModel, key string or dict, got {type(model)}")


def galaxy_merger_rate(
    model, z, log10_mstar, q_star, galaxy_type: str = "total", *, per: str = "mstar", config=None
) -> np.ndarray:
    """Galaxy merger rate density of a model (paper eq. Galaxy_and_MBH_Merger_ratio).

    Parameters
    ----------
    model : PopulationModel, str or dict
    z, log10_mstar, q_star : array_like
        Redshift (0 <= z < z_max), log10 primary stellar mass [Msun] and stellar mass ratio,
        broadcast together (shape S).  Zero below log10_mstar_min and outside [q_min, 1].
    galaxy_type : {'early', 'late', 'total'}
    per : {'mstar', 'log10_mstar'}
        'mstar': d3n_G/(dz dM* dq*) [Mpc^-3 Msun^-1] (the paper's form);
        'log10_mstar': d3n_G/(dz dlog10 M* dq*) [Mpc^-3].
    config : PopulationModelsSettings, optional
        The ``population_models`` settings (defaults otherwise).

    Returns
    -------
    numpy.ndarray
        Shape S.
    """
    model = _as_model(model)
    cfg = config or PopulationModelsSettings.parse()
    if per not in ("mstar", "log10_mstar"):
        raise ValueError(f"per must be 'mstar' or 'log10_mstar', got {per!r}")
    gsmf, pair, tau, _ = model.ingredients
    z, lm, q = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (z, log10_mstar, q_star)))
    if np.any(z >= cfg.z_max) or np.any(z < 0):
        raise ValueError(f"z must lie in [0, z_max={cfg.z_max})")
    cosmo = make_cosmology(cfg.cosmology.H0, cfg.cosmology.Om0, cfg.cosmology.Ob0)
    rate = (
        gsmf.phi(lm, z, galaxy_type, model.gsmf_variant, cfg.gsmf_systematic_dex)
        * pair.differential(z, q)
        / tau.tau_gyr(z, lm, q)
        * dt_dz_gyr(z, cosmo)
    )
    rate = np.where(lm >= cfg.log10_mstar_min, rate, 0.0)
    if per == "mstar":
        rate = rate / (10.0**lm * LN10)
    return rate


def galaxy_merger_rate_grid(model, grids: Grids, cfg: PopulationModelsSettings, galaxy_type: str, z=None):
    """d3n_G/(dz dlog10 M* dq*) [Mpc^-3] on (z, grids.x, grids.q), shape (Nz, Nx, Nq).

    ``z`` (1-D) defaults to the cell centres ``grids.z``.
    """
    model = _as_model(model)
    gsmf, pair, tau, _ = model.ingredients
    z = grids.z if z is None else np.asarray(z, dtype=float)
    cosmo = make_cosmology(cfg.cosmology.H0, cfg.cosmology.Om0, cfg.cosmology.Ob0)
    phi = gsmf.phi(grids.x[None, :], z[:, None], galaxy_type, model.gsmf_variant, cfg.gsmf_systematic_dex)  # (Nz, Nx)
    F = pair.differential(z[:, None], grids.q[None, :])  # (Nz, Nq)
    t = tau.tau_gyr(z[:, None, None], grids.x[None, :, None], grids.q[None, None, :])
    return phi[:, :, None] * F[:, None, :] / t * dt_dz_gyr(z, cosmo)[:, None, None]


def _mass_kernels(relation_key, galaxy_type, cfg, q_min, shift_dex=0.0):
    """Kernels of log10 M_BH for primaries gA (Nx, Ny) and companions gB (Nx, Nq, Ny)."""
    g = make_grids(cfg, q_min)
    rel = mbh_relation_library()[relation_key]
    rel = rel.shifted(shift_dex) if shift_dex else rel
    n_fb = int(cfg.n_bulge_fraction_nodes)
    ga = mbh_mass_kernel(rel, g.y, g.x, galaxy_type, n_fb)
    gb = mbh_mass_kernel(rel, g.y, g.x[:, None] + np.log10(g.q)[None, :], galaxy_type, n_fb)
    return ga, gb


_cached_mass_kernels = functools.lru_cache(maxsize=64)(_mass_kernels)


def mass_kernels(
    relation_key: str, galaxy_type: str, cfg: PopulationModelsSettings, q_min: float, shift_dex: float = 0.0
):
    """MBH mass kernels (see :func:`eccpta.population.mbh_relations.mbh_mass_kernel`) of a relation
    whose normalisation is shifted by ``shift_dex`` [dex]; the published relations' (shift 0) are
    cached, a calibrated model's shift is its own and is not.

    Returns
    -------
    ga : ndarray (Nx, Ny)
        Density of log10 m_A for primaries of stellar mass 10^x.
    gb : ndarray (Nx, Nq, Ny)
        Density of log10 m_B for companions of stellar mass q 10^x.
    """
    if galaxy_type not in GALAXY_TYPES:
        raise ValueError(f"galaxy_type must be 'early' or 'late', got {galaxy_type!r}")
    kernels = _cached_mass_kernels if shift_dex == 0 else _mass_kernels
    return kernels(relation_key, galaxy_type, cfg, float(q_min), float(shift_dex))


class MergerRateDensity:
    """MBH-binary merger-rate density d3n/(dz dlog10 M dq) of one model, on arrays.

    Parameters
    ----------
    model : PopulationModel, str or dict
    config : PopulationModelsSettings, optional
        The ``population_models`` settings (defaults otherwise).

    Notes
    -----
    ``M`` is the **total** binary mass m1 + m2 [Msun], ``q = m2/m1`` in (0, 1]; units Mpc^-3.
    """

    def __init__(self, model, config=None):
        self.model = _as_model(model)
        self.config = config or PopulationModelsSettings.parse()
        _, pair, _, self.relation = self.model.ingredients
        self.grids = make_grids(self.config, pair.q_min)

    def pair_density(self, z) -> np.ndarray:
        """Density of MBH pairs n_AB per (dz dlog10 m_A dlog10 m_B) [Mpc^-3] on the y grid.

        Parameters
        ----------
        z : array_like
            1-D redshifts in [0, z_max), shape (Nz,).

        Returns
        -------
        numpy.ndarray
            Shape (Nz, Ny, Ny); axis 1 is the MBH of the primary galaxy, axis 2 of the companion.
        """
        z = np.atleast_1d(np.asarray(z, dtype=float))
        if z.ndim != 1:
            raise ValueError("z must be 1-D")
        if np.any(z < 0) or np.any(z >= self.config.z_max):
            raise ValueError(f"z must lie in [0, z_max={self.config.z_max})")
        g = self.grids
        out = np.zeros((z.size, g.y.size, g.y.size))
        for t in GALAXY_TYPES:
            ga, gb = mass_kernels(self.model.mbh_relation, t, self.config, g.q_min, self.model.mbh_shift_dex)
            rate = galaxy_merger_rate_grid(self.model, g, self.config, t, z)  # (Nz, Nx, Nq)
            h = np.einsum("zxq,xqb->zxb", rate * (g.dx[:, None] * g.dq[None, :]), gb)
            out += np.einsum("xa,zxb->zab", ga, h)
        return out

    def __call__(self, z, log10_m, q) -> np.ndarray:
        """d3n/(dz dlog10 M dq) [Mpc^-3] at broadcast arrays (z, log10 M [Msun], q).

        Parameters
        ----------
        z : array_like
            Redshift in [0, z_max).
        log10_m : array_like
            log10 of the total binary mass [Msun].
        q : array_like
            Mass ratio m2/m1 in (0, 1]; values outside give 0.

        Returns
        -------
        numpy.ndarray
            Broadcast shape of the inputs.
        """
        z, lm, q = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (z, log10_m, q)))
        shape = z.shape
        z, lm, q = z.ravel(), lm.ravel(), q.ravel()
        out = np.zeros(z.shape)
        ok = (q > 0) & (q <= 1)
        qs = np.where(ok, q, 1.0)
        y1 = lm - np.log10(1.0 + qs)
        y2 = y1 + np.log10(qs)
        g = self.grids
        ia, ib = (y1 - g.y[0]) / g.dy, (y2 - g.y[0]) / g.dy
        zu, inv = np.unique(z, return_inverse=True)
        chunk = max(1, int(2e7 // g.y.size**2))
        for start in range(0, zu.size, chunk):
            nab = self.pair_density(zu[start : start + chunk])
            for j in range(nab.shape[0]):
                sel = np.nonzero(inv == start + j)[0]
                if sel.size == 0:
                    continue
                c12 = np.vstack([ia[sel], ib[sel]])
                c21 = np.vstack([ib[sel], ia[sel]])
                val = map_coordinates(nab[j], c12, order=1, mode="constant", cval=0.0) + map_coordinates(
                    nab[j], c21, order=1, mode="constant", cval=0.0
                )
                out[sel] = val / (qs[sel] * LN10)
        return np.where(ok, out, 0.0).reshape(shape)


def merger_rate_density(model, z, log10_m, q, *, config=None) -> np.ndarray:
    """d3n/(dz dlog10 M dq) [Mpc^-3] of a model at (z, log10 total mass [Msun], q).

    Shorthand for ``MergerRateDensity(model, config)(z, log10_m, q)``.
    """
    return MergerRateDensity(model, config)(z, log10_m, q)
