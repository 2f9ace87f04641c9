# The robustness study (docs/resolve.md, "Which claims are robust"): a seeded subsample drawn and
# resolved under the baseline config and each variant one switch away from it. Its own target,
# not in `rule all`: `snakemake --cores 2 robustness_study`. With robustness.enabled the
# comparison report reads its table (and so `all` runs it).


rule robustness_study:
    input:
        pool=rules.arrays_ska_pool.output.pool,
        tracks=robustness_tracks_files(),
    output:
        table=results("tables/robustness.csv"),
        sources=results("robustness/sources.csv"),
        png=report(
            results("figures/robustness.png"), caption="../report/robustness.rst", category="Comparison with the paper"
        ),
        pdf=results("figures/robustness.pdf"),
        provenance=results("robustness/robustness.provenance.json"),
    log:
        results("logs/robustness/study.log"),
    benchmark:
        results("benchmarks/robustness/study.tsv")
    threads: config["robustness"]["workers"]
    params:
        # everything a population, its library and its resolution depend on (not whether the
        # report reads the table, nor the number of processes)
        config={
            **{k: config[k] for k in ("seed", "signal", "arrays", "population_models", "populations", "resolve")},
            "robustness": {k: v for k, v in config["robustness"].items() if k not in ("enabled", "workers")},
        },
    script:
        "../scripts/robustness_study.py"
