# Parameter estimation (paper Sect. 3.2, 5.3; docs/fisher.md): the Fisher errors of every source
# resolved by the SKA and the MPTA in the subsample (resolve.subsample.draws of every
# distribution), for every convention preset; Figs 8 (SKA) and A1 (MPTA).


rule fisher_chunk:
    input:
        draws=chunk_draws_files,
        pool=rules.arrays_ska_pool.output.pool,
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


_FISHER_FIGURES = {"ska": "fig08_fisher_ska", "mpta": "figA1_fisher_mpta"}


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
        figure="fig08_fisher_ska|figA1_fisher_mpta",
    params:
        array=lambda wc: {v: k for k, v in _FISHER_FIGURES.items()}[wc.figure],
        title=lambda wc: f"{'SKA' if 'ska' in wc.figure else 'MPTA'} resolved sources, {wc.conventions} conventions",
    script:
        "../scripts/fisher_figures.py"


ALL_TARGETS.extend(
    expand(results("figures/{conventions}/{figure}.png"), conventions=PRESETS, figure=_FISHER_FIGURES.values())
)
