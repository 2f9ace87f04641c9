# The two pulsar timing arrays (paper Sect. 3.3, 4.2; docs/arrays.md): the SKA pulsar pool,
# its comparison with the known-MSP catalogue, the hasasia sensitivity curves of the 10-yr
# MPTA and one 30-yr SKA draw, and Figs 1 and 2.


rule arrays_ska_pool:
    """Pool of SKA-detectable simulated MSPs (seeded chunks; eccpta.arrays.msp_population.build_pool)."""
    output:
        pool=results("arrays/ska_pool.h5"),
    log:
        results("logs/arrays/ska_pool.log"),
    benchmark:
        results("benchmarks/arrays_ska_pool/pool.tsv")
    params:
        seed=config["seed"],
        arrays={"ska_pool": config["arrays"]["ska_pool"]},
    script:
        "../scripts/arrays_ska_pool.py"


rule arrays_catalogue_comparison:
    """|b| and DM of the pool and of a catalogue-like survey vs PsrPopPy's known Galactic MSPs."""
    input:
        pool=rules.arrays_ska_pool.output.pool,
    output:
        json=results("arrays/catalogue_comparison.json"),
        png=report(
            results("figures/fig_catalogue_comparison.png"),
            caption="../report/catalogue_comparison.rst",
            category="Arrays",
        ),
        pdf=results("figures/fig_catalogue_comparison.pdf"),
    log:
        results("logs/arrays/catalogue_comparison.log"),
    benchmark:
        results("benchmarks/arrays_catalogue_comparison/comparison.tsv")
    params:
        seed=config["seed"],
        arrays={"comparison": config["arrays"]["comparison"]},
    script:
        "../scripts/arrays_catalogue_comparison.py"


rule arrays_sensitivity:
    """hasasia curves (white only; white + red) of the MPTA or of the SKA draw curve_draw."""
    input:
        # the SKA draw needs the pool; the MPTA needs only the shipped table
        pool=lambda wc: rules.arrays_ska_pool.output.pool if wc.array == "ska" else [],
    output:
        h5=results("arrays/sensitivity_{array}.h5"),
    log:
        results("logs/arrays/sensitivity_{array}.log"),
    benchmark:
        results("benchmarks/arrays_sensitivity/{array}.tsv")
    wildcard_constraints:
        array="mpta|ska",
    params:
        seed=config["seed"],
        # the array's own settings and the curve grid: a change of one array keeps the other's curve
        arrays=lambda wc: {k: config["arrays"][k] for k in (wc.array, "curves")},
    script:
        "../scripts/arrays_sensitivity.py"


rule arrays_fig1:
    """Fig. 1: Mollweide sky map (equatorial) of the MPTA pulsars, the SKA pool and one SKA draw."""
    input:
        pool=rules.arrays_ska_pool.output.pool,
        ska=results("arrays/sensitivity_ska.h5"),
    output:
        png=report(results("figures/fig01_sky.png"), caption="../report/fig01.rst", category="Arrays"),
        pdf=results("figures/fig01_sky.pdf"),
    log:
        results("logs/arrays/fig1.log"),
    script:
        "../scripts/arrays_fig1.py"


rule arrays_fig2:
    """Fig. 2: sensitivity curves with 1/T lines (+ the mean background when configured)."""
    input:
        mpta=results("arrays/sensitivity_mpta.h5"),
        ska=results("arrays/sensitivity_ska.h5"),
        # the mean background per e0 of the populations (arrays.fig2.background)
        background=[results("populations/summary/mean_background.h5")] if config["arrays"]["fig2"]["background"] else [],
    output:
        png=report(results("figures/fig02_sensitivity.png"), caption="../report/fig02.rst", category="Arrays"),
        pdf=results("figures/fig02_sensitivity.pdf"),
    log:
        results("logs/arrays/fig2.log"),
    params:
        arrays={"fig2": config["arrays"]["fig2"]},
    script:
        "../scripts/arrays_fig2.py"


ALL_TARGETS.extend(
    [
        rules.arrays_ska_pool.output.pool,
        rules.arrays_catalogue_comparison.output.json,
        rules.arrays_catalogue_comparison.output.png,
        results("arrays/sensitivity_mpta.h5"),
        results("arrays/sensitivity_ska.h5"),
        rules.arrays_fig1.output.png,
        rules.arrays_fig2.output.png,
    ]
)
