"""The Snakemake workflow: the DAG of the paper config, config validation before any job, and
an end-to-end run of the tiny config (config/quick.yaml + config/tiny.yaml) in a scratch directory."""

import io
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
from helpers import approx, mpta_table

from eccpta.checksums import verify_file
from eccpta.config_checks import ConfigError, check_config
from eccpta.population.store import DrawsFile
from eccpta.resolve.catalogue import read_resolved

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
    "overlay, n_tracks",
    [("robustness_reduced.yaml", 6), ("robustness_timing.yaml", 9)],
)
def test_robustness_overlays_run_as_documented(tmp_path, overlay, n_tracks):
    """The robustness study's shipped overlays, layered on the paper config as docs/resolve.md says,
    are valid and make the study one job (after the SKA pool and the tracks of its C and e0)."""
    wd = workdir(tmp_path)
    shutil.copy(ROOT / "config" / overlay, wd / "config" / overlay)
    counts = job_counts(["--configfile", f"config/{overlay}", "--", "robustness_study"], wd)
    assert counts.get("robustness_study") == 1 and counts.get("population_tracks") == n_tracks, counts
    assert counts.get("total") == 2 + n_tracks, counts


@pytest.mark.parametrize(
    "overlay, rule, n_jobs",
    [("with_robustness.yaml", "robustness_study", 1), ("with_posterior.yaml", "posterior_chunk", 36)],
)
def test_with_overlays_put_their_study_in_the_full_run(tmp_path, overlay, rule, n_jobs):
    """config/with_robustness.yaml and with_posterior.yaml: `rule all` then runs the robustness study
    once, or the posterior check's 72 sources in 36 jobs, for the report, and the gallery shows its
    figure."""
    wd = workdir(tmp_path)
    shutil.copy(ROOT / "config" / overlay, wd / "config" / overlay)
    assert rule not in job_counts([], wd) and rule not in job_counts(["gallery"], wd)
    assert job_counts(["--configfile", f"config/{overlay}"], wd).get(rule) == n_jobs
    assert job_counts(["gallery", "--configfile", f"config/{overlay}"], wd).get(rule) == n_jobs


#: bad configurations and the key each message must name
BAD_CONFIGS = [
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
    # your own arrays: the table is read before any job
    (
        {"arrays": {"custom": {"mine": {"table": "no.csv", "span_yr": 10, "cadence_days": 14, "snr_threshold": 3}}}},
        "arrays.custom.mine.table: 'no.csv' is not a file",
    ),
    ({"arrays": {"custom": {"mine": {"tabel": "no.csv"}}}}, "did you mean 'table'"),
    ({"robustness": {"e0_values": [0.0, 0.33]}}, "robustness.e0_values"),
    ({"robustness": {"variants": ["ska_pink"]}}, "robustness.variants"),
    ({"robustness": {"presets": ["literal"]}}, "presets"),
]


@pytest.mark.parametrize("overrides, key", BAD_CONFIGS)
def test_bad_config_is_refused_naming_the_key(tmp_path, monkeypatch, overrides, key):
    """Each bad configuration fails the workflow's config check (the one common.smk runs when the
    workflow loads, relative to the working directory), naming the key."""
    wd = workdir(tmp_path, overrides)
    monkeypatch.chdir(wd)
    with pytest.raises(ConfigError) as err:
        check_config(yaml.safe_load((wd / "config" / "config.yaml").read_text()))
    assert key in str(err.value)


#: one case of each stage of the check (a schema, an unknown key, a custom array's table), also run by Snakemake
THROUGH_SNAKEMAKE = ("nmax_factor", "did you mean 'fk_min'", "arrays.custom.mine.table: 'no.csv' is not a file")


@pytest.mark.parametrize("overrides, key", [case for case in BAD_CONFIGS if case[1] in THROUGH_SNAKEMAKE])
def test_bad_config_stops_before_any_job(tmp_path, overrides, key):
    """A bad configuration (a schema, an unknown key, a custom array's table) stops the workflow
    before any job, naming the key."""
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


