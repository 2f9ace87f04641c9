"""Binary distributions and Monte-Carlo populations (paper Sect. 4.1, eq. Comoving_Merger; issue 5).

A *distribution* is one (population model, e0, C): the expected number of binaries per cell of a
grid in (z, log10 M, q, ln f_k) (M the total mass, q = m2/m1, f_k the observed Keplerian
frequency),

    dN/(dz dlog10M dq dln f_k) = d3n/(dz dlog10M dq) * f_r/(df_r/dt_r) * 4 pi c D_L^2/(1+z),

with f_r = f_k (1+z) and the residence time f_r/(df_r/dt_r) and e(f_r) from the stellar-hardening +
GW track of (M, q, C, e0) (:func:`eccpta.evolution.evolve`; equations.md 5b, 8). The cell count is
the product of the cell widths in log10 M, q and ln f_k, the density and residence time at the
cell centre, and the integral of 4 pi c D_L^2/(1+z) over the cell's redshift range.  Cells whose
centre frequency lies above the ISCO Keplerian frequency c^3/(6^(3/2) 2 pi G M) are empty.

A *population* is one Poisson realisation: N ~ Poisson(sum of the cell counts), then N cells drawn
with probabilities proportional to the counts (equivalent to independent Poisson numbers per cell,
and O(N log n_cells) instead of O(n_cells)). Within a cell, log10 M, q and ln f_k are uniform and z
follows 4 pi c D_L^2/(1+z) (the volume factor; uniform z would overpopulate the nearest, loudest
redshifts of the first cell). e is interpolated (trilinearly, in log10 M, q and ln f_r) from the
tracks. Angles are isotropic.

The cells fall into two tiers, set by the population's storage cut h_cut (:func:`storage_cut`:
6e-17, or 1e-17 for the threshold-study populations). A cell is *individual* if the largest
threshold amplitude any binary in it can have (nearest redshift edge, heaviest corner, highest
frequency) is >= h_cut; the others are *faint*: every binary in a faint cell has h < h_cut, so none
of them can be stored, be an SNR candidate or be resolved. The workflow draws the binaries of the
individual cells one by one (a few hundred to ~2e4 per population at h_cut = 6e-17) and adds the
faint cells' *expected* background (expected count x mean h_c^2 per binary, summed over cells:
:attr:`Distribution.faint_backgrounds`); the faint binaries (1e4 to 2e6 per population) are not drawn.
Their Poisson scatter is thereby left out of the background: it is < 5 % of the per-bin variance of
the total background (docs/populations.md). :func:`draw_population` still returns every binary (the
faint ones drawn too). Random numbers come from ``SeedSequence([seed, model, e0_index, C_index,
draw])``, one child stream per tier (spawn keys (0,) individual, (1,) faint), so a population depends
only on its own identifiers, never on how populations are grouped into jobs, and its individual
binaries are the same whether or not the faint ones are drawn.
"""

from __future__ import annotations

import functools
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from .constants import C as C_LIGHT
from .constants import DAY, G, MPC, MSUN, YR
from .cosmology import make_cosmology
from .evolution import Tracks, chirp_mass, evolve
from .strain import THRESHOLD_DEFINITIONS, threshold_amplitude
from .validation import merge_defaults

#: parts of a population that :meth:`Distribution.sample` can draw
PARTS = ("all", "individual", "faint")

__all__ = [
    "DEFAULTS",
    "SEED",
    "SIGNAL_DEFAULTS",
    "resolve_config",
    "study_config",
    "label",
    "CellGrid",
    "cell_grid",
    "model_tracks",
    "model_density",
    "Distribution",
    "population_seed",
    "sample_population",
    "draw_population",
    "population_distribution",
    "tier_rng",
    "population_backgrounds",
    "a_yr_from_background",
    "COLUMNS",
]

#: Defaults of the ``populations`` config section (mirrors workflow/schemas/populations.schema.yaml;
#: a test checks they agree).
DEFAULTS = {
    "e0_values": [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9],
    "C_values": [0.1, 1.0, 10.0],
    "n_draws": 10,
    "models": None,
    "n_model_chunks": 9,
    "models_csv": "results/population/models.csv",
    "n_z": 26,
    "n_z_sub": 16,
    "log10_m_min": 9.0,
    "log10_m_max": 11.5,
    "d_log10_m": 0.1,
    "q_min": 0.01,
    "n_q": 16,
    "fk_min": 1e-10,
    "fk_max": 5e-7,
    "d_ln_f": 0.05,
    "track_step": 0.01,
    "storage_h_min": 6e-17,
    "deep_h_min": 1e-17,
    "deep_draws": [0],
    "deep_e0_values": [0.0, 0.5, 0.9],
    "deep_C_values": [1.0],
    "n_e_hist": 50,
    "g_table_e_max": 0.97,
    "g_table_du": 0.005,
    "a_yr_f_max": 3e-8,
}
#: base seed of config/config.yaml
SEED = 20240917
#: the signal-section keys used here (defaults of workflow/schemas/signal.schema.yaml)
SIGNAL_DEFAULTS = {"nmax_factor": 4, "threshold_definition": "zeta_pi_fk"}
#: columns of a population table
COLUMNS = ("mc", "z", "fk", "e", "zeta", "inc", "psi", "l0", "gamma", "ra", "dec", "h")
#: measured GWB amplitudes at 1/yr compared with (NANOGrav 15 yr; EPTA DR2new)
A_YR_MEASURED = {"NANOGrav15": 2.4e-15, "EPTA_DR2new": 2.5e-15}


