"""Binary distributions and their Poisson sampling (paper Sect. 4.1, eq. Comoving_Merger).

A *distribution* is one (population model, e0, C): the expected number of binaries per cell of a
grid in (z, log10 M, q, ln f_k) (M the total mass, q = m2/m1, f_k the observed Keplerian
frequency),

    dN/(dz dlog10M dq dln f_k) = d3n/(dz dlog10M dq) * f_r/(df_r/dt_r) * 4 pi c D_L^2/(1+z),

with f_r = f_k (1+z) and the residence time f_r/(df_r/dt_r) and e(f_r) from the stellar-hardening +
GW track of (M, q, C, e0) (:func:`eccpta.population.evolution.evolve`; docs/equations.md §5b, 8).
The cell count is the product of the cell widths in log10 M, q and ln f_k, the density and
residence time at the cell centre, and the integral of 4 pi c D_L^2/(1+z) over the cell's redshift range.  Cells whose
centre frequency lies above the ISCO Keplerian frequency c^3/(6^(3/2) 2 pi G M) are empty.

A *population* is one Poisson realisation: N ~ Poisson(sum of the cell counts), then N cells drawn
with probabilities proportional to the counts (equivalent to independent Poisson numbers per cell,
and O(N log n_cells) instead of O(n_cells)). Within a cell, log10 M, q and ln f_k are uniform and z
follows 4 pi c D_L^2/(1+z) (the volume factor; uniform z would overpopulate the nearest, loudest
redshifts of the first cell). e is interpolated (trilinearly, in log10 M, q and ln f_r) from the
tracks. Angles are isotropic.

The cells fall into two tiers, set by the population's storage cut h_cut
(:func:`eccpta.population.draws.storage_cut`: 6e-17, or 1e-17 for the threshold-study
populations). A cell is *individual* if the largest threshold amplitude any binary in it can have
(nearest redshift edge, heaviest corner, highest frequency) is >= h_cut; the others are *faint*:
every binary in a faint cell has h < h_cut, so none of them can be stored, be an SNR candidate or
be resolved. The workflow draws the binaries of the individual cells one by one (a few hundred to
~2e4 per population at h_cut = 6e-17) and adds the faint cells' *expected* background (expected
count x mean h_c^2 per binary, summed over cells: :attr:`Distribution.faint_backgrounds`); the
faint binaries (1e4 to 2e6 per population) are not drawn. Their Poisson scatter is thereby left
out of the background: it is < 5 % of the per-bin variance of the total background
(docs/populations.md). :func:`eccpta.population.draw_population` still returns every binary (the
faint ones drawn too). Each tier draws from its own child stream of the population's seed
(:func:`population_seed`; spawn keys (0,) individual, (1,) faint), so its individual binaries are
the same whether or not the faint ones are drawn.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..constants import MPC, MSUN, G
from ..constants import C as C_LIGHT
from ..cosmology import make_cosmology
from ..signal.amplitude import (
    THRESHOLD_DEFINITIONS,
    amplitude_parameter,
    threshold_amplitude,
)
from ..signal.background import Background, GTable, binned_backgrounds
from .evolution import Tracks, chirp_mass, evolve
from .merger_rate import MergerRateDensity
from .parameters import DrawSettings
from .store import COLUMNS

#: parts of a population that :meth:`Distribution.sample` can draw
PARTS = ("all", "individual", "faint")

__all__ = [
    "PARTS",
    "CellGrid",
    "cell_grid",
    "model_tracks",
    "model_density",
    "luminosity_distance_mpc",
    "Distribution",
    "population_seed",
    "tier_rng",
    "sample_population",
    "g_table_for",
    "population_backgrounds",
    "band_limits",
]


@dataclass(frozen=True)
class CellGrid:
    """Edges and centres of the (z, log10 M, q, ln f_k) cells of a distribution.

    Attributes
    ----------
    z_edges, lm_edges, q_edges, lnf_edges : ndarray
        Cell edges: redshift, log10 total mass [Msun], mass ratio (log-spaced), ln f_k [ln Hz].
    z, lm, q, lnf : ndarray
        Cell centres (q: geometric centres).
    """

    z_edges: np.ndarray
    lm_edges: np.ndarray
    q_edges: np.ndarray
    lnf_edges: np.ndarray

    @property
    def z(self):
        """Redshift cell centres, shape (n_z,)."""
        return 0.5 * (self.z_edges[1:] + self.z_edges[:-1])

    @property
    def lm(self):
        """log10 M [Msun] cell centres, shape (n_m,)."""
        return 0.5 * (self.lm_edges[1:] + self.lm_edges[:-1])

    @property
    def q(self):
        """Mass-ratio cell centres (geometric), shape (n_q,)."""
        return np.sqrt(self.q_edges[1:] * self.q_edges[:-1])

    @property
    def lnf(self):
        """ln f_k [ln Hz] cell centres, shape (n_f,)."""
        return 0.5 * (self.lnf_edges[1:] + self.lnf_edges[:-1])

    @property
    def shape(self):
        """(n_z, n_m, n_q, n_f)."""
        return (self.z.size, self.lm.size, self.q.size, self.lnf.size)


def cell_grid(study: DrawSettings) -> CellGrid:
    """The cell grid of a study's population settings."""
    p = study.populations
    z_max = study.population_models.z_max
    n_m = int(round((p.log10_m_max - p.log10_m_min) / p.d_log10_m))
    n_f = int(np.ceil(np.log(p.fk_max / p.fk_min) / p.d_ln_f - 1e-9))
    return CellGrid(
        np.linspace(0.0, z_max, int(p.n_z) + 1),
        np.linspace(p.log10_m_min, p.log10_m_min + n_m * p.d_log10_m, n_m + 1),
        np.geomspace(p.q_min, 1.0, int(p.n_q) + 1),
        np.log(p.fk_min) + p.d_ln_f * np.arange(n_f + 1),
    )


