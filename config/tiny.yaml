# Tiny configuration for CI and the workflow tests (about a minute): layered on the quick one,
#   snakemake --cores 2 --configfile config/quick.yaml config/tiny.yaml
# It checks the machinery end to end; its numbers mean nothing (a 40-pulsar SKA, two models).

# Its own result tree.
results_dir: results/tiny
gallery_dir: results/tiny/gallery

arrays:
  ska:
    n_psr: 40               # pulsars per SKA draw (the paper's 200 in config.yaml and quick.yaml)
  ska_pool:
    size: 2000              # SKA-detectable pulsars in the pool
    chunk: 10000
  comparison:
    n_sim: 100000           # MSPs simulated for the catalogue-like survey
    n_gain: 8
  curves:
    n_psr: 20               # pulsars of the SKA draw whose curves are computed
    n_freq: 20              # hasasia frequencies

# Two models, two e0 values, two draws.
populations:
  models: [0, 107]
  e0_values: [0.0, 0.9]
  deep_e0_values: [0.0, 0.9]

# Robustness study: the tiny models and e0 (its baseline and mass calibration).
robustness:
  models: [0, 107]
# One source of the posterior check, on a short budget.
resolve:
  posterior:
    max_sources: 1
    nlive: 30
    maxcall: 3000
