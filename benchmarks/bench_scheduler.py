"""Snakemake's own CPU under a ``max-jobs-per-timespan`` setting, on a synthetic workflow shaped
like the study's (many short jobs, then long jobs that each read several of their outputs).

    python benchmarks/bench_scheduler.py [--short 300] [--long 30] [--limits 100/1s 50/10s 500/1m]

Snakemake 9 starts a re-evaluation timer at the end of every scheduling pass, also of the passes
a finished job triggers, and each timer's pass starts the next: after n finished jobs about n
timers fire once per timespan, each pass stats every input of every ready job. The script prints,
per setting, the wall time, the CPU time of the snakemake process itself (not of its jobs, read
from /proc), its peak thread count, and the seconds between the last job's end and the exit
(the process waits for its pending timers).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SNAKEFILE = """
SHORT = range(config["short"])
LONG = range(config["long"])
PER = config["short"] // config["long"]

rule all:
    input: expand("long/{i}", i=LONG)

rule short_job:
    output: "short/{i}"
    shell: "sleep 0.3 && touch {output}"

rule long_job:
    input: lambda w: [f"short/{j}" for j in range(int(w.i) * PER, (int(w.i) + 1) * PER)]
    output: "long/{i}"
    shell: "sleep 5 && touch {output}"
"""


def own_cpu_and_threads(pid):
    """CPU seconds (user + system) of process ``pid`` itself and its thread count, or None."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except FileNotFoundError:
        return None
    fields = stat.rsplit(")", 1)[1].split()
    ticks = os.sysconf("SC_CLK_TCK")
    return (int(fields[11]) + int(fields[12])) / ticks, int(fields[17])


def run(limit, short, long):
    """Run the synthetic workflow once with ``--max-jobs-per-timespan limit``; return its numbers."""
    with tempfile.TemporaryDirectory() as tmp:
        Path(tmp, "Snakefile").write_text(SNAKEFILE)
        command = [
            sys.executable,
            "-m",
            "snakemake",
            "--cores",
            "2",
            "--max-jobs-per-timespan",
            limit,
            "--config",
            f"short={short}",
            f"long={long}",
            "--quiet",
            "all",
        ]
        start = time.monotonic()
        process = subprocess.Popen(command, cwd=tmp, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        cpu, threads, last_output = 0.0, 0, start
        while process.poll() is None:
            reading = own_cpu_and_threads(process.pid)
            if reading is not None:
                cpu, threads = reading[0], max(threads, reading[1])
            outputs = list(Path(tmp, "long").glob("*")) if Path(tmp, "long").exists() else []
            if len(outputs) == long and last_output == start:
                last_output = time.monotonic()
            time.sleep(0.2)
        wall = time.monotonic() - start
        if process.returncode != 0:
            raise RuntimeError(f"snakemake failed with {limit}: {process.stderr.read().decode()[-2000:]}")
        return wall, cpu, threads, wall - (last_output - start)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--short", type=int, default=300, help="number of 0.3 s jobs")
    parser.add_argument("--long", type=int, default=30, help="number of 5 s jobs, each reading short/long inputs")
    parser.add_argument("--limits", nargs="+", default=["100/1s", "50/10s", "500/1m"])
    args = parser.parse_args()
    print(f"{args.short} jobs of 0.3 s, then {args.long} jobs of 5 s on 2 cores")
    print(
        f"{'max-jobs-per-timespan':>22} {'wall [s]':>9} {'snakemake CPU [s]':>18} {'threads':>8} {'exit wait [s]':>14}"
    )
    for limit in args.limits:
        wall, cpu, threads, exit_wait = run(limit, args.short, args.long)
        print(f"{limit:>22} {wall:9.1f} {cpu:18.1f} {threads:8d} {exit_wait:14.1f}")


if __name__ == "__main__":
    main()