def _track_f_range(study, grid):
    """Rest-frame frequency range [Hz] of the tracks: below fk_min, above fk_max (1 + z_max)."""
    z_max = grid.z_edges[-1]
    return float(np.exp(grid.lnf_edges[0]) / 4), float(np.exp(grid.lnf_edges[-1]) * (1 + z_max) * 4)


def model_tracks(C, e0, study: DrawSettings) -> Tracks:
    """Tracks of (C, e0) on the (log10 M, q) cell centres of ``study`` (arrays (n_f, n_m, n_q)).

    The integration starts below every binary's pairing frequency (at 1e-14 Hz or lower); the
    returned grid is cropped to a factor 4 below fk_min and a factor 4 above fk_max (1 + z_max).
    """
    grid = cell_grid(study)
    lo, hi = _track_f_range(study, grid)
    # the track grid must start below the pairing frequency of every binary: start far lower
    full = evolve(
        10.0 ** grid.lm[:, None],
        grid.q[None, :],
        float(C),
        float(e0),
        f_min=min(lo, 1e-14),
        f_max=hi,
        step=study.populations.track_step,
    )
    keep = slice(max(int(np.searchsorted(full.ln_f, np.log(lo))) - 1, 0), None)
    return Tracks(ln_f=full.ln_f[keep], e=full.e[keep], residence=full.residence[keep])


def model_density(model_key: str, study: DrawSettings) -> np.ndarray:
    """d3n/(dz dlog10 M dq) [Mpc^-3] of a model at the cell centres, shape (n_z, n_m, n_q)."""
    grid = cell_grid(study)
    dens = MergerRateDensity(model_key, study.population_models)
    z, lm, q = np.meshgrid(grid.z, grid.lm, grid.q, indexing="ij")
    return dens(z, lm, q)


@functools.lru_cache(maxsize=8)
def _distance_table(H0, Om0, Ob0, z_max):
    """Fine tables of z, D_L [Mpc] for interpolation."""
    cosmo = make_cosmology(H0, Om0, Ob0)
    z = np.linspace(0.0, z_max, 4097)
    return z, cosmo.luminosity_distance(z).to_value("Mpc")


