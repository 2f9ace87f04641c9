# Local defaults, picked up automatically by `snakemake` run from the repository root.
# Keys are snakemake command-line flags without the leading dashes.
cores: 2                   # the reference machine has 2 cores
rerun-incomplete: true     # a job interrupted mid-way is rerun, never trusted
printshellcmds: true       # show each shell command
show-failed-logs: true     # print the log of a failed job
