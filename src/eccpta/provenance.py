"""Provenance records and atomic file output.

Every result file carries where it came from: the eccpta version, the git commit of the
working tree it was made in, the versions of eccpta's direct dependencies, and the config; the
run's ``provenance.json`` also lists every distribution installed in the environment.
Outputs are written to a temporary file in the target folder and renamed into place, so an
interrupted job never leaves a truncated file behind.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import re
import subprocess
from functools import cache
from importlib import metadata
from pathlib import Path

import numpy as np
import scipy

from . import __version__


def git_commit(cwd=None) -> str:
    """The git commit hash of ``cwd`` (with ``-dirty`` if it has changes), or 'unknown'."""
    try:
        out = subprocess.run(
            ["git", "describe", "--always", "--dirty", "--abbrev=40"],
            cwd=cwd,
            capture_output=True,
            text=True,
            timeout=10,
            check=True,
        )
        return out.stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def config_digest(config) -> str:
    """SHA-256 of the config serialised as canonical JSON."""
    return hashlib.sha256(json.dumps(config, sort_keys=True, default=str).encode()).hexdigest()


@cache
def dependency_versions() -> dict:
    """{name: version} of eccpta's direct (non-optional) dependencies as installed."""
    names = (
        re.match(r"[A-Za-z0-9_.-]+", req).group(0) for req in metadata.requires("eccpta") or () if "extra ==" not in req
    )
    return {name: metadata.version(name) for name in sorted(names, key=str.lower)}


def installed_versions() -> dict:
    """{name: version} of every distribution installed in the running environment."""
    found = {dist.metadata["Name"]: dist.version for dist in metadata.distributions()}
    return dict(sorted(found.items(), key=lambda item: item[0].lower()))


def provenance(config=None, *, environment=False, **extra) -> dict:
    """A JSON-serialisable provenance record: versions, git commit, config and its digest.

    ``environment=True`` adds ``installed``, the version of every installed distribution."""
    record = {
        "eccpta_version": __version__,
        "git_commit": git_commit(),
        "numpy_version": np.__version__,
        "scipy_version": scipy.__version__,
        "dependencies": dependency_versions(),
    }
    if environment:
        record["installed"] = installed_versions()
    if config is not None:
        record["config"] = config
        record["config_sha256"] = config_digest(config)
    record.update(extra)
    return record


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def atomic_output(path):
    """Yield the temporary path ``.<name>.partial`` next to ``path``; rename it to ``path`` only
    on success. The name is fixed, so a job killed outright (SIGKILL, node failure) leaves at
    most one partial file per output, and the rerun that remakes the output overwrites and
    renames it: no litter survives a resumed run. One writer per output (Snakemake's rule) is
    assumed. The file gets the permissions of a newly created file (0666 less the umask)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.partial")
    tmp.unlink(missing_ok=True)
    try:
        yield tmp
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def write_json(path, obj):
    """Write ``obj`` as indented, key-sorted JSON, atomically."""
    with atomic_output(path) as tmp:
        tmp.write_text(json.dumps(obj, indent=2, sort_keys=True, default=str) + "\n")


def write_csv(path, table, float_format="%.10g"):
    """Write a DataFrame as CSV without its index, atomically (``float_format`` as pandas)."""
    with atomic_output(path) as tmp:
        table.to_csv(tmp, index=False, float_format=float_format)