def resolve_config(config=None) -> dict:
    """The ``populations`` section with defaults filled in and values checked.

    Parameters
    ----------
    config : dict or None
        The section itself or a full config containing ``populations``.

    Returns
    -------
    dict
        A new dict; raises ValueError naming the first bad key.
    """
    cfg = merge_defaults(config.get("populations", config) if config else None, DEFAULTS, "populations")
    for key in ("e0_values", "C_values"):
        vals = cfg[key]
        if not isinstance(vals, (list, tuple)) or len(vals) == 0 or len(set(vals)) != len(vals):
            raise ValueError(f"populations.{key} must be a non-empty list of distinct numbers")
    if any(not (0 <= v < 1) for v in cfg["e0_values"]):
        raise ValueError("populations.e0_values must lie in [0, 1)")
    if any(not (v > 0 and np.isfinite(v)) for v in cfg["C_values"]):
        raise ValueError("populations.C_values must be > 0")
    for key in ("n_draws", "n_model_chunks", "n_z", "n_z_sub", "n_q", "n_e_hist"):
        if int(cfg[key]) != cfg[key] or cfg[key] < 1:
            raise ValueError(f"populations.{key} must be a positive integer, got {cfg[key]!r}")
    for key in ("deep_draws", "deep_e0_values", "deep_C_values"):
        if not isinstance(cfg[key], (list, tuple)):
            raise ValueError(f"populations.{key} must be a list")
    for key in ("d_log10_m", "q_min", "fk_min", "fk_max", "d_ln_f", "track_step", "storage_h_min", "deep_h_min",
                "g_table_du", "a_yr_f_max"):
        if not (np.isfinite(cfg[key]) and cfg[key] > 0):
            raise ValueError(f"populations.{key} must be > 0, got {cfg[key]!r}")
    if not cfg["log10_m_min"] < cfg["log10_m_max"]:
        raise ValueError("populations.log10_m_min must be < log10_m_max")
    if not cfg["fk_min"] < cfg["fk_max"]:
        raise ValueError("populations.fk_min must be < fk_max")
    if not cfg["q_min"] < 1:
        raise ValueError("populations.q_min must be < 1")
    if not 0 < cfg["g_table_e_max"] < 1:
        raise ValueError("populations.g_table_e_max must lie in (0, 1)")
    if cfg["models"] is not None:
        m = cfg["models"]
        if not isinstance(m, (list, tuple)) or not m or any(int(i) != i or i < 0 for i in m):
            raise ValueError("populations.models must be null or a non-empty list of model ids >= 0")
    return cfg


def study_config(config=None) -> dict:
    """Everything a population needs from a full config, defaults filled in.

    Returns
    -------
    dict
        Keys ``seed``, ``populations`` (resolved), ``population_models`` (resolved by
        :func:`eccpta.population.resolve_config`), ``signal`` (nmax_factor, threshold_definition)
        and ``arrays`` (span [s] and cadence [s] of ``mpta`` and ``ska``).
    """
    from .population import resolve_config as resolve_models
    from .pta import MPTA_DEFAULTS, SKA_DEFAULTS

    config = config or {}
    signal = dict(SIGNAL_DEFAULTS)
    signal.update({k: v for k, v in config.get("signal", {}).items() if k in SIGNAL_DEFAULTS})
    if signal["threshold_definition"] not in THRESHOLD_DEFINITIONS:
        raise ValueError(f"signal.threshold_definition must be one of {sorted(THRESHOLD_DEFINITIONS)}")
    if not signal["nmax_factor"] > 0:
        raise ValueError("signal.nmax_factor must be > 0")
    arrays = {}
    for name, defaults in (("mpta", MPTA_DEFAULTS), ("ska", SKA_DEFAULTS)):
        sec = dict(defaults)
        sec.update(config.get("arrays", {}).get(name, {}))
        arrays[name] = {"span": float(sec["span_yr"]) * YR, "cadence": float(sec["cadence_days"]) * DAY}
    seed = int(config.get("seed", SEED))
    if seed < 0:
        raise ValueError("seed must be >= 0")
    return {
        "seed": seed,
        "populations": resolve_config(config.get("populations")),
        "population_models": resolve_models(config.get("population_models")),
        "signal": signal,
        "arrays": arrays,
    }


def label(value) -> str:
    """Path label of an e0 or C value: ``0``, ``0.1``, ``10`` (``%g`` of the float)."""
    return f"{float(value):g}"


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


