# Config validation (before any rule reads config) and helpers shared by all rule files.
from pathlib import Path

import yaml
from snakemake.exceptions import WorkflowError
from snakemake.utils import validate

from eccpta.config_checks import cross_key_errors, unknown_keys
from eccpta.settings import population_models_settings, resolve_settings, results_models_csv, signal_settings

# The top-level schema lists the sections (no unknown keys allowed); each section has its own
# schema, workflow/schemas/<section>.schema.yaml, which also fills in the defaults.
# A bad key or value stops the run here, before any job starts, with the key named: first
# unknown keys (with the nearest valid one), then the schemas, then the constraints across keys.
_SECTIONS = ("signal", "arrays", "population_models", "populations", "resolve")
_SCHEMAS = Path(workflow.basedir) / "workflow" / "schemas"
_unknown = unknown_keys(
    config, {"properties": {k: {} for k in yaml.safe_load((_SCHEMAS / "config.schema.yaml").read_text())["properties"]}}, ""
)
for _section in _SECTIONS:
    _unknown += unknown_keys(
        config.get(_section, {}), yaml.safe_load((_SCHEMAS / f"{_section}.schema.yaml").read_text()), _section
    )
if _unknown:
    raise WorkflowError("Invalid config:\n  " + "\n  ".join(_unknown))
validate(config, schema="../schemas/config.schema.yaml")
for _section in _SECTIONS:
    try:
        validate(config[_section], schema=f"../schemas/{_section}.schema.yaml")
    except WorkflowError as _err:
        raise WorkflowError(f"Invalid config section '{_section}':\n{_err}") from None
# the checks of each section the schemas cannot express (eccpta.settings; the populations section's
# run in populations.smk), then the constraints across sections
for _section, _check in (("signal", signal_settings), ("population_models", population_models_settings),
                         ("resolve", resolve_settings)):
    try:
        _check(config if _section != "population_models" else config[_section])
    except ValueError as _err:
        raise WorkflowError(f"Invalid config section '{_section}': {_err}") from None
_cross = cross_key_errors(config)
if _cross:
    raise WorkflowError("Invalid config (constraints across keys):\n  " + "\n  ".join(_cross))

# Every output lies under results_dir; the model table defaults to the one built there.
RESULTS = config["results_dir"].rstrip("/")
config["populations"]["models_csv"] = results_models_csv(config)
