# The paper's Figs 5, 6, 7, 9 and 10 from the run's own outputs (docs/figures.md): the SNR
# distribution and the properties of the resolved sources per convention preset, the strain of
# two example binaries, and the frequency and precession drifts during the observation.


rule figures_snr_distribution:
    """Fig. 5: CDF of the SNR of the SKA detections per e0 and the counts relative to e0 = 0."""
    input:
        resolved=lambda wc: resolved_files(wc.conventions),
    output:
        csv=results("figures/{conventions}/fig05_snr_distribution.csv"),
        png=report(
            results("figures/{conventions}/fig05_snr_distribution.png"),
            caption="../report/fig05.rst",
            category="Resolved sources",
        ),
        pdf=results("figures/{conventions}/fig05_snr_distribution.pdf"),
    log:
        results("logs/figures/{conventions}/fig05_snr_distribution.log"),
    params:
        e0=FIG_E0,
        snr_threshold=config["resolve"]["snr_threshold"]["ska"],
    script:
        "../scripts/figures_snr_distribution.py"


rule figures_source_properties:
    """Fig. 6: Mc, z, f_2 and inclination of the SKA and MPTA sources per e0 (and the quoted numbers)."""
    input:
        resolved=lambda wc: resolved_files(wc.conventions),
    output:
        csv=results("figures/{conventions}/fig06_source_properties.csv"),
        png=report(
            results("figures/{conventions}/fig06_source_properties.png"),
            caption="../report/fig06.rst",
            category="Resolved sources",
        ),
        pdf=results("figures/{conventions}/fig06_source_properties.pdf"),
    log:
        results("logs/figures/{conventions}/fig06_source_properties.log"),
    params:
        e0=FIG_E0,
        span_yr=SPAN_YR,
    script:
        "../scripts/figures_source_properties.py"


rule figures_strain_examples:
    """Fig. 7: h_c of the harmonics of two example binaries, the rms background, the SKA curve."""
    input:
        background=results("populations/summary/mean_background.h5"),
        ska=results("arrays/sensitivity_ska.h5"),
    output:
        csv=results("figures/fig07_strain_examples.csv"),
        png=report(results("figures/fig07_strain_examples.png"), caption="../report/fig07.rst", category="Signal"),
        pdf=results("figures/fig07_strain_examples.pdf"),
    log:
        results("logs/figures/fig07_strain_examples.log"),
    params:
        curve=config["arrays"]["fig2"]["curve"],
        nmax_factor=config["signal"]["nmax_factor"],
        cosmology=config["population_models"]["cosmology"],
    script:
        "../scripts/figures_strain_examples.py"


rule figures_candidate_drift:
    """D_f and D_gamma counts of the binaries with h > h_th in the subsample (any preset's Figs 9, 10)."""
    input:
        draws=all_draws_files(),
        sources=draw_sources(),
    output:
        counts=results("figures/drift_candidates.csv"),
    log:
        results("logs/figures/drift_candidates.log"),
    params:
        draws=config["resolve"]["subsample"]["draws"],
        h_threshold=config["resolve"]["h_threshold"],
        span_yr=SPAN_YR["ska"],
    script:
        "../scripts/figures_candidate_drift.py"


rule figures_drift:
    """Figs 9 (D_f) and 10 (D_gamma): the binaries with h > h_th and the SKA-resolved sources."""
    input:
        candidates=rules.figures_candidate_drift.output.counts,
        resolved=lambda wc: resolved_files(wc.conventions),
    output:
        fig09_csv=results("figures/{conventions}/fig09_frequency_drift.csv"),
        fig09_png=report(
            results("figures/{conventions}/fig09_frequency_drift.png"),
            caption="../report/fig09.rst",
            category="Binary evolution",
        ),
        fig09_pdf=results("figures/{conventions}/fig09_frequency_drift.pdf"),
        fig10_csv=results("figures/{conventions}/fig10_precession.csv"),
        fig10_png=report(
            results("figures/{conventions}/fig10_precession.png"),
            caption="../report/fig10.rst",
            category="Binary evolution",
        ),
        fig10_pdf=results("figures/{conventions}/fig10_precession.pdf"),
    log:
        results("logs/figures/{conventions}/drift.log"),
    params:
        span_yr=SPAN_YR["ska"],
    script:
        "../scripts/figures_drift.py"


ALL_TARGETS.extend(
    expand(
        results("figures/{conventions}/{figure}.{ext}"),
        conventions=PRESETS,
        figure=("fig05_snr_distribution", "fig06_source_properties", "fig09_frequency_drift", "fig10_precession"),
        ext=("png", "pdf", "csv"),
    )
    + expand(results("figures/fig07_strain_examples.{ext}"), ext=("png", "pdf", "csv"))
)
