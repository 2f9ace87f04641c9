"""profiles/slurm end to end on a single-node SLURM cluster on localhost (tests/slurm_cluster.py):
the tiny config runs locally and, at the same time, through the Snakemake SLURM executor plugin,
and every output must be the same, byte for byte.

Opt-in (``pytest -m slurm``; ``bash .ci/run`` runs it): the fixture installs Debian packages and
starts root daemons. It skips, with the reason, where it cannot (not root, no apt-get, packages
not installable, plugin not installed).
"""

import importlib.util
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest
import yaml
from slurm_cluster import (
    DEFAULT_PARTITION,
    PARTITION,
    LocalSlurmCluster,
    install_packages,
)
from test_profiles import local_rules, profile_request

from eccpta.checksums import verify_file

pytestmark = pytest.mark.slurm

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = [sys.executable, "-m", "snakemake", "--snakefile", str(ROOT / "Snakefile")]
PROFILE = ROOT / "profiles" / "slurm"
#: plugin flags for a cluster without slurmdbd (tests/slurm_cluster.py)
NO_ACCOUNTING = ["--slurm-status-command", "squeue", "--slurm-init-seconds-before-status-checks", "1"]
#: hard limit of one snakemake run [s]; snakemake ignores SIGTERM while jobs are queued
TIMEOUT = 1800
#: result files that legitimately differ between two runs: logs (timings, host names) and
#: benchmarks (timings)
VOLATILE_DIRS = {"logs", "benchmarks"}
#: the tiny config (layered on the quick one) and its result tree
CONFIG = ["--configfile", "config/quick.yaml", "config/tiny.yaml"]
RESULTS = "results/tiny"


@pytest.fixture(scope="module")
def cluster():
    """A running single-node cluster (partitions main and eccpta), stopped and removed afterwards."""
    if os.geteuid() != 0:
        pytest.skip("the SLURM test runs slurmctld, slurmd and munged as root: run it as root")
    if importlib.util.find_spec("snakemake_executor_plugin_slurm") is None:
        pytest.skip("snakemake-executor-plugin-slurm is not installed: pip install -e '.[slurm]'")
    reason = install_packages()
    if reason:
        pytest.skip(f"cannot install the SLURM packages: {reason}")
    slurm = LocalSlurmCluster()
    try:
        slurm.start()
        yield slurm
    finally:
        slurm.stop()
        slurm.remove()


def run_env(slurm: LocalSlurmCluster) -> dict:
    """The cluster's environment without the caller's own SLURM settings (sbatch options, a site
    profile), so that only what a test sets reaches sbatch; a fixed matplotlib backend."""
    env = {
        key: val
        for key, val in slurm.env.items()
        if not key.startswith(("SBATCH_", "SLURM_", "SNAKEMAKE_")) or key == "SLURM_CONF"
    }
    return {**env, "MPLBACKEND": "Agg"}


def tiny_workdir(path: Path) -> Path:
    """A scratch working directory with the paper, quick and tiny configs (as in test_workflow)."""
    (path / "config").mkdir(parents=True)
    for name in ("config.yaml", "quick.yaml", "tiny.yaml"):
        shutil.copy(ROOT / "config" / name, path / "config" / name)
    return path


def snakemake(args, cwd: Path, env: dict) -> tuple[subprocess.CompletedProcess, float]:
    """Run snakemake under a hard ``timeout -s KILL``; the process and its wall time [s]."""
    return finish(start(args, cwd, env))


def start(args, cwd: Path, env: dict) -> tuple[subprocess.Popen, list, float]:
    """Start snakemake under a hard ``timeout -s KILL``, its output in temporary files."""
    command = ["timeout", "-s", "KILL", str(TIMEOUT), *SNAKEMAKE, *args]
    out, err = (tempfile.TemporaryFile(mode="w+") for _ in range(2))
    popen = subprocess.Popen(command, cwd=cwd, env=env, stdout=out, stderr=err, text=True)
    return popen, [command, out, err], time.monotonic()


