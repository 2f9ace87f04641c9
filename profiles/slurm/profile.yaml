# SLURM cluster profile: snakemake --workflow-profile profiles/slurm
# Needs the executor plugin: pip install snakemake-executor-plugin-slurm
# Keys are snakemake command-line flags without the leading dashes.
executor: slurm
jobs: 100                  # at most this many jobs queued at once
latency-wait: 60           # shared file systems can be slow to show new files [s]
retries: 1                 # resubmit a failed job once
rerun-incomplete: true
default-resources:
  slurm_account: "your_account"   # set to your allocation
  slurm_partition: "short"        # set to your partition
  runtime: 30                     # [min]
  mem_mb: 4000
