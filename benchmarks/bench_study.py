"""Where a finished run spent its time, memory and disk, and what another run will cost: per rule
(stage) the jobs, their summed and longest run times, the time per population (every stage) and per
unit (population drawn, (population, array) resolved, Fisher source), the peak memory where the rule
records a Snakemake benchmark and the disk of its outputs; the resolve and Fisher cost per unit of
each convention preset beside the paper preset's (the timing preset's target: at most 2x); then
the projected wall time of the same jobs on k cores and on a cluster that runs j jobs at once
(`eccpta.run_cost.makespan`), also for a study ``--scale`` times as large in the stages that grow
with the number of populations.

    python benchmarks/bench_study.py [--workdir .] [--results-dir results] [--scale 10]
        [--cores 1 2 4 8 16] [--cluster-jobs 50 200] [--cluster-overhead 30]

Job times come from Snakemake's metadata (``.snakemake/metadata``: start and end of every job
of the run that made each output), so the numbers are those of the run itself, not of a re-timing.
On a run still going, every number is that of its finished jobs (the units are counted from the
per-chunk tables those jobs wrote).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import pandas as pd

from eccpta.run_cost import critical_path, disk_per_rule, job_needs, makespan, run_jobs

#: rules whose work grows with the number of populations (more draws or models): scaled by --scale
POPULATION_RULES = (
    "population_draws",
    "population_summary",
    "resolve_chunk",
    "fisher_chunk",
    "resolve_e0_decomposition",
    "figures_drift",
    "figures_candidate_drift",
)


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
    pairs = sum(resolved_pairs(p) for p in (results / "resolve").iterdir() if p.is_dir())
    if pairs:
        out["resolve_chunk"] = (pairs, "(population, array)")
    sources = sum(len(pd.read_csv(p)) for p in (results / "fisher").glob("*/fisher_chunk~*.csv"))
    if sources:
        out["fisher_chunk"] = (sources, "source")
    return out


def resolved_pairs(preset_dir):
    """(population, array) pairs in a preset's per-chunk N_res tables: those of its finished resolve
    jobs, so a run still going is costed by what it has done."""
    return sum(len(pd.read_csv(p)) for p in preset_dir.glob("nres_chunk~*.csv"))


def preset_costs(jobs, results):
    """Per convention preset: the summed time of its resolve and Fisher jobs, its (population, array)
    pairs and Fisher sources, and their cost per unit, with each preset's ratio to the paper preset's."""
    rows = []
    for preset_dir in sorted(p for p in (results / "resolve").iterdir() if p.is_dir()):
        pairs = resolved_pairs(preset_dir)
        if not pairs:
            continue
        preset = preset_dir.name
        row = {"preset": preset}
        for rule, stage, unit_count in (
            ("resolve_chunk", "resolve", pairs),
            (
                "fisher_chunk",
                "fisher",
                sum(len(pd.read_csv(p)) for p in (results / "fisher" / preset).glob("fisher_chunk~*.csv")),
            ),
        ):
            mine = jobs[(jobs["rule"] == rule) & jobs["outputs"].map(lambda o: f"/{stage}/{preset}/" in o[0])]
            row[f"{stage}_s"] = mine["seconds"].sum()
            row[f"{stage}_units"] = unit_count
            row[f"{stage}_ms_per_unit"] = 1e3 * row[f"{stage}_s"] / unit_count if unit_count else float("nan")
        rows.append(row)
    table = pd.DataFrame(rows, columns=["preset"] + [c for r in rows[:1] for c in r if c != "preset"])
    table = table.set_index("preset")
    if "paper" in table.index:
        for stage in ("resolve", "fisher"):
            table[f"{stage}_vs_paper"] = table[f"{stage}_ms_per_unit"] / table.loc["paper", f"{stage}_ms_per_unit"]
    return table


def disk(results):
    """Disk use [GB] of each top-level part of the result tree."""
    return {
        p.name: sum(f.stat().st_size for f in p.rglob("*") if f.is_file()) / 1e9
        for p in sorted(results.iterdir())
        if p.is_dir()
    }


def cost_model(jobs, scale, cores, cluster_jobs, cluster_overhead):
    """Projected wall time [h] of the run's jobs, their population stages scaled by ``scale``, on each
    number of cores and cluster slots; with the two lower bounds (summed time / slots, critical path)."""
    needs = job_needs(jobs)
    seconds = jobs["seconds"].where(~jobs["rule"].isin(POPULATION_RULES), jobs["seconds"] * scale).to_numpy()
    longest = critical_path(seconds, needs).max()
    rows = [
        {
            "where": f"{k} cores",
            "wall_h": makespan(seconds, needs, k) / 3600,
            "bound_h": max(seconds.sum() / k, longest) / 3600,
        }
        for k in cores
    ]
    rows += [
        {
            "where": f"cluster, {j} jobs at once, +{cluster_overhead:g} s per job",
            "wall_h": makespan(seconds, needs, j, overhead=cluster_overhead) / 3600,
            "bound_h": max(
                (seconds + cluster_overhead).sum() / j, critical_path(seconds + cluster_overhead, needs).max()
            )
            / 3600,
        }
        for j in cluster_jobs
    ]
    return pd.DataFrame(rows), seconds.sum() / 3600


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--workdir", default=".", help="directory snakemake ran in")
    parser.add_argument("--results-dir", default="results", help="the run's results_dir (relative to --workdir)")
    parser.add_argument("--scale", type=float, default=1.0, help="populations of the projected study / this run's")
    parser.add_argument("--cores", type=int, nargs="+", default=[1, 2, 4, 8, 16], help="cores of the projections")
    parser.add_argument(
        "--cluster-jobs", type=int, nargs="+", default=[50, 200], help="cluster slots of the projections"
    )
    parser.add_argument(
        "--cluster-overhead", type=float, default=30.0, help="queueing and start-up per cluster job [s]"
    )
    args = parser.parse_args(argv)
    results = Path(args.workdir) / args.results_dir
    jobs = run_jobs(args.workdir, args.results_dir)
    if jobs.empty:
        raise SystemExit(f"no finished jobs recorded for {results} in {args.workdir}/.snakemake/metadata")
    per_rule = (
        jobs.groupby("rule")["seconds"]
        .agg(jobs="size", total_s="sum", max_s="max")
        .sort_values("total_s", ascending=False)
    )
    count, rss, size = units(results), peak_memory(results), disk_per_rule(jobs, args.workdir)
    n_pop = count.get("population_draws", (float("nan"),))[0]
    per_rule["per_population_ms"] = 1e3 * per_rule["total_s"] / n_pop
    per_rule["per_unit_ms"] = [
        1e3 * per_rule.loc[r, "total_s"] / count[r][0] if r in count else float("nan") for r in per_rule.index
    ]
    per_rule["unit"] = [count[r][1] if r in count else "" for r in per_rule.index]
    per_rule["peak_rss_MB"] = [rss.get(r, float("nan")) for r in per_rule.index]
    per_rule["disk_GB"] = [size.get(r, 0) / 1e9 for r in per_rule.index]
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
    if (results / "resolve").is_dir():
        print("\nper preset (resolve: per (population, array) pair; Fisher: per source):")
        print(preset_costs(jobs, results).to_string(float_format=lambda v: f"{v:.4g}"))
    model, summed = cost_model(jobs, args.scale, args.cores, args.cluster_jobs, args.cluster_overhead)
    print(
        f"\nprojected wall time of these jobs, the stages {', '.join(POPULATION_RULES)} x{args.scale:g} "
        f"(summed job time {summed:.2f} h; bound = max(summed / slots, critical path)):"
    )
    print(model.to_string(index=False, float_format=lambda v: f"{v:.2f}"))


if __name__ == "__main__":
    main()
