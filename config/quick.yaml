# Quick configuration for CI / end-to-end checks: merged on top of config/config.yaml via
#   snakemake --cores 2 <targets> --configfile=config/quick.yaml
# Only coarser grids and smaller samples; every section keeps the paper's logic.

# Its own result tree: a quick look never overwrites the full run's results/.
results_dir: results/quick
gallery_dir: results/quick/gallery

# Population-model library: coarser grids (the selection logic still runs on all candidates).
population_models:
  n_z: 26                 # dz = 0.05
  n_log10_mstar: 40       # 0.0625 dex cells
  n_q_star: 12
  d_log10_mbh: 0.05       # [dex]
  n_bulge_fraction_nodes: 4

# Arrays: a small SKA pool and comparison population, few hasasia frequencies, a 40-pulsar SKA
# draw for the curves (the logic is that of the full run); the populations are resolved with
# the paper's 200-pulsar SKA.
arrays:
  ska_pool:
    size: 5000              # SKA-detectable pulsars in the pool
    chunk: 20000
  comparison:
    n_sim: 200000           # MSPs simulated for the catalogue-like survey
    n_gain: 16
  curves:
    n_psr: 40               # pulsars of the SKA draw whose curves are computed (hasasia's cost)
    n_freq: 40              # hasasia frequencies

# Populations: three models, e0 in {0, 0.5, 0.9}, one C, two draws, coarser cells.
populations:
  models: [0, 53, 107]
  e0_values: [0.0, 0.5, 0.9]
  C_values: [1.0]
  n_draws: 2
  n_model_chunks: 1
  n_z: 13
  d_log10_m: 0.2
  n_q: 8
  d_ln_f: 0.1

# Resolve: a few catalogues and thresholds for the h_th study, a small convention sample.
resolve:
  threshold_study:
    n_per_e0: 2
    h_thresholds: [1.0e-17, 3.0e-17, 6.0e-17, 2.0e-16]
  convention_study:
    n_populations: 4
  posterior:
    max_sources: 3          # three sources of the posterior check, a few minutes each
    nlive: 200

# Robustness study: three models, e0 in {0, 0.9}, the quick C, the baseline and the mass
# calibration (about a minute).
robustness:
  models: [0, 53, 107]
  e0_values: [0.0, 0.9]
  C_values: [1.0]
  variants: [calibration_by_mbh_mass]
