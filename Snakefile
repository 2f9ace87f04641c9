# eccpta: eccentric MBHBs resolved by the 10-yr MeerKAT PTA and the 30-yr SKA PTA.
# Reproduce the study:  snakemake --cores 2        (config/config.yaml = the paper)
# A quick subset:       snakemake --cores 2 --configfile=config/quick.yaml
from snakemake.utils import min_version

min_version("9.0")


configfile: "config/config.yaml"


# Every rule file appends its final products to ALL_TARGETS; `rule all` builds them.
ALL_TARGETS = []


include: "workflow/rules/common.smk"
include: "workflow/rules/provenance.smk"
include: "workflow/rules/arrays.smk"
include: "workflow/rules/population_models.smk"
include: "workflow/rules/populations.smk"
include: "workflow/rules/resolve.smk"
include: "workflow/rules/fisher.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/robustness.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/posterior.smk"


rule all:
    default_target: True
    input:
        ALL_TARGETS,


# Rules that only aggregate finished results, draw figures from them or write the provenance
# record: with a cluster executor they run on the submit host instead of waiting in the queue
# (seconds each in the full study; resolve_e0_decomposition, which bins every draws file, ~80 s).
# Every other rule computes and is submitted as a job.
localrules:
    all,
    provenance,
    arrays_fig1,
    arrays_fig2,
    population_summary,
    resolve_summary,
    resolve_presets,
    resolve_e0_decomposition,
    fisher_figures,
    posterior_selection,
    posterior_summary,
    posterior_validation,
    figures_snr_distribution,
    figures_source_properties,
    figures_strain_examples,
    figures_drift,
    report_comparison,
    gallery,