def _volume_factor(study, z):
    """4 pi c D_L^2 / (1 + z) [Mpc^3/s] at redshifts z."""
    c = study.population_models.cosmology
    zt, dl = _distance_table(c.H0, c.Om0, c.Ob0, float(study.population_models.z_max))
    d = np.interp(z, zt, dl)
    return 4 * np.pi * (C_LIGHT / MPC) * d**2 / (1 + z)


def luminosity_distance_mpc(study, z):
    """D_L [Mpc] at redshifts 0 <= z <= z_max (linear on a uniform 4097-node table; relative error
    < 1e-6 for z > 1e-3)."""
    c = study.population_models.cosmology
    zt, dl = _distance_table(c.H0, c.Om0, c.Ob0, float(study.population_models.z_max))
    x = np.clip(np.asarray(z, dtype=float) / zt[-1], 0.0, 1.0) * (zt.size - 1)
    k = np.minimum(x.astype(np.int64), zt.size - 2)
    w = x - k
    return (1 - w) * dl[k] + w * dl[k + 1]


class Distribution:
    """Expected binary counts of one (model, e0, C) on a :class:`CellGrid`.

    Parameters
    ----------
    density : ndarray, shape (n_z, n_m, n_q)
        d3n/(dz dlog10 M dq) [Mpc^-3] at the cell centres (:func:`model_density`).
    tracks : Tracks
        Tracks of (C, e0) on the (log10 M, q) cell centres (:func:`model_tracks`).
    study : DrawSettings
    h_individual : float, optional
        Tier boundary (see the module docstring); default ``populations.storage_h_min``.

    Attributes
    ----------
    counts : ndarray, shape (n_z, n_m, n_q, n_f)
        Expected number of binaries per cell.
    total : float
        Expected number of binaries in the grid.
    total_faint : float
        Expected number of binaries in the faint cells.
    individual : ndarray of bool, shape (n_z, n_m, n_q, n_f)
        The individual cells.
    """

    def __init__(self, density, tracks: Tracks, study: DrawSettings, h_individual=None):
        self.study = study
        self.grid = g = cell_grid(study)
        density = np.asarray(density, dtype=float)
        if density.shape != g.shape[:3]:
            raise ValueError(f"density must have shape {g.shape[:3]}, got {density.shape}")
        if not np.all(np.isfinite(density)) or np.any(density < 0):
            raise ValueError("density must be finite and >= 0")
        if tracks.e.shape[1:] != g.shape[1:3]:
            raise ValueError(f"tracks must be on the (log10 M, q) grid {g.shape[1:3]}, got {tracks.e.shape[1:]}")
        self.tracks = tracks
        # z: integral of the volume factor over each cell, and the CDF within the cell
        n_sub = int(study.populations.n_z_sub)
        t = np.linspace(0.0, 1.0, n_sub + 1)
        zs = g.z_edges[:-1, None] + np.diff(g.z_edges)[:, None] * t[None, :]
        v = _volume_factor(study, zs)
        seg = 0.5 * (v[:, 1:] + v[:, :-1]) * np.diff(zs, axis=1)
        self._z_cdf = np.concatenate([np.zeros((g.z.size, 1)), np.cumsum(seg, axis=1)], axis=1)
        vol = self._z_cdf[:, -1]  # [Mpc^3/s] integrated over dz
        self._z_cdf = self._z_cdf / np.where(vol > 0, vol, 1.0)[:, None]
        self._z_sub = t
        # inverse CDF per cell on 257 uniform nodes in u (linear between the CDF's sub-nodes)
        uu = np.linspace(0.0, 1.0, 257)
        self._z_icdf = np.stack([np.interp(uu, row, t) for row in self._z_cdf])
        r, self._e_tab = _track_tables(tracks, study)
        widths = np.diff(g.lm_edges)[:, None] * np.diff(g.q_edges)[None, :] * np.diff(g.lnf_edges)[0]
        counts = (density * vol[:, None, None] * widths[None])[:, :, :, None] * r
        self.counts = counts
        self.total = float(counts.sum())
        # tiers: individual cells can hold a binary with h >= h_individual
        self.h_individual = float(study.populations.storage_h_min if h_individual is None else h_individual)
        self.individual = self.max_threshold_amplitude() >= self.h_individual
        flat = counts.ravel()
        tiers = self.individual.ravel()
        self._cells = {}
        for part, sel in (("individual", tiers), ("faint", ~tiers)):
            idx = np.flatnonzero(sel & (flat > 0))
            self._cells[part] = (idx, np.cumsum(flat[idx]))
        self.total_faint = float(self._cells["faint"][1][-1]) if self._cells["faint"][0].size else 0.0

    @classmethod
    def build(cls, model_key, e0, C, study, h_individual=None, density_scale=1.0):
        """A distribution computed from scratch (density x ``density_scale``, and tracks)."""
        return cls(
            model_density(model_key, study) * float(density_scale), model_tracks(C, e0, study), study, h_individual
        )

    def sample(self, seed, part="all") -> pd.DataFrame:
        """One Poisson realisation (see the module docstring); columns :data:`COLUMNS`.

        Parameters
        ----------
        seed : numpy.random.SeedSequence or int or sequence of int
            The population's seed (:func:`population_seed`); each tier draws from its own child.
        part : {"all", "individual", "faint"}
            Which cells' binaries: all (individual first, then faint), the individual cells only
            (what the workflow stores and resolves) or the faint cells only.
        """
        if part not in PARTS:
            raise ValueError(f"part must be one of {PARTS}, got {part!r}")
        parts = ("individual", "faint") if part == "all" else (part,)
        pops = [sample_population(self, tier_rng(seed, p), p) for p in parts]
        return pops[0] if len(pops) == 1 else pd.concat(pops, ignore_index=True)

    def max_threshold_amplitude(self) -> np.ndarray:
        """Upper bound of the threshold amplitude over each cell, shape (n_z, n_m, n_q, n_f): at the
        cell's lowest-z (D_L), highest-(1 + z), heaviest (M, q) and highest-f_k corner (inf in
        cells starting at z = 0)."""
        g = self.grid
        mc = chirp_mass(10.0 ** g.lm_edges[1:, None], g.q_edges[None, 1:])  # [Msun]; Mc rises with q <= 1
        dl = luminosity_distance_mpc(self.study, g.z_edges[:-1]) * MPC
        with np.errstate(divide="ignore"):
            zeta = amplitude_parameter(mc[None], g.z_edges[1:, None, None], dl[:, None, None])
        coef = THRESHOLD_DEFINITIONS[self.study.threshold_definition]
        return coef * zeta[..., None] * np.exp(g.lnf_edges[1:]) ** (2 / 3)

    def faint_counts(self, seed) -> dict:
        """Counts of the faint binaries of a population without drawing them: ``n`` ~ Poisson
        (the same number :meth:`sample` draws first from the faint stream), and per array band
        ``n_band_<array>`` ~ Binomial(n, expected fraction in the band)."""
        rng = tier_rng(seed, "faint")
        n = int(rng.poisson(self.total_faint))
        out = {"n": n}
        for name, frac in self._faint_band_fractions.items():
            out[f"n_band_{name}"] = int(rng.binomial(n, frac))
        return out

    @functools.cached_property
    def _faint_band_fractions(self) -> dict:
        """Expected fraction of the faint binaries with cell-centre f_k in each array's band."""
        per_f = np.where(self.individual, 0.0, self.counts).sum(axis=(0, 1, 2))
        f = np.exp(self.grid.lnf)
        out = {}
        for name, a in self.study.arrays.items():
            lo, hi = band_limits(a)
            out[name] = (
                min(float(per_f[(f >= lo) & (f < hi)].sum()) / self.total_faint, 1.0) if self.total_faint else 0.0
            )
        return out

    @functools.cached_property
    def faint_cells(self) -> dict:
        """The faint cells as weighted pseudo-binaries for the expected background.

        Returns
        -------
        dict
            ``fk`` [Hz], ``e``, ``weight`` = sum over cells of (expected count x mean zeta^2
            [s^(4/3)]), one entry per (frequency cell, sub-frequency, eccentricity group): the
            cells of one frequency cell are grouped by e (steps of 0.01 in -ln(1 - e)), each group
            at its weighted mean e, and the frequency cell is split into 4 equal sub-cells in
            ln f_k. mean zeta^2 is the exact average over the cell (uniform log10 M and q, z by
            the volume factor). ``e_cells`` and ``count_cells``: the cell-centre e and expected
            count of every faint cell.
        """
        g = self.grid
        idx = self._cells["faint"][0]
        iz, im, iq, jf = np.unravel_index(idx, g.shape)
        lam = self.counts.ravel()[idx]
        # <zeta^2> = (G Msun)^(10/3)/c^8 <M^(10/3)> <eta(q)^(10/3)> <(1+z)^(10/3)/D_L^2>, Mc = M eta(q)
        k = 10 / 3
        lo, hi = g.lm_edges[:-1], g.lm_edges[1:]
        e_m = (10.0 ** (k * hi) - 10.0 ** (k * lo)) / (k * np.log(10) * (hi - lo))
        x, wq = np.polynomial.legendre.leggauss(8)
        qs = g.q_edges[:-1, None] + 0.5 * (x[None] + 1) * np.diff(g.q_edges)[:, None]
        e_q = (0.5 * wq[None] * chirp_mass(1.0, qs) ** k).sum(axis=1)
        zs = g.z_edges[:-1, None] + np.diff(g.z_edges)[:, None] * (self._z_sub[None, 1:] + self._z_sub[None, :-1]) / 2
        with np.errstate(divide="ignore", invalid="ignore"):
            e_z = (
                np.diff(self._z_cdf, axis=1) * (1 + zs) ** k / (luminosity_distance_mpc(self.study, zs) * MPC) ** 2
            ).sum(axis=1)
        weight = lam * (G * MSUN) ** k / C_LIGHT**8 * e_m[im] * e_q[iq] * e_z[iz]
        # eccentricity at the cell centre (trilinear on the track nodes, as the sampler)
        tr = self.tracks
        xf = (g.lnf[jf] + np.log1p(g.z[iz]) - tr.ln_f[0]) / (tr.ln_f[1] - tr.ln_f[0])
        e = np.clip(_trilinear(self._e_tab, im.astype(float), iq.astype(float), xf), 0.0, 1 - 1e-9)
        n_u = int(np.ceil(-np.log(1e-9) / 0.01)) + 1
        key = jf * n_u + np.round(-np.log1p(-e) / 0.01).astype(np.int64)
        uniq, inv = np.unique(key, return_inverse=True)
        w_sum = np.bincount(inv, weights=weight)
        e_mean = np.bincount(inv, weights=weight * e) / w_sum
        jf_g = uniq // n_u
        n_sub = 4
        sub = (np.arange(n_sub) + 0.5) / n_sub
        lnf = g.lnf_edges[jf_g][:, None] + sub[None] * (g.lnf_edges[1] - g.lnf_edges[0])
        rep = np.repeat
        return {
            "fk": np.exp(lnf).ravel(),
            "e": rep(e_mean, n_sub),
            "weight": rep(w_sum / n_sub, n_sub),
            "e_cells": e,
            "count_cells": lam,
        }

    @functools.cached_property
    def faint_backgrounds(self) -> dict:
        """Expected binned backgrounds of the faint cells, ``{background: Background}`` (the bins of
        ``study.arrays``; orientation-averaged, (A^2 + B^2)/2 = 8/5)."""
        fc = self.faint_cells
        return _backgrounds(np.sqrt(fc["weight"]), fc["fk"], fc["e"], None, self.study, orientation=8 / 5)

    def faint_e_hist(self, edges) -> np.ndarray:
        """Expected histogram (float) of the eccentricities of the faint binaries on ``edges``."""
        fc = self.faint_cells
        return np.histogram(fc["e_cells"], bins=edges, weights=fc["count_cells"])[0]

    def faint_mean_e(self) -> float:
        """Expected mean eccentricity of the faint binaries (NaN without any)."""
        fc = self.faint_cells
        tot = fc["count_cells"].sum()
        return float((fc["e_cells"] * fc["count_cells"]).sum() / tot) if tot > 0 else float("nan")

    def expected_in(self, fk_lo=0.0, fk_hi=np.inf):
        """Expected number of binaries with cell-centre f_k in [fk_lo, fk_hi) [Hz]."""
        f = np.exp(self.grid.lnf)
        sel = (f >= fk_lo) & (f < fk_hi)
        return float(self.counts[..., sel].sum())

    def expected_above(self, h_min):
        """Expected number of binaries whose cell-centre threshold amplitude is >= h_min."""
        g = self.grid
        mc = chirp_mass(10.0 ** g.lm[:, None], g.q[None, :])  # (n_m, n_q) [Msun]
        dl = luminosity_distance_mpc(self.study, g.z) * MPC
        zeta = amplitude_parameter(mc[None], g.z[:, None, None], dl[:, None, None])
        h = threshold_amplitude(zeta[..., None], np.exp(g.lnf)[None, None, None, :], self.study.threshold_definition)
        return float(self.counts[h >= h_min].sum())


