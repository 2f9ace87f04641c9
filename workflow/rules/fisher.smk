# Parameter estimation (paper Sect. 3.2, 5.3; docs/fisher.md): the Fisher errors of every source
# resolved by the SKA, the MPTA and each custom array in the subsample (resolve.subsample.draws of
# every distribution), for every convention preset; Figs 8 (SKA), A1 (MPTA) and fig_fisher_<name>.


rule fisher_chunk:
    input:
        resolved=rules.resolve_chunk.output.h5,
        pool=rules.arrays_ska_pool.output.pool,
        tables=CUSTOM_TABLES,
    output:
        csv=results("fisher/{conventions}/fisher_chunk~{pchunk}_C~{C}.csv"),
    log:
        results("logs/fisher/{conventions}/chunk~{pchunk}_C~{C}.log"),
    benchmark:
        results("benchmarks/fisher_chunk/{conventions}/chunk~{pchunk}_C~{C}.tsv")
    params:
        sections=_RESOLVE_SECTIONS,
    script:
        "../scripts/fisher_chunk.py"


_FISHER_FIGURES = {"ska": "fig08_fisher_ska", "mpta": "figA1_fisher_mpta"} | {
    name: f"fig_fisher_{name}" for name in CUSTOM
}
_FIGURE_ARRAY = {v: k for k, v in _FISHER_FIGURES.items()}


rule fisher_figures:
    input:
        csv=lambda wc: fisher_files(wc.conventions),
    output:
        table=results("fisher/{conventions}/{figure}_medians.csv"),
        png=report(
            results("figures/{conventions}/{figure}.png"),
            caption="../report/fisher.rst",
            category="Parameter estimation",
        ),
        pdf=results("figures/{conventions}/{figure}.pdf"),
    log:
        results("logs/fisher/{conventions}/{figure}.log"),
    wildcard_constraints:
        figure="|".join(_FISHER_FIGURES.values()),
    params:
        array=lambda wc: _FIGURE_ARRAY[wc.figure],
        # a custom array's threshold (its lowest SNR bin); the paper's for the SKA and the MPTA
        snr_threshold=lambda wc: CUSTOM.get(_FIGURE_ARRAY[wc.figure], {}).get("snr_threshold"),
        title=lambda wc: f"{array_label(_FIGURE_ARRAY[wc.figure])} resolved sources, {wc.conventions} conventions",
    script:
        "../scripts/fisher_figures.py"


ALL_TARGETS.extend(
    expand(results("figures/{conventions}/{figure}.png"), conventions=PRESETS, figure=_FISHER_FIGURES.values())
)
