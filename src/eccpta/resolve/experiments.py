"""Robustness of N_res: the h_th threshold study (paper Fig. 3) and the open conventions.

Threshold study: on catalogues chosen at random (seeded) among the populations stored with the
deep storage cut (``populations.deep_*``), N_res in one array (paper: SKA white noise only) for
a grid of candidate thresholds h_th. N_res can only grow as h_th falls (more candidates, and
every resolved source lowers the background for the rest), and the paper finds it saturated
at h_th = 6e-17.

Convention study: N_res of a seeded sample of populations under each of
:data:`CONVENTION_VARIANTS` (the two presets and each switch of the paper's procedure alone).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..population.distribution import population_seed
from ..population.store import DrawsFile
from .iterate import resolve_sources, resolve_sweep

#: the variants of the convention study, each a complete setting of the open switches (so the
#: study does not depend on the config's preset): the presets, each switch of the paper's
#: procedure alone, the paper with the variance-preserving background PSD, and the two steps from
#: the harmonic sum to the timing preset -- the exact SNR on the TOAs with the spin-down fitted
#: (quadratic), then with the astrometric terms too (timing). (The exact SNR with only an offset
#: fitted is no step: the periodic Fourier-basis noise leaves a slow trend's non-periodic part
#: against white noise alone, and hundreds of binaries per population pass; docs/resolve.md.)
#: Differences are reported against "corrected".
CONVENTION_VARIANTS = {
    "corrected": {"conventions": "corrected"},
    "subtract_t0_only": {"conventions": "corrected", "subtract_t0": True},
    "harmonics_below_band_only": {"conventions": "corrected", "harmonics_below_band": True},
    "paper": {"conventions": "paper"},
    "paper_variance_preserving": {"conventions": "paper", "background_psd": "variance_preserving"},
    "timing_quadratic": {"conventions": "timing", "timing_model": "quadratic"},
    "timing": {"conventions": "timing"},
}


def _stored_populations(paths):
    """(path, row, e0, C, model, draw, h_cut) of every population in the draws chunk files ``paths``."""
    out = []
    for path in paths:
        f = DrawsFile(path)
        for k, rec in enumerate(f.records):
            out.append((f.path, k, f.e0, f.C, int(rec["model"]), int(rec["draw"]), float(rec["h_cut"])))
    return pd.DataFrame(out, columns=["path", "row", "e0", "C", "model", "draw", "h_cut"])


def _population(path, row, background):
    """Stored binaries and the binned background ``background`` of one population."""
    f = DrawsFile(path)
    return f.binaries(row), f.background(background, row)


def choose_catalogues(table, n_per_e0, seed):
    """A seeded random choice of up to ``n_per_e0`` populations per e0 (rows of ``table``)."""
    rng = np.random.default_rng(np.random.SeedSequence([int(seed), 606]))
    picks = []
    for _, grp in table.groupby("e0", sort=True):
        take = min(int(n_per_e0), len(grp))
        picks.append(grp.iloc[np.sort(rng.choice(len(grp), size=take, replace=False))])
    return pd.concat(picks, ignore_index=True) if picks else table.iloc[:0]


def threshold_study(paths, settings, *, h_thresholds, n_per_e0, array="ska_white", pool=None):
    """N_res against the candidate threshold h_th on a seeded choice of deep-stored catalogues.

    Parameters
    ----------
    paths : sequence of path
        Draws chunk files (:class:`eccpta.population.store.DrawsFile`); only populations stored with
        h_cut <= min(h_thresholds) are eligible.
    settings : eccpta.settings.StudySettings
    h_thresholds : sequence of float
        Candidate thresholds.
    n_per_e0 : int
        Catalogues per e0 (paper: 96).
    array : {"mpta", "ska", "ska_white"}
    pool : MSPPool or path, optional

    Returns
    -------
    pandas.DataFrame
        One row per (catalogue, h_th): model, e0, C, draw, h_threshold, n_res, n_candidates.
    """
    h_thresholds = np.sort(np.asarray(h_thresholds, dtype=float))
    table = _stored_populations(paths)
    table = table[table["h_cut"] <= h_thresholds[0] * (1 + 1e-12)]
    chosen = choose_catalogues(table, n_per_e0, settings.seed)
    study, snr_threshold = settings.draws, settings.resolve.threshold(array)
    rows = []
    for cat in chosen.itertuples(index=False):
        pop, bg = _population(cat.path, cat.row, settings.arrays.background(array))
        seed = population_seed(study, cat.model, cat.e0, cat.C, cat.draw).entropy
        pta = settings.arrays.array(array, seed=seed, pool=pool)
        sweep = resolve_sweep(
            pop, bg, pta, snr_threshold=snr_threshold, h_thresholds=h_thresholds, **settings.signal.snr_options
        )
        for h_th, res in zip(h_thresholds, sweep):
            rows.append(
                {
                    "model": cat.model,
                    "e0": cat.e0,
                    "C": cat.C,
                    "draw": cat.draw,
                    "h_threshold": h_th,
                    "n_res": int(res.index.size),
                    "n_candidates": res.n_candidates,
                }
            )
    return pd.DataFrame(rows)


def threshold_summary(study_table):
    """Median, mean and 16/84 percentiles of N_res per (e0, h_th)."""
    g = study_table.groupby(["e0", "h_threshold"], sort=True)["n_res"]
    out = g.agg(["count", "median", "mean"]).reset_index()
    out["p16"] = g.quantile(0.16).to_numpy()
    out["p84"] = g.quantile(0.84).to_numpy()
    return out.rename(columns={"count": "n_catalogues"})


def convention_study(paths, settings, *, n_populations, arrays=("mpta", "ska"), pool=None):
    """N_res of a seeded sample of populations under each of :data:`CONVENTION_VARIANTS`
    (``settings``: the :class:`eccpta.settings.StudySettings`; the variants change its ``signal``).

    Returns
    -------
    pandas.DataFrame
        One row per (population, array, convention): model, e0, C, draw, array, convention, n_res.
    """
    table = _stored_populations(paths)
    rng = np.random.default_rng(np.random.SeedSequence([settings.seed, 607]))
    take = min(int(n_populations), len(table))
    chosen = table.iloc[np.sort(rng.choice(len(table), size=take, replace=False))] if take else table
    study = settings.draws
    variants = {name: settings.signal.variant(**change).snr_options for name, change in CONVENTION_VARIANTS.items()}
    rows = []
    for cat in chosen.itertuples(index=False):
        seed = population_seed(study, cat.model, cat.e0, cat.C, cat.draw).entropy
        for array in arrays:
            pop, bg = _population(cat.path, cat.row, settings.arrays.background(array))
            pta = settings.arrays.array(array, seed=seed, pool=pool)
            for name, options in variants.items():
                res = resolve_sources(
                    pop,
                    bg,
                    pta,
                    snr_threshold=settings.resolve.threshold(array),
                    h_threshold=settings.resolve.h_threshold,
                    **options,
                )
                rows.append(
                    {
                        "model": cat.model,
                        "e0": cat.e0,
                        "C": cat.C,
                        "draw": cat.draw,
                        "array": array,
                        "convention": name,
                        "n_res": int(res.index.size),
                    }
                )
    return pd.DataFrame(rows)


def convention_summary(study_table):
    """Mean and median N_res per (array, convention), and the mean change against "corrected"."""
    rows = []
    for array, grp in study_table.groupby("array", sort=True):
        base = grp[grp["convention"] == "corrected"].set_index(["model", "e0", "C", "draw"])["n_res"]
        for name in CONVENTION_VARIANTS:
            cur = grp[grp["convention"] == name].set_index(["model", "e0", "C", "draw"])["n_res"]
            diff = (cur - base.reindex(cur.index)).to_numpy(float)
            rows.append(
                {
                    "array": array,
                    "convention": name,
                    "n_populations": int(cur.size),
                    "mean_n_res": float(cur.mean()),
                    "median_n_res": float(cur.median()),
                    "mean_change": float(diff.mean()),
                    "relative_change": float(diff.sum() / max(base.sum(), 1)),
                }
            )
    return pd.DataFrame(rows)