#: (id(tracks), study) -> (tracks, tables) of the last _TRACK_MEMO_SIZE tracks, oldest first
_TRACK_MEMO = {}
#: the tracks whose tables are kept (~18 MB each): every (C, e0) of a robustness model task
_TRACK_MEMO_SIZE = 12


def _track_tables(tracks: Tracks, study: DrawSettings):
    """What a :class:`Distribution` needs of its tracks, the same for every model of one (C, e0):
    the residence time of each cell, shape (n_z, n_m, n_q, n_f) [s], and the eccentricity table
    on (m, q, track ln f) for trilinear interpolation (both read-only). Memoised for the last
    :data:`_TRACK_MEMO_SIZE` tracks: the models of a draws job share one, and a robustness model
    task goes through every (C, e0) of its study for each model."""
    key = (id(tracks), study)
    if key in _TRACK_MEMO and _TRACK_MEMO[key][0] is tracks:
        _TRACK_MEMO[key] = _TRACK_MEMO.pop(key)  # the most recent last
        return _TRACK_MEMO[key][1]
    g = cell_grid(study)
    # residence time at f_r = f_k (1 + z) (cell centres), log-linear in ln f_r on the track grid
    ln_fr = g.lnf[None, :] + np.log1p(g.z)[:, None]  # (n_z, n_f)
    x = (ln_fr - tracks.ln_f[0]) / (tracks.ln_f[1] - tracks.ln_f[0])
    i0 = np.clip(np.floor(x).astype(np.int64), 0, tracks.ln_f.size - 2)
    w = x - i0
    with np.errstate(invalid="ignore", divide="ignore"):
        lres = np.log(tracks.residence)  # (n_tf, n_m, n_q), NaN below the start
    r = np.exp((1 - w)[..., None, None] * lres[i0] + w[..., None, None] * lres[i0 + 1])  # (n_z, n_f, n_m, n_q)
    r = np.where(np.isfinite(r), r, 0.0)
    m = 10.0**g.lm
    f_isco = C_LIGHT**3 / (6**1.5 * 2 * np.pi * G * m * MSUN)
    r = np.where(np.exp(ln_fr)[:, :, None, None] < f_isco[None, None, :, None], r, 0.0)
    r = np.moveaxis(r, 1, 3)
    # eccentricity table on (m, q, track ln f) for trilinear interpolation; NaN (before the
    # start) -> e0, where no binary is drawn anyway
    e_tab = np.moveaxis(tracks.e, 0, -1)
    ok = np.isfinite(e_tab)
    first = np.take_along_axis(e_tab, np.argmax(ok, axis=-1)[..., None], axis=-1)
    e_tab = np.where(ok, e_tab, np.where(np.isfinite(first), first, 0.0))
    for table in (r, e_tab):
        table.flags.writeable = False
    _TRACK_MEMO.pop(key, None)
    _TRACK_MEMO[key] = (tracks, (r, e_tab))
    while len(_TRACK_MEMO) > _TRACK_MEMO_SIZE:
        del _TRACK_MEMO[next(iter(_TRACK_MEMO))]
    return r, e_tab


