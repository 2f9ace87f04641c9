"""Which modelling choices carry the headline numbers: the robustness study.

Each *variant* is the study's baseline with exactly one *switch* changed (:data:`SWITCHES`): how
the library reaches the measured amplitude (``population_models.calibration``, ``calibration_by``,
``selection``), the SKA red noise (off, or its amplitude scaled), the C grid (one C value alone)
and the library split by one ingredient (GSMF slot, pair-fraction slot, MBH-bulge relation, merger
timescale). Every variant resolves the same seeded subsample: model ids ``robustness.models``, e0
in ``robustness.e0_values``, C in ``robustness.C_values`` and draws ``robustness.draws``, each
population with the study's seed ``SeedSequence([seed, model, e0 index, C index, draw])``
(:func:`eccpta.population.distribution.population_seed`), so a variant that keeps the library draws
exactly the baseline's binaries. Variants that share a library (the same ``population_models``
switches) share its draws: each library is built and drawn once (:func:`library_populations`), and
the variants are selections of its resolved sources.

A population is drawn as the workflow draws it (the binaries of its individual cells, with the
study's storage cut :func:`eccpta.population.draws.storage_cut`, and the faint cells' expected
background), so the baseline's populations are the study's own, and resolved in the MPTA and in
the variant's SKA with every preset of ``robustness.presets``.
"""

from __future__ import annotations

import contextlib
import json
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pandas as pd
from threadpoolctl import threadpool_limits

from ..population.diagnostics import frequency_drift
from ..population.distribution import (
    Distribution,
    model_density,
    model_tracks,
    population_backgrounds,
    population_seed,
)
from ..population.draws import a_yr_from_background, storage_cut
from ..population.galaxies import gsmf_library, merger_timescale_library, pair_fraction_library
from ..population.mbh_relations import mbh_relation_library
from ..population.model_library import build_library
from ..settings import StudySettings, population_models_settings
from ..signal.background import Background
from .iterate import resolved_table
from .study import resolve_in_array

__all__ = [
    "SWITCHES",
    "baseline_switches",
    "study_variants",
    "config_diff",
    "library_populations",
    "variant_rows",
    "robustness_study",
]

#: the switches a variant can change, with what each means
SWITCHES = {
    "population_models.selection": "library selection (band | measured)",
    "population_models.calibration": "calibration to the measured amplitude (measured | none)",
    "population_models.calibration_by": "how the calibration reaches it (density | mbh_mass)",
    "population_models.pair_fraction_substitutes": "values for the substituted pair fractions (mundy2017 | man2012)",
    "population_models.local_gsmf": "GSMF below z = 0.2 of the binned surveys (bell2003 | chen2019)",
    "arrays.ska.red_noise_scale": "SKA red-noise amplitude factor (0: white noise only)",
    "C_values": "C values of the subsample",
    "library.gsmf": "models of one GSMF slot only (all: every model)",
    "library.pair_fraction": "models of one pair-fraction slot only (all: every model)",
    "library.mbh_relation": "models of one MBH-bulge relation only (all: every model)",
    "library.merger_timescale": "models of one merger-timescale prescription only (all: every model)",
}
#: the ingredient libraries of the split switches (``library.<column>``)
SPLITS = {
    "gsmf": gsmf_library,
    "pair_fraction": pair_fraction_library,
    "mbh_relation": mbh_relation_library,
    "merger_timescale": merger_timescale_library,
}
#: the library-building switches (variants equal in these share a library and its draws)
LIBRARY_SWITCHES = tuple(k for k in SWITCHES if k.startswith("population_models."))


def baseline_switches(config, robustness) -> dict:
    """The baseline's value of every switch: the config's library settings, the SKA as configured
    (scale 1), ``robustness.C_values`` and the whole library."""
    pm = population_models_settings(config.get("population_models"))
    return {
        "population_models.selection": pm.selection,
        "population_models.calibration": pm.calibration,
        "population_models.calibration_by": pm.calibration_by,
        "population_models.pair_fraction_substitutes": pm.pair_fraction_substitutes,
        "population_models.local_gsmf": pm.local_gsmf,
        "arrays.ska.red_noise_scale": 1.0,
        "C_values": tuple(float(c) for c in robustness["C_values"]),
        **{f"library.{col}": "all" for col in SPLITS},
    }


