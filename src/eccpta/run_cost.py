"""What a finished Snakemake run cost, and what another will (docs/layout.md, ``benchmarks/bench_study.py``).

The jobs of a run (rule, start, end, the files they made and read) come from Snakemake's own metadata
(``.snakemake/metadata``), so their durations are those of the run itself. A job needs the jobs that
made its inputs; :func:`makespan` schedules these jobs on a given number of slots (cores, or the jobs
a cluster runs at once), each ready job first by its longest remaining path, so that a user can size a
bigger study (more draws, more models) on their own machine or cluster before running it.
"""

from __future__ import annotations

import base64
import heapq
import json
from pathlib import Path

import numpy as np
import pandas as pd

__all__ = ["run_jobs", "job_needs", "makespan", "critical_path", "disk_per_rule"]


def run_jobs(workdir, results_dir):
    """One row per job that made an output under ``results_dir``.

    Returns
    -------
    pandas.DataFrame
        Columns ``rule``, ``start``, ``end`` [s since the epoch], ``seconds``, ``outputs`` and
        ``inputs`` (lists of paths as Snakemake recorded them), in order of start.
    """
    meta = Path(workdir) / ".snakemake" / "metadata"
    prefix = str(results_dir).rstrip("/") + "/"
    jobs = {}
    for path in meta.rglob("*"):
        if not path.is_file():
            continue
        # Snakemake's record name: the url-safe base64 of the output path, split into '@'-prefixed
        # directories where it exceeds the file-name limit
        name = base64.urlsafe_b64decode("".join(part.removeprefix("@") for part in path.relative_to(meta).parts))
        name = name.decode(errors="replace")
        if not name.startswith(prefix):
            continue
        record = json.loads(path.read_text())
        if record.get("incomplete") or record.get("starttime") is None:
            continue
        # the outputs of one job share its hash; their records differ by milliseconds
        key = (record["rule"], record["job_hash"])
        job = jobs.setdefault(
            key, {"rule": record["rule"], "start": np.inf, "end": -np.inf, "outputs": [], "inputs": set()}
        )
        job["start"], job["end"] = min(job["start"], record["starttime"]), max(job["end"], record["endtime"])
        job["outputs"].append(name)
        job["inputs"].update(record.get("input") or ())
    table = pd.DataFrame(list(jobs.values()), columns=["rule", "start", "end", "outputs", "inputs"])
    table["inputs"] = [sorted(i) for i in table["inputs"]]
    table["seconds"] = table["end"] - table["start"]
    return table.sort_values("start", ignore_index=True)


def job_needs(jobs):
    """For each job (row of :func:`run_jobs`), the rows of the jobs that made its inputs (tuple of int)."""
    made_by = {out: row for row, outs in enumerate(jobs["outputs"]) for out in outs}
    return [
        tuple(sorted({made_by[i] for i in inputs if i in made_by and made_by[i] != row}))
        for row, inputs in enumerate(jobs["inputs"])
    ]


def _successors(needs):
    """Per job, the jobs that wait for it."""
    after = [[] for _ in needs]
    for job, before in enumerate(needs):
        for b in set(before):
            after[b].append(job)
    return after


def critical_path(seconds, needs):
    """Longest chain of durations from each job to the end of the run [s], shape (n_jobs,)."""
    seconds = np.asarray(seconds, dtype=float)
    after = _successors(needs)
    order = _topological(needs)
    tail = np.zeros(seconds.size)
    for job in reversed(order):
        tail[job] = seconds[job] + max((tail[a] for a in after[job]), default=0.0)
    return tail


def _topological(needs):
    """The jobs in an order where each comes after every job it needs; ValueError on a cycle."""
    waiting = [len(set(n)) for n in needs]
    after = _successors(needs)
    ready = [j for j, w in enumerate(waiting) if w == 0]
    order = []
    while ready:
        job = ready.pop()
        order.append(job)
        for a in after[job]:
            waiting[a] -= 1
            if waiting[a] == 0:
                ready.append(a)
    if len(order) != len(needs):
        raise ValueError("the jobs' dependencies form a cycle")
    return order


def makespan(seconds, needs, slots, overhead=0.0):
    """Wall time [s] of the jobs on ``slots`` parallel slots, each job started as soon as a slot is free
    and every job it needs has ended, the ready job with the longest remaining path first.

    Parameters
    ----------
    seconds : array_like, shape (n_jobs,)
        Job durations [s].
    needs : sequence of sequence of int
        Per job, the jobs it waits for (:func:`job_needs`).
    slots : int
        Cores of one machine, or the jobs a cluster runs at once.
    overhead : float
        Added to every job [s] (e.g. a cluster's queueing and start-up).
    """
    if slots < 1:
        raise ValueError(f"slots must be at least 1, got {slots}")
    seconds = np.asarray(seconds, dtype=float) + overhead
    if seconds.size == 0:
        return 0.0
    priority = critical_path(seconds, needs)
    waiting = [len(set(n)) for n in needs]
    after = _successors(needs)
    ready = [(-priority[j], j) for j, w in enumerate(waiting) if w == 0]
    heapq.heapify(ready)
    running, now, free = [], 0.0, slots  # running: (end time, job)
    while ready or running:
        while ready and free:
            _, job = heapq.heappop(ready)
            heapq.heappush(running, (now + seconds[job], job))
            free -= 1
        now, job = heapq.heappop(running)
        free += 1
        for a in after[job]:
            waiting[a] -= 1
            if waiting[a] == 0:
                heapq.heappush(ready, (-priority[a], a))
    return float(now)


def disk_per_rule(jobs, workdir="."):
    """Bytes of the outputs that still exist, summed per rule (files and the files under directories;
    relative paths are taken from ``workdir``)."""
    out = {}
    for rule, outputs in zip(jobs["rule"], jobs["outputs"]):
        size = 0
        for name in outputs:
            path = Path(workdir) / name
            if path.is_file():
                size += path.stat().st_size
            elif path.is_dir():
                size += sum(f.stat().st_size for f in path.rglob("*") if f.is_file())
        out[rule] = out.get(rule, 0) + size
    return out
