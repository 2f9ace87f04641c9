# The robustness study at reduced scale (docs/resolve.md, "Which claims are robust"): layered on
# config/config.yaml, 12 of the 108 models, the three C and e0 in {0, 0.9}, every variant,
#   snakemake --cores 2 robustness_study --configfile config/robustness_reduced.yaml
results_dir: results/robustness_reduced
robustness:
  models: [0, 10, 19, 29, 39, 49, 58, 68, 78, 88, 97, 107]
  e0_values: [0.0, 0.9]
