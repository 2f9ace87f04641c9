# SLURM cluster profile (Snakemake SLURM executor plugin; README, "Running on a cluster"):
#   pip install -e '.[slurm]'
#   snakemake --workflow-profile profiles/slurm --default-resources slurm_account=ACCOUNT slurm_partition=PARTITION
# Keys are snakemake command-line flags without the leading dashes.
# Account and partition are not set here on purpose: a `default-resources:` key in this workflow
# profile would hide the one of a site profile ($SNAKEMAKE_PROFILE), and --default-resources on
# the command line would replace it wholesale. Every job's memory and runtime is in set-resources.
executor: slurm
jobs: 100                  # at most this many jobs queued or running at once
latency-wait: 60           # shared file systems can be slow to show a job's outputs [s]
retries: 1                 # resubmit a failed job once, with twice the memory and runtime (attempt 2)
rerun-incomplete: true     # a job interrupted mid-way is rerun, never trusted
printshellcmds: true
show-failed-logs: true     # print the log of a failed job
max-jobs-per-timespan: 50/10s   # Snakemake's scheduler CPU against its exit wait: profiles/default says why

# Per-rule requests at attempt 1 (x attempt on the retry): mem_mb [MB] and runtime [min].
# Aggregation and figure rules are `localrules` (Snakefile) and need none. Measured on two runs
# of the full study (config/config.yaml; one stopped near its end, one 92% done at the time) on a
# 2-core machine running two jobs at a time and busy with other work, so runtimes are pessimistic:
#   runtime = 3 x the rule's longest job (Snakemake's job metadata: endtime - starttime), rounded
#     up to whole minutes, at least 5 min (a SLURM job also spends seconds starting Snakemake).
#   mem_mb = 2 x (the peak resident memory of the rule's script + 450 MB for the two Snakemake
#     processes and srun a SLURM job runs around it, measured in the SLURM test), rounded up to
#     500 MB. Peaks: "benchmark" = max_rss of the rule's benchmark file; "time -v" = /usr/bin/time
#     -v of the rule's heaviest job rerun alone on the full run's inputs; "sampled" = the largest
#     VmHWM of the rule's script processes, read every 2 s during the full runs.
set-resources:
  arrays_ska_pool:               # peak 157 MB (benchmark); longest 3 s
    mem_mb: "1500 * attempt"
    runtime: "5 * attempt"
  arrays_catalogue_comparison:   # peak 359 MB (benchmark); longest 6 s
    mem_mb: "2000 * attempt"
    runtime: "5 * attempt"
  arrays_sensitivity:            # peak 1256 MB (sampled, SKA); longest 177 s (SKA)
    mem_mb: "3500 * attempt"
    runtime: "9 * attempt"
  population_models:             # peak 464 MB (sampled); longest 5 s
    mem_mb: "2000 * attempt"
    runtime: "5 * attempt"
  population_tracks:             # peak 267 MB (sampled, 30 jobs); longest 24 s
    mem_mb: "1500 * attempt"
    runtime: "5 * attempt"
  population_density:            # peak 524 MB (sampled, 9 jobs); longest 44 s
    mem_mb: "2000 * attempt"
    runtime: "5 * attempt"
  population_draws:              # one job per (chunk, C), its 10 e0 in turn; per e0 (measured as one job each): peak 1279 MB (sampled, 270 jobs; time -v of the largest draws file: 975 MB), longest 67 s
    mem_mb: "3500 * attempt"
    runtime: "34 * attempt"
  resolve_chunk:                 # peak 789 MB (sampled, 51 of the 54 jobs); longest 603 s
    mem_mb: "2500 * attempt"
    runtime: "31 * attempt"
  fisher_chunk:                  # peak 723 MB (sampled, 45 of the 54 jobs; time -v of the job with the most sources: 513 MB); longest 453 s
    mem_mb: "2500 * attempt"
    runtime: "23 * attempt"
  posterior_chunk:               # sources_per_job = 2 sources, each run twice: longest job 1130 s (the 36 jobs, 2a5ed6c)
    mem_mb: "2000 * attempt"
    runtime: "30 * attempt"
  resolve_threshold_study:       # peak 3008 MB (sampled); longest 1090 s
    mem_mb: "7000 * attempt"
    runtime: "55 * attempt"
  resolve_convention_study:      # peak 495 MB (time -v); longest 60 s
    mem_mb: "2000 * attempt"
    runtime: "5 * attempt"
  robustness_study:              # peak 2010 MB (benchmark, 2 workers); 68 min on 2 cores shared with a test run (paper preset, six libraries)
    mem_mb: "6000 * attempt"
    runtime: "204 * attempt"
  figures_candidate_drift:       # peak <= 1775 MB (time -v of the run that made it and the other figures); longest 35 s
    mem_mb: "4500 * attempt"
    runtime: "5 * attempt"