def cell_grid(study: dict) -> CellGrid:
    """The cell grid of a :func:`study_config`."""
    p = study["populations"]
    z_max = study["population_models"]["z_max"]
    n_m = int(round((p["log10_m_max"] - p["log10_m_min"]) / p["d_log10_m"]))
    n_f = int(np.ceil(np.log(p["fk_max"] / p["fk_min"]) / p["d_ln_f"] - 1e-9))
    return CellGrid(
        np.linspace(0.0, z_max, int(p["n_z"]) + 1),
        np.linspace(p["log10_m_min"], p["log10_m_min"] + n_m * p["d_log10_m"], n_m + 1),
        np.geomspace(p["q_min"], 1.0, int(p["n_q"]) + 1),
        np.log(p["fk_min"]) + p["d_ln_f"] * np.arange(n_f + 1),
    )


def _track_f_range(study, grid):
    """Rest-frame frequency range [Hz] of the tracks: below fk_min, above fk_max (1 + z_max)."""
    z_max = grid.z_edges[-1]
    return float(np.exp(grid.lnf_edges[0]) / 4), float(np.exp(grid.lnf_edges[-1]) * (1 + z_max) * 4)


def model_tracks(C, e0, study: dict) -> Tracks:
    """Tracks of (C, e0) on the (log10 M, q) cell centres of ``study`` (arrays (n_f, n_m, n_q)).

    The integration starts below every binary's pairing frequency (at 1e-14 Hz or lower); the
    returned grid is cropped to a factor 4 below fk_min and a factor 4 above fk_max (1 + z_max).
    """
    grid = cell_grid(study)
    lo, hi = _track_f_range(study, grid)
    # the track grid must start below the pairing frequency of every binary: start far lower
    full = evolve(10.0 ** grid.lm[:, None], grid.q[None, :], float(C), float(e0),
                  f_min=min(lo, 1e-14), f_max=hi, step=study["populations"]["track_step"])
    keep = slice(max(int(np.searchsorted(full.ln_f, np.log(lo))) - 1, 0), None)
    return Tracks(ln_f=full.ln_f[keep], e=full.e[keep], residence=full.residence[keep])


def model_density(model_key: str, study: dict) -> np.ndarray:
    """d3n/(dz dlog10 M dq) [Mpc^-3] of a model at the cell centres, shape (n_z, n_m, n_q)."""
    from .population import MergerRateDensity

    grid = cell_grid(study)
    dens = MergerRateDensity(model_key, study["population_models"])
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
    c = study["population_models"]["cosmology"]
    zt, dl = _distance_table(c["H0"], c["Om0"], c["Ob0"], float(study["population_models"]["z_max"]))
    d = np.interp(z, zt, dl)
    return 4 * np.pi * (C_LIGHT / MPC) * d**2 / (1 + z)