def _alternatives(base, robustness):
    """(variant name, switch, value) of every one-switch change of the baseline."""
    other = {  # the other value of each two-valued library switch
        "selection": {"band": "measured", "measured": "band"},
        "calibration": {"measured": "none", "none": "measured"},
        "calibration_by": {"density": "mbh_mass", "mbh_mass": "density"},
        "pair_fraction_substitutes": {"mundy2017": "man2012", "man2012": "mundy2017"},
        "local_gsmf": {"bell2003": "chen2019", "chen2019": "bell2003"},
    }
    out = []
    for name, values in other.items():
        v = values[base[f"population_models.{name}"]]
        out.append((f"{name}_{v}", f"population_models.{name}", v))
    factor = float(robustness["red_noise_factor"])
    out += [
        ("ska_white", "arrays.ska.red_noise_scale", 0.0),
        (f"ska_red_x{factor:g}", "arrays.ska.red_noise_scale", factor),
    ]
    if len(base["C_values"]) > 1:
        out += [(f"C_{c:g}", "C_values", (c,)) for c in base["C_values"]]
    out += [(f"{col}_{k}", f"library.{col}", k) for col, lib in SPLITS.items() for k in lib()]
    return out


def study_variants(config, robustness) -> dict:
    """``{name: switches}`` of the baseline and every variant of ``robustness.variants`` (null:
    all), each a complete setting of :data:`SWITCHES`, in a fixed order (baseline first)."""
    base = baseline_switches(config, robustness)
    variants = {"baseline": dict(base)}
    for name, key, value in _alternatives(base, robustness):
        variants[name] = {**base, key: value}
    wanted = robustness.get("variants")
    if wanted is not None:
        unknown = [v for v in wanted if v not in variants]
        if unknown:
            raise ValueError(f"robustness.variants: unknown variant(s) {unknown}; known: {list(variants)}")
        variants = {k: v for k, v in variants.items() if k == "baseline" or k in wanted}
    return variants


def config_diff(base, switches) -> dict:
    """``{switch: [baseline value, variant value]}`` of the switches that differ."""
    return {k: [_plain(base[k]), _plain(v)] for k, v in switches.items() if _plain(base[k]) != _plain(v)}


def _plain(v):
    return list(v) if isinstance(v, tuple) else v


def _ska_arrays(settings, seed, scales, pool):
    """``{scale: (threshold array name, PTA)}`` of the SKA draw of a population's ``seed``."""
    out = {}
    red = settings.arrays.array("ska", seed=seed, pool=pool)
    for s in scales:
        if s == 0:
            out[s] = ("ska_white", red.white_only())
        elif s == 1:
            out[s] = ("ska", red)
        else:
            out[s] = ("ska", red.red_noise_scaled(s))
    return out


def _model_task(args):
    """Draw and resolve every population of the models of one model key (a worker's job): the
    key's merger-rate density is computed once and scaled by each library's ``density_scale``,
    and so are the faint cells' expected backgrounds (linear in the density), computed for the
    first instance (the baseline's, when it has the key) and scaled for the others.
    Returns ``[(pops, tables)]``, one per instance of ``instances``."""
    settings, presets, model_key, instances, e0_values, C_values, draws, pool = args
    dens = model_density(model_key, settings.draws)
    faint = {}
    return [
        _model_populations(
            settings, presets, model_id, dens, float(scale), e0_values, C_values, draws, scales, pool, faint
        )
        for model_id, scale, scales in instances
    ]


def _faint_backgrounds(dist, scale, key, shared):
    """The faint backgrounds of ``dist`` (density x ``scale``): computed, or those of ``shared[key] =
    (scale_0, backgrounds)`` (the same density at another scale) times scale / scale_0."""
    if key not in shared:
        shared[key] = (scale, dist.faint_backgrounds)
        return shared[key][1]
    scale0, bgs = shared[key]
    if scale == scale0:
        return bgs
    r = scale / scale0
    return {k: Background(b.span, b.cadence, b.hc2 * r, b.sh_vp * r) for k, b in bgs.items()}


