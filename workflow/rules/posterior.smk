# The posterior check of the Fisher errors (docs/fisher.md, "Posterior check"): a seeded sample of the
# subsample's resolved sources of one preset, two dynesty runs each, set beside their Fisher errors.
# Outside `rule all`: snakemake --cores 2 posterior_validation (needs the `posterior` extra).

_POST = config["resolve"]["posterior"]
_POST_MAX = sum(_POST["per_bin"][a] * len(_POST["snr_edges"][a]) * 2 for a in ("ska", "mpta"))  # two e classes
if _POST["max_sources"] is not None:
    _POST_MAX = min(_POST_MAX, _POST["max_sources"])
POSTERIOR_JOBS = range(max(1, -(-_POST_MAX // _POST["sources_per_job"])))
# the check's own settings: resolve.posterior.in_report changes only the report, never the check
_POST_CHECK = {k: v for k, v in _POST.items() if k != "in_report"}


rule posterior_selection:
    input:
        csv=fisher_files(_POST["preset"]),
    output:
        csv=results("posterior/selection.csv"),
    log:
        results("logs/posterior/selection.log"),
    params:
        posterior=_POST_CHECK,
        seed=config["seed"],
    script:
        "../scripts/posterior_selection.py"


rule posterior_chunk:
    input:
        selection=rules.posterior_selection.output.csv,
        resolved=resolved_files(_POST["preset"]),
        pool=rules.arrays_ska_pool.output.pool,
    output:
        csv=results("posterior/posterior_chunk~{job}.csv"),
    log:
        results("logs/posterior/chunk~{job}.log"),
    benchmark:
        results("benchmarks/posterior_chunk/chunk~{job}.tsv")
    params:
        sections=_RESOLVE_SECTIONS,
        posterior=_POST_CHECK,
    script:
        "../scripts/posterior_chunk.py"


rule posterior_summary:
    input:
        csv=expand(results("posterior/posterior_chunk~{job}.csv"), job=POSTERIOR_JOBS),
    output:
        table=results("posterior/posterior_validation.csv"),
        medians=results("posterior/posterior_medians.csv"),
        trust=results("posterior/posterior_trust.csv"),
        medians_by_e=results("posterior/posterior_medians_by_e.csv"),
        trust_by_e=results("posterior/posterior_trust_by_e.csv"),
        png=results(f"figures/{_POST['preset']}/posterior_validation.png"),
        pdf=results(f"figures/{_POST['preset']}/posterior_validation.pdf"),
    log:
        results("logs/posterior/summary.log"),
    script:
        "../scripts/posterior_summary.py"


rule posterior_validation:
    input:
        rules.posterior_summary.output,
