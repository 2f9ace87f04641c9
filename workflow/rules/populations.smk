# Orbital evolution and the Monte-Carlo MBHB populations (paper Sect. 4.1; issue 5;
# docs/populations.md): tracks per (C, e0), merger-rate densities per model chunk, one job per
# (model chunk, e0, C) drawing all its populations, and the study summaries.
from eccpta.population.draws import chunk_models as _chunk_models
from eccpta.population.store import label as _label
from eccpta.settings import populations_settings as _populations_settings

# cross-field checks the schema cannot express (ranges, ordering); a bad value stops here
try:
    _POP = _populations_settings(config["populations"])
except ValueError as _err:
    raise WorkflowError(f"Invalid config section 'populations': {_err}") from None
_POP_CHUNKS = _chunk_models(
    {"populations": _POP}, config["population_models"]["n_models"]
)
_E0 = {_label(v): float(v) for v in _POP["e0_values"]}
_CN = {_label(v): float(v) for v in _POP["C_values"]}
# Each rule gets exactly the settings its script reads (Snakemake reruns a job whose params
# change): the draws read only the span and cadence of the arrays and two signal keys, so a new
# pulsar noise or SNR convention reruns the resolving, never the ~40 min of draws.
_DRAW_SECTIONS = {
    "seed": config["seed"],
    "populations": config["populations"],
    "population_models": {k: config["population_models"][k] for k in ("cosmology", "z_max")},
    "signal": {k: config["signal"][k] for k in ("nmax_factor", "threshold_definition")},
    "arrays": {a: {k: config["arrays"][a][k] for k in ("span_yr", "cadence_days")} for a in ("mpta", "ska")},
}


wildcard_constraints:
    pchunk=r"\d+",
    e0=r"[0-9.]+",
    C=r"[0-9.e+-]+",


rule population_tracks:
    output:
        RESULTS + "/populations/tracks/C~{C}_e0~{e0}.h5",
    log:
        RESULTS + "/logs/populations/tracks_C~{C}_e0~{e0}.log",
    benchmark:
        RESULTS + "/benchmarks/population_tracks/C~{C}_e0~{e0}.tsv"
    params:
        C=lambda wc: _CN[wc.C],
        e0=lambda wc: _E0[wc.e0],
        sections={k: _DRAW_SECTIONS[k] for k in ("populations", "population_models")},
    script:
        "../scripts/populations_tracks.py"


rule population_density:
    input:
        models=config["populations"]["models_csv"],
    output:
        RESULTS + "/populations/density/chunk~{pchunk}.h5",
    log:
        RESULTS + "/logs/populations/density_chunk~{pchunk}.log",
    benchmark:
        RESULTS + "/benchmarks/population_density/chunk~{pchunk}.tsv"
    params:
        models=lambda wc: _POP_CHUNKS[int(wc.pchunk)],
        sections={k: config[k] for k in ("populations", "population_models")},
    script:
        "../scripts/populations_density.py"


rule population_draws:
    input:
        density=RESULTS + "/populations/density/chunk~{pchunk}.h5",
        tracks=RESULTS + "/populations/tracks/C~{C}_e0~{e0}.h5",
    output:
        h5=RESULTS + "/populations/draws/chunk~{pchunk}_C~{C}_e0~{e0}.h5",
        csv=RESULTS + "/populations/draws/chunk~{pchunk}_C~{C}_e0~{e0}.csv",
    log:
        RESULTS + "/logs/populations/draws_chunk~{pchunk}_C~{C}_e0~{e0}.log",
    benchmark:
        RESULTS + "/benchmarks/population_draws/chunk~{pchunk}_C~{C}_e0~{e0}.tsv"
    params:
        C=lambda wc: _CN[wc.C],
        e0=lambda wc: _E0[wc.e0],
        sections=_DRAW_SECTIONS,
    script:
        "../scripts/populations_draws.py"


_DRAW_JOBS = [
    (k, c, e) for k in range(len(_POP_CHUNKS)) for c in _CN for e in _E0
]


rule population_summary:
    input:
        h5=[
            f"{RESULTS}/populations/draws/chunk~{k}_C~{c}_e0~{e}.h5"
            for k, c, e in _DRAW_JOBS
        ],
        csv=[
            f"{RESULTS}/populations/draws/chunk~{k}_C~{c}_e0~{e}.csv"
            for k, c, e in _DRAW_JOBS
        ],
    output:
        distributions=RESULTS + "/populations/summary/distributions.csv",
        populations=RESULTS + "/populations/summary/populations.csv",
        a_yr=RESULTS + "/populations/summary/a_yr.csv",
        background=RESULTS + "/populations/summary/mean_background.h5",
        provenance=RESULTS + "/populations/summary/summary.json",
    log:
        RESULTS + "/logs/populations/summary.log",
    script:
        "../scripts/populations_summary.py"


ALL_TARGETS.extend(
    [
        rules.population_summary.output.distributions,
        rules.population_summary.output.populations,
        rules.population_summary.output.a_yr,
        rules.population_summary.output.background,
    ]
)
