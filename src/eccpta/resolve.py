"""Resolving individual binaries by iterative SNR evaluation and background subtraction
(paper Sect. 4.3; equations.md Sect. 5c, 6).

Candidates are the binaries with threshold amplitude h > h_th. The SNR of candidate j uses
the population's binned background with j's own contributions removed (self-exclusion) and
with the contributions of every source already resolved removed. A candidate whose SNR
exceeds the array's threshold is resolved; the procedure repeats until no candidate is left
above threshold.

Removing background can only raise an SNR, so the map R -> {j : SNR_j(B - R - j) > threshold}
is monotone, and any procedure that adds only candidates above threshold and stops when none
is left reaches its least fixed point. The one-at-a-time procedure in rank order (the paper's)
and the fast form used here — resolve every candidate above threshold at once, subtract them
all, re-evaluate — therefore give the same set (tested against each other). The reported SNR of
a resolved source is evaluated once more against the final background (all *other* resolved
sources subtracted), which does not depend on the order either.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .background import PSD_MODES, Background, harmonic_contributions
from .snr import SourceBatch
from .strain import hc2_harmonic
from .validation import SOURCE_KEYS, merge_defaults, require_positive

#: conventions of config ``signal`` that the SNR takes
SNR_CONVENTIONS = ("subtract_t0", "harmonics_below_band", "harmonics_above_nyquist")


@dataclass(frozen=True)
class Resolution:
    """Outcome of :func:`resolve_sources`.

    Attributes
    ----------
    index : ndarray of int
        Row positions (in the candidates' ranking order) of the resolved binaries in the input table.
    snr : ndarray
        Their final SNRs.
    harmonics, snr2 : list of ndarray
        Per resolved source, the harmonics that count and their SNR^2.
    n_candidates, n_iterations : int
        Candidates examined and passes of the fast form.
    background : Background
        The background left after subtracting every resolved source.
    """

    index: np.ndarray
    snr: np.ndarray
    harmonics: list
    snr2: list
    n_candidates: int
    n_iterations: int
    background: Background


def _own_contributions(table, background, nmax_factor):
    """Each candidate's own h_c^2 and variance-preserving S_h per bin, shape (m, N + 1) each."""
    size = background.hc2.size
    cells = len(table) * size
    own_hc2, own_sh = np.zeros(cells), np.zeros(cells)
    for binary, b, h, f in harmonic_contributions(
        table["zeta"].to_numpy(float), table["fk"].to_numpy(float), table["e"].to_numpy(float),
        table["inc"].to_numpy(float), background.span, background.cadence, nmax_factor=nmax_factor,
    ):
        flat = binary * size + b
        own_hc2 += np.bincount(flat, weights=h, minlength=cells)
        own_sh += np.bincount(flat, weights=h / (12 * np.pi**2 * f**3), minlength=cells)
    return own_hc2.reshape(-1, size), own_sh.reshape(-1, size)


def _pair_levels(batch, hc2, sh_vp, mode, own=None):
    """S_h at every (candidate, harmonic) pair of ``batch`` for the background (hc2, sh_vp),
    with each candidate's own contribution ``own = (own_hc2, own_sh)`` removed if given;
    0 above the last bin."""
    size = hc2.size
    inside = batch.bins < size
    b = np.minimum(batch.bins, size - 1)
    if mode == "bin_centre":
        level = hc2[b] - (own[0][batch.source, b] if own is not None else 0.0)
        level = np.clip(level, 0.0, None) / (12 * np.pi**2 * ((b + 0.5) / batch.span) ** 3)
    else:
        level = np.clip(sh_vp[b] - (own[1][batch.source, b] if own is not None else 0.0), 0.0, None)
    return np.where(inside, level, 0.0)


def resolve_sources(binaries, background, pta, *, snr_threshold, h_threshold, background_psd="bin_centre",
                    nmax_factor=4.0, **conventions):
    """Resolve the binaries of one population in one PTA (fast form, see the module docstring).

    Parameters
    ----------
    binaries : pandas.DataFrame
        The population: columns of :data:`eccpta.validation.SOURCE_KEYS` and ``h`` (threshold
        amplitude), e.g. from :func:`eccpta.population.draw_population`.
    background : eccpta.background.Background
        The binned background of *all* binaries of the population for this array's span.
    pta : eccpta.pta.PTA
    snr_threshold : float
        A source is resolved when its SNR exceeds this value (3 for MPTA, 5 for SKA).
    h_threshold : float
        Only binaries with h > h_threshold are candidates.
    background_psd : {"bin_centre", "variance_preserving"}
    nmax_factor : float
    **conventions
        ``subtract_t0``, ``harmonics_below_band``, ``harmonics_above_nyquist`` (config ``signal``).

    Returns
    -------
    Resolution

    Notes
    -----
    Removing background only raises an SNR, so two cheap bounds drop candidates that can never
    be resolved before the iterations: the SNR without any background, then the SNR against the
    background minus every remaining candidate (:func:`floor_snr2`). In the full study (30 random
    populations, median 1045 candidates) the first leaves a median of 630 SKA candidates and the
    second 16 (at most 2% of the candidates in any array), so the iterations cost little.
    """
    return resolve_sweep(binaries, background, pta, snr_threshold=snr_threshold, h_thresholds=[h_threshold],
                         background_psd=background_psd, nmax_factor=nmax_factor, **conventions)[0]


def resolve_sweep(binaries, background, pta, *, snr_threshold, h_thresholds, background_psd="bin_centre",
                  nmax_factor=4.0, **conventions):
    """:func:`resolve_sources` for several candidate thresholds at once (the h_th study).

    The SNR terms of the candidates above the lowest threshold are computed once; each threshold
    then resolves its own candidate subset, so the results equal separate
    :func:`resolve_sources` calls (tested).

    Returns
    -------
    list of Resolution
        One per entry of ``h_thresholds``, in the given order.
    """
    h_thresholds = np.atleast_1d(np.asarray(h_thresholds, dtype=float))
    require_positive(snr_threshold=snr_threshold, h_threshold=h_thresholds)
    if background_psd not in PSD_MODES:
        raise ValueError(f"background_psd must be one of {PSD_MODES}, got {background_psd!r}")
    unknown = set(conventions) - set(SNR_CONVENTIONS)
    if unknown:
        raise ValueError(f"unknown SNR conventions {sorted(unknown)}; expected {list(SNR_CONVENTIONS)}")
    missing = [c for c in (*SOURCE_KEYS, "h") if c not in binaries.columns]
    if missing:
        raise ValueError(f"binaries lacks columns {missing}")
    h = binaries["h"].to_numpy(float)
    order = np.flatnonzero(h > h_thresholds.min())
    order = order[np.argsort(-rank_strain(binaries.iloc[order]), kind="stable")]
    batch = SourceBatch(binaries.iloc[order], pta, nmax_factor=nmax_factor, **conventions)
    batch.check_background(background)
    candidates = h[order]
    viable = batch.snr2() > snr_threshold**2
    order, batch = order[viable], batch.subset(viable)
    own = _own_contributions(binaries.iloc[order], background, nmax_factor)
    out = []
    for h_th in h_thresholds:
        keep = h[order] > h_th
        keep &= floor_snr2(batch, own, keep, background, background_psd) > snr_threshold**2
        res = _iterate(order[keep], batch.subset(keep), (own[0][keep], own[1][keep]), background,
                       snr_threshold, background_psd)
        out.append(replace(res, n_candidates=int((candidates > h_th).sum())))
    return out


def floor_snr2(batch, own, members, background, background_psd):
    """SNR^2 of every source of ``batch`` against the lowest background it can face while the
    sources ``members`` (boolean mask, shape (m,)) are resolved: ``background`` minus the
    contributions ``own = (own_hc2, own_sh)`` (shape (m, N + 1) each) of all members.

    Every state of the iterations has subtracted a subset of the members and the source itself,
    and an SNR only grows as background is removed, so no member whose floor SNR is below the
    threshold can ever be resolved (tested); shape (m,)."""
    floor = [np.clip(level - part[members].sum(axis=0), 0.0, None)
             for level, part in zip((background.hc2, background.sh_vp), own)]
    return batch.snr2(_pair_levels(batch, *floor, background_psd))


def _iterate(order, batch, own, background, snr_threshold, background_psd):
    """The fast form's passes over viable candidates ``order`` (rows, rank order) with SNR terms
    ``batch`` and own contributions ``own = (own_hc2, own_sh)``; n_candidates left at 0."""
    own_hc2, own_sh = own
    hc2, sh = background.hc2.copy(), background.sh_vp.copy()
    resolved = np.zeros(order.size, dtype=bool)
    iterations = 0
    while True:
        iterations += 1
        snr2 = batch.snr2(_pair_levels(batch, hc2, sh, background_psd, own=own))
        new = np.flatnonzero(~resolved & (snr2 > snr_threshold**2))
        if new.size == 0:
            break
        resolved[new] = True
        hc2 = np.clip(hc2 - own_hc2[new].sum(axis=0), 0.0, None)
        sh = np.clip(sh - own_sh[new].sum(axis=0), 0.0, None)
    # final SNR of a resolved source: the final background already lacks it and every other
    # resolved source, so no further self-exclusion
    final = np.flatnonzero(resolved)
    pairs = batch.snr2_pairs(_pair_levels(batch, hc2, sh, background_psd))
    return Resolution(
        index=order[final],
        snr=np.sqrt(np.bincount(batch.source, weights=pairs, minlength=order.size)[final]),
        harmonics=[batch.n[batch.source == j] for j in final],
        snr2=[pairs[batch.source == j] for j in final],
        n_candidates=0,
        n_iterations=iterations,
        background=Background(background.span, background.cadence, hc2, sh),
    )


def resolve_one_at_a_time(binaries, background, pta, *, snr_threshold, h_threshold, snr_function=None,
                          **snr_options):
    """The paper's procedure, literally (reference for tests and benchmarks; slow).

    In rank order, compute each remaining candidate's SNR (``snr_function(source, pta, background,
    **snr_options)``, default :func:`eccpta.snr.snr`; background minus resolved sources minus
    itself); resolve the first one above threshold, subtract it, and start again from the top.
    Returns the sorted row positions of the resolved binaries.
    """
    from .snr import snr as default_snr

    snr = snr_function or default_snr
    cand = np.flatnonzero(binaries["h"].to_numpy(float) > h_threshold)
    cand = list(cand[np.argsort(-rank_strain(binaries.iloc[cand]), kind="stable")])
    current, resolved = background, []
    while True:
        for j in cand:
            row = binaries.iloc[j]
            own = current.without(row.zeta, row.fk, row.e, row.inc, nmax_factor=snr_options.get("nmax_factor", 4.0))
            if snr({k: row[k] for k in SOURCE_KEYS}, pta, own, **snr_options) > snr_threshold:
                resolved.append(int(j))
                cand.remove(j)
                current = own
                break
        else:
            return sorted(resolved)


def rank_strain(binaries):
    """Ranking amplitude of each binary: its n = 2 characteristic strain squared per unit span,
    (A^2 + B^2)/2 zeta^2 (2 pi f_k)^(4/3) g(2, e) 2 f_k (the factor T is common to all)."""
    return hc2_harmonic(
        binaries["zeta"].to_numpy(float), binaries["fk"].to_numpy(float), binaries["e"].to_numpy(float),
        binaries["inc"].to_numpy(float), 2, 1.0,
    )


def resolved_table(binaries, resolution):
    """The resolved binaries as a DataFrame: the input columns plus ``snr`` and ``f2`` = 2 f_k."""
    out = binaries.iloc[resolution.index].copy()
    out["snr"] = resolution.snr
    out["f2"] = 2 * out["fk"]
    return out.reset_index(drop=True)


#: defaults of the ``resolve`` config section (workflow/schemas/resolve.schema.yaml; a test checks
#: that they agree)
DEFAULTS = {
    "h_threshold": 6e-17,
    "snr_threshold": {"mpta": 3.0, "ska": 5.0, "ska_white": 5.0},
    "threshold_study": {
        "n_per_e0": 96,
        "array": "ska_white",
        "h_thresholds": [1e-17, 1.5e-17, 2e-17, 3e-17, 4e-17, 6e-17, 1e-16, 2e-16, 4e-16, 1e-15],
    },
    "convention_study": {"n_populations": 200, "arrays": ["mpta", "ska"]},
}
#: which binned background (span) each array uses
ARRAY_BACKGROUND = {"mpta": "mpta", "ska": "ska", "ska_white": "ska"}
#: the paper's headline N_res (abstract, Sect. 5.1, conclusions): median and 68% interval
PAPER_HEADLINE = {
    ("mpta", 0.0): (4, 2, 7),
    ("mpta", 0.9): (4, 2, 7),
    ("ska", 0.0): (30, 20, 41),
    ("ska", 0.9): (40, 25, 55),
}
#: the paper's SKA white-noise-only excess over SKA with red noise (Sect. 5.1: "~30%")
PAPER_WHITE_EXCESS = 0.30


def resolve_settings(config=None):
    """The ``resolve`` section with defaults filled in; raises ValueError naming a bad key."""
    section = merge_defaults((config or {}).get("resolve"), DEFAULTS, "resolve")
    require_positive(h_threshold=section["h_threshold"], **{f"snr_threshold.{k}": v for k, v in section["snr_threshold"].items()})
    return section


def _signal_conventions(config):
    """The SNR conventions of config ``signal`` (defaults if absent)."""
    sig = (config or {}).get("signal", {})
    conv = {k: sig[k] for k in ("subtract_t0", "harmonics_below_band", "harmonics_above_nyquist") if k in sig}
    return conv, float(sig.get("nmax_factor", 4.0)), sig.get("background_psd", "bin_centre")


def resolve_in_array(binaries, background, array, pta, config=None):
    """Resolve one population in one named array with the config's thresholds and conventions."""
    settings = resolve_settings(config)
    conventions, nmax_factor, psd = _signal_conventions(config)
    return resolve_sources(
        binaries, background, pta, snr_threshold=settings["snr_threshold"][array],
        h_threshold=settings["h_threshold"], background_psd=psd, nmax_factor=nmax_factor, **conventions,
    )


def resolve_population(model, e0, C, draw, array, *, config=None, pool=None):
    """The resolved binaries of population (model, e0, C, draw) in ``array``.

    Parameters
    ----------
    model, e0, C, draw
        As for :func:`eccpta.population.draw_population`.
    array : {"mpta", "ska", "ska_white"}
        The SKA pulsars are drawn with the population's seed entropy, so "ska" and "ska_white"
        share their pulsars and every population has its own draw.
    config : dict, optional
        Full config; package defaults otherwise.
    pool : MSPPool or path, optional
        SKA pool (default: the library's default pool).

    Returns
    -------
    pandas.DataFrame
        The columns of ``draw_population`` plus ``snr`` and ``f2``; deterministic, and the same
        as the workflow's (the faint binaries, which cannot be candidates, enter as their expected
        background: eccpta.draws).
    """
    from . import draws
    from .pta import array_from_config

    study = draws.study_config(config)
    dist = draws.population_distribution(model, e0, C, draw, config=config)
    seed = draws.population_seed(study, model, e0, C, draw)
    # as the workflow: the individual cells' binaries plus the faint cells' expected background
    pop = dist.sample(seed, part="individual")
    background = draws.population_backgrounds(pop, study, faint=dist.faint_backgrounds)[ARRAY_BACKGROUND[array]]
    seed = seed.entropy
    pta = array_from_config(array, (config or {}).get("arrays"), seed=seed, pool=pool)
    return resolved_table(pop, resolve_in_array(pop, background, array, pta, config))


def resolve_chunk(draws_h5, config, *, pool=None):
    """Resolve every population of a draws chunk file (eccpta.draws.write_chunk) in every array.

    Parameters
    ----------
    draws_h5 : path
        Chunk file: stored binaries (h >= the storage cut, which lies below h_threshold) and the
        binned backgrounds of all binaries of each population.
    config : dict
        Full config.
    pool : MSPPool or path, optional
        SKA pool.

    Returns
    -------
    nres : pandas.DataFrame
        One row per population and array: model, e0, C, draw, array, n_res, n_candidates, n_iterations.
    sources : pandas.DataFrame
        One row per resolved source: model, e0, C, draw, array, the population columns, snr, f2.
    harmonics : dict of ndarray
        Per-harmonic SNR^2 split of the resolved sources: ``n``, ``snr2`` (flattened) and
        ``offset`` (source k holds entries offset[k]:offset[k+1]).
    """
    import h5py
    import pandas as pd

    from . import draws
    from .msp_population import MSPPool
    from .pta import ARRAY_NAMES, array_from_config

    settings = resolve_settings(config)
    study = draws.study_config(config)
    if pool is not None and not isinstance(pool, MSPPool):
        pool = MSPPool.from_hdf5(pool)
    mpta_array = array_from_config("mpta", config.get("arrays"))
    with h5py.File(draws_h5, "r") as h5:
        e0, C = float(h5.attrs["e0"]), float(h5.attrs["C"])
        records = h5["populations"][()]
        backgrounds = {
            name: (h5[f"bg/{name}/hc2"][()], h5[f"bg/{name}/sh_vp"][()], float(h5[f"bg/{name}"].attrs["span"]),
                   float(h5[f"bg/{name}"].attrs["cadence"]))
            for name in set(ARRAY_BACKGROUND.values())
        }
    nres_rows, tables, n_all, snr2_all = [], [], [], []
    for k, rec in enumerate(records):
        model, draw = int(rec["model"]), int(rec["draw"])
        if float(rec["h_cut"]) > settings["h_threshold"]:
            raise ValueError(f"population (model={model}, draw={draw}) was stored above h >= {rec['h_cut']:g}, "
                             f"more than resolve.h_threshold = {settings['h_threshold']:g}")
        pop, _ = draws.read_population(draws_h5, model, draw)
        seed = draws.population_seed(study, model, e0, C, draw).entropy
        for array in ARRAY_NAMES:
            hc2, sh, span, cadence = backgrounds[ARRAY_BACKGROUND[array]]
            pta = mpta_array if array == "mpta" else array_from_config(array, config.get("arrays"), seed=seed, pool=pool)
            res = resolve_in_array(pop, Background(span, cadence, hc2[k], sh[k]), array, pta, config)
            ids = {"model": model, "e0": e0, "C": C, "draw": draw, "array": array}
            nres_rows.append({**ids, "n_res": int(res.index.size), "n_candidates": res.n_candidates,
                              "n_iterations": res.n_iterations})
            table = resolved_table(pop, res)
            for key, value in reversed(ids.items()):
                table.insert(0, key, value)
            tables.append(table)
            n_all.extend(res.harmonics)
            snr2_all.extend(res.snr2)
    sources = pd.concat(tables, ignore_index=True) if tables else pd.DataFrame()
    lengths = np.array([len(a) for a in n_all], dtype=np.int64)
    harmonics = {
        "n": np.concatenate(n_all).astype(np.int64) if n_all else np.zeros(0, np.int64),
        "snr2": np.concatenate(snr2_all) if snr2_all else np.zeros(0),
        "offset": np.concatenate([[0], np.cumsum(lengths)]),
    }
    return pd.DataFrame(nres_rows), sources, harmonics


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
    import pandas as pd

    rows = []
    for (array, e0), grp in nres.groupby(["array", "e0"], sort=True):
        values = grp["n_res"].to_numpy(float)
        paper = PAPER_HEADLINE.get((array, float(e0)), (np.nan, np.nan, np.nan))
        rows.append({"array": array, "e0": float(e0), "n_populations": int(values.size),
                     "median": float(np.median(values)), "p16": float(np.percentile(values, 16)),
                     "p84": float(np.percentile(values, 84)), "mean": float(values.mean()),
                     "paper_median": paper[0], "paper_p16": paper[1], "paper_p84": paper[2]})
    return pd.DataFrame(rows)


def write_resolved(path, sources, harmonics, provenance_record):
    """Write resolved sources of several :func:`resolve_chunk` calls to one HDF5 file, atomically.

    Layout: group ``sources`` (one dataset per column; ``array`` as bytes), group ``harmonics``
    with ``n``, ``snr2`` and ``offset`` (source k's harmonics are entries offset[k]:offset[k+1]),
    root attribute ``provenance`` (JSON).
    """
    import json

    import h5py
    import pandas as pd

    from .provenance import atomic_output

    table = pd.concat(sources, ignore_index=True) if sources else pd.DataFrame()
    n = [h["n"] for h in harmonics]
    snr2 = [h["snr2"] for h in harmonics]
    lengths = np.concatenate([np.diff(h["offset"]) for h in harmonics]) if harmonics else np.zeros(0, np.int64)
    with atomic_output(path) as tmp:
        with h5py.File(tmp, "w") as h5:
            h5.attrs["provenance"] = json.dumps(provenance_record, sort_keys=True, default=str)
            grp = h5.create_group("sources")
            for col in table.columns:
                values = table[col].to_numpy()
                grp.create_dataset(col, data=values.astype("S16") if values.dtype == object else values)
            h5.create_dataset("harmonics/n", data=np.concatenate(n) if n else np.zeros(0, np.int64))
            h5.create_dataset("harmonics/snr2", data=np.concatenate(snr2) if snr2 else np.zeros(0))
            h5.create_dataset("harmonics/offset", data=np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64))


def read_resolved(path):
    """The resolved sources (DataFrame) and their per-harmonic (n, snr2) lists from :func:`write_resolved`."""
    import h5py
    import pandas as pd

    with h5py.File(path, "r") as h5:
        table = pd.DataFrame({c: h5["sources"][c][()] for c in h5["sources"]})
        n, snr2, offset = (h5[f"harmonics/{k}"][()] for k in ("n", "snr2", "offset"))
    if "array" in table:
        table["array"] = table["array"].str.decode("ascii")
    split = [(n[a:b], snr2[a:b]) for a, b in zip(offset[:-1], offset[1:])]
    return table, split
