# Orbital evolution and the Monte-Carlo MBHB populations (paper Sect. 4.1; docs/populations.md):
# tracks per (C, e0), merger-rate densities per model chunk, one job per (model chunk, C) drawing
# all its populations at every e0 (one draws file per e0), and the study summaries.

# Each rule gets exactly the settings its script reads (Snakemake reruns a job whose params
# change): the draws read only the span and cadence of the arrays and two signal keys, so a new
# pulsar noise or SNR convention reruns the resolving, never the ~40 min of draws. A custom array
# enters only with a span and cadence that neither the MPTA nor the SKA has, under the name of its
# background (eccpta.settings.draw_settings), so renaming it or changing its table reruns no draws.
_TIMING = ("span_yr", "cadence_days")
_DRAW_ARRAYS = {a: {k: config["arrays"][a][k] for k in _TIMING} for a in ("mpta", "ska")}
_EXTRA_BACKGROUNDS = {}
for _name, _key in background_keys(config["arrays"]).items():
    if _name in CUSTOM and _key not in _DRAW_ARRAYS:
        _EXTRA_BACKGROUNDS.setdefault(_key, {k: CUSTOM[_name][k] for k in _TIMING})
_DRAW_SECTIONS = {
    "seed": config["seed"],
    "populations": config["populations"],
    "population_models": {k: config["population_models"][k] for k in ("cosmology", "z_max")},
    "signal": {k: config["signal"][k] for k in ("nmax_factor", "threshold_definition")},
    "arrays": _DRAW_ARRAYS | ({"custom": _EXTRA_BACKGROUNDS} if _EXTRA_BACKGROUNDS else {}),
}


wildcard_constraints:
    pchunk=r"\d+",
    e0=r"[0-9.]+",
    C=r"[0-9.e+-]+",


rule population_tracks:
    output:
        results("populations/tracks/C~{C}_e0~{e0}.h5"),
    log:
        results("logs/populations/tracks_C~{C}_e0~{e0}.log"),
    benchmark:
        results("benchmarks/population_tracks/C~{C}_e0~{e0}.tsv")
    params:
        C=lambda wc: CN[wc.C],
        e0=lambda wc: E0[wc.e0],
        sections={k: _DRAW_SECTIONS[k] for k in ("populations", "population_models")},
    script:
        "../scripts/population_tracks.py"


rule population_density:
    input:
        models=config["populations"]["models_csv"],
    output:
        results("populations/density/chunk~{pchunk}.h5"),
    log:
        results("logs/populations/density_chunk~{pchunk}.log"),
    benchmark:
        results("benchmarks/population_density/chunk~{pchunk}.tsv")
    params:
        models=lambda wc: POP_CHUNKS[int(wc.pchunk)],
        sections={k: config[k] for k in ("populations", "population_models")},
    script:
        "../scripts/population_density.py"


rule population_draws:
    input:
        density=results("populations/density/chunk~{pchunk}.h5"),
        tracks=lambda wc: tracks_files(wc.C),
    output:
        h5=[draws_file("{pchunk}", "{C}", e) for e in E0],
        csv=[draws_file("{pchunk}", "{C}", e, ext="csv") for e in E0],
    log:
        results("logs/populations/draws_chunk~{pchunk}_C~{C}.log"),
    benchmark:
        results("benchmarks/population_draws/chunk~{pchunk}_C~{C}.tsv")
    params:
        C=lambda wc: CN[wc.C],
        e0=[E0[e] for e in E0],
        sections=_DRAW_SECTIONS,
    script:
        "../scripts/population_draws.py"


rule population_summary:
    input:
        h5=all_draws_files(),
        csv=all_draws_files(ext="csv"),
    output:
        distributions=results("populations/summary/distributions.csv"),
        populations=results("populations/summary/populations.csv"),
        a_yr=results("populations/summary/a_yr.csv"),
        background=results("populations/summary/mean_background.h5"),
        provenance=results("populations/summary/summary.json"),
    log:
        results("logs/populations/summary.log"),
    script:
        "../scripts/population_summary.py"


ALL_TARGETS.extend(
    [
        rules.population_summary.output.distributions,
        rules.population_summary.output.populations,
        rules.population_summary.output.a_yr,
        rules.population_summary.output.background,
    ]
)
