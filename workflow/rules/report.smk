# The headline table (every preset, array and e0) and the comparison with the paper
# (docs/figures.md): results_dir/tables/headline.csv, results_dir/report/comparison.{md,csv}; the gallery.
import os

from eccpta.report.gallery import GALLERY_FIGURES, POSTERIOR_FIGURE, ROBUSTNESS_FIGURE, config_label


rule report_comparison:
    input:
        unpack(lambda wc: per_preset("resolved", resolved_files)),
        unpack(lambda wc: per_preset("fisher", fisher_files)),
        unpack(
            lambda wc: per_preset(
                "drift",
                lambda p: [results(f"figures/{p}/{f}.csv") for f in ("fig09_frequency_drift", "fig10_precession")],
            )
        ),
        presets=rules.resolve_presets.output.table,
        conventions=rules.resolve_convention_study.output.summary,
        decomposition=rules.resolve_e0_decomposition.output.table,
        # the robustness study's table, only with robustness.enabled (it is its own target)
        robustness=[rules.robustness_study.output.table] if config["robustness"]["enabled"] else [],
        # the posterior check's medians (all e, then per e class), only with resolve.posterior.in_report
        # (it is its own target)
        posterior=(
            [results("posterior/posterior_medians.csv"), results("posterior/posterior_medians_by_e.csv")]
            if config["resolve"]["posterior"]["in_report"]
            else []
        ),
    output:
        headline=results("tables/headline.csv"),
        table=results("report/comparison.csv"),
        markdown=report(
            results("report/comparison.md"), caption="../report/comparison.rst", category="Comparison with the paper"
        ),
    log:
        results("logs/report/comparison.log"),
    params:
        presets=PRESETS,
        subsample_draws=config["resolve"]["subsample"]["draws"],
        span_yr=SPAN_YR,
        custom_snr_threshold={name: c["snr_threshold"] for name, c in CUSTOM.items()},
        posterior_preset=config["resolve"]["posterior"]["preset"],
    script:
        "../scripts/report_comparison.py"


ALL_TARGETS.extend([rules.report_comparison.output.headline, rules.report_comparison.output.markdown])


# The results gallery (not part of `all`): `snakemake --cores 2 gallery` after a finished run writes
# gallery_dir/results.md with the run's figures (PNGs of at most 300 kB) under gallery_dir/results/.
_GALLERY = config["gallery_dir"].rstrip("/")
_GALLERY_FIGURES = [
    (stem.format(preset=p), title.format(preset=p))
    for stem, title in GALLERY_FIGURES
    for p in (PRESETS if "{preset}" in stem else [None])
] + ([ROBUSTNESS_FIGURE] if config["robustness"]["enabled"] else [])
if config["resolve"]["posterior"]["in_report"]:
    _GALLERY_FIGURES.append(tuple(s.format(preset=config["resolve"]["posterior"]["preset"]) for s in POSTERIOR_FIGURE))


rule gallery:
    input:
        figures=[results(f"figures/{stem}.png") for stem, _ in _GALLERY_FIGURES],
        headline=rules.report_comparison.output.headline,
        comparison=rules.report_comparison.output.markdown,
        provenance=rules.provenance.output[0],
    output:
        page=f"{_GALLERY}/results.md",
        figures=[f"{_GALLERY}/results/{'_'.join(Path(stem).parts)}.png" for stem, _ in _GALLERY_FIGURES],
    log:
        results("logs/report/gallery.log"),
    params:
        titles=[title for _, title in _GALLERY_FIGURES],
        e0=[min(E0.values()), max(E0.values())],
        # the config files of the run: config/config.yaml and any --configfile merged on top of it
        config_name=config_label(os.path.relpath(f) for f in workflow.configfiles),
    script:
        "../scripts/report_gallery.py"
