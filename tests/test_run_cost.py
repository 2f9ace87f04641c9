"""The cost model of a finished run (eccpta.run_cost): dependencies from Snakemake's metadata and the
schedule of the jobs on k slots, against schedules worked out by hand."""

import base64
import json

import pytest
from helpers import approx

from eccpta.run_cost import critical_path, job_needs, makespan, run_jobs


def test_independent_jobs_fill_the_slots():
    assert makespan([4, 4, 4, 4], [(), (), (), ()], 1) == 16
    assert makespan([4, 4, 4, 4], [(), (), (), ()], 2) == 8
    assert makespan([4, 4, 4, 4], [(), (), (), ()], 8) == 4


def test_a_chain_takes_its_sum_on_any_number_of_slots():
    needs = [(), (0,), (1,)]
    assert makespan([1, 2, 3], needs, 1) == 6
    assert makespan([1, 2, 3], needs, 16) == 6
    assert list(critical_path([1, 2, 3], needs)) == [6, 5, 3]


def test_longest_remaining_path_goes_first():
    """Two slots: the job that heads a long chain starts at once (wall 10), a naive order would
    start the two short jobs first (wall 11)."""
    seconds = [1, 1, 2, 8]
    needs = [(), (), (), (2,)]
    assert makespan(seconds, needs, 2) == 10


def test_overhead_is_added_to_every_job():
    assert makespan([1, 1], [(), (0,)], 4, overhead=30) == 62


def test_cycles_and_bad_slots_are_errors():
    with pytest.raises(ValueError, match="cycle"):
        makespan([1, 1], [(1,), (0,)], 2)
    with pytest.raises(ValueError, match="slots"):
        makespan([1], [()], 0)


def test_jobs_and_their_needs_from_snakemake_metadata(tmp_path):
    meta = tmp_path / ".snakemake" / "metadata"
    meta.mkdir(parents=True)

    def record(output, rule, job_hash, start, end, inputs=()):
        name = base64.urlsafe_b64encode(output.encode()).decode()
        body = {"rule": rule, "job_hash": job_hash, "starttime": start, "endtime": end, "input": list(inputs)}
        (meta / name).write_text(json.dumps({**body, "incomplete": False}))

    record("results/a.h5", "draws", 1, 0.0, 10.0)
    record("results/a.csv", "draws", 1, 0.0, 10.001)  # a second output of the same job
    record("results/b.h5", "resolve", 2, 11.0, 15.0, ["results/a.h5", "config/x.yaml"])
    record("elsewhere/c.txt", "other", 3, 0.0, 1.0)  # not under results/
    jobs = run_jobs(tmp_path, "results")
    assert list(jobs["rule"]) == ["draws", "resolve"]
    assert jobs["seconds"].tolist() == approx([10.001, 4.0], 1e-9)
    assert sorted(jobs["outputs"][0]) == ["results/a.csv", "results/a.h5"]
    assert job_needs(jobs) == [(), (0,)]
