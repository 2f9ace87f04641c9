"""The checks of a study config, run when the workflow loads it (workflow/rules/common.smk), before
any job: unknown keys with the nearest valid one, the section schemas, and what the schemas cannot
express (the constraints that tie keys of different sections together, the tables of the custom
arrays). Each message names the key(s) and the value(s)."""

from __future__ import annotations

import difflib
from pathlib import Path

__all__ = ["ConfigError", "check_config", "unknown_keys", "cross_key_errors", "custom_array_errors"]

#: the config sections with a schema of their own (eccpta/schemas/<section>.schema.yaml)
SECTIONS = ("signal", "arrays", "population_models", "populations", "resolve", "robustness")


class ConfigError(ValueError):
    """A study config that the workflow must not run; the message names the bad key(s)."""


def check_config(config):
    """Check a study config (dict, as Snakemake loads it) and fill in the schemas' defaults in place.

    In order: unknown keys (with the nearest valid one), the top-level schema and each section's
    (:func:`snakemake.utils.validate`, which fills the defaults), each section's own checks
    (:mod:`eccpta.settings`), then the constraints across sections (:func:`cross_key_errors`).
    Raises :class:`ConfigError` at the first stage that fails, with every message of that stage.
    """
    from snakemake.exceptions import WorkflowError
    from snakemake.utils import validate

    from . import settings
    from .schema import load_schema, schema_path

    config.setdefault("robustness", {})
    top = {"properties": dict.fromkeys(load_schema("config")["properties"], {})}
    unknown = unknown_keys(config, top, "")
    for section in SECTIONS:
        unknown += unknown_keys(config.get(section, {}), load_schema(section), section)
    if unknown:
        raise ConfigError("Invalid config:\n  " + "\n  ".join(unknown))
    try:
        validate(config, schema=schema_path("config"))
    except WorkflowError as err:
        raise ConfigError(f"Invalid config:\n{err}") from None
    for section in SECTIONS:
        try:
            validate(config[section], schema=schema_path(section))
        except WorkflowError as err:
            raise ConfigError(f"Invalid config section '{section}':\n{err}") from None
    for section, check in (
        ("signal", lambda: settings.signal_settings(config)),
        ("population_models", lambda: settings.population_models_settings(config["population_models"])),
        ("populations", lambda: settings.populations_settings(config["populations"])),
        ("resolve", lambda: settings.resolve_settings(config)),
    ):
        try:
            check()
        except ValueError as err:
            raise ConfigError(f"Invalid config section '{section}': {err}") from None
    cross = cross_key_errors(config)
    if cross:
        raise ConfigError("Invalid config (constraints across keys):\n  " + "\n  ".join(cross))


def unknown_keys(section, schema, path):
    """Messages for the keys of ``section`` that ``schema`` (a JSON schema dict with
    ``properties``, or ``additionalProperties`` for a mapping of user-chosen names) does not know,
    recursively, each with the nearest valid key."""
    out = []
    props = schema.get("properties", {})
    if isinstance(section, dict) and isinstance(schema.get("additionalProperties"), dict):
        # a mapping of user-chosen names (e.g. arrays.custom): each value against the one schema
        return [
            m
            for key, value in section.items()
            for m in unknown_keys(value, schema["additionalProperties"], f"{path}.{key}")
        ]
    if not isinstance(section, dict) or not props:
        return out
    for key, value in section.items():
        name = f"{path}.{key}" if path else key
        if key not in props:
            close = difflib.get_close_matches(str(key), list(props), n=1)
            hint = f"; did you mean '{close[0]}'?" if close else f"; valid keys: {', '.join(sorted(props))}"
            out.append(f"unknown config key '{name}'{hint}")
        else:
            out += unknown_keys(value, props[key], name)
    return out


def _span_days(a):
    return float(a["span_yr"]) * 365.25


