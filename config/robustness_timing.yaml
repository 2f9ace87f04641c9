# The robustness study in the paper and the timing presets (docs/resolve.md, "Which claims are
# robust"): layered on config/config.yaml, every third of the 108 models, the three C and e0 in
# {0, 0.5, 0.9}, draw 0 (324 populations per library), every variant,
#   snakemake --cores 2 robustness_study --configfile config/robustness_timing.yaml
results_dir: results/robustness_timing
robustness:
  models: [0, 3, 6, 9, 12, 15, 18, 21, 24, 27, 30, 33, 36, 39, 42, 45, 48, 51,
           54, 57, 60, 63, 66, 69, 72, 75, 78, 81, 84, 87, 90, 93, 96, 99, 102, 105]
  presets: [paper, timing]
