# Resolving individual binaries (paper Sect. 4.3; docs/resolve.md): one job per (model chunk, C)
# resolves all populations of its draws files (every e0) in the MPTA, the SKA and the SKA with
# white noise only. Rerunning it after a change of thresholds or conventions keeps the draws.


rule resolve_chunk:
    input:
        draws=lambda wc: [
            f"results/populations/draws/chunk~{wc.pchunk}_C~{wc.C}_e0~{e}.h5" for e in _E0
        ],
        pool=rules.arrays_ska_pool.output.pool,
    output:
        h5="results/resolve/chunk~{pchunk}_C~{C}.h5",
        csv="results/resolve/nres_chunk~{pchunk}_C~{C}.csv",
    log:
        "results/logs/resolve/chunk~{pchunk}_C~{C}.log",
    params:
        sections={
            k: config[k]
            for k in ("seed", "signal", "arrays", "populations", "population_models", "resolve")
        },
    script:
        "../scripts/resolve_chunk.py"


rule resolve_summary:
    input:
        csv=[
            f"results/resolve/nres_chunk~{k}_C~{c}.csv"
            for k in range(len(_POP_CHUNKS))
            for c in _CN
        ],
    output:
        nres="results/resolve/nres.csv",
        summary="results/resolve/nres_summary.csv",
    log:
        "results/logs/resolve/summary.log",
    script:
        "../scripts/resolve_summary.py"


ALL_TARGETS.extend([rules.resolve_summary.output.nres, rules.resolve_summary.output.summary])
