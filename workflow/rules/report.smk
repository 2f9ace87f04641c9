# The headline table (every preset, array and e0) and the comparison with the paper
# (docs/figures.md): results_dir/tables/headline.csv, results_dir/report/comparison.{md,csv}.


rule report_comparison:
    input:
        presets=rules.resolve_presets.output.table,
        resolved=[
            f"{RESULTS}/resolve/{p}/chunk~{k}_C~{c}.h5"
            for p in _PRESETS
            for k in range(len(_POP_CHUNKS))
            for c in _CN
        ],
        fisher=[
            f"{RESULTS}/fisher/{p}/fisher_chunk~{k}_C~{c}.csv"
            for p in _PRESETS
            for k in range(len(_POP_CHUNKS))
            for c in _CN
        ],
        drift=expand(RESULTS + "/figures/{conventions}/{figure}.csv", conventions=_PRESETS,
                     figure=("fig09_frequency_drift", "fig10_precession")),
        conventions=rules.resolve_convention_study.output.summary,
        decomposition=rules.resolve_e0_decomposition.output.table,
    output:
        headline=RESULTS + "/tables/headline.csv",
        table=RESULTS + "/report/comparison.csv",
        markdown=report(RESULTS + "/report/comparison.md", caption="../report/comparison.rst", category="Comparison with the paper"),
    log:
        RESULTS + "/logs/report/comparison.log",
    params:
        presets=_PRESETS,
        subsample_draws=config["resolve"]["subsample"]["draws"],
        span_yr={a: config["arrays"][a]["span_yr"] for a in ("mpta", "ska")},
    script:
        "../scripts/report_comparison.py"


ALL_TARGETS.extend([rules.report_comparison.output.headline, rules.report_comparison.output.markdown])
