# Local defaults, picked up automatically by `snakemake` run from the repository root.
# Keys are snakemake command-line flags without the leading dashes.
cores: 2                   # the reference machine has 2 cores
rerun-incomplete: true     # a job interrupted mid-way is rerun, never trusted
printshellcmds: true       # show each shell command
show-failed-logs: true     # print the log of a failed job
# Snakemake re-examines the ready jobs once per rate-limit timespan (and whenever a job ends), and
# each pass stats every input of every ready job. With the default 100/1s that is every second:
# the full study's snakemake process used 26 min of CPU in its first 67 min (py-spy: in
# JobScheduler.update_input_sizes), a fifth of this 2-core machine. 50/10s: one pass per 10 s.
max-jobs-per-timespan: 50/10s
