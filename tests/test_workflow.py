"""The Snakemake workflow: the DAG of the paper config, config validation before any job, and
an end-to-end run of the tiny config (config/quick.yaml + config/tiny.yaml) in a scratch directory."""

import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import h5py
import pandas as pd
import pytest
import yaml
from helpers import approx

from eccpta.checksums import verify_file

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = [sys.executable, "-m", "snakemake", "--snakefile", str(ROOT / "Snakefile")]


def run(args, cwd, check=True):
    proc = subprocess.run(SNAKEMAKE + args, cwd=cwd, capture_output=True, text=True, timeout=3000)
    if check and proc.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed:\n{proc.stdout[-4000:]}\n{proc.stderr[-4000:]}")
    return proc


def workdir(tmp_path, overrides=None):
    """A scratch working directory with the paper config (optionally overridden)."""
    (tmp_path / "config").mkdir()
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    for section, values in (overrides or {}).items():
        if isinstance(values, dict):
            config.setdefault(section, {}).update(values)
        else:
            config[section] = values
    (tmp_path / "config" / "config.yaml").write_text(yaml.safe_dump(config))
    return tmp_path


def job_counts(args, cwd):
    """Jobs per rule that a dry run of ``args`` would run."""
    proc = run(["-n", "--quiet", "rules", "--cores", "2", *args], cwd=cwd)
    counts = {}
    for line in proc.stdout.splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[1].isdigit():
            counts[parts[0]] = int(parts[1])
    return counts


def test_paper_dag_is_small(tmp_path):
    """The full study's job graph stays within ~500 jobs (a DAG this size keeps Snakemake's
    scheduling overhead small)."""
    counts = job_counts([], workdir(tmp_path))
    assert counts.get("all") == 1
    assert counts.get("total", 0) <= 500


@pytest.mark.parametrize(
    "overrides, key",
    [
        # single keys (schemas)
        ({"signal": {"nmax_factor": -1}}, "nmax_factor"),
        ({"signal": {"threshold_definition": "literal"}}, "threshold_definition"),
        ({"signal": {"conventions": "literal"}}, "conventions"),
        ({"populations": {"n_draws": 0}}, "n_draws"),
        ({"populations": {"fk_min": 1e-5}}, "fk_min"),
        ({"arrays": {"mpta": {"white_noise": "tnequad"}}}, "white_noise"),
        ({"population_models": {"log10_a_yr_range": [-14.5, -15.0]}}, "log10_a_yr_range"),
        # unknown keys, with the nearest valid one suggested
        ({"signal": {"unknown_switch": True}}, "unknown_switch"),
        ({"bogus_section": 1}, "bogus_section"),
        ({"populations": {"fk_mn": 1e-10}}, "did you mean 'fk_min'"),
        ({"resolve": {"snr_threshold": {"skaa": 5.0}}}, "resolve.snr_threshold.skaa"),
        # constraints across keys
        ({"resolve": {"threshold_study": {"h_thresholds": [5e-18, 6e-17]}}}, "populations.deep_h_min"),
        ({"populations": {"deep_e0_values": [0.0, 0.55]}}, "populations.deep_e0_values"),
        ({"populations": {"deep_C_values": [3.0]}}, "populations.deep_C_values"),
        ({"populations": {"deep_draws": [12]}}, "populations.deep_draws"),
        ({"resolve": {"subsample": {"draws": [10]}}}, "resolve.subsample.draws"),
        ({"resolve": {"h_threshold": 1e-17}}, "populations.storage_h_min"),
        ({"populations": {"models": [0, 200]}}, "populations.models"),
        ({"arrays": {"ska": {"n_psr": 200000}}}, "arrays.ska_pool.size"),
        ({"arrays": {"ska": {"red_log10_A_min": -13.0, "red_log10_A_max": -14.0}}}, "arrays.ska.red_log10_A_min"),
        ({"arrays": {"mpta": {"span_yr": 0.05}}}, "arrays.mpta.span_yr"),
        ({"populations": {"models": [0, 1], "n_model_chunks": 5}}, "populations.n_model_chunks"),
        ({"arrays": {"curves": {"n_psr": 200000}}}, "arrays.curves.n_psr"),
        ({"results_dir": ""}, "results_dir"),
    ],
)
def test_bad_config_stops_before_any_job(tmp_path, overrides, key):
    """Each bad configuration stops the workflow before any job, naming the key."""
    proc = run(["-n", "--cores", "1"], cwd=workdir(tmp_path, overrides), check=False)
    assert proc.returncode != 0
    assert key in proc.stdout + proc.stderr
    assert "Job stats" not in proc.stdout
    assert not (tmp_path / "results").exists()