def test_robustness_study_is_its_own_target_and_the_report_cites_it(tiny_run, tmp_path):
    """`snakemake robustness_study` (not part of `all`) writes one row per variant, each one switch
    from the baseline, with no NaN where populations exist, and its figure; with
    robustness.enabled the comparison report reads it and cites the variant that moves a claim."""
    wd = tmp_path / "wd"
    shutil.copytree(tiny_run, wd, symlinks=True)
    assert "Nothing to be done" in run(["-n", "--cores", "2", *TINY], cwd=wd).stdout  # not in `all`
    run(["--cores", "2", "robustness_study", *TINY], cwd=wd)
    out = wd / "results" / "tiny"
    table = pd.read_csv(out / "tables" / "robustness.csv")
    assert list(table["variant"]) == ["baseline"] * 2 + ["calibration_by_mbh_mass"] * 2
    assert list(table["preset"]) == ["paper", "timing"] * 2  # the default presets
    assert [json.loads(d) for d in table["config_diff"]] == [{}] * 2 + [
        {"population_models.calibration_by": ["density", "mbh_mass"]}
    ] * 2
    assert (table["n_populations"] == 4).all()
    population_columns = [c for c in table if c.startswith(("nres_", "n_", "A_yr", "candidates"))]
    assert table[population_columns].notna().all().all()
    assert (out / "figures" / "robustness.png").stat().st_size > 0
    (wd / "config" / "robust.yaml").write_text(yaml.safe_dump({"robustness": {"enabled": True}}))
    counts = job_counts([*TINY, "config/robust.yaml"], wd)
    # the table is there: only the report (and the provenance record of the new config) reruns
    assert counts.get("report_comparison") == 1, counts
    assert set(counts) <= {"report_comparison", "provenance", "all", "total"}, counts
    run(["--cores", "2", *TINY, "config/robust.yaml"], cwd=wd)
    report = (out / "report" / "comparison.md").read_text()
    assert "robustness study (robustness.csv, paper preset, 4 populations in the baseline)" in report
    assert "the variant that moves it most (of those with at least 25% of its populations) is calibration_by" in report
    assert "results/tiny/tables/robustness.csv" in report


@pytest.mark.skipif(
    __import__("importlib").util.find_spec("dynesty") is None, reason="the posterior check needs dynesty"
)
def test_posterior_validation_runs_one_source(tiny_run, tmp_path):
    """`snakemake posterior_validation` (outside `all`) on a finished tiny run: the tiny config's one
    source on a short budget, its row with both runs' widths beside the Fisher errors, the medians, the
    trust limits (one row per width) and the figure; with resolve.posterior.in_report the comparison
    report reads the medians."""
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
        agree = table[[c for c in table.columns if c.startswith("agree_")]]
        assert agree.shape[1] == 8 and table["run_agreement"].iloc[0] == approx(agree.max(axis=1).iloc[0], rel=1e-6)
        medians = pd.read_csv(out / "posterior" / "posterior_medians.csv")
        assert medians["n"].sum() == 1
        trust = pd.read_csv(out / "posterior" / "posterior_trust.csv")
        assert len(trust) == 8 and set(trust["array"]) == set(selection["array"])
        by_e = pd.read_csv(out / "posterior" / "posterior_medians_by_e.csv")
        assert by_e["n"].sum() == 1 and list(by_e["e_class"]) == list(selection["e_class"])
        trust_by_e = pd.read_csv(out / "posterior" / "posterior_trust_by_e.csv")
        assert len(trust_by_e) == 8 and set(trust_by_e["e_class"]) == set(selection["e_class"])
    assert (out / "figures" / "timing" / "posterior_validation.png").stat().st_size > 0
    # with resolve.posterior.in_report the comparison report reads the medians: only it reruns
    (wd / "config" / "post.yaml").write_text(yaml.safe_dump({"resolve": {"posterior": {"in_report": True}}}))
    counts = job_counts([*TINY, "config/post.yaml"], wd)
    assert counts.get("report_comparison") == 1 and set(counts) <= {"report_comparison", "provenance", "all", "total"}
    run(["--cores", "2", *TINY, "config/post.yaml"], cwd=wd)
    report = (out / "report" / "comparison.md").read_text()
    assert "results/tiny/posterior/posterior_medians.csv" in report
    assert "## The posterior check of the Fisher errors (timing preset)" in report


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


#: the targets of the killed run: N_res of both presets, i.e. the model library, the SKA pool, the
#: population stages and the resolve jobs (the jobs that write the large HDF5 files)
RESOLVED = ["results/tiny/resolve/paper/nres.csv", "results/tiny/resolve/timing/nres.csv"]


