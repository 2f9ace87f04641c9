# One ninth of the paper's study, to time it on a small machine: 12 of the 108 population models
# (evenly spaced ids) as one model chunk, so every job is the size of a full-run job and the full run
# has nine times as many of the population jobs. Everything else is config/config.yaml (both
# presets, every array, the h_th and convention studies, all figures). Then
#   python benchmarks/bench_study.py --results-dir results/ninth --scale 9
# projects the full run's wall time on 2 cores from this run's jobs.
#   snakemake --cores 2 --configfile benchmarks/study_ninth.yaml
results_dir: results/ninth
gallery_dir: results/ninth/gallery
populations:
  models: [0, 9, 18, 27, 36, 45, 54, 63, 72, 81, 90, 99]
  n_model_chunks: 1
