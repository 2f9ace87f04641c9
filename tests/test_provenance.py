"""Provenance records and atomic output: what every result file carries and how it is written."""

import json
import subprocess

import pandas as pd
import pytest

from eccpta import __version__
from eccpta.provenance import (
    atomic_output,
    config_digest,
    git_commit,
    provenance,
    write_csv,
    write_json,
)


def test_git_commit_inside_and_outside_a_repository(tmp_path):
    assert git_commit(tmp_path) == "unknown"
    subprocess.run(["git", "init", "-q", str(tmp_path)], check=True)
    (tmp_path / "a.txt").write_text("a")
    env = ["-c", "user.name=t", "-c", "user.email=t@example.org"]
    subprocess.run(["git", *env, "-C", str(tmp_path), "add", "a.txt"], check=True)
    subprocess.run(["git", *env, "-C", str(tmp_path), "commit", "-q", "-m", "a"], check=True)
    clean = git_commit(tmp_path)
    assert len(clean) == 40 and all(c in "0123456789abcdef" for c in clean)
    (tmp_path / "a.txt").write_text("b")
    assert git_commit(tmp_path) == clean + "-dirty"


def test_config_digest_is_canonical():
    a = {"seed": 1, "signal": {"nmax_factor": 4, "subtract_t0": False}}
    b = {"signal": {"subtract_t0": False, "nmax_factor": 4}, "seed": 1}
    assert config_digest(a) == config_digest(b) and len(config_digest(a)) == 64
    assert config_digest(a) != config_digest({**a, "seed": 2})


def test_provenance_record():
    rec = provenance(config={"seed": 3}, job="x")
    assert rec["eccpta_version"] == __version__ and rec["job"] == "x"
    assert rec["config"] == {"seed": 3} and rec["config_sha256"] == config_digest({"seed": 3})
    assert {"git_commit", "numpy_version", "scipy_version"} <= set(rec)
    assert "config" not in provenance()
    json.dumps(rec)  # serialisable


def test_provenance_names_every_dependency_version():
    from importlib import metadata

    import astropy
    import h5py
    import pandas

    deps = provenance()["dependencies"]
    assert {"astropy", "hasasia", "pandas", "h5py", "snakemake", "numpy", "scipy"} <= set(deps)
    assert deps["astropy"] == astropy.__version__ and deps["h5py"] == h5py.__version__
    assert deps["pandas"] == pandas.__version__ and deps["snakemake"] == metadata.version("snakemake")
    assert "pytest" not in deps  # an optional (test) dependency is not a dependency of the study
    installed = provenance(environment=True)["installed"]
    assert installed["eccpta"] == __version__ and installed["pytest"] == metadata.version("pytest")
    assert "installed" not in provenance()


def test_atomic_output_keeps_the_old_file_on_failure(tmp_path):
    target = tmp_path / "sub" / "out.txt"
    with atomic_output(target) as tmp:
        tmp.write_text("first")
    assert target.read_text() == "first"
    with pytest.raises(RuntimeError):
        with atomic_output(target) as tmp:
            tmp.write_text("half-written")
            raise RuntimeError("job killed")
    assert target.read_text() == "first"
    assert sorted(p.name for p in target.parent.iterdir()) == ["out.txt"]  # no temporary left


def test_atomic_output_replaces_the_partial_file_of_a_killed_writer(tmp_path):
    """A writer killed outright leaves its partial file; the next write of the same output
    overwrites and renames it, leaving only the output."""
    target = tmp_path / "out.h5"
    stale = tmp_path / ".out.h5.partial"
    stale.write_text("half-written by a killed job, longer than the new content")
    with atomic_output(target) as tmp:
        assert tmp == stale and not tmp.exists()
        tmp.write_text("new")
    assert target.read_text() == "new"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.h5"]


def test_outputs_respect_the_umask(tmp_path):
    import os

    old = os.umask(0o022)
    try:
        write_json(tmp_path / "a.json", {"a": 1})
        assert (tmp_path / "a.json").stat().st_mode & 0o777 == 0o644
        os.umask(0o077)
        write_json(tmp_path / "b.json", {"a": 1})
        assert (tmp_path / "b.json").stat().st_mode & 0o777 == 0o600
    finally:
        os.umask(old)


def test_write_json_and_csv(tmp_path):
    write_json(tmp_path / "a.json", {"b": 1, "a": [1, 2]})
    text = (tmp_path / "a.json").read_text()
    assert json.loads(text) == {"a": [1, 2], "b": 1} and text.index('"a"') < text.index('"b"')
    table = pd.DataFrame({"x": [1.0 / 3, 2.0], "n": [1, 2]})
    write_csv(tmp_path / "t.csv", table, float_format="%.4g")
    assert (tmp_path / "t.csv").read_text() == "x,n\n0.3333,1\n2,2\n"