def finish(started) -> tuple[subprocess.CompletedProcess, float]:
    """Wait for a snakemake from :func:`start`; the completed process and the time from its start
    until it was waited for [s] (its wall time when waited for at once)."""
    popen, (command, out, err), t0 = started
    popen.wait()
    seconds = time.monotonic() - t0
    out.seek(0), err.seek(0)
    with out, err:
        return subprocess.CompletedProcess(command, popen.returncode, out.read(), err.read()), seconds


def result_files(workdir: Path) -> dict[str, Path]:
    """Every file the run wrote, by path relative to ``workdir``, except snakemake's own state
    (.snakemake/: metadata, the plugin's job logs), the config we put there and VOLATILE_DIRS."""
    files = {}
    for path in sorted(workdir.rglob("*")):
        rel = path.relative_to(workdir)
        if path.is_file() and rel.parts[0] not in (".snakemake", "config") and not VOLATILE_DIRS & set(rel.parts):
            files[str(rel)] = path
    return files


def minutes(limit: str) -> float:
    """A squeue time limit ([days-][hours:]minutes:seconds) in minutes."""
    days, _, clock = limit.rpartition("-")
    seconds = 0
    for part in clock.split(":"):
        seconds = 60 * seconds + int(part)
    return int(days or 0) * 1440 + seconds / 60


def failure(what: str, proc: subprocess.CompletedProcess, slurm: LocalSlurmCluster, workdir: Path) -> str:
    """The message of a failed run: snakemake's output, the SLURM logs of failed jobs (the plugin
    deletes those of successful ones) and the daemons' logs."""
    job_logs = "".join(
        f"--- {path.relative_to(workdir)}:\n{path.read_text(errors='replace')[-2000:]}\n"
        for path in sorted((workdir / ".snakemake" / "slurm_logs").rglob("*.log"))
    )
    killed = ", killed by the timeout" if proc.returncode == -9 else ""
    return (
        f"{what} failed (exit {proc.returncode}{killed}):\n--- snakemake stdout (tail):\n{proc.stdout[-3000:]}\n"
        f"--- snakemake stderr (tail):\n{proc.stderr[-6000:]}\n{job_logs}"
        f"--- slurmctld.log (tail):\n{slurm.log_tail('slurmctld')}\n--- slurmd.log (tail):\n{slurm.log_tail('slurmd')}"
    )


def submitted_jobs(log: str, slurm: LocalSlurmCluster) -> list[dict]:
    """The SLURM jobs a snakemake run (its log) submitted, as slurmctld holds them, with their rule."""
    jobs = {job["id"]: job for job in slurm.jobs()}
    found = []
    for jobid in re.findall(r"has been submitted with SLURM jobid (\d+)", log):
        job = jobs[jobid]
        found.append({**job, "rule": re.match(r"rule_(\w+?)(?:_wildcards_|$)", job["comment"]).group(1)})
    return found


