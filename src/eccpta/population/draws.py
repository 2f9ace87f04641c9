"""Monte-Carlo populations of the study (paper Sect. 4.1): seeds, storage cuts and draws jobs.

A population is one (model, e0, C, draw). Its binaries are drawn from the
:class:`~eccpta.population.distribution.Distribution` of (model, e0, C) with the random stream
``SeedSequence([seed, model, e0_index, C_index, draw])``, so it depends only on its own
identifiers, never on how populations are grouped into jobs. The workflow draws the binaries of the
individual cells one by one and adds the faint cells' expected background
(:mod:`eccpta.population.distribution`); :func:`draw_population` returns every binary.
"""

from __future__ import annotations

import functools
import time
from pathlib import Path

import numpy as np
import pandas as pd

from .. import paper
from ..constants import YR
from .distribution import (
    Distribution,
    band_limits,
    population_backgrounds,
    population_seed,
)
from .parameters import DrawSettings, PopulationsSettings
from .store import BINARY_DTYPE, COLUMNS, write_draws

__all__ = [
    "load_models",
    "draw_population",
    "population_distribution",
    "storage_cut",
    "chunk_models",
    "population_record",
    "distribution_record",
    "a_yr_from_background",
    "stored_rows",
    "regenerate_binaries",
    "is_stored",
    "draw_chunk",
]


@functools.lru_cache(maxsize=4)
def _cached_distribution(model, e0, C, h_cut, study):
    models = load_models(study.populations.models_csv)
    if model >= len(models):
        raise ValueError(f"model must be < {len(models)} (rows of {study.populations.models_csv}), got {model}")
    return Distribution.build(
        models.loc[model, "model_key"],
        e0,
        C,
        study,
        h_individual=h_cut,
        density_scale=models.loc[model, "density_scale"],
    )


def load_models(path) -> pd.DataFrame:
    """models.csv of the population-model library at ``path`` (``populations.models_csv``; index =
    model id; ``density_scale``, the calibration factor of each model's merger-rate density, is 1
    where the table has none)."""
    path = Path(path)
    if not path.exists():
        raise ValueError(
            f"populations.models_csv {str(path)!r} does not exist; build it with `snakemake --cores 2 {path}`"
        )
    models = pd.read_csv(path, index_col="model_id")
    if "density_scale" not in models:
        models["density_scale"] = 1.0
    return models


