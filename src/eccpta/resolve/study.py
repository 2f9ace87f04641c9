"""Resolving the study's populations (paper Sect. 4.3): one population in one named array, every
population of a draws chunk file, and the N_res summary beside the paper's headline numbers.

The arrays are ``mpta`` (SNR > 3), ``ska`` (SNR > 5), ``ska_white`` (the SKA pulsars with white
noise only) and the study's own (``arrays.custom``); the arrays, their thresholds and backgrounds and
the conventions come from the study's settings (:class:`eccpta.settings.StudySettings`).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pandas as pd

from ..arrays.msp_population import MSPPool
from ..paper import NRES
from ..population.distribution import population_backgrounds, population_seed
from ..population.draws import population_distribution
from ..population.store import DrawsFile
from ..settings import StudySettings
from ..signal.background import Background
from .decomposition import candidate_counts
from .iterate import resolve_sources, resolved_table

__all__ = [
    "fixed_arrays",
    "resolve_in_array",
    "resolve_population",
    "resolve_chunk",
    "ChunkResolution",
    "nres_summary",
    "preset_table",
]

#: the arrays drawn anew for every population (from the population's seed)
SEEDED_ARRAYS = ("ska", "ska_white")


def fixed_arrays(settings, arrays=None):
    """``{name: PTA}`` of the arrays among ``arrays`` (default: the study's) that are the same for every
    population (the MPTA and the custom arrays), built once."""
    names = settings.array_names if arrays is None else arrays
    return {a: settings.arrays.array(a) for a in names if a not in SEEDED_ARRAYS}


def resolve_in_array(binaries, background, array, pta, settings):
    """Resolve one population in one named array with the thresholds and conventions of
    ``settings`` (:class:`eccpta.settings.StudySettings`)."""
    return resolve_sources(
        binaries,
        background,
        pta,
        snr_threshold=settings.resolve.threshold(array),
        h_threshold=settings.resolve.h_threshold,
        **settings.signal.snr_options,
    )


def resolve_population(model, e0, C, draw, array, *, settings=None, conventions=None, pool=None):
    """The resolved binaries of population (model, e0, C, draw) in ``array``.

    Parameters
    ----------
    model, e0, C, draw
        As for :func:`eccpta.population.draw_population`.
    array : str
        One of ``settings.array_names`` ("mpta", "ska", "ska_white" and the custom arrays). The SKA
        pulsars are drawn with the population's seed entropy, so "ska" and "ska_white" share their
        pulsars and every population has its own draw.
    settings : StudySettings, optional
        The study's settings (:meth:`StudySettings.parse` of a config); the defaults otherwise.
    conventions : {"paper", "corrected", "timing"}, optional
        A convention preset instead of that of ``settings`` (explicit switches kept).
    pool : MSPPool or path, optional
        SKA pool (default: the library's default pool).

    Returns
    -------
    pandas.DataFrame
        The columns of ``draw_population`` plus ``snr`` and ``f2``; deterministic, and the same
        as the workflow's (the faint binaries, which cannot be candidates, enter as their expected
        background: eccpta.population.distribution).
    """
    settings = settings or StudySettings.parse()
    if conventions is not None:
        settings = settings.with_conventions(conventions)
    study = settings.draws
    dist = population_distribution(model, e0, C, draw, study=study)
    seed = population_seed(study, model, e0, C, draw)
    # as the workflow: the individual cells' binaries plus the faint cells' expected background
    pop = dist.sample(seed, part="individual")
    background = population_backgrounds(pop, study, faint=dist.faint_backgrounds)[settings.arrays.background(array)]
    pta = settings.arrays.array(array, seed=seed.entropy, pool=pool)
    return resolved_table(pop, resolve_in_array(pop, background, array, pta, settings))


class ChunkResolution(NamedTuple):
    """What :func:`resolve_chunk` gives for one draws chunk file (see its Returns)."""

    nres: pd.DataFrame
    sources: pd.DataFrame
    harmonics: dict
    candidates: pd.DataFrame
    final_backgrounds: list


def resolve_chunk(draws_h5, settings, *, draws=None, pool=None, final_draws=None) -> ChunkResolution:
    """Resolve every population of a draws chunk file (:class:`eccpta.population.store.DrawsFile`) in every
    array of the study (``settings.array_names``).

    Parameters
    ----------
    draws_h5 : path
        Chunk file: stored binaries (h >= the storage cut, which lies below h_threshold) and the
        binned backgrounds of all binaries of each population.
    settings : StudySettings
        The study's settings (the conventions: ``settings.signal``).
    draws : sequence of int, optional
        Resolve only these draw numbers (e.g. the subsample); default every population.
    pool : MSPPool or path, optional
        SKA pool.
    final_draws : sequence of int, optional
        The draws whose final backgrounds are kept (the Fisher step's noise); default
        ``resolve.subsample.draws``.

    Returns
    -------
    ChunkResolution
        A named tuple of:
    nres : pandas.DataFrame
        One row per population and array: model, e0, C, draw, array, n_res, n_candidates, n_iterations,
        bound_excess (:attr:`eccpta.resolve.iterate.Resolution.bound_excess`).
    sources : pandas.DataFrame
        One row per resolved source: model, e0, C, draw, array, the population columns, snr, f2.
    harmonics : dict of ndarray
        Per-harmonic SNR^2 split of the resolved sources: ``n``, ``snr2`` (flattened) and
        ``offset`` (source k holds entries offset[k]:offset[k+1]).
    candidates : pandas.DataFrame
        One row per population: model, e0, C, draw and its candidates per bin of f_k, Mc and e
        (:func:`eccpta.resolve.decomposition.candidate_counts`).
    final_backgrounds : list of dict
        Per resolved population of ``final_draws`` and array: model, e0, C, draw, array and
        ``background``, the population's background after every resolved source is subtracted
        (:attr:`eccpta.resolve.iterate.Resolution.background`).
    """
    h_threshold, study = settings.resolve.h_threshold, settings.draws
    if pool is not None and not isinstance(pool, MSPPool):
        pool = MSPPool.from_hdf5(pool)
    fixed = fixed_arrays(settings)
    chunk = DrawsFile(draws_h5)
    e0, C, records = chunk.e0, chunk.C, chunk.records
    bg_of = {a: settings.arrays.background(a) for a in settings.array_names}
    backgrounds = {key: chunk.backgrounds(key) for key in set(bg_of.values())}
    keep = None if draws is None else {int(d) for d in draws}
    finals = {int(d) for d in (settings.resolve.subsample.draws if final_draws is None else final_draws)}
    nres_rows, tables, n_all, snr2_all, cand_rows, backgrounds_out = [], [], [], [], [], []
    for k, rec in enumerate(records):
        model, draw = int(rec["model"]), int(rec["draw"])
        if keep is not None and draw not in keep:
            continue
        if float(rec["h_cut"]) > h_threshold:
            raise ValueError(
                f"population (model={model}, draw={draw}) was stored above h >= {rec['h_cut']:g}, "
                f"more than resolve.h_threshold = {h_threshold:g}"
            )
        pop = chunk.binaries(k)
        seed = population_seed(study, model, e0, C, draw).entropy
        cand_rows.append({"model": model, "e0": e0, "C": C, "draw": draw, **candidate_counts(pop, h_threshold)})
        found = []  # (array, Resolution) of this population
        for array in settings.array_names:
            hc2, sh, span, cadence = backgrounds[bg_of[array]]
            pta = fixed[array] if array in fixed else settings.arrays.array(array, seed=seed, pool=pool)
            res = resolve_in_array(pop, Background(span, cadence, hc2[k], sh[k]), array, pta, settings)
            ids = {"model": model, "e0": e0, "C": C, "draw": draw, "array": array}
            nres_rows.append(
                {
                    **ids,
                    "n_res": int(res.index.size),
                    "n_candidates": res.n_candidates,
                    "n_iterations": res.n_iterations,
                    "bound_excess": res.bound_excess,
                }
            )
            found.append((array, res))
            n_all.extend(res.harmonics)
            snr2_all.extend(res.snr2)
            if draw in finals:
                backgrounds_out.append({**ids, "background": res.background})
        tables.append(_population_table(pop, found, model=model, e0=e0, C=C, draw=draw))
    sources = pd.concat(tables, ignore_index=True) if tables else pd.DataFrame()
    lengths = np.array([len(a) for a in n_all], dtype=np.int64)
    harmonics = {
        "n": np.concatenate(n_all).astype(np.int64) if n_all else np.zeros(0, np.int64),
        "snr2": np.concatenate(snr2_all) if snr2_all else np.zeros(0),
        "offset": np.concatenate([[0], np.cumsum(lengths)]),
    }
    return ChunkResolution(pd.DataFrame(nres_rows), sources, harmonics, pd.DataFrame(cand_rows), backgrounds_out)


def _population_table(pop, found, **ids):
    """The resolved sources of one population in every array, in array order: the id columns (``ids``
    and ``array``), the population's columns, ``snr`` and ``f2`` = 2 f_k (:func:`resolved_table`)."""
    counts = [res.index.size for _, res in found]
    table = pop.iloc[np.concatenate([res.index for _, res in found]).astype(np.int64)].reset_index(drop=True)
    table["snr"] = np.concatenate([res.snr for _, res in found])
    table["f2"] = 2 * table["fk"]
    columns = {key: np.repeat(np.asarray(value), sum(counts)) for key, value in ids.items()}
    columns["array"] = np.repeat(np.array([array for array, _ in found], dtype=object), counts)
    return pd.concat([pd.DataFrame(columns), table], axis=1)


def nres_summary(nres):
    """Median and 16/84 percentiles of N_res per (array, e0), with the paper's headline values.

    Parameters
    ----------
    nres : pandas.DataFrame
        Rows of :func:`resolve_chunk` (all populations).

    Returns
    -------
    pandas.DataFrame
        Columns array, e0, n_populations, median, p16, p84, mean, paper_median, paper_p16, paper_p84.
    """
    rows = []
    for (array, e0), grp in nres.groupby(["array", "e0"], sort=True):
        values = grp["n_res"].to_numpy(float)
        paper = NRES.get((array, float(e0)), (np.nan, np.nan, np.nan))
        rows.append(
            {
                "array": array,
                "e0": float(e0),
                "n_populations": int(values.size),
                "median": float(np.median(values)),
                "p16": float(np.percentile(values, 16)),
                "p84": float(np.percentile(values, 84)),
                "mean": float(values.mean()),
                "paper_median": paper[0],
                "paper_p16": paper[1],
                "paper_p84": paper[2],
            }
        )
    return pd.DataFrame(rows)


def preset_table(nres_by_preset, subsample_draws):
    """N_res per (preset, population set, array, e0): all populations where a preset resolved
    them all, and the subsample (``subsample_draws``) in every preset, so the presets compare on
    the same populations.

    Parameters
    ----------
    nres_by_preset : dict
        ``{preset: DataFrame}`` of :func:`resolve_chunk` rows (``nres.csv``).
    subsample_draws : sequence of int

    Returns
    -------
    pandas.DataFrame
        Columns conventions, populations ("all" or "subsample"), then those of :func:`nres_summary`
        plus ``sem`` (standard error of the mean).
    """
    parts = []
    for preset, nres in nres_by_preset.items():
        sub = nres[nres["draw"].isin([int(d) for d in subsample_draws])]
        sets = {"subsample": sub} if len(sub) == len(nres) else {"all": nres, "subsample": sub}
        for name, table in sets.items():
            summary = nres_summary(table)
            sem = table.groupby(["array", "e0"], sort=True)["n_res"].sem().to_numpy()
            summary.insert(0, "populations", name)
            summary.insert(0, "conventions", preset)
            summary["sem"] = sem
            parts.append(summary)
    return pd.concat(parts, ignore_index=True)