def test_tiny_config_on_slurm_matches_local_run(cluster, tmp_path, capsys):
    """The tiny config through ``--executor slurm`` with profiles/slurm (account and partition on
    the command line) writes exactly the files of a local ``--cores 2`` run, byte for byte; every
    non-local job went through SLURM with the profile's memory and runtime, every local rule ran on
    the host."""
    env = run_env(cluster)
    local, remote = tiny_workdir(tmp_path / "local"), tiny_workdir(tmp_path / "slurm")
    # the local run beside the SLURM run: most of the SLURM run's wall time is job submission and polling
    local_run = start(["--cores", "2", *CONFIG], local, env)
    proc, t_slurm = snakemake(
        [
            "--workflow-profile",
            str(PROFILE),
            *CONFIG,
            "--default-resources",
            "slurm_account=eccpta-cli",
            f"slurm_partition={PARTITION}",
            *NO_ACCOUNTING,
        ],
        remote,
        env,
    )
    local_proc, t_local = finish(local_run)
    assert local_proc.returncode == 0, failure("the local run", local_proc, cluster, local)
    assert proc.returncode == 0, failure("the SLURM run", proc, cluster, remote)
    with capsys.disabled():
        print(f"\ntiny config: SLURM {t_slurm:.0f} s, the local --cores 2 run beside it done within {t_local:.0f} s")

    # every non-local job was a SLURM job with the requested account and partition and the
    # profile's resources; the local rules ran on the host
    submitted = submitted_jobs(proc.stderr, cluster)
    ran_locally = set(re.findall(r"^localrule (\w+):", proc.stderr, re.MULTILINE))
    assert submitted and ran_locally, proc.stderr[-3000:]
    assert ran_locally <= local_rules(), f"rules run on the host but not in localrules: {ran_locally - local_rules()}"
    for job in submitted:
        assert job["rule"] not in local_rules(), f"local rule {job['rule']} was submitted to SLURM"
        assert (job["state"], job["account"], job["partition"]) == ("COMPLETED", "eccpta-cli", PARTITION), job
        assert job["mem"] == f"{profile_request(job['rule'], 'mem_mb')}M", job
        assert minutes(job["limit"]) == profile_request(job["rule"], "runtime"), job

    # the same files, byte for byte; every HDF5 file opens and matches its checksums
    local_files, remote_files = result_files(local), result_files(remote)
    assert local_files and sorted(local_files) == sorted(remote_files)
    differ = [rel for rel in local_files if local_files[rel].read_bytes() != remote_files[rel].read_bytes()]
    assert not differ, f"files that differ between the local and the SLURM run: {differ}"
    h5 = [path for rel, path in remote_files.items() if rel.endswith(".h5")]
    assert h5 and all(verify_file(path) > 0 for path in h5)
    with capsys.disabled():
        print(f"{len(local_files)} result files identical ({len(h5)} HDF5 files verified)")


@pytest.mark.parametrize("route", ["sbatch_variables", "site_profile"])
def test_account_and_partition_from_the_environment(cluster, tmp_path, route):
    """What reaches sbatch from the environment (docs/cluster.md, "Account and partition"), on one job:
    SBATCH_ACCOUNT does (the plugin passes no -A of its own), SBATCH_PARTITION does not (the plugin
    passes the cluster's default partition); a site profile named by $SNAKEMAKE_PROFILE sets both,
    its values may name environment variables."""
    env = run_env(cluster)
    if route == "sbatch_variables":
        env.update(SBATCH_ACCOUNT="eccpta-env", SBATCH_PARTITION=PARTITION)
        expected = ("eccpta-env", DEFAULT_PARTITION)
    else:
        site = tmp_path / "site-profile"
        site.mkdir()
        (site / "config.yaml").write_text(
            yaml.safe_dump(
                {
                    "default-resources": {
                        "slurm_account": "$ECCPTA_TEST_ACCOUNT",
                        "slurm_partition": "$ECCPTA_TEST_PARTITION",
                    }
                }
            )
        )
        env.update(SNAKEMAKE_PROFILE=str(site), ECCPTA_TEST_ACCOUNT="eccpta-site", ECCPTA_TEST_PARTITION=PARTITION)
        expected = ("eccpta-site", PARTITION)
    workdir = tiny_workdir(tmp_path / "run")
    proc, _ = snakemake(
        ["--workflow-profile", str(PROFILE), f"{RESULTS}/arrays/ska_pool.h5", *CONFIG, *NO_ACCOUNTING], workdir, env
    )
    assert proc.returncode == 0, failure(f"the SLURM run ({route})", proc, cluster, workdir)
    [job] = submitted_jobs(proc.stderr, cluster)
    assert (job["rule"], job["state"], job["account"], job["partition"]) == ("arrays_ska_pool", "COMPLETED", *expected)