def population_seed(study, model, e0, C, draw) -> np.random.SeedSequence:
    """SeedSequence([seed, model, e0_index, C_index, draw]) of a population."""
    p = study.populations
    e0s = [float(v) for v in p.e0_values]
    cs = [float(v) for v in p.C_values]
    if float(e0) not in e0s:
        raise ValueError(f"e0 must be one of populations.e0_values {e0s}, got {e0!r}")
    if float(C) not in cs:
        raise ValueError(f"C must be one of populations.C_values {cs}, got {C!r}")
    if int(model) != model or model < 0:
        raise ValueError(f"model must be a model id >= 0, got {model!r}")
    if int(draw) != draw or draw < 0:
        raise ValueError(f"draw must be an integer >= 0, got {draw!r}")
    return np.random.SeedSequence([int(study.seed), int(model), e0s.index(float(e0)), cs.index(float(C)), int(draw)])


def _trilinear(table, x0, x1, x2):
    """Trilinear interpolation of a 3-D ``table`` at fractional indices (clamped to the edges)."""
    idx, wts = [], []
    for x, n in zip((x0, x1, x2), table.shape):
        x = np.clip(x, 0.0, n - 1)
        i = np.minimum(x.astype(np.int64), max(n - 2, 0))
        idx.append((i, np.minimum(i + 1, n - 1)))
        wts.append((1 - (x - i), x - i))
    s1, s2 = table.shape[1] * table.shape[2], table.shape[2]
    flat = table.ravel()
    out = 0.0
    for a in (0, 1):
        for b in (0, 1):
            base = idx[0][a] * s1 + idx[1][b] * s2
            wab = wts[0][a] * wts[1][b]
            out = out + wab * (wts[2][0] * flat[base + idx[2][0]] + wts[2][1] * flat[base + idx[2][1]])
    return out