def luminosity_distance_mpc(study, z):
    """D_L [Mpc] at redshifts 0 <= z <= z_max (linear on a uniform 4097-node table; relative error
    < 1e-6 for z > 1e-3)."""
    c = study["population_models"]["cosmology"]
    zt, dl = _distance_table(c["H0"], c["Om0"], c["Ob0"], float(study["population_models"]["z_max"]))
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
    study : dict
        :func:`study_config` output.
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

    def __init__(self, density, tracks: Tracks, study: dict, h_individual=None):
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
        n_sub = int(study["populations"]["n_z_sub"])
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
        # residence time at f_r = f_k (1 + z) (cell centres), log-linear in ln f_r on the track grid
        ln_fr = g.lnf[None, :] + np.log1p(g.z)[:, None]  # (n_z, n_f)
        x = (ln_fr - tracks.ln_f[0]) / (tracks.ln_f[1] - tracks.ln_f[0])
        i0 = np.clip(np.floor(x).astype(np.int64), 0, tracks.ln_f.size - 2)
        w = x - i0
        with np.errstate(invalid="ignore", divide="ignore"):
            lres = np.log(tracks.residence)  # (n_tf, n_m, n_q), NaN below the start
        r = np.exp((1 - w)[..., None, None] * lres[i0] + w[..., None, None] * lres[i0 + 1])  # (n_z, n_f, n_m, n_q)
        r = np.where(np.isfinite(r), r, 0.0)
        m = 10.0 ** g.lm
        f_isco = C_LIGHT**3 / (6**1.5 * 2 * np.pi * G * m * MSUN)
        r = np.where(np.exp(ln_fr)[:, :, None, None] < f_isco[None, None, :, None], r, 0.0)
        widths = np.diff(g.lm_edges)[:, None] * np.diff(g.q_edges)[None, :] * np.diff(g.lnf_edges)[0]
        counts = (density * vol[:, None, None] * widths[None])[:, :, :, None] * np.moveaxis(r, 1, 3)
        self.counts = counts
        self.total = float(counts.sum())
        # tiers: individual cells can hold a binary with h >= h_individual
        self.h_individual = float(study["populations"]["storage_h_min"] if h_individual is None else h_individual)
        self.individual = self.max_threshold_amplitude() >= self.h_individual
        flat = counts.ravel()
        tiers = self.individual.ravel()
        self._cells = {}
        for part, sel in (("individual", tiers), ("faint", ~tiers)):
            idx = np.flatnonzero(sel & (flat > 0))
            self._cells[part] = (idx, np.cumsum(flat[idx]))
        self.total_faint = float(self._cells["faint"][1][-1]) if self._cells["faint"][0].size else 0.0
        # eccentricity table on (m, q, track ln f) for trilinear interpolation; NaN (before the
        # start) -> e0, where no binary is drawn anyway
        e_tab = np.moveaxis(tracks.e, 0, -1)
        ok = np.isfinite(e_tab)
        first = np.take_along_axis(e_tab, np.argmax(ok, axis=-1)[..., None], axis=-1)
        self._e_tab = np.where(ok, e_tab, np.where(np.isfinite(first), first, 0.0))

    @classmethod
    def build(cls, model_key, e0, C, study, h_individual=None):
        """A distribution computed from scratch (density and tracks)."""
        return cls(model_density(model_key, study), model_tracks(C, e0, study), study, h_individual)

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
        mc = chirp_mass(10.0 ** g.lm_edges[1:, None], g.q_edges[None, 1:]) * MSUN  # Mc rises with q <= 1
        dl = luminosity_distance_mpc(self.study, g.z_edges[:-1]) * MPC
        with np.errstate(divide="ignore"):
            zeta = (G * mc[None] * (1 + g.z_edges[1:, None, None])) ** (5 / 3) / (C_LIGHT**4 * dl[:, None, None])
        coef = THRESHOLD_DEFINITIONS[self.study["signal"]["threshold_definition"]]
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
        for name, a in self.study["arrays"].items():
            lo, hi = band_limits(a)
            out[name] = min(float(per_f[(f >= lo) & (f < hi)].sum()) / self.total_faint, 1.0) if self.total_faint else 0.0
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
            e_z = (np.diff(self._z_cdf, axis=1) * (1 + zs) ** k / (luminosity_distance_mpc(self.study, zs) * MPC) ** 2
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
        return {"fk": np.exp(lnf).ravel(), "e": rep(e_mean, n_sub), "weight": rep(w_sum / n_sub, n_sub),
                "e_cells": e, "count_cells": lam}

    @functools.cached_property
    def faint_backgrounds(self) -> dict:
        """Expected binned backgrounds of the faint cells, ``{array: Background}`` (MPTA and SKA
        bins; orientation-averaged, (A^2 + B^2)/2 = 8/5)."""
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
        mc = chirp_mass(10.0 ** g.lm[:, None], g.q[None, :]) * MSUN  # (n_m, n_q)
        dl = luminosity_distance_mpc(self.study, g.z) * MPC
        zeta = (G * mc[None] * (1 + g.z)[:, None, None]) ** (5 / 3) / (C_LIGHT**4 * dl[:, None, None])
        h = threshold_amplitude(zeta[..., None], np.exp(g.lnf)[None, None, None, :],
                                self.study["signal"]["threshold_definition"])
        return float(self.counts[h >= h_min].sum())


def population_seed(study, model, e0, C, draw) -> np.random.SeedSequence:
    """SeedSequence([seed, model, e0_index, C_index, draw]) of a population."""
    p = study["populations"]
    e0s = [float(v) for v in p["e0_values"]]
    cs = [float(v) for v in p["C_values"]]
    if float(e0) not in e0s:
        raise ValueError(f"e0 must be one of populations.e0_values {e0s}, got {e0!r}")
    if float(C) not in cs:
        raise ValueError(f"C must be one of populations.C_values {cs}, got {C!r}")
    if int(model) != model or model < 0:
        raise ValueError(f"model must be a model id >= 0, got {model!r}")
    if int(draw) != draw or draw < 0:
        raise ValueError(f"draw must be an integer >= 0, got {draw!r}")
    return np.random.SeedSequence([int(study["seed"]), int(model), e0s.index(float(e0)),
                                   cs.index(float(C)), int(draw)])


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
        One row per binary, columns :data:`COLUMNS`: ``mc`` rest-frame chirp mass [Msun], ``z``,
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
    zeta = (G * mc * MSUN * (1 + z)) ** (5 / 3) / (C_LIGHT**4 * dl)
    h = threshold_amplitude(zeta, fk, dist.study["signal"]["threshold_definition"]) if n else np.zeros(0)
    return pd.DataFrame({
        "mc": mc, "z": z, "fk": fk, "e": e, "zeta": zeta,
        "inc": np.arccos(1 - 2 * ang[0]), "psi": np.pi * ang[1], "l0": 2 * np.pi * ang[2],
        "gamma": 2 * np.pi * ang[3], "ra": 2 * np.pi * ang[4], "dec": np.arcsin(2 * ang[5] - 1),
    }).assign(h=h)[list(COLUMNS)]


def _config_key(config) -> str:
    return json.dumps(config or {}, sort_keys=True, default=str)


@functools.lru_cache(maxsize=4)
def _cached_distribution(model, e0, C, h_cut, key):
    study = study_config(json.loads(key))
    models = load_models(study)
    if model >= len(models):
        raise ValueError(f"model must be < {len(models)} (rows of {study['populations']['models_csv']}), got {model}")
    return Distribution.build(models.loc[model, "model_key"], e0, C, study, h_individual=h_cut)


def load_models(study) -> pd.DataFrame:
    """models.csv of the population-model library (index = model id)."""
    path = Path(study["populations"]["models_csv"])
    if not path.exists():
        raise ValueError(f"populations.models_csv {str(path)!r} does not exist; build it with "
                         "`snakemake --cores 2 results/population/models.csv`")
    return pd.read_csv(path, index_col="model_id")


def draw_population(model, e0, C, draw, *, config=None) -> pd.DataFrame:
    """Every binary of population (model, e0, C, draw), before any cut.

    Parameters
    ----------
    model : int
        Row index (``model_id``) of models.csv (``populations.models_csv``).
    e0 : float
        Initial eccentricity, one of ``populations.e0_values``.
    C : float
        Stellar-density normalisation, one of ``populations.C_values``.
    draw : int
        Monte-Carlo draw number (>= 0).
    config : dict, optional
        Full config (sections ``seed``, ``populations``, ``population_models``, ``signal``,
        ``arrays``); the package defaults (= config/config.yaml) otherwise.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`COLUMNS` (see :func:`sample_population`). The same arguments always give
        the same binaries.
    """
    seed = population_seed(study_config(config), model, e0, C, draw)
    return population_distribution(model, e0, C, draw, config=config).sample(seed)


def population_distribution(model, e0, C, draw, *, config=None) -> Distribution:
    """The (cached) :class:`Distribution` of (model, e0, C) with the tiers of population ``draw``
    (individual cells: those that can reach the population's :func:`storage_cut`); arguments as
    :func:`draw_population`."""
    study = study_config(config)
    population_seed(study, model, e0, C, draw)  # validates the identifiers
    cut = storage_cut(study, e0, C, draw)
    return _cached_distribution(int(model), float(e0), float(C), cut, _config_key(config))


@functools.lru_cache(maxsize=4)
def _g_table(e_max, du, nmax_factor):
    from .background import GTable

    return GTable(e_max=e_max, du=du, nmax_factor=nmax_factor)


def g_table_for(study):
    """The (cached) g(n, e) table of a study config."""
    p = study["populations"]
    return _g_table(float(p["g_table_e_max"]), float(p["g_table_du"]), float(study["signal"]["nmax_factor"]))


def _backgrounds(zeta, fk, e, inc, study, orientation=None) -> dict:
    """Binned backgrounds ``{array: Background}`` of binaries for the spans of ``study["arrays"]``."""
    from .background import binned_backgrounds

    arrays = study["arrays"]
    out = {}
    for cad in sorted({a["cadence"] for a in arrays.values()}):
        names = [k for k, a in arrays.items() if a["cadence"] == cad]
        bgs = binned_backgrounds(zeta, fk, e, inc, [arrays[k]["span"] for k in names], cad,
                                 g_table=g_table_for(study), nmax_factor=study["signal"]["nmax_factor"],
                                 orientation=orientation)
        out.update(zip(names, bgs))
    return out


def population_backgrounds(pop: pd.DataFrame, study: dict, faint=None) -> dict:
    """Binned backgrounds of the binaries of a population for the MPTA and SKA spans.

    Parameters
    ----------
    pop : DataFrame
        Binaries (columns zeta, fk, e, inc).
    study : dict
    faint : dict, optional
        Backgrounds to add, e.g. :attr:`Distribution.faint_backgrounds` when ``pop`` holds only the
        individual cells' binaries (the workflow's populations).

    Returns
    -------
    dict
        ``{"mpta": Background, "ska": Background}`` (one entry per array of ``study["arrays"]``).
    """
    from .background import Background

    cols = [pop[c].to_numpy() for c in ("zeta", "fk", "e", "inc")]
    out = _backgrounds(*cols, study)
    if faint is not None:
        out = {k: Background(b.span, b.cadence, b.hc2 + faint[k].hc2, b.sh_vp + faint[k].sh_vp) for k, b in out.items()}
    return out


def a_yr_from_background(bg, f_max) -> float:
    """GWB amplitude at 1/yr of a binned background: the median over bins 1..i with
    f_i = (i + 1/2)/T <= f_max of h_c(f_i) (f_i yr)^(2/3) (bins with no power skipped; NaN if none)."""
    f = bg.bin_centres
    sel = (np.arange(f.size) >= 1) & (f <= f_max) & (bg.hc2 > 0)
    if not np.any(sel):
        return float("nan")
    return float(np.median(np.sqrt(bg.hc2[sel]) * (f[sel] * YR) ** (2 / 3)))


def chunk_models(study, n_models_default) -> list:
    """Model ids of each model chunk (``populations.models`` or all ``n_models_default``), split
    into ``n_model_chunks`` contiguous chunks (empty chunks dropped)."""
    p = study["populations"]
    ids = list(p["models"]) if p["models"] is not None else list(range(int(n_models_default)))
    return [list(map(int, c)) for c in np.array_split(np.asarray(ids, dtype=int), int(p["n_model_chunks"])) if c.size]


def band_limits(array):
    """[1/T, 1/(2 dt)) [Hz] of an array dict (span, cadence [s])."""
    return 1.0 / array["span"], 1.0 / (2 * array["cadence"])


def population_record(pop: pd.DataFrame, bgs: dict, study: dict, faint=None, faint_mean_e=float("nan")) -> dict:
    """Counts and amplitudes of one population (no timings: records are reproducible).

    ``pop`` holds the drawn binaries; ``faint`` (:meth:`Distribution.faint_counts`) and
    ``faint_mean_e`` (:meth:`Distribution.faint_mean_e`) add the faint binaries that were not drawn.
    ``n_h_6e-17`` counts the drawn binaries with h >= 6e-17 (all the population's when its storage
    cut is <= 6e-17, the default)."""
    faint = faint or {"n": 0}
    n_ind = int(len(pop))
    rec = {"n_binaries": n_ind + faint["n"], "n_individual": n_ind}
    for name, a in study["arrays"].items():
        lo, hi = band_limits(a)
        rec[f"n_band_{name}"] = int(((pop["fk"] >= lo) & (pop["fk"] < hi)).sum()) + faint.get(f"n_band_{name}", 0)
    rec["n_h_6e-17"] = int((pop["h"] >= 6e-17).sum())
    e_sum = float(pop["e"].sum()) + (faint["n"] * faint_mean_e if faint["n"] else 0.0)
    rec["mean_e"] = e_sum / rec["n_binaries"] if rec["n_binaries"] else float("nan")
    for name, bg in bgs.items():
        rec[f"A_yr_{name}"] = a_yr_from_background(bg, study["populations"]["a_yr_f_max"])
    return rec


def distribution_record(dist: Distribution, study: dict) -> dict:
    """Expected counts of a distribution (total, per array band, above the storage cut and 6e-17)."""
    rec = {"expected_binaries": dist.total}
    for name, a in study["arrays"].items():
        rec[f"expected_band_{name}"] = dist.expected_in(*band_limits(a))
    rec["expected_individual"] = dist.total - dist.total_faint
    rec["expected_stored"] = dist.expected_above(study["populations"]["storage_h_min"])
    rec["expected_h_6e-17"] = dist.expected_above(6e-17)
    return rec


def storage_cut(study, e0, C, draw) -> float:
    """Threshold-amplitude cut of the binaries stored for a population: ``deep_h_min`` for the
    threshold-study subset (draw in ``deep_draws``, e0 in ``deep_e0_values``, C in
    ``deep_C_values``), ``storage_h_min`` otherwise."""
    p = study["populations"]
    deep = (int(draw) in p["deep_draws"] and float(e0) in map(float, p["deep_e0_values"])
            and float(C) in map(float, p["deep_C_values"]))
    return float(min(p["deep_h_min"], p["storage_h_min"]) if deep else p["storage_h_min"])


#: storage dtype of a binary: f_k in double precision, everything else single
BINARY_DTYPE = np.dtype([(c, "f8" if c == "fk" else "f4") for c in COLUMNS])


def write_chunk(h5_path, model_ids, model_keys, densities, tracks, e0, C, study, provenance_record, log=None):
    """Draw and store every population of one (model chunk, e0, C) job.

    Parameters
    ----------
    h5_path : path
        Output HDF5 file (written atomically). Layout: root attrs ``provenance`` (JSON), ``e0``,
        ``C``, ``models``; ``populations`` (one row per population: model, draw, seed entropy,
        h_cut, start, stop and the counts of :func:`population_record`); ``binaries``
        (:data:`BINARY_DTYPE` rows; population k holds rows start[k]:stop[k], the binaries with
        h >= h_cut); ``bg/<array>/hc2`` and ``bg/<array>/sh_vp``, shape (n_populations, N + 1)
        (bins i = 0..N from all binaries: the drawn ones plus the faint cells' expectation) with
        attrs span, cadence [s] and dataset ``bg/<array>/f_centres`` [Hz]; ``e_hist``, shape
        (n_populations, n_e_hist), the histogram of all binaries' e (drawn counts plus the faint
        cells' expected counts, so float), with ``e_hist_edges``.
    model_ids : sequence of int
    model_keys : sequence of str
    densities : ndarray, shape (n_models, n_z, n_m, n_q)
        :func:`model_density` of each model.
    tracks : Tracks
        Tracks of (C, e0) (:func:`model_tracks`).
    e0, C : float
    study : dict
    provenance_record : dict
    log : file, optional
        Progress and timings are written here.

    Returns
    -------
    dist_rows, pop_rows : list of dict
        One row per distribution and per population.
    """
    import time

    import h5py

    from .background import n_bins
    from .provenance import atomic_output

    p = study["populations"]
    edges = np.linspace(0.0, 1.0, int(p["n_e_hist"]) + 1)
    dist_rows, pop_rows, stored, e_hist = [], [], [], []
    bg_rows = {name: ([], []) for name in study["arrays"]}
    start = 0
    for mid, key, dens in zip(model_ids, model_keys, densities):
        t0 = time.perf_counter()
        dists = {}  # one per storage cut (tier boundary)
        for cut in sorted({storage_cut(study, e0, C, d) for d in range(int(p["n_draws"]))}, reverse=True):
            dists[cut] = Distribution(dens, tracks, study, h_individual=cut)
        faint_hist = {cut: d.faint_e_hist(edges) for cut, d in dists.items()}  # also builds the faint cells
        t_dist = time.perf_counter() - t0
        base = {"model": int(mid), "model_key": key, "e0": float(e0), "C": float(C)}
        dist_rows.append({**base, **distribution_record(dists[max(dists)], study)})
        for draw in range(int(p["n_draws"])):
            seed = population_seed(study, mid, e0, C, draw)
            cut = storage_cut(study, e0, C, draw)
            dist = dists[cut]
            t1 = time.perf_counter()
            pop = dist.sample(seed, part="individual")
            t2 = time.perf_counter()
            bgs = population_backgrounds(pop, study, faint=dist.faint_backgrounds)
            t3 = time.perf_counter()
            rec = population_record(pop, bgs, study, dist.faint_counts(seed), dist.faint_mean_e())
            keep = pop["h"].to_numpy() >= cut
            rec["n_stored"] = int(keep.sum())
            rows = np.empty(int(keep.sum()), dtype=BINARY_DTYPE)
            for col in COLUMNS:
                rows[col] = pop[col].to_numpy()[keep]
            stored.append(rows)
            for name, bg in bgs.items():
                bg_rows[name][0].append(bg.hc2)
                bg_rows[name][1].append(bg.sh_vp)
            e_hist.append(np.histogram(pop["e"].to_numpy(), bins=edges)[0] + faint_hist[cut])
            pop_rows.append({**base, "draw": draw, **rec, "h_cut": cut, "start": start,
                             "stop": start + rows.size, "seed_entropy": "|".join(map(str, seed.entropy))})
            start += rows.size
            if log is not None:
                print(f"model {mid} e0 {e0:g} C {C:g} draw {draw}: {rec['n_binaries']} binaries, {len(pop)} drawn, "
                      f"{rows.size} stored (h >= {cut:g}); distribution {t_dist:.2f} s, draw "
                      f"{t2 - t1:.3f} s, backgrounds {t3 - t2:.3f} s", file=log, flush=True)
    table = pd.DataFrame(pop_rows).drop(columns=["model_key", "e0", "C"])
    rec_dtype = [(c, "S64" if c == "seed_entropy" else ("f8" if table[c].dtype.kind == "f" else "i8"))
                 for c in table.columns]
    records = np.empty(len(table), dtype=rec_dtype)
    for c, _ in rec_dtype:
        records[c] = table[c].to_numpy().astype("S64") if c == "seed_entropy" else table[c].to_numpy()
    with atomic_output(h5_path) as tmp:
        with h5py.File(tmp, "w") as h5:
            h5.attrs["provenance"] = json.dumps(provenance_record, sort_keys=True, default=str)
            h5.attrs["e0"] = float(e0)
            h5.attrs["C"] = float(C)
            h5.attrs["models"] = np.asarray(model_ids, dtype=np.int64)
            h5.create_dataset("populations", data=records)
            h5.create_dataset("binaries", data=np.concatenate(stored) if stored else np.empty(0, BINARY_DTYPE))
            h5.create_dataset("e_hist_edges", data=edges)
            h5.create_dataset("e_hist", data=np.asarray(e_hist, dtype=float).reshape(-1, edges.size - 1))
            for name, a in study["arrays"].items():
                grp = h5.create_group(f"bg/{name}")
                grp.attrs["span"] = a["span"]
                grp.attrs["cadence"] = a["cadence"]
                size = n_bins(a["span"], a["cadence"]) + 1
                grp.create_dataset("f_centres", data=(np.arange(size) + 0.5) / a["span"])
                grp.create_dataset("hc2", data=np.asarray(bg_rows[name][0]).reshape(-1, size))
                grp.create_dataset("sh_vp", data=np.asarray(bg_rows[name][1]).reshape(-1, size))
    return dist_rows, pop_rows


def read_population(h5_path, model, draw):
    """Stored binaries (DataFrame, columns :data:`COLUMNS`) and record of one population of a
    chunk file written by :func:`write_chunk`."""
    import h5py

    with h5py.File(h5_path, "r") as h5:
        recs = h5["populations"][()]
        k = np.nonzero((recs["model"] == model) & (recs["draw"] == draw))[0]
        if k.size != 1:
            raise ValueError(f"population (model={model}, draw={draw}) is not in {h5_path}")
        rec = recs[k[0]]
        rows = h5["binaries"][int(rec["start"]):int(rec["stop"])]
    return pd.DataFrame({c: rows[c].astype(float) for c in COLUMNS}), rec


def save_arrays(path, attrs=None, **arrays):
    """Write named arrays (and JSON-able attrs) to an HDF5 file, atomically and byte-reproducibly."""
    import h5py

    from .provenance import atomic_output

    with atomic_output(path) as tmp:
        with h5py.File(tmp, "w") as h5:
            for k, v in (attrs or {}).items():
                h5.attrs[k] = v
            for k, v in arrays.items():
                h5.create_dataset(k, data=v)


def save_tracks(path, tracks: Tracks, attrs=None):
    """Write tracks to an HDF5 file ``path`` (datasets ln_f, e, residence)."""
    save_arrays(path, attrs, ln_f=tracks.ln_f, e=tracks.e, residence=tracks.residence)


def load_tracks(path) -> Tracks:
    """Tracks saved by :func:`save_tracks`."""
    import h5py

    with h5py.File(path, "r") as h5:
        return Tracks(ln_f=h5["ln_f"][()], e=h5["e"][()], residence=h5["residence"][()])


def a_yr_table(pops: pd.DataFrame) -> pd.DataFrame:
    """Distribution of A_yr over populations per (e0, C) and per e0 (C = 'all').

    Parameters
    ----------
    pops : DataFrame
        Population rows (columns e0, C, A_yr_<array>).

    Returns
    -------
    DataFrame
        Per group and array: number of populations, quantiles (5, 16, 50, 84, 95 %) of A_yr,
        the median relative to the NANOGrav 15-yr (2.4e-15) and EPTA DR2new (2.5e-15) values, and
        the fraction of populations at or above each.
    """
    arrays = sorted(c[5:] for c in pops.columns if c.startswith("A_yr_"))
    rows = []
    groups = [((e0, C), g) for (e0, C), g in pops.groupby(["e0", "C"], sort=True)]
    groups += [((e0, "all"), g) for e0, g in pops.groupby("e0", sort=True)]
    for (e0, C), g in groups:
        for name in arrays:
            a = g[f"A_yr_{name}"].to_numpy(dtype=float)
            a = a[np.isfinite(a)]
            row = {"e0": e0, "C": C, "array": name, "n_populations": int(a.size)}
            qs = np.quantile(a, [0.05, 0.16, 0.5, 0.84, 0.95]) if a.size else [np.nan] * 5
            row.update({f"A_yr_q{int(p * 100):02d}": v for p, v in zip([0.05, 0.16, 0.5, 0.84, 0.95], qs)})
            for ref, val in A_YR_MEASURED.items():
                row[f"median_over_{ref}"] = row["A_yr_q50"] / val
                row[f"fraction_ge_{ref}"] = float(np.mean(a >= val)) if a.size else np.nan
            rows.append(row)
    return pd.DataFrame(rows)


def mean_backgrounds(h5_paths, out_path, attrs=None):
    """Mean background over populations per e0 and per (e0, C), for every array.

    Writes ``out_path`` (HDF5, atomically): ``<array>/f_centres`` [Hz] and, per group
    ``<array>/e0~<e0>`` and ``<array>/e0~<e0>/C~<C>``, the datasets ``mean_hc`` (mean of
    h_c(f_i) over populations, the curve of Fig. 2) and ``rms_hc`` (sqrt of the mean h_c^2), with
    attr ``n_populations``.
    """
    import h5py

    from .provenance import atomic_output

    sums, freqs = {}, {}
    for path in h5_paths:
        with h5py.File(path, "r") as h5:
            e0, C = float(h5.attrs["e0"]), float(h5.attrs["C"])
            for name in h5["bg"]:
                freqs[name] = h5[f"bg/{name}/f_centres"][()]
                hc2 = h5[f"bg/{name}/hc2"][()]
                for key in ((name, e0, -1.0), (name, e0, C)):
                    s = sums.setdefault(key, [0, 0.0, 0.0])
                    s[0] += hc2.shape[0]
                    s[1] = s[1] + np.sqrt(hc2).sum(axis=0)
                    s[2] = s[2] + hc2.sum(axis=0)
    with atomic_output(out_path) as tmp:
        with h5py.File(tmp, "w") as h5:
            for k, v in (attrs or {}).items():
                h5.attrs[k] = v
            for name, f in sorted(freqs.items()):
                h5.create_dataset(f"{name}/f_centres", data=f)
            for (name, e0, C), (n, s1, s2) in sorted(sums.items()):
                path = f"{name}/e0~{label(e0)}" + ("" if C < 0 else f"/C~{label(C)}")
                grp = h5.require_group(path)
                grp.attrs["n_populations"] = n
                grp.create_dataset("mean_hc", data=s1 / max(n, 1))
                grp.create_dataset("rms_hc", data=np.sqrt(s2 / max(n, 1)))


def read_mean_background(path, array="ska", stat="rms_hc"):
    """The per-e0 mean background of :func:`mean_backgrounds` for plotting (Fig. 2).

    Parameters
    ----------
    path : path
        ``results/populations/summary/mean_background.h5``.
    array : {"mpta", "ska"}
        Whose bins.
    stat : {"rms_hc", "mean_hc"}
        sqrt of the mean h_c^2 over populations (the paper's "square mean") or the mean h_c.

    Returns
    -------
    dict
        ``freqs`` (n_f,) [Hz], ``e0`` (n_e0,), ``hc_mean`` (n_e0, n_f): bins 1..N (bin 0, below 1/T, left out).
    """
    import h5py

    if stat not in ("rms_hc", "mean_hc"):
        raise ValueError(f"stat must be 'rms_hc' or 'mean_hc', got {stat!r}")
    with h5py.File(path, "r") as h5:
        grp = h5[array]
        keys = sorted((k for k in grp if k.startswith("e0~")), key=lambda k: float(k[3:]))
        return {
            "freqs": grp["f_centres"][1:],
            "e0": np.array([float(k[3:]) for k in keys]),
            "hc_mean": np.array([grp[k][stat][1:] for k in keys]),
        }