def _model_populations(
    settings, presets, model_id, dens, density_scale, e0_values, C_values, draws, scales, pool, faint
):
    """Draw and resolve every population of one model of density ``dens`` x ``density_scale`` (see
    :func:`library_populations`); ``faint``: the faint backgrounds of the key's other instances
    (:func:`_faint_backgrounds`), updated."""
    study = settings.draws
    dens = dens * density_scale
    mpta = settings.arrays.array("mpta")
    by_preset = {p: settings.with_conventions(p) for p in presets}
    pops, tables = [], []
    for C in C_values:
        for e0 in e0_values:
            tracks, dists = _tracks(C, e0, study), {}
            for draw in draws:
                cut = storage_cut(study, e0, C, draw)
                if cut not in dists:
                    dists[cut] = Distribution(dens, tracks, study, h_individual=cut)
                dist = dists[cut]
                seed = population_seed(study, model_id, e0, C, draw)
                pop = dist.sample(seed, part="individual")
                bgs = population_backgrounds(
                    pop, study, faint=_faint_backgrounds(dist, density_scale, (C, e0, cut), faint)
                )
                ids = {"model": int(model_id), "e0": float(e0), "C": float(C), "draw": int(draw)}
                a_yr = a_yr_from_background(bgs["ska"], study.populations.a_yr_f_max)
                arrays = {("mpta", 1.0): ("mpta", mpta)}
                arrays.update({("ska", s): a for s, a in _ska_arrays(settings, seed.entropy, scales, pool).items()})
                for preset, st in by_preset.items():
                    for (array, scale), (name, pta) in arrays.items():
                        res = resolve_in_array(pop, bgs[st.arrays.background(name)], name, pta, st)
                        row = {**ids, "preset": preset, "array": array, "red_noise_scale": scale}
                        pops.append(
                            {**row, "A_yr": a_yr, "n_res": int(res.index.size), "n_candidates": res.n_candidates}
                        )
                        t = resolved_table(pop, res)[["mc", "q", "z", "fk", "e", "f2", "snr"]]
                        tables.append(t.assign(**row))
    return pops, tables


#: tracks {(C, e0, study): Tracks} of this process: computed once (:func:`_tracks`) or given to
#: each worker of the study by :func:`_share_tracks`
_TRACKS = {}


def _tracks(C, e0, study):
    """Tracks of (C, e0), cached per process."""
    key = (float(C), float(e0), study)
    if key not in _TRACKS:
        _TRACKS[key] = model_tracks(C, e0, study)
    return _TRACKS[key]


def _share_tracks(tracks):
    """Worker initializer: ``tracks`` {(C, e0, study): Tracks} become this process's cache."""
    _TRACKS.update(tracks)


def _compute_tracks(args):
    """:func:`model_tracks` of (C, e0, study) (a worker's job)."""
    return model_tracks(*args)


def _library_models(section):
    """The models.csv rows of the library of a ``population_models`` section."""
    return build_library(population_models_settings(section))[1]


def _build_libraries(sections, executor):
    """The models.csv rows of the library of each section: on the pool's workers, except that a
    library calibrated by MBH mass is built here with its per-model root-finds on the pool (they
    are most of the time of all the libraries); in this process without a pool."""
    if executor is None:
        return [_library_models(s) for s in sections]
    settings = [population_models_settings(s) for s in sections]
    by_mass = [st.calibration == "measured" and st.calibration_by == "mbh_mass" for st in settings]
    pending = {j: executor.submit(_library_models, s) for j, (s, m) in enumerate(zip(sections, by_mass)) if not m}
    here = {j: build_library(st, map=executor.map)[1] for j, (st, m) in enumerate(zip(settings, by_mass)) if m}
    return [here[j] if j in here else pending[j].result() for j in range(len(sections))]


