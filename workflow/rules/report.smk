# The headline table (every preset, array and e0) and the comparison with the paper
# (docs/figures.md): results_dir/tables/headline.csv, results_dir/report/comparison.{md,csv}.


rule report_comparison:
    input:
        unpack(lambda wc: per_preset("resolved", resolved_files)),
        unpack(lambda wc: per_preset("fisher", fisher_files)),
        unpack(
            lambda wc: per_preset(
                "drift", lambda p: [results(f"figures/{p}/{f}.csv") for f in ("fig09_frequency_drift", "fig10_precession")]
            )
        ),
        presets=rules.resolve_presets.output.table,
        conventions=rules.resolve_convention_study.output.summary,
        decomposition=rules.resolve_e0_decomposition.output.table,
    output:
        headline=results("tables/headline.csv"),
        table=results("report/comparison.csv"),
        markdown=report(results("report/comparison.md"), caption="../report/comparison.rst", category="Comparison with the paper"),
    log:
        results("logs/report/comparison.log"),
    params:
        presets=PRESETS,
        subsample_draws=config["resolve"]["subsample"]["draws"],
        span_yr=SPAN_YR,
    script:
        "../scripts/report_comparison.py"


ALL_TARGETS.extend([rules.report_comparison.output.headline, rules.report_comparison.output.markdown])
