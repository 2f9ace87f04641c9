# The robustness study in the timing preset at the paper scale (docs/resolve.md, "Which claims are
# robust"): layered on config/config.yaml, the 108 models, the three C and e0 in {0, 0.5, 0.9},
# draw 0 (972 populations per library), every variant; the paper preset's rows are those of the
# default study (`snakemake --cores 2 robustness_study`),
#   snakemake --cores 2 robustness_study --configfile config/robustness_timing.yaml
results_dir: results/robustness_timing
robustness:
  presets: [timing]
