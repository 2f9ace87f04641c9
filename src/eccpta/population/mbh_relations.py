"""MBH - bulge mass relations with intrinsic scatter (paper eq. ScalingRelation_SMBHs).

``log10 M_BH = alpha + beta log10(M_bulge / 1e11 Msun) + E``, E ~ Normal(0, scatter) [dex], with
M_bulge = f_b M* (``eccpta.population.galaxies.bulge_fraction_nodes``).  The paper uses Kormendy & Ho 2013,
McConnell & Ma 2013 and Graham & Scott 2013; the last is ``not_found`` in the literature table and
is replaced by the flagged substitute: a bent relation built from the Graham 2012 abstract values
(``log M_BH = min(log(0.0036 M_sph), 8.38 + 1.92 log(M_sph / 7e10))``) with 0.3 dex scatter.

Scatter is applied as a convolution on a regular grid in log10 M_BH: :func:`log_mass_kernel` gives
the discretised probability density of log10 M_BH for given bulge masses.
"""

from __future__ import annotations

import dataclasses
import functools
from dataclasses import dataclass

import numpy as np
from scipy.special import ndtr

from .galaxies import _choices, bulge_fraction_nodes, load_literature

__all__ = [
    "MBHBulgeRelation",
    "BentMBHBulgeRelation",
    "mbh_relation_library",
    "log_mass_kernel",
    "mbh_mass_kernel",
]


@dataclass(frozen=True)
class MBHBulgeRelation:
    """Power-law relation log10 M_BH = alpha + beta log10(M_bulge / m_ref) (+ scatter).

    Attributes
    ----------
    key : str
    alpha : float
        Zero point [log10 Msun] at M_bulge = m_ref.
    beta : float
        Logarithmic slope (> 0).
    scatter_dex : float
        Intrinsic scatter [dex] (>= 0).
    m_ref : float
        Pivot bulge mass [Msun].
    status : str
    substitutes : tuple of str
    """

    key: str
    alpha: float
    beta: float
    scatter_dex: float
    m_ref: float = 1e11
    status: str = ""
    substitutes: tuple = ()
    source: str = ""

    def __post_init__(self):
        if not (self.beta > 0):
            raise ValueError(f"beta must be > 0, got {self.beta!r}")
        if not (np.isfinite(self.scatter_dex) and self.scatter_dex >= 0):
            raise ValueError(f"scatter_dex must be >= 0, got {self.scatter_dex!r}")

    @property
    def form(self) -> str:
        """The relation as text."""
        return f"log10 M_BH = {self.alpha:g} + {self.beta:g} log10(M_bulge/{self.m_ref:.3g})"

    def mean_log10_mbh(self, log10_mbulge) -> np.ndarray:
        """Mean log10 M_BH [Msun] for log10 M_bulge [Msun] (any shape)."""
        lb = np.asarray(log10_mbulge, dtype=float)
        return self.alpha + self.beta * (lb - np.log10(self.m_ref))

    def log10_mbh(self, log10_mbulge, epsilon=0.0) -> np.ndarray:
        """log10 M_BH [Msun] for log10 M_bulge [Msun] and scatter draws ``epsilon`` [dex]."""
        return self.mean_log10_mbh(log10_mbulge) + np.asarray(epsilon, dtype=float)

    def with_scatter(self, scatter_dex: float):
        """A copy with a different intrinsic scatter [dex]."""
        return dataclasses.replace(self, scatter_dex=float(scatter_dex))

    def shifted(self, shift_dex: float):
        """A copy whose normalisation is raised by ``shift_dex`` [dex]: every M_BH x 10^shift_dex."""
        if not np.isfinite(shift_dex):
            raise ValueError(f"shift_dex must be finite, got {shift_dex!r}")
        return dataclasses.replace(self, alpha=self.alpha + float(shift_dex))


@dataclass(frozen=True)
class BentMBHBulgeRelation(MBHBulgeRelation):
    """min(linear branch, steep branch): log M_BH = min(log(ratio M_b), zp + slope log(M_b/pivot)).

    ``alpha``/``beta``/``m_ref`` describe the steep branch; ``ratio`` the linear branch M_BH/M_b.
    """

    ratio: float = 0.0

    def __post_init__(self):
        super().__post_init__()
        if not (self.ratio > 0):
            raise ValueError(f"ratio must be > 0, got {self.ratio!r}")

    @property
    def form(self) -> str:
        return (
            f"log10 M_BH = min(log10({self.ratio:g} M_bulge), "
            f"{self.alpha:g} + {self.beta:g} log10(M_bulge/{self.m_ref:.3g}))"
        )

    def shifted(self, shift_dex: float):
        """A copy with both branches raised by ``shift_dex`` [dex]."""
        return dataclasses.replace(super().shifted(shift_dex), ratio=self.ratio * 10.0 ** float(shift_dex))

    def mean_log10_mbh(self, log10_mbulge) -> np.ndarray:
        lb = np.asarray(log10_mbulge, dtype=float)
        steep = self.alpha + self.beta * (lb - np.log10(self.m_ref))
        return np.minimum(np.log10(self.ratio) + lb, steep)