TINY = ["--configfile", "config/quick.yaml", "config/tiny.yaml"]
#: files that legitimately differ between two runs of the same config: logs, Snakemake benchmarks
#: (timings) and the report of wall times
VOLATILE = ("logs", "benchmarks")


def tiny_workdir(path):
    wd = workdir(path)
    for name in ("quick.yaml", "tiny.yaml"):
        shutil.copy(ROOT / "config" / name, wd / "config" / name)
    return wd


def result_files(results):
    """Every output under a result tree except :data:`VOLATILE`, by relative path."""
    return {
        p.relative_to(results): p
        for p in sorted(results.rglob("*"))
        if p.is_file() and p.relative_to(results).parts[0] not in VOLATILE
    }


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    """The tiny config run once end to end in a scratch directory."""
    wd = tiny_workdir(tmp_path_factory.mktemp("tiny"))
    run(["--cores", "2", *TINY], cwd=wd)
    return wd


def test_tiny_config_end_to_end(tiny_run):
    """`snakemake --cores 2` on the tiny config builds every target under its own results_dir,
    with provenance, checksummed HDF5 files, and nothing left to do afterwards."""
    wd = tiny_run
    assert sorted(p.name for p in (wd / "results").iterdir()) == ["tiny"]  # nothing outside results_dir
    prov = json.loads((wd / "results" / "tiny" / "provenance.json").read_text())
    assert prov["config"]["seed"] == yaml.safe_load((ROOT / "config" / "config.yaml").read_text())["seed"]
    assert len(prov["config_sha256"]) == 64
    for name in ("fig01_sky", "fig02_sensitivity", "fig03_threshold", "fig04_nres_vs_e0"):
        assert (wd / "results" / "tiny" / "figures" / f"{name}.png").stat().st_size > 0
    headline = pd.read_csv(wd / "results" / "tiny" / "tables" / "headline.csv")
    assert {"n_res", "frac_snr_below_15", "fisher_sky_area_deg2"} <= set(headline["quantity"])
    report = (wd / "results" / "tiny" / "report" / "comparison.md").read_text()
    assert "| claim (where) | published | ours: paper preset | ours: timing preset |" in report
    assert "- **ours, timing preset** (subsample populations): MPTA " in report
    h5 = [p for p in (wd / "results" / "tiny").rglob("*.h5")]
    assert len(h5) > 10 and all(verify_file(p) > 0 for p in h5)
    assert "Nothing to be done" in run(["-n", "--cores", "2", *TINY], cwd=wd).stdout
    # a change of pulsar noise or of an SNR convention reruns the resolving, never a population job
    changes = {
        "arrays": {"ska": {"sigma_w_ns": 50.0}, "mpta": {"white_noise": "efac_equad"}},
        "signal": {"subtract_t0": True},
    }
    (wd / "config" / "change.yaml").write_text(yaml.safe_dump(changes))
    counts = job_counts([*TINY, "config/change.yaml"], wd)
    assert counts.get("resolve_chunk", 0) >= 1, counts
    assert not [rule for rule in counts if rule.startswith("population")], counts


def test_report_html_holds_every_figure_and_the_comparison(tiny_run, tmp_path):
    """`snakemake --report report.html` (README) on a finished run: one self-contained page with
    every figure of the run and the comparison with the paper."""
    html = tmp_path / "report.html"
    run(["--cores", "2", *TINY, "--report", str(html)], cwd=tiny_run)
    text = html.read_text()
    figures = sorted((tiny_run / "results" / "tiny" / "figures").rglob("*.png"))
    assert len(figures) >= 16
    missing = [p.stem for p in figures if p.stem not in text]
    assert not missing, missing
    assert "comparison.md" in text and "Fig. 4. Top: number of resolved binaries" in text