def cross_key_errors(config):
    """Messages for every violated constraint between keys (empty if none).

    Parameters
    ----------
    config : dict
        The full config, validated against the schemas (defaults filled in).
    """
    pop, res, arr, lib = config["populations"], config["resolve"], config["arrays"], config["population_models"]
    errors = []
    e0s, cs = [float(v) for v in pop["e0_values"]], [float(v) for v in pop["C_values"]]
    for key, values, grid in (
        ("deep_e0_values", pop["deep_e0_values"], e0s),
        ("deep_C_values", pop["deep_C_values"], cs),
    ):
        bad = [v for v in values if float(v) not in grid]
        if bad:
            other = key.replace("deep_", "")
            errors.append(f"populations.{key} {bad} are not in populations.{other} {grid}")
    n_draws = int(pop["n_draws"])
    for key, draws in (
        ("populations.deep_draws", pop["deep_draws"]),
        ("resolve.subsample.draws", res["subsample"]["draws"]),
        ("resolve.draws", res["draws"] or []),
    ):
        bad = [d for d in draws if not 0 <= int(d) < n_draws]
        if bad:
            errors.append(f"{key} {bad} must lie in 0..populations.n_draws-1 = {n_draws - 1}")
    resolved = [config["signal"]["conventions"], *res["subsample"]["conventions"]]
    if res["posterior"]["preset"] not in resolved:
        errors.append(
            f"resolve.posterior.preset {res['posterior']['preset']!r} is not resolved: it must be "
            f"signal.conventions or in resolve.subsample.conventions {resolved}"
        )
    h_th = res["threshold_study"]["h_thresholds"]
    if min(h_th) < float(pop["deep_h_min"]) * (1 - 1e-12):
        errors.append(
            f"resolve.threshold_study.h_thresholds minimum {min(h_th):g} lies below "
            f"populations.deep_h_min = {pop['deep_h_min']:g} (no population is stored that deep)"
        )
    if float(res["h_threshold"]) < float(pop["storage_h_min"]) * (1 - 1e-12):
        errors.append(
            f"resolve.h_threshold = {res['h_threshold']:g} lies below populations.storage_h_min = "
            f"{pop['storage_h_min']:g} (the candidates below it are not stored)"
        )
    n_models = int(lib["n_models"])
    if pop["models"] is not None:
        bad = [m for m in pop["models"] if int(m) >= n_models]
        if bad:
            errors.append(
                f"populations.models {bad} lie beyond the library (population_models.n_models = {n_models}: "
                f"ids 0..{n_models - 1})"
            )
    n_used = len(pop["models"]) if pop["models"] is not None else n_models
    if int(pop["n_model_chunks"]) > n_used:
        errors.append(f"populations.n_model_chunks = {pop['n_model_chunks']} exceeds the {n_used} models used")
    ska, pool = arr["ska"], arr["ska_pool"]
    for key, n_psr in (("arrays.ska.n_psr", ska["n_psr"]), ("arrays.curves.n_psr", arr["curves"].get("n_psr"))):
        if n_psr is not None and int(n_psr) > int(pool["size"]):
            errors.append(f"{key} = {n_psr} exceeds the pool, arrays.ska_pool.size = {pool['size']}")
    if not float(ska["red_log10_A_min"]) < float(ska["red_log10_A_max"]):
        errors.append(
            f"arrays.ska.red_log10_A_min = {ska['red_log10_A_min']} must be < "
            f"arrays.ska.red_log10_A_max = {ska['red_log10_A_max']}"
        )
    custom = arr.get("custom") or {}
    for key, a in [("mpta", arr["mpta"]), ("ska", arr["ska"]), *((f"custom.{n}", c) for n, c in custom.items())]:
        if _span_days(a) < 4 * float(a["cadence_days"]):
            errors.append(
                f"arrays.{key}.span_yr = {a['span_yr']} is shorter than four cadences "
                f"(arrays.{key}.cadence_days = {a['cadence_days']}): no frequency bin above 1/T"
            )
    return errors + custom_array_errors(custom) + _robustness_errors(config.get("robustness"), pop, lib)


def custom_array_errors(custom):
    """Messages for the ``arrays.custom`` entries (validated by the schema): a name of a built-in
    array, or a table that is missing or does not make an array (:meth:`eccpta.pta.PTA.from_table`, whose
    message names the file, row, pulsar and column). Every table is read here, before any job."""
    from .settings import RESERVED_ARRAY_NAMES, CustomArraySettings

    errors = []
    for name, c in custom.items():
        key = f"arrays.custom.{name}"
        if name in RESERVED_ARRAY_NAMES:
            errors.append(f"{key}: the name is taken (custom arrays cannot be named {', '.join(RESERVED_ARRAY_NAMES)})")
            continue
        if not Path(c["table"]).is_file():
            errors.append(f"{key}.table: {c['table']!r} is not a file (relative to the working directory {Path.cwd()})")
            continue
        if _span_days(c) < 4 * float(c["cadence_days"]):
            continue  # reported with the span
        try:
            CustomArraySettings(name, **c).array()
        except ValueError as err:
            errors.append(f"{key}.table: {err}")
    return errors


def _robustness_errors(rob, pop, lib):
    """The robustness subsample must use the study's seeds: its e0, C and draws in the population grids."""
    if not rob:
        return []
    errors = []
    for key, grid in (("e0_values", pop["e0_values"]), ("C_values", pop["C_values"])):
        bad = [v for v in rob[key] if float(v) not in [float(g) for g in grid]]
        if bad:
            errors.append(f"robustness.{key} {bad} are not in populations.{key} {list(grid)}")
    bad = [d for d in rob["draws"] if not 0 <= int(d) < int(pop["n_draws"])]
    if bad:
        errors.append(f"robustness.draws {bad} must lie in 0..populations.n_draws-1 = {int(pop['n_draws']) - 1}")
    bad = [m for m in rob["models"] or [] if not 0 <= int(m) < int(lib["n_models"])]
    if bad:
        errors.append(
            f"robustness.models {bad} must lie in 0..population_models.n_models-1 = {int(lib['n_models']) - 1}"
        )
    from .resolve.robustness import study_variants

    try:
        study_variants({"population_models": lib}, rob)
    except ValueError as err:
        errors.append(str(err))
    return errors
