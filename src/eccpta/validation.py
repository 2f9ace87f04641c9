"""Input checks that raise ``ValueError`` naming the offending parameter."""

from __future__ import annotations

import math

import numpy as np


def require_finite(**values):
    """Raise ValueError if any named value contains NaN or inf."""
    for name, value in values.items():
        ok = math.isfinite(value) if isinstance(value, float) else np.isfinite(np.asarray(value, dtype=float)).all()
        if not ok:
            raise ValueError(f"{name} must be finite, got {value!r}")


def require_positive(**values):
    """Raise ValueError unless every named value is finite and > 0."""
    require_finite(**values)
    for name, value in values.items():
        if not np.all(np.asarray(value, dtype=float) > 0):
            raise ValueError(f"{name} must be > 0, got {value!r}")


def require_eccentricity(e, name="e"):
    """Raise ValueError unless every eccentricity is finite and in [0, 1)."""
    require_finite(**{name: e})
    arr = np.asarray(e, dtype=float)
    if np.any(arr < 0) or np.any(arr >= 1):
        raise ValueError(f"{name} must lie in [0, 1), got {e!r}")


SOURCE_KEYS = ("zeta", "fk", "e", "inc", "psi", "l0", "gamma", "ra", "dec")


class CheckedSource(dict):
    """A source mapping that :func:`check_source` has already validated (floats only)."""


def check_source(source):
    """Validate a source mapping (keys of :data:`SOURCE_KEYS`) and return it as floats.

    Raises
    ------
    ValueError
        If a key is missing, a value is non-finite, ``zeta <= 0``, ``fk <= 0``,
        ``e`` outside [0, 1) or ``dec`` outside [-pi/2, pi/2]; the message names the key.
    """
    if isinstance(source, CheckedSource):
        return source
    missing = [k for k in SOURCE_KEYS if k not in source]
    if missing:
        raise ValueError(f"source is missing keys {missing}; needs {list(SOURCE_KEYS)}")
    out = CheckedSource((k, float(source[k])) for k in SOURCE_KEYS)
    require_finite(**out)
    require_positive(zeta=out["zeta"], fk=out["fk"])
    require_eccentricity(out["e"])
    if abs(out["dec"]) > np.pi / 2:
        raise ValueError(f"dec must lie in [-pi/2, pi/2] rad, got {out['dec']!r}")
    return out


def check_sources(sources):
    """Validate many sources at once: a DataFrame or mapping with the :data:`SOURCE_KEYS`
    columns; returns a dict of 1-d float arrays (same checks as :func:`check_source`)."""
    missing = [k for k in SOURCE_KEYS if k not in sources]
    if missing:
        raise ValueError(f"sources lack keys {missing}; need {list(SOURCE_KEYS)}")
    out = {k: np.atleast_1d(np.asarray(sources[k], dtype=float)) for k in SOURCE_KEYS}
    sizes = {v.size for v in out.values()}
    if len(sizes) != 1:
        raise ValueError(f"source columns differ in length: {sorted(sizes)}")
    if next(iter(sizes)):
        require_finite(**out)
        require_positive(zeta=out["zeta"], fk=out["fk"])
        require_eccentricity(out["e"])
        if np.any(np.abs(out["dec"]) > np.pi / 2):
            raise ValueError("dec must lie in [-pi/2, pi/2] rad")
    return out


def merge_defaults(section, defaults, name):
    """A config section with its defaults filled in (a new dict; ``section`` may be None).

    Dict-valued defaults are merged one level deep. Unknown keys, at either level, raise
    ValueError naming them as ``name.key``; an empty dict default (a mapping of user-chosen names,
    e.g. ``arrays.custom``) takes the section's value as it is, for the schema to check.
    """
    import copy

    out = copy.deepcopy(defaults)
    for key, value in (section or {}).items():
        if key not in defaults:
            raise ValueError(f"unknown {name} keys: {sorted(set(section) - set(defaults))}")
        if isinstance(defaults[key], dict) and defaults[key]:
            bad = set(value or {}) - set(defaults[key])
            if bad:
                raise ValueError(f"unknown {name}.{key} keys: {sorted(bad)}")
            out[key].update(copy.deepcopy(value or {}))
        else:
            out[key] = copy.deepcopy(value)
    return out