def tier_rng(seed, part) -> np.random.Generator:
    """Generator of one tier (``"individual"`` or ``"faint"``) of a population seed: the child
    SeedSequence(seed.entropy, spawn_key=(0,) or (1,))."""
    ss = seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(seed)
    key = {"individual": 0, "faint": 1}[part]
    return np.random.default_rng(np.random.SeedSequence(ss.entropy, spawn_key=tuple(ss.spawn_key) + (key,)))


def sample_population(dist: Distribution, rng, part="individual") -> pd.DataFrame:
    """One Poisson realisation of the cells of one tier of a distribution.

    Parameters
    ----------
    dist : Distribution
    rng : numpy.random.Generator
    part : {"individual", "faint"}
        The tier whose cells are drawn (see the module docstring).

    Returns
    -------
    pandas.DataFrame
        One row per binary, columns :data:`COLUMNS`: ``mc`` rest-frame chirp mass [Msun], ``q``
        mass ratio m2/m1, ``z``,
        ``fk`` observed Keplerian frequency [Hz], ``e``, ``zeta`` [s^(2/3)], ``inc``, ``psi``,
        ``l0``, ``gamma``, ``ra``, ``dec`` [rad] and ``h`` (threshold amplitude).
    """
    g = dist.grid
    cells, cdf = dist._cells[part]
    total = float(cdf[-1]) if cdf.size else 0.0
    n = int(rng.poisson(total))
    # sorted uniforms: the same cells as unsorted ones (exchangeable), but a cache-friendly search
    pick = np.minimum(np.searchsorted(cdf, np.sort(rng.random(n)) * total, side="right"), max(cdf.size - 1, 0))
    iz, im, iq, jf = np.unravel_index(cells[pick], g.shape)
    u = rng.random((4, n))
    lm = g.lm_edges[im] + u[0] * np.diff(g.lm_edges)[im]
    q = g.q_edges[iq] + u[1] * np.diff(g.q_edges)[iq]
    lnf = g.lnf_edges[jf] + u[2] * np.diff(g.lnf_edges)[jf]
    # z within the cell: inverse CDF of the volume factor, tabulated per cell on a uniform grid in u
    x = u[3] * (dist._z_icdf.shape[1] - 1)
    k = np.minimum(x.astype(np.int64), dist._z_icdf.shape[1] - 2)
    w = x - k
    flat = iz * dist._z_icdf.shape[1] + k
    icdf = dist._z_icdf.ravel()
    t = (1 - w) * icdf[flat] + w * icdf[flat + 1]
    z = g.z_edges[iz] + t * np.diff(g.z_edges)[iz]
    ang = rng.random((6, n))
    fk = np.exp(lnf)
    # eccentricity: trilinear in (log10 M, q, ln f_r) on the track nodes (clamped at the edges)
    tr = dist.tracks
    xm = (lm - g.lm[0]) / (g.lm[1] - g.lm[0]) if g.lm.size > 1 else np.zeros(n)
    xq = np.log(q / g.q[0]) / np.log(g.q[1] / g.q[0]) if g.q.size > 1 else np.zeros(n)
    xf = (lnf + np.log1p(z) - tr.ln_f[0]) / (tr.ln_f[1] - tr.ln_f[0])
    e = np.clip(_trilinear(dist._e_tab, xm, xq, xf), 0.0, 1 - 1e-9)
    mc = chirp_mass(10.0**lm, q)
    dl = luminosity_distance_mpc(dist.study, z) * MPC
    zeta = amplitude_parameter(mc, z, dl)
    h = threshold_amplitude(zeta, fk, dist.study.threshold_definition) if n else np.zeros(0)
    return pd.DataFrame(
        {
            "mc": mc,
            "q": q,
            "z": z,
            "fk": fk,
            "e": e,
            "zeta": zeta,
            "inc": np.arccos(1 - 2 * ang[0]),
            "psi": np.pi * ang[1],
            "l0": 2 * np.pi * ang[2],
            "gamma": 2 * np.pi * ang[3],
            "ra": 2 * np.pi * ang[4],
            "dec": np.arcsin(2 * ang[5] - 1),
        }
    ).assign(h=h)[list(COLUMNS)]