def _model_tasks(settings, libraries, robustness, pool):
    """The :func:`_model_task` arguments of the models of every library, one per model key (the
    largest first), and ``[(library, model id)]`` of each task's instances.

    ``libraries``: ``[(models, scales)]``, a library's models.csv rows and its SKA red-noise scales."""
    by_key = {}
    for lib, (models, scales) in enumerate(libraries):
        ids = robustness["models"] if robustness["models"] is not None else range(len(models))
        for i in ids:
            m = models[int(i)]
            by_key.setdefault(m["model_key"], []).append(
                (lib, int(m["model_id"]), float(m["density_scale"]), tuple(scales))
            )
    common = tuple(tuple(robustness[k]) for k in ("e0_values", "C_values", "draws"))
    tasks, owners = [], []
    for key, inst in sorted(by_key.items(), key=lambda kv: -sum(len(i[3]) for i in kv[1])):
        tasks.append((settings, tuple(robustness["presets"]), key, [i[1:] for i in inst], *common, pool))
        owners.append([(i[0], i[1]) for i in inst])
    return tasks, owners


def library_populations(settings, libraries, robustness, *, pool=None, executor=None, log=None):
    """Draw and resolve the subsample of several libraries, every library's models at once.

    Parameters
    ----------
    settings : StudySettings
    libraries : list of (list of dict, sequence of float)
        Per library, its models.csv rows (:func:`eccpta.population.model_library.build_library`)
        and the SKA red-noise scales to resolve with (0: white noise only).
    robustness : dict
        The ``robustness`` section (models, e0_values, C_values, draws, presets).
    executor : concurrent.futures.Executor, optional
        Runs one model key per task (the result does not depend on it); default: in this process.
    log : file, optional
        A line per tenth of the tasks done.

    Returns
    -------
    list of (populations, sources), one per library
        populations (DataFrame): per population (model, e0, C, draw) and (preset, array,
        red_noise_scale), A_yr (of the population's SKA background), n_res and n_candidates;
        sources (DataFrame): the resolved sources, model, e0, C, draw, preset, array,
        red_noise_scale, mc, q, z, fk, e, f2, snr; the rows of each library in the order of its model ids.
    """
    tasks, owners = _model_tasks(settings, libraries, robustness, pool)
    results = executor.map(_model_task, tasks) if executor is not None else map(_model_task, tasks)
    done = {}
    for k, (owner, result) in enumerate(zip(owners, results), start=1):
        done.update(zip(owner, result))
        if log is not None and (10 * k) // len(tasks) > (10 * (k - 1)) // len(tasks):
            print(f"{k} of {len(tasks)} model keys drawn and resolved", file=log, flush=True)
    out = []
    for lib, (models, _) in enumerate(libraries):
        ids = robustness["models"] if robustness["models"] is not None else range(len(models))
        per_model = [done[(lib, int(models[int(i)]["model_id"]))] for i in ids]
        pops = pd.DataFrame([r for p, _ in per_model for r in p])
        tables = [t for _, ts in per_model for t in ts]
        out.append((pops, pd.concat(tables, ignore_index=True) if tables else pd.DataFrame()))
    return out


def _median(v):
    v = np.asarray(v, dtype=float)
    return float(np.median(v)) if v.size else np.nan


def _ratio(hi, lo):
    """mean(hi)/mean(lo) of two independent samples and its delta-method standard error,
    sqrt(var_hi/(n_hi m_lo^2) + m_hi^2 var_lo/(n_lo m_lo^4)) (NaN for fewer than 2 values or m_lo = 0)."""
    hi, lo = np.asarray(hi, float), np.asarray(lo, float)
    if hi.size < 2 or lo.size < 2 or lo.mean() == 0:
        return np.nan, np.nan
    m_hi, m_lo = hi.mean(), lo.mean()
    se2 = hi.var(ddof=1) / (hi.size * m_lo**2) + m_hi**2 * lo.var(ddof=1) / (lo.size * m_lo**4)
    return float(m_hi / m_lo), float(np.sqrt(se2))


