# Resolving individual binaries (paper Sect. 4.3; docs/resolve.md): one job per (model chunk, C)
# resolves all populations of its draws files (every e0) in the MPTA, the SKA and the SKA with
# white noise only. Rerunning it after a change of thresholds or conventions keeps the draws.

# what the resolve and Fisher scripts read: seeds and the e0/C grids (population seeds), the
# signal conventions, the arrays and the candidate and SNR thresholds (and the subsample); the h_th
# and convention studies also their own settings
_RESOLVE_SECTIONS = {
    "seed": config["seed"],
    "populations": {k: config["populations"][k] for k in ("e0_values", "C_values")},
    "signal": config["signal"],
    "arrays": config["arrays"],
    "resolve": {k: config["resolve"][k] for k in ("h_threshold", "snr_threshold", "subsample")},
}
_STUDY_SECTIONS = {**_RESOLVE_SECTIONS, "resolve": config["resolve"]}


# The convention presets resolved: the headline preset (signal.conventions) on every population,
# each preset of resolve.subsample.conventions on the subsample (resolve.subsample.draws of every
# distribution); outputs side by side in results/resolve/<preset>/.
_HEADLINE = config["signal"]["conventions"]
_PRESETS = [_HEADLINE] + [c for c in config["resolve"]["subsample"]["conventions"] if c != _HEADLINE]


wildcard_constraints:
    conventions="paper|corrected|timing",


rule resolve_chunk:
    input:
        draws=lambda wc: [
            f"{RESULTS}/populations/draws/chunk~{wc.pchunk}_C~{wc.C}_e0~{e}.h5" for e in _E0
        ],
        pool=rules.arrays_ska_pool.output.pool,
    output:
        h5=RESULTS + "/resolve/{conventions}/chunk~{pchunk}_C~{C}.h5",
        csv=RESULTS + "/resolve/{conventions}/nres_chunk~{pchunk}_C~{C}.csv",
    log:
        RESULTS + "/logs/resolve/{conventions}/chunk~{pchunk}_C~{C}.log",
    benchmark:
        RESULTS + "/benchmarks/resolve_chunk/{conventions}/chunk~{pchunk}_C~{C}.tsv"
    params:
        sections=_RESOLVE_SECTIONS,
        # the headline preset: every population (or resolve.draws); the others: the subsample
        draws=lambda wc: config["resolve"]["draws"] if wc.conventions == _HEADLINE else config["resolve"]["subsample"]["draws"],
    script:
        "../scripts/resolve_chunk.py"


rule resolve_summary:
    input:
        csv=lambda wc: [
            f"{RESULTS}/resolve/{wc.conventions}/nres_chunk~{k}_C~{c}.csv"
            for k in range(len(_POP_CHUNKS))
            for c in _CN
        ],
    output:
        nres=RESULTS + "/resolve/{conventions}/nres.csv",
        summary=RESULTS + "/resolve/{conventions}/nres_summary.csv",
    log:
        RESULTS + "/logs/resolve/{conventions}/summary.log",
    script:
        "../scripts/resolve_summary.py"


rule resolve_presets:
    """N_res per array and e0 in every preset, on all populations and on the subsample, beside
    the paper (table and Fig. 4 with the eccentricity distributions)."""
    input:
        nres=expand(RESULTS + "/resolve/{conventions}/nres.csv", conventions=_PRESETS),
        decomposition=RESULTS + "/resolve/e0_decomposition.csv",
    output:
        table=RESULTS + "/resolve/nres_presets.csv",
        png=report(RESULTS + "/figures/fig04_nres_vs_e0.png", caption="../report/fig04.rst", category="Resolved sources"),
        pdf=RESULTS + "/figures/fig04_nres_vs_e0.pdf",
    log:
        RESULTS + "/logs/resolve/presets.log",
    params:
        presets=_PRESETS,
        subsample_draws=config["resolve"]["subsample"]["draws"],
    script:
        "../scripts/resolve_presets.py"


rule resolve_e0_decomposition:
    """Candidates and resolved sources per population in bins of f_k and Mc (the e0 trend)."""
    input:
        draws=[f"{RESULTS}/populations/draws/chunk~{k}_C~{c}_e0~{e}.h5" for k, c, e in _DRAW_JOBS],
        resolved=[
            f"{RESULTS}/resolve/{p}/chunk~{k}_C~{c}.h5"
            for p in _PRESETS
            for k in range(len(_POP_CHUNKS))
            for c in _CN
        ],
    output:
        table=RESULTS + "/resolve/e0_decomposition.csv",
    log:
        RESULTS + "/logs/resolve/e0_decomposition.log",
    params:
        presets=_PRESETS,
        h_threshold=config["resolve"]["h_threshold"],
        subsample_draws=config["resolve"]["subsample"]["draws"],
    script:
        "../scripts/resolve_e0_decomposition.py"


ALL_TARGETS.extend(
    [rules.resolve_e0_decomposition.output.table]
    + expand(RESULTS + "/resolve/{conventions}/nres_summary.csv", conventions=_PRESETS)
    + [rules.resolve_presets.output.table, rules.resolve_presets.output.png]
)


# The h_th study (paper Fig. 3) on the deep-stored populations, and the convention study.
_DEEP_DRAWS = [
    f"{RESULTS}/populations/draws/chunk~{k}_C~{_label(c)}_e0~{_label(e)}.h5"
    for k in range(len(_POP_CHUNKS))
    for c in config["populations"]["deep_C_values"]
    for e in config["populations"]["deep_e0_values"]
    if _label(c) in _CN and _label(e) in _E0
]


rule resolve_threshold_study:
    input:
        draws=_DEEP_DRAWS,
        pool=rules.arrays_ska_pool.output.pool,
    output:
        table=RESULTS + "/resolve/threshold_study.csv",
        summary=RESULTS + "/resolve/threshold_summary.csv",
        png=report(RESULTS + "/figures/fig03_threshold.png", caption="../report/fig3.rst", category="Resolved sources"),
        pdf=RESULTS + "/figures/fig03_threshold.pdf",
    log:
        RESULTS + "/logs/resolve/threshold_study.log",
    params:
        sections=_STUDY_SECTIONS,
    script:
        "../scripts/resolve_threshold_study.py"


rule resolve_convention_study:
    input:
        draws=[
            f"{RESULTS}/populations/draws/chunk~{k}_C~{c}_e0~{e}.h5"
            for k, c, e in _DRAW_JOBS
        ],
        pool=rules.arrays_ska_pool.output.pool,
    output:
        table=RESULTS + "/resolve/convention_study.csv",
        summary=RESULTS + "/resolve/convention_summary.csv",
    log:
        RESULTS + "/logs/resolve/convention_study.log",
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