def draw_population(model, e0, C, draw, *, study=None) -> pd.DataFrame:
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
    study : DrawSettings, optional
        The study's draw settings (``eccpta.settings.StudySettings.draws``); the defaults
        (= config/config.yaml) otherwise.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`eccpta.population.store.COLUMNS` (see
        :func:`eccpta.population.distribution.sample_population`). The same arguments always give
        the same binaries.
    """
    study = study or DrawSettings.default()
    seed = population_seed(study, model, e0, C, draw)
    return population_distribution(model, e0, C, draw, study=study).sample(seed)


def population_distribution(model, e0, C, draw, *, study=None) -> Distribution:
    """The (cached) :class:`Distribution` of (model, e0, C) with the tiers of population ``draw``
    (individual cells: those that can reach the population's :func:`storage_cut`); arguments as
    :func:`draw_population`."""
    study = study or DrawSettings.default()
    population_seed(study, model, e0, C, draw)  # validates the identifiers
    cut = storage_cut(study, e0, C, draw)
    return _cached_distribution(int(model), float(e0), float(C), cut, study)


def a_yr_from_background(bg, f_max) -> float:
    """GWB amplitude at 1/yr of a binned background: the median over bins 1..i with
    f_i = (i + 1/2)/T <= f_max of h_c(f_i) (f_i yr)^(2/3) (bins with no power skipped; NaN if none)."""
    f = bg.bin_centres
    sel = (np.arange(f.size) >= 1) & (f <= f_max) & (bg.hc2 > 0)
    if not np.any(sel):
        return float("nan")
    return float(np.median(np.sqrt(bg.hc2[sel]) * (f[sel] * YR) ** (2 / 3)))


def chunk_models(populations: PopulationsSettings, n_models_default) -> list:
    """Model ids of each model chunk (``populations.models`` or all ``n_models_default``), split
    into ``populations.n_model_chunks`` contiguous chunks (empty chunks dropped)."""
    ids = list(populations.models) if populations.models is not None else list(range(int(n_models_default)))
    return [list(map(int, c)) for c in np.array_split(np.asarray(ids, dtype=int), populations.n_model_chunks) if c.size]


def population_record(pop: pd.DataFrame, bgs: dict, study: DrawSettings, faint=None, faint_mean_e=float("nan")) -> dict:
    """Counts and amplitudes of one population (no timings: records are reproducible).

    ``pop`` holds the drawn binaries; ``faint`` (:meth:`Distribution.faint_counts`) and
    ``faint_mean_e`` (:meth:`Distribution.faint_mean_e`) add the faint binaries that were not drawn.
    ``n_h_paper_threshold`` counts the drawn binaries with h >= the paper's h_th
    (:data:`eccpta.paper.H_THRESHOLD`; all the population's when its storage cut is at most that, the default)."""
    faint = faint or {"n": 0}
    n_ind = int(len(pop))
    rec = {"n_binaries": n_ind + faint["n"], "n_individual": n_ind}
    for name, a in study.arrays.items():
        lo, hi = band_limits(a)
        rec[f"n_band_{name}"] = int(((pop["fk"] >= lo) & (pop["fk"] < hi)).sum()) + faint.get(f"n_band_{name}", 0)
    rec["n_h_paper_threshold"] = int((pop["h"] >= paper.H_THRESHOLD).sum())
    e_sum = float(pop["e"].sum()) + (faint["n"] * faint_mean_e if faint["n"] else 0.0)
    rec["mean_e"] = e_sum / rec["n_binaries"] if rec["n_binaries"] else float("nan")
    for name, bg in bgs.items():
        rec[f"A_yr_{name}"] = a_yr_from_background(bg, study.populations.a_yr_f_max)
    return rec


def distribution_record(dist: Distribution, study: DrawSettings) -> dict:
    """Expected counts of a distribution (total, per array band, above the storage cut and the paper's h_th)."""
    rec = {"expected_binaries": dist.total}
    for name, a in study.arrays.items():
        rec[f"expected_band_{name}"] = dist.expected_in(*band_limits(a))
    rec["expected_individual"] = dist.total - dist.total_faint
    rec["expected_stored"] = dist.expected_above(study.populations.storage_h_min)
    rec["expected_h_paper_threshold"] = dist.expected_above(paper.H_THRESHOLD)
    return rec


def storage_cut(study, e0, C, draw) -> float:
    """Threshold-amplitude cut of the binaries stored for a population: ``deep_h_min`` for the
    threshold-study subset (draw in ``deep_draws``, e0 in ``deep_e0_values``, C in
    ``deep_C_values``), ``storage_h_min`` otherwise."""
    p = study.populations
    deep = (
        int(draw) in p.deep_draws
        and float(e0) in map(float, p.deep_e0_values)
        and float(C) in map(float, p.deep_C_values)
    )
    return float(min(p.deep_h_min, p.storage_h_min) if deep else p.storage_h_min)


def stored_rows(pop: pd.DataFrame, cut) -> np.ndarray:
    """The :data:`~eccpta.population.store.BINARY_DTYPE` rows of the binaries of ``pop`` with h >= ``cut``."""
    keep = pop["h"].to_numpy() >= cut
    rows = np.empty(int(keep.sum()), dtype=BINARY_DTYPE)
    for col in COLUMNS:
        rows[col] = pop[col].to_numpy()[keep]
    return rows


def regenerate_binaries(dist: Distribution, seed_entropy, cut) -> np.ndarray:
    """The stored rows (:func:`stored_rows`) of a population drawn again: its individual cells
    sampled from ``dist`` with the seed of entropy ``seed_entropy`` (the record's ``|``-joined
    string), bit for bit those of its draws job."""
    seed = np.random.SeedSequence([int(x) for x in str(seed_entropy).split("|")])
    return stored_rows(dist.sample(seed, part="individual"), cut)


def is_stored(study, draw) -> bool:
    """Whether the draws file stores the binaries of draw ``draw`` (``populations.stored_draws``;
    null: every draw) instead of drawing them again when they are read."""
    keep = study.populations.stored_draws
    return keep is None or int(draw) in keep


def draw_chunk(
    h5_path, model_ids, model_keys, densities, tracks, e0, C, study, provenance_record, log=None, sources=None
):
    """Draw and store every population of one (model chunk, e0, C) job.

    Parameters
    ----------
    h5_path : path
        Output draws chunk file (:func:`eccpta.population.store.write_draws`): per population its
        record (model, draw, seed entropy, h_cut, the counts of :func:`population_record`), the
        binaries with h >= h_cut (of the draws in ``populations.stored_draws``; the checksum of the
        others, which are drawn again when read), the binned backgrounds of all its binaries (the drawn ones plus
        the faint cells' expectation) and the histogram of all binaries' e (drawn counts plus the
        faint cells' expected counts, so float).
    model_ids : sequence of int
    model_keys : sequence of str
    densities : ndarray, shape (n_models, n_z, n_m, n_q)
        :func:`eccpta.population.distribution.model_density` of each model.
    tracks : Tracks
        Tracks of (C, e0) (:func:`eccpta.population.distribution.model_tracks`).
    e0, C : float
    study : DrawSettings
    provenance_record : dict
    log : file, optional
        Progress and timings are written here.
    sources : dict, optional
        ``density`` and ``tracks`` (the files ``densities`` and ``tracks`` were read from) and
        ``sections`` (the config sections of ``study``), recorded so that readers can draw the
        populations that ``populations.stored_draws`` leaves out again. Without them every
        population is stored.

    Returns
    -------
    dist_rows, pop_rows : list of dict
        One row per distribution and per population.
    """
    p = study.populations
    edges = np.linspace(0.0, 1.0, int(p.n_e_hist) + 1)
    dist_rows, pop_rows, stored, e_hist = [], [], [], []
    bg_rows = {name: ([], []) for name in study.arrays}
    start = 0
    for mid, key, dens in zip(model_ids, model_keys, densities):
        t0 = time.perf_counter()
        dists = {}  # one per storage cut (tier boundary)
        for cut in sorted({storage_cut(study, e0, C, d) for d in range(int(p.n_draws))}, reverse=True):
            dists[cut] = Distribution(dens, tracks, study, h_individual=cut)
        faint_hist = {cut: d.faint_e_hist(edges) for cut, d in dists.items()}  # also builds the faint cells
        t_dist = time.perf_counter() - t0
        base = {"model": int(mid), "model_key": key, "e0": float(e0), "C": float(C)}
        dist_rows.append({**base, **distribution_record(dists[max(dists)], study)})
        for draw in range(int(p.n_draws)):
            seed = population_seed(study, mid, e0, C, draw)
            cut = storage_cut(study, e0, C, draw)
            dist = dists[cut]
            t1 = time.perf_counter()
            pop = dist.sample(seed, part="individual")
            t2 = time.perf_counter()
            bgs = population_backgrounds(pop, study, faint=dist.faint_backgrounds)
            t3 = time.perf_counter()
            rec = population_record(pop, bgs, study, dist.faint_counts(seed), dist.faint_mean_e())
            rows = stored_rows(pop, cut)
            rec["n_stored"] = int(rows.size)
            keep = sources is None or is_stored(study, draw)
            stored.append(rows)
            for name, bg in bgs.items():
                bg_rows[name][0].append(bg.hc2)
                bg_rows[name][1].append(bg.sh_vp)
            e_hist.append(np.histogram(pop["e"].to_numpy(), bins=edges)[0] + faint_hist[cut])
            pop_rows.append(
                {
                    **base,
                    "draw": draw,
                    **rec,
                    "h_cut": cut,
                    "stored": int(keep),
                    "start": start,
                    "stop": start + (rows.size if keep else 0),
                    "seed_entropy": "|".join(map(str, seed.entropy)),
                }
            )
            start += rows.size if keep else 0
            if log is not None:
                print(
                    f"model {mid} e0 {e0:g} C {C:g} draw {draw}: {rec['n_binaries']} binaries, {len(pop)} drawn, "
                    f"{rows.size} with h >= {cut:g}{'' if keep else ' (not stored)'}; distribution "
                    f"{t_dist:.2f} s, draw {t2 - t1:.3f} s, backgrounds {t3 - t2:.3f} s",
                    file=log,
                    flush=True,
                )
    table = pd.DataFrame(pop_rows).drop(columns=["model_key", "e0", "C"])
    write_draws(
        h5_path,
        e0=e0,
        C=C,
        model_ids=model_ids,
        table=table,
        binaries=stored,
        e_hist=e_hist,
        e_hist_edges=edges,
        backgrounds=bg_rows,
        arrays=study.arrays,
        provenance_record=provenance_record,
        sources=sources,
    )
    return dist_rows, pop_rows