def variant_rows(name, switches, base, library_models, pops, sources, robustness, spans):
    """The robustness.csv rows of one variant (one per preset): see :func:`robustness_study`."""
    from ..report.headline import redshift_peak

    keep = pd.Series(True, index=pd.RangeIndex(len(library_models)))
    lib = pd.DataFrame(library_models).set_index("model_id")
    for col in SPLITS:
        if switches[f"library.{col}"] != "all":
            keep &= (lib[col] == switches[f"library.{col}"]).to_numpy()
    models = set(lib.index[keep.to_numpy()])
    cs = {float(c) for c in switches["C_values"]}
    scale = float(switches["arrays.ska.red_noise_scale"])

    def select(t):
        return t[t["model"].isin(models) & t["C"].isin(cs)]

    p_all, s_all = select(pops), select(sources) if len(sources) else sources
    a_yr = p_all.drop_duplicates(["model", "e0", "C", "draw"])
    e0s = sorted(float(e) for e in robustness["e0_values"])
    rows = []
    for preset in robustness["presets"]:
        row = {
            "variant": name,
            "preset": preset,
            "config_diff": json.dumps(config_diff(base, switches), sort_keys=True),
            "n_models": len(models & {int(m) for m in a_yr["model"]}),
            "n_populations": int(len(a_yr)),
            "A_yr_library_median": _median(lib.loc[sorted(models & set(a_yr["model"])), "A_yr"].astype(float)),
            "A_yr_populations_median": _median(a_yr["A_yr"]),
        }
        for array in ("mpta", "ska"):
            sc = 1.0 if array == "mpta" else scale
            p = p_all[(p_all["preset"] == preset) & (p_all["array"] == array) & (p_all["red_noise_scale"] == sc)]
            if array == "ska":
                row["candidates_mean"] = float(p["n_candidates"].mean()) if len(p) else np.nan
            for e0 in e0s:
                n = p[np.isclose(p["e0"], e0)]["n_res"]
                row[f"nres_median_{array}_e0_{e0:g}"] = _median(n)
                row[f"nres_mean_{array}_e0_{e0:g}"] = float(n.mean()) if len(n) else np.nan
            lo, hi = (p[np.isclose(p["e0"], e)]["n_res"] for e in (e0s[0], e0s[-1]))
            row[f"e0_ratio_{array}"], row[f"e0_ratio_se_{array}"] = _ratio(hi, lo)
            s = s_all[(s_all["preset"] == preset) & (s_all["array"] == array) & (s_all["red_noise_scale"] == sc)]
            row[f"n_sources_{array}"] = int(len(s))
            row[f"median_log10_mc_{array}"] = _median(np.log10(s["mc"])) if len(s) else np.nan
            row[f"median_z_{array}"] = _median(s["z"]) if len(s) else np.nan
            row[f"peak_z_{array}"] = redshift_peak(s["z"].to_numpy(float)) if len(s) else np.nan
            row[f"median_log10_f2_{array}"] = _median(np.log10(s["f2"])) if len(s) else np.nan
            row[f"frac_e_below_0.6_{array}"] = float((s["e"] < 0.6).mean()) if len(s) else np.nan
            if array == "ska":
                d_f = frequency_drift(s["mc"], s["z"], s["fk"], s["e"], spans["ska"]) if len(s) else np.zeros(0)
                row["frac_D_f_above_1_ska"] = float((d_f > 1).mean()) if len(s) else np.nan
        rows.append(row)
    return rows


