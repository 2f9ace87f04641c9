"""Where a finished run spent its time, memory and disk: per rule (stage) the jobs, their summed
and longest run times, the time per population (draws), per (population, array) (resolving) and
per source (Fisher), the peak memory where the rule records a Snakemake benchmark, and the disk
of each part of the result tree.

    python benchmarks/bench_study.py [--workdir .] [--results-dir results]

Job times come from Snakemake's metadata (``.snakemake/metadata``: start and end of every job
of the run that made each output), so the numbers are those of the run itself, not of a re-timing.
"""

from __future__ import annotations

import argparse
import base64
import json
from pathlib import Path

import pandas as pd


def job_times(workdir, results_dir):
    """One row per job that made an output under ``results_dir``: rule, start, end [s since epoch]."""
    meta = Path(workdir) / ".snakemake" / "metadata"
    jobs = {}
    for path in meta.rglob("*"):
        if not path.is_file():
            continue
        # Snakemake's record name: the url-safe base64 of the output path, split into '@'-prefixed
        # directories where it exceeds the file-name limit
        name = base64.urlsafe_b64decode("".join(part.removeprefix("@") for part in path.relative_to(meta).parts))
        name = name.decode(errors="replace")
        if not name.startswith(str(results_dir).rstrip("/") + "/"):
            continue
        record = json.loads(path.read_text())
        if record.get("incomplete") or record.get("starttime") is None:
            continue
        # the outputs of one job share its hash; their records differ by milliseconds
        start, end = jobs.get((record["rule"], record["job_hash"]), (record["starttime"], record["endtime"]))
        jobs[(record["rule"], record["job_hash"])] = (min(start, record["starttime"]), max(end, record["endtime"]))
    return pd.DataFrame([{"rule": r, "start": s, "end": e} for (r, _), (s, e) in jobs.items()])


def peak_memory(results):
    """Largest max_rss [MB] per rule from the Snakemake benchmark files (results_dir/benchmarks/<rule>/*.tsv)."""
    out = {}
    for tsv in (results / "benchmarks").rglob("*.tsv"):
        rule = tsv.relative_to(results / "benchmarks").parts[0]
        rss = pd.read_csv(tsv, sep="\t")["max_rss"].max()
        out[rule] = max(out.get(rule, 0.0), float(rss))
    return out


def units(results):
    """What each heavy stage processes: populations drawn, (population, array) pairs resolved per
    preset, Fisher sources per preset."""
    out = {}
    pops = results / "populations" / "summary" / "populations.csv"
    if pops.exists():
        out["population_draws"] = (len(pd.read_csv(pops)), "population")
    pairs = sum(len(pd.read_csv(p)) for p in (results / "resolve").glob("*/nres.csv"))
    if pairs:
        out["resolve_chunk"] = (pairs, "(population, array)")
    sources = sum(len(pd.read_csv(p)) for p in (results / "fisher").glob("*/fisher_chunk~*.csv"))
    if sources:
        out["fisher_chunk"] = (sources, "source")
    return out


def disk(results):
    """Disk use [GB] of each top-level part of the result tree."""
    return {
        p.name: sum(f.stat().st_size for f in p.rglob("*") if f.is_file()) / 1e9
        for p in sorted(results.iterdir())
        if p.is_dir()
    }


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--workdir", default=".", help="directory snakemake ran in")
    parser.add_argument("--results-dir", default="results", help="the run's results_dir (relative to --workdir)")
    args = parser.parse_args(argv)
    results = Path(args.workdir) / args.results_dir
    jobs = job_times(args.workdir, args.results_dir)
    if jobs.empty:
        raise SystemExit(f"no finished jobs recorded for {results} in {args.workdir}/.snakemake/metadata")
    jobs["seconds"] = jobs["end"] - jobs["start"]
    per_rule = (
        jobs.groupby("rule")["seconds"]
        .agg(jobs="size", total_s="sum", max_s="max")
        .sort_values("total_s", ascending=False)
    )
    count, rss = units(results), peak_memory(results)
    per_rule["per_unit_ms"] = [
        1e3 * per_rule.loc[r, "total_s"] / count[r][0] if r in count else float("nan") for r in per_rule.index
    ]
    per_rule["unit"] = [count[r][1] if r in count else "" for r in per_rule.index]
    per_rule["peak_rss_MB"] = [rss.get(r, float("nan")) for r in per_rule.index]
    wall = jobs["end"].max() - jobs["start"].min()
    print(per_rule.to_string(float_format=lambda v: f"{v:.4g}"))
    print(
        f"\n{len(jobs)} jobs; summed job time {jobs['seconds'].sum() / 3600:.2f} h; first job start to last "
        f"job end {wall / 3600:.2f} h (the wall time when one run made every output)"
    )
    print(
        "disk [GB]: "
        + ", ".join(f"{k} {v:.2f}" for k, v in disk(results).items())
        + f"; total {sum(disk(results).values()):.2f}"
    )


if __name__ == "__main__":
    main()
