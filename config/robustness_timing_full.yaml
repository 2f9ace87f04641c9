# The robustness study at the paper scale in the timing preset (docs/resolve.md, "Which claims are
# robust"): layered on config/config.yaml, whose own robustness study is the paper preset, so the
# two tables together hold both presets on the same 108 models x 3 C x e0 in {0, 0.5, 0.9} x draw 0,
#   snakemake --cores 2 robustness_study --configfile config/robustness_timing_full.yaml
results_dir: results/robustness_timing_full
robustness:
  presets: [timing]
