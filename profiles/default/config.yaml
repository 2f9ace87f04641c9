# Local defaults, picked up automatically by `snakemake` run from the repository root.
# Keys are snakemake command-line flags without the leading dashes.
cores: 2                   # the reference machine has 2 cores
rerun-incomplete: true     # a job interrupted mid-way is rerun, never trusted
printshellcmds: true       # show each shell command
show-failed-logs: true     # print the log of a failed job
# Snakemake re-examines the ready jobs once per rate-limit timespan (and whenever a job ends), and
# each pass stats every input of every ready job; every pass a finished job triggers starts one
# more periodic timer, so after n jobs about n passes fire per timespan. With the default 100/1s
# the full study's snakemake process used 39 min of CPU in 98 min (py-spy: in
# JobScheduler.update_input_sizes); with 50/10s about 11 min in the whole 1 h 41 min run. At exit the
# process waits up to one timespan for its timers. `python benchmarks/bench_scheduler.py` (300
# short and 30 long jobs): 100/1s 78.5 s of snakemake CPU, exit wait 1.6 s; 50/10s 17.7 s, 10.6 s;
# 500/1m 10.5 s, 60.5 s. 50/10s is the balance.
max-jobs-per-timespan: 50/10s
