"""The config schemas shipped with the package (``eccpta/schemas/<section>.schema.yaml``; the
workflow validates against the same files through ``workflow/schemas``): the one source of every
default, and the checks they express.

A leaf module (no eccpta imports), so the low-level modules can take their keyword defaults from it.
"""

from __future__ import annotations

import copy
import functools
from importlib import resources

import yaml

__all__ = ["load_schema", "schema_defaults", "check_section", "schema_path"]


@functools.cache
def _load(name):
    return yaml.safe_load(resources.files(__package__).joinpath(f"schemas/{name}.schema.yaml").read_text())


def load_schema(name) -> dict:
    """The schema ``name`` (``config`` or a section: ``signal``, ``arrays``, ...) as a dict (a copy)."""
    return copy.deepcopy(_load(name))


def _defaults(prop):
    """Default of one schema property: an object with ``properties`` gives the dict of theirs."""
    if prop.get("type") == "object" and "properties" in prop:
        return {k: _defaults(v) for k, v in prop["properties"].items()}
    return copy.deepcopy(prop.get("default"))


def schema_defaults(name) -> dict:
    """Every default of schema ``name``: ``{key: default}``, nested sections as dicts."""
    return {k: _defaults(v) for k, v in _load(name)["properties"].items()}


@functools.cache
def _validator(name):
    import jsonschema

    schema = _load(name)
    return jsonschema.validators.validator_for(schema)(schema)


def _plain(value):
    """Tuples as lists (what the schemas call arrays), recursively."""
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def check_section(section, name) -> None:
    """Raise ValueError naming the first key of ``section`` (a dict, defaults filled in) that the
    schema ``name`` rejects, as ``name.key[.subkey]``."""
    errors = sorted(_validator(name).iter_errors(_plain(section)), key=lambda e: [str(p) for p in e.path])
    if errors:
        err = errors[0]
        key = ".".join([name, *map(str, err.path)])
        raise ValueError(f"{key}: {err.message}")


def schema_path(name) -> str:
    """The file of schema ``name`` (for :func:`snakemake.utils.validate`, which also fills defaults)."""
    return str(resources.files(__package__).joinpath(f"schemas/{name}.schema.yaml"))