def test_gallery_builds_from_a_finished_run(tiny_run, tmp_path):
    """`snakemake gallery` (README) writes the page with every figure of the run, each PNG at most
    300 kB, the N_res table and the comparison summary, and names the run's commit."""
    wd = tmp_path / "wd"
    shutil.copytree(tiny_run, wd, symlinks=True)
    run(["--cores", "2", "gallery", *TINY], cwd=wd)
    gallery = wd / "results" / "tiny" / "gallery"
    page = (gallery / "results.md").read_text()
    pngs = sorted((gallery / "results").glob("*.png"))
    assert len(pngs) == len(re.findall(r"^!\[", page, re.M)) >= 16
    assert all(p.stat().st_size <= 300_000 and f"results/{p.name}" in page for p in pngs)
    provenance = json.loads((wd / "results" / "tiny" / "provenance.json").read_text())
    assert f"`{provenance['git_commit']}`" in page and "`config/tiny.yaml`" in page
    assert "| paper (all) | 0 |" in page and "- **published** (Truant et al.)" in page


@pytest.mark.skipif(
    __import__("importlib").util.find_spec("dynesty") is None, reason="the posterior check needs dynesty"
)
def test_posterior_validation_runs_one_source(tiny_run, tmp_path):
    """`snakemake posterior_validation` (outside `all`) on a finished tiny run: the tiny config's one
    source on a short budget, its row with both runs' widths beside the Fisher errors, the medians and
    the figure."""
    wd = tmp_path / "wd"
    shutil.copytree(tiny_run, wd, symlinks=True)
    run(["--cores", "2", "posterior_validation", *TINY], cwd=wd)
    out = wd / "results" / "tiny"
    selection = pd.read_csv(out / "posterior" / "selection.csv")
    assert len(selection) <= 1
    if len(selection):
        table = pd.read_csv(out / "posterior" / "posterior_validation.csv")
        assert list(table["source"]) == [0] and table["n_likelihood_calls"].iloc[0] > 0
        ratio = table["post_d_zeta_rel"].iloc[0] / table["fisher_d_zeta_rel"].iloc[0]
        assert table["ratio_d_zeta_rel"].iloc[0] == approx(ratio, rel=1e-6)
        medians = pd.read_csv(out / "posterior" / "posterior_medians.csv")
        assert medians["n"].sum() == 1
    assert (out / "figures" / "timing" / "posterior_validation.png").stat().st_size > 0


def test_corrupted_or_truncated_draws_file_stops_the_job_naming_it(tiny_run, tmp_path):
    """Rows swapped in a draws file (same size, valid values) or a truncated file: the job that
    reads it fails, and the message names the file."""
    wd = tmp_path / "wd"
    shutil.copytree(tiny_run, wd, symlinks=True)
    draws = sorted((wd / "results" / "tiny" / "populations" / "draws").glob("*.h5"))[0]
    rel = draws.relative_to(wd)
    with h5py.File(draws, "r+") as h5:
        rows = h5["binaries"][()]
        h5["binaries"][0], h5["binaries"][1] = rows[1], rows[0]
    proc = run(["--cores", "2", *TINY, "--forcerun", "resolve_chunk"], cwd=wd, check=False)
    assert proc.returncode != 0
    assert f"dataset /binaries of {rel} does not match" in proc.stdout + proc.stderr
    os.truncate(draws, draws.stat().st_size // 2)
    proc = run(["--cores", "2", *TINY, "--forcerun", "resolve_chunk"], cwd=wd, check=False)
    assert proc.returncode != 0 and f"cannot read {rel}" in proc.stdout + proc.stderr


def test_killed_run_resumes_with_identical_outputs(tiny_run, tmp_path):
    """SIGKILL the tiny workflow's whole process tree mid-run, unlock, rerun: every output is
    byte-identical to the uninterrupted run and every HDF5 file opens and verifies."""
    wd = tiny_workdir(tmp_path)
    proc = subprocess.Popen(
        SNAKEMAKE + ["--cores", "2", *TINY],
        cwd=wd,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    draws = wd / "results" / "tiny" / "populations" / "draws"
    deadline = time.monotonic() + 600
    while not (draws.is_dir() and any(draws.glob("*.h5"))) and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.1)
    assert proc.poll() is None, "the run ended before it could be killed mid-way"
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    run(["--unlock", *TINY], cwd=wd)
    run(["--cores", "2", *TINY], cwd=wd)
    ref, got = result_files(tiny_run / "results" / "tiny"), result_files(wd / "results" / "tiny")
    assert sorted(got) == sorted(ref)
    differ = [str(k) for k in ref if ref[k].read_bytes() != got[k].read_bytes()]
    assert not differ, f"outputs differ after the resumed run: {differ}"
    assert all(verify_file(p) > 0 for p in got.values() if p.suffix == ".h5")
