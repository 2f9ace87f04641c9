# Resolving individual binaries (paper Sect. 4.3; docs/resolve.md): one job per (model chunk, C)
# resolves all populations of its draws files (every e0) in the MPTA, the SKA, the SKA with
# white noise only and every custom array (arrays.custom). Rerunning it after a change of
# thresholds, conventions or a custom array's table keeps the draws.

# what the resolve and Fisher scripts read: seeds and the e0/C grids (population seeds), the
# signal conventions, the arrays and the candidate and SNR thresholds (and the subsample); the h_th
# and convention studies also their own settings, and only the built-in arrays they resolve in (so
# a custom array reruns neither)
_RESOLVE_SECTIONS = {
    "seed": config["seed"],
    "populations": {k: config["populations"][k] for k in ("e0_values", "C_values")},
    "signal": config["signal"],
    # arrays.custom only when it holds arrays (an empty one leaves the params, and the outputs, as they were)
    "arrays": {k: v for k, v in config["arrays"].items() if k != "custom" or v},
    "resolve": {k: config["resolve"][k] for k in ("h_threshold", "snr_threshold", "subsample")},
}
_STUDY_SECTIONS = {
    **_RESOLVE_SECTIONS,
    "arrays": {k: v for k, v in config["arrays"].items() if k != "custom"},
    "resolve": {k: v for k, v in config["resolve"].items() if k != "posterior"},
}

# The presets (common.smk PRESETS) write side by side in results/resolve/<preset>/.


wildcard_constraints:
    conventions="paper|corrected|timing",


rule resolve_chunk:
    input:
        draws=chunk_draws_files,
        sources=chunk_draw_sources,
        pool=rules.arrays_ska_pool.output.pool,
        tables=CUSTOM_TABLES,
    output:
        h5=results("resolve/{conventions}/chunk~{pchunk}_C~{C}.h5"),
        csv=results("resolve/{conventions}/nres_chunk~{pchunk}_C~{C}.csv"),
        candidates=results("resolve/{conventions}/candidates_chunk~{pchunk}_C~{C}.csv"),
    log:
        results("logs/resolve/{conventions}/chunk~{pchunk}_C~{C}.log"),
    benchmark:
        results("benchmarks/resolve_chunk/{conventions}/chunk~{pchunk}_C~{C}.tsv")
    params:
        sections=_RESOLVE_SECTIONS,
        # the headline preset: every population (or resolve.draws); the others: the subsample
        draws=lambda wc: (
            config["resolve"]["draws"] if wc.conventions == HEADLINE else config["resolve"]["subsample"]["draws"]
        ),
    script:
        "../scripts/resolve_chunk.py"


rule resolve_summary:
    input:
        csv=lambda wc: [f"{RESULTS}/resolve/{wc.conventions}/nres_chunk~{k}_C~{c}.csv" for k in CHUNKS for c in CN],
    output:
        nres=results("resolve/{conventions}/nres.csv"),
        summary=results("resolve/{conventions}/nres_summary.csv"),
    log:
        results("logs/resolve/{conventions}/summary.log"),
    script:
        "../scripts/resolve_summary.py"


rule resolve_presets:
    """N_res per array and e0 in every preset, on all populations and on the subsample, beside
    the paper (table and Fig. 4 with the eccentricity distributions)."""
    input:
        nres=expand(results("resolve/{conventions}/nres.csv"), conventions=PRESETS),
        decomposition=results("resolve/e0_decomposition.csv"),
    output:
        table=results("resolve/nres_presets.csv"),
        png=report(results("figures/fig04_nres_vs_e0.png"), caption="../report/fig04.rst", category="Resolved sources"),
        pdf=results("figures/fig04_nres_vs_e0.pdf"),
    log:
        results("logs/resolve/presets.log"),
    params:
        presets=PRESETS,
        subsample_draws=config["resolve"]["subsample"]["draws"],
    script:
        "../scripts/resolve_presets.py"


rule resolve_e0_decomposition:
    """Candidates and resolved sources per population in bins of f_k and Mc (the e0 trend)."""
    input:
        unpack(lambda wc: per_preset("resolved", resolved_files)),
        candidates=[results(f"resolve/{HEADLINE}/candidates_chunk~{k}_C~{c}.csv") for k in CHUNKS for c in CN],
    output:
        table=results("resolve/e0_decomposition.csv"),
    log:
        results("logs/resolve/e0_decomposition.log"),
    params:
        presets=PRESETS,
        subsample_draws=config["resolve"]["subsample"]["draws"],
        arrays=ARRAYS,
    script:
        "../scripts/resolve_e0_decomposition.py"


ALL_TARGETS.extend(
    [rules.resolve_e0_decomposition.output.table]
    + expand(results("resolve/{conventions}/nres_summary.csv"), conventions=PRESETS)
    + [rules.resolve_presets.output.table, rules.resolve_presets.output.png]
)


# The h_th study (paper Fig. 3) on the deep-stored populations, and the convention study.
_DEEP_DRAWS = [
    draws_file(k, label(c), label(e))
    for k in CHUNKS
    for c in config["populations"]["deep_C_values"]
    for e in config["populations"]["deep_e0_values"]
    if label(c) in CN and label(e) in E0
]


rule resolve_threshold_study:
    input:
        draws=_DEEP_DRAWS,
        sources=draw_sources(),
        pool=rules.arrays_ska_pool.output.pool,
    output:
        table=results("resolve/threshold_study.csv"),
        summary=results("resolve/threshold_summary.csv"),
        png=report(results("figures/fig03_threshold.png"), caption="../report/fig03.rst", category="Resolved sources"),
        pdf=results("figures/fig03_threshold.pdf"),
    log:
        results("logs/resolve/threshold_study.log"),
    params:
        sections=_STUDY_SECTIONS,
    script:
        "../scripts/resolve_threshold_study.py"


rule resolve_convention_study:
    input:
        draws=all_draws_files(),
        sources=draw_sources(),
        pool=rules.arrays_ska_pool.output.pool,
    output:
        table=results("resolve/convention_study.csv"),
        summary=results("resolve/convention_summary.csv"),
    log:
        results("logs/resolve/convention_study.log"),
    params:
        sections=_STUDY_SECTIONS,
    script:
        "../scripts/resolve_convention_study.py"


ALL_TARGETS.extend(
    [
        rules.resolve_threshold_study.output.summary,
        rules.resolve_threshold_study.output.png,
        rules.resolve_convention_study.output.summary,
    ]
)