def test_killed_run_resumes_with_identical_outputs(tiny_run, tmp_path):
    """SIGKILL the tiny workflow's whole process tree while it writes the populations, unlock, rerun
    (to N_res of both presets): every output is byte-identical to the uninterrupted run's and every
    HDF5 file opens and verifies."""
    wd = tiny_workdir(tmp_path)
    proc = subprocess.Popen(
        SNAKEMAKE + ["--cores", "2", *TINY, "--", *RESOLVED],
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
    run(["--cores", "2", *TINY, "--", *RESOLVED], cwd=wd)
    ref, got = result_files(tiny_run / "results" / "tiny"), result_files(wd / "results" / "tiny")
    assert {Path(t).relative_to("results/tiny") for t in RESOLVED} <= set(got) <= set(ref)
    assert any(p.parts[0] == "populations" for p in got) and any(p.parts[0] == "resolve" for p in got)
    differ = [str(k) for k in got if ref[k].read_bytes() != got[k].read_bytes()]
    assert not differ, f"outputs differ after the resumed run: {differ}"
    assert all(verify_file(p) > 0 for p in got.values() if p.suffix == ".h5")


def _without_array(table, array):
    """The rows of ``array`` without the array column, in file order."""
    return table[table["array"] == array].drop(columns="array").reset_index(drop=True)


def test_custom_array_of_the_mpta_data_resolves_as_the_mpta(tiny_run, tmp_path):
    """``arrays.custom.mine`` = the MPTA's data with its span, cadence and threshold, added to the finished
    tiny run: no population job reruns, and every preset gives ``mine`` the MPTA's N_res, resolved
    catalogue and Fisher errors, a Fisher figure, its headline rows and its line in the report, while the
    built-in arrays' results stay as they were. A new span or cadence reruns the draws."""
    wd = tmp_path / "wd"
    shutil.copytree(tiny_run, wd, symlinks=True)
    mpta_table(wd / "mine.csv")
    mine = {"table": "mine.csv", "span_yr": 10.0, "cadence_days": 14.0, "snr_threshold": 3.0}
    (wd / "config" / "mine.yaml").write_text(yaml.safe_dump({"arrays": {"custom": {"mine": mine}}}))
    (wd / "config" / "long.yaml").write_text(
        yaml.safe_dump({"arrays": {"custom": {"mine": {**mine, "span_yr": 20.0}}}})
    )
    assert job_counts([*TINY, "config/long.yaml"], wd).get("population_draws", 0) >= 1
    counts = job_counts([*TINY, "config/mine.yaml"], wd)
    assert counts.get("resolve_chunk", 0) >= 1 and counts.get("fisher_chunk", 0) >= 1, counts
    assert not [rule for rule in counts if rule.startswith("population")], counts
    before = {p: p.read_bytes() for p in (wd / "results" / "tiny" / "resolve").glob("*/nres.csv")}
    run(["--cores", "2", *TINY, "config/mine.yaml"], cwd=wd)
    res = wd / "results" / "tiny"
    presets = sorted(p.name for p in (res / "resolve").iterdir() if (p / "nres.csv").exists())
    assert len(presets) >= 2
    for preset in presets:
        nres = pd.read_csv(res / "resolve" / preset / "nres.csv")
        pd.testing.assert_frame_equal(_without_array(nres, "mine"), _without_array(nres, "mpta"))
        old = pd.read_csv(io.BytesIO(before[res / "resolve" / preset / "nres.csv"]))
        pd.testing.assert_frame_equal(nres[nres["array"] != "mine"].reset_index(drop=True), old)
        sources = pd.concat([read_resolved(p)[0] for p in sorted((res / "resolve" / preset).glob("chunk~*.h5"))])
        assert (sources["array"] == "mpta").sum() > 0
        pd.testing.assert_frame_equal(_without_array(sources, "mine"), _without_array(sources, "mpta"))
        fisher = pd.concat([pd.read_csv(p) for p in sorted((res / "fisher" / preset).glob("fisher_chunk~*.csv"))])
        pd.testing.assert_frame_equal(_without_array(fisher, "mine"), _without_array(fisher, "mpta"))
        assert (res / "figures" / preset / "fig_fisher_mine.png").stat().st_size > 0
    headline = pd.read_csv(res / "tables" / "headline.csv")
    n_res = headline[headline["quantity"] == "n_res"]
    pd.testing.assert_frame_equal(_without_array(n_res, "mine"), _without_array(n_res, "mpta"))
    assert "- **mine** (your array, not in the paper): " in (res / "report" / "comparison.md").read_text()
    assert all(DrawsFile(p).arrays() == ["mpta", "ska"] for p in (res / "populations" / "draws").glob("*.h5"))