@functools.lru_cache(maxsize=1)
def mbh_relation_library() -> dict:
    """The paper's three MBH-bulge relations (KH13, MM13, GS13 slot), keyed by source."""
    lit = load_literature()["mbh_bulge"]
    ch = _choices()["mbh_relation_slots"]
    kh, mm = lit["kormendy_ho_2013"], lit["mcconnell_ma_2013"]
    gs = ch["graham_scott_2013"]
    return {
        "kormendy_ho_2013": MBHBulgeRelation(
            "kormendy_ho_2013",
            kh["alpha"],
            kh["beta"],
            kh["scatter_dex"],
            1e11,
            kh["status"],
            (),
            "mbh_bulge.kormendy_ho_2013",
        ),
        "mcconnell_ma_2013": MBHBulgeRelation(
            "mcconnell_ma_2013",
            mm["alpha"],
            mm["beta"],
            mm["scatter_dex"],
            1e11,
            mm["status"],
            (),
            "mbh_bulge.mcconnell_ma_2013",
        ),
        "graham_scott_2013": BentMBHBulgeRelation(
            "graham_scott_2013",
            gs["steep_branch"]["zero_point"],
            gs["steep_branch"]["slope"],
            gs["scatter_dex"]["value"],
            gs["steep_branch"]["pivot_msun"],
            gs["status"],
            (
                "relation:graham2012_bent_for_graham_scott_2013",
                f"relation_scatter:{gs['scatter_dex']['value']:g}dex(paper_range_low_end)",
            ),
            "eccpta_model_choices.mbh_relation_slots.graham_scott_2013",
            ratio=gs["linear_branch_ratio"]["value"],
        ),
    }


def log_mass_kernel(y_grid, mu, sigma: float) -> np.ndarray:
    """Probability density of y ~ Normal(mu, sigma) discretised on a regular grid.

    For sigma > 0 the value at node y_a is the Gaussian probability of the cell
    [y_a - dy/2, y_a + dy/2] divided by dy.  For sigma = 0 the unit mass is shared linearly
    between the two nodes bracketing mu (cloud in cell), which keeps the mean exactly.  Mass
    outside the grid is lost (not renormalised).

    Parameters
    ----------
    y_grid : array_like
        Regular, increasing grid of shape (Ny,).
    mu : array_like
        Means, any shape S.
    sigma : float
        Standard deviation (>= 0), same units as y.

    Returns
    -------
    numpy.ndarray
        Density per unit y, shape S + (Ny,); ``sum(...) * dy`` is 1 for kernels inside the grid.
    """
    y = np.asarray(y_grid, dtype=float)
    if y.ndim != 1 or y.size < 2:
        raise ValueError("y_grid must be 1-D with at least 2 nodes")
    dy = y[1] - y[0]
    if not np.allclose(np.diff(y), dy, rtol=1e-9, atol=0) or dy <= 0:
        raise ValueError("y_grid must be regular and increasing")
    if not (np.isfinite(sigma) and sigma >= 0):
        raise ValueError(f"sigma must be >= 0, got {sigma!r}")
    mu = np.asarray(mu, dtype=float)[..., None]
    if sigma > 0:
        return (ndtr((y + 0.5 * dy - mu) / sigma) - ndtr((y - 0.5 * dy - mu) / sigma)) / dy
    t = (mu - y[0]) / dy
    return np.clip(1.0 - np.abs(np.arange(y.size) - t), 0.0, None) / dy


def mbh_mass_kernel(
    relation: MBHBulgeRelation, y_grid, log10_mstar, galaxy_type: str, n_bulge_nodes: int = 8
) -> np.ndarray:
    """Density of log10 M_BH for galaxies of stellar mass M*: bulge fraction x relation x scatter.

    Parameters
    ----------
    relation : MBHBulgeRelation
    y_grid : array_like
        Regular grid of log10 M_BH [Msun], shape (Ny,).
    log10_mstar : array_like
        log10 M* [Msun], shape S.
    galaxy_type : {'early', 'late'}
    n_bulge_nodes : int
        Quadrature nodes for the late-type uniform bulge fraction.

    Returns
    -------
    numpy.ndarray
        Density per unit log10 M_BH, shape S + (Ny,) (mixture over the bulge-fraction nodes).
    """
    lm = np.asarray(log10_mstar, dtype=float)
    fb, w = bulge_fraction_nodes(lm, galaxy_type, n_bulge_nodes)
    mu = relation.mean_log10_mbh(lm[..., None] + np.log10(fb))  # S + (K,)
    ker = log_mass_kernel(y_grid, mu, relation.scatter_dex)  # S + (K, Ny)
    return np.einsum("...ky,k->...y", ker, w)