@functools.lru_cache(maxsize=4)
def _g_table(e_max, du, nmax_factor):
    return GTable(e_max=e_max, du=du, nmax_factor=nmax_factor)


def g_table_for(study):
    """The (cached) g(n, e) table of a study config."""
    p = study.populations
    return _g_table(float(p.g_table_e_max), float(p.g_table_du), float(study.nmax_factor))


def _backgrounds(zeta, fk, e, inc, study, orientation=None) -> dict:
    """Binned backgrounds ``{array: Background}`` of binaries for the spans of ``study.arrays``."""
    arrays = study.arrays
    out = {}
    for cad in sorted({a.cadence for a in arrays.values()}):
        names = [k for k, a in arrays.items() if a.cadence == cad]
        bgs = binned_backgrounds(
            zeta,
            fk,
            e,
            inc,
            [arrays[k].span for k in names],
            cad,
            g_table=g_table_for(study),
            nmax_factor=study.nmax_factor,
            orientation=orientation,
        )
        out.update(zip(names, bgs))
    return out


def population_backgrounds(pop: pd.DataFrame, study: DrawSettings, faint=None) -> dict:
    """Binned backgrounds of the binaries of a population for the spans and cadences of ``study.arrays``
    (the MPTA's, the SKA's and any further ones of the study's own arrays).

    Parameters
    ----------
    pop : DataFrame
        Binaries (columns zeta, fk, e, inc).
    study : DrawSettings
    faint : dict, optional
        Backgrounds to add, e.g. :attr:`Distribution.faint_backgrounds` when ``pop`` holds only the
        individual cells' binaries (the workflow's populations).

    Returns
    -------
    dict
        ``{"mpta": Background, "ska": Background, ...}`` (one entry per background of ``study.arrays``).
    """
    cols = [pop[c].to_numpy() for c in ("zeta", "fk", "e", "inc")]
    out = _backgrounds(*cols, study)
    if faint is not None:
        out = {k: Background(b.span, b.cadence, b.hc2 + faint[k].hc2, b.sh_vp + faint[k].sh_vp) for k, b in out.items()}
    return out


def band_limits(array):
    """[1/T, 1/(2 dt)) [Hz] of an :class:`ArrayTiming` (span, cadence [s])."""
    return 1.0 / array.span, 1.0 / (2 * array.cadence)