def robustness_study(config, robustness, *, pool=None, tracks=None, workers=1, log=None):
    """The robustness table: one row per (variant, preset).

    Parameters
    ----------
    config : dict
        The full config (its ``population_models`` section is the baseline library).
    robustness : dict
        The ``robustness`` section: ``models`` (ids; null = all), ``e0_values``, ``C_values``,
        ``draws``, ``presets``, ``variants`` (null = all), ``red_noise_factor``.
    pool : path or MSPPool, optional
    tracks : mapping, optional
        ``{(C, e0): Tracks}`` of the study (e.g. its stored tracks files); the missing ones are computed.
    workers : int
        Processes, shared by every library (each gets the tracks); 1: this process.
    log : file, optional

    Returns
    -------
    table : pandas.DataFrame
        Columns variant, preset, config_diff (JSON ``{switch: [baseline, variant]}``), n_models,
        n_populations, A_yr_library_median (models.csv A_yr of the models used), A_yr_populations_median
        (the drawn populations' SKA-background A_yr), candidates_mean (binaries with h > h_th per
        population), per array (mpta, ska) and e0: nres_median_, nres_mean_; per array: e0_ratio_
        (mean N_res at the largest e0 over the smallest) and its standard error e0_ratio_se_,
        n_sources_, median_log10_mc_ [Msun], median_z_, peak_z_ (the redshift histogram's peak,
        0.05 bins), median_log10_f2_ [Hz], frac_e_below_0.6_; frac_D_f_above_1_ska.
    sources : pandas.DataFrame
        Every resolved source of every library (with a ``library`` column).
    """
    settings = StudySettings.parse(config)
    study = settings.draws
    variants = study_variants(config, robustness)
    base = variants["baseline"]
    spans = {name: t.span for name, t in settings.arrays.timing}
    by_library = {}
    for name, sw in variants.items():
        by_library.setdefault(tuple(sw[k] for k in LIBRARY_SWITCHES), []).append(name)
    switches = [dict(zip(LIBRARY_SWITCHES, k)) for k in by_library]
    sections = [
        {**config.get("population_models", {}), **{k.split(".")[1]: v for k, v in sw.items()}} for sw in switches
    ]
    given = {(float(C), float(e0)): t for (C, e0), t in (tracks or {}).items()}
    todo = [
        (float(C), float(e0), study)
        for C in robustness["C_values"]
        for e0 in robustness["e0_values"]
        if (float(C), float(e0)) not in given
    ]
    # the libraries and the missing tracks first, then every library's models at once, each worker
    # holding every track
    with _executor(workers) as ex:
        models = _build_libraries(sections, ex)
        given.update({k[:2]: t for k, t in zip(todo, (ex.map if ex else map)(_compute_tracks, todo))})
    shared = {(C, e0, study): t for (C, e0), t in given.items()}
    libraries = [
        (m, sorted({float(variants[n]["arrays.ska.red_noise_scale"]) for n in names}))
        for m, names in zip(models, by_library.values())
    ]
    if workers > 1:
        with _executor(workers, initializer=_share_tracks, initargs=(shared,)) as ex:
            drawn = library_populations(settings, libraries, robustness, pool=pool, executor=ex, log=log)
    else:
        saved = dict(_TRACKS)
        _share_tracks(shared)
        try:
            drawn = library_populations(settings, libraries, robustness, pool=pool, log=log)
        finally:
            _TRACKS.clear()
            _TRACKS.update(saved)
    rows, all_sources = [], []
    for sw, names, lib_models, (pops, sources) in zip(switches, by_library.values(), models, drawn):
        if log is not None:
            print(f"library {sw}: {len(pops)} rows, {len(sources)} sources", file=log, flush=True)
        for n in names:
            rows.extend(variant_rows(n, variants[n], base, lib_models, pops, sources, robustness, spans))
        if len(sources):
            all_sources.append(sources.assign(library=json.dumps(sw, sort_keys=True)))
    order = {n: i for i, n in enumerate(variants)}
    table = pd.DataFrame(rows).sort_values(
        ["variant", "preset"], key=lambda c: c.map(order) if c.name == "variant" else c
    )
    return table.reset_index(drop=True), (pd.concat(all_sources, ignore_index=True) if all_sources else pd.DataFrame())


def _executor(workers, initializer=None, initargs=()):
    """A process pool of ``workers`` (> 1) whose processes each run ``initializer(*initargs)`` and
    one BLAS thread (:func:`_single_blas_thread`), else a context holding None (work in this process)."""
    if workers <= 1:
        return contextlib.nullcontext()
    return ProcessPoolExecutor(
        max_workers=int(workers), initializer=_single_blas_thread, initargs=(initializer, initargs)
    )


def _single_blas_thread(initializer, initargs):
    """Worker initializer: one BLAS thread per process, then ``initializer(*initargs)``.

    The workers are the study's parallelism: Snakemake gives the job's thread count to BLAS too
    (OPENBLAS_NUM_THREADS), and two processes of two BLAS threads on two cores spend more time
    waiting for each other than computing (the timing preset's SNRs are mostly BLAS). One thread
    also makes a worker's results independent of the machine's core count."""
    threadpool_limits(limits=1, user_api="blas")
    if initializer is not None:
        initializer(*initargs)
