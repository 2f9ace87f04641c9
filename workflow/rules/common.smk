# Config validation (before any rule reads config) and helpers shared by all rule files.
from snakemake.exceptions import WorkflowError
from snakemake.utils import validate

# The top-level schema lists the sections (no unknown keys allowed); each section has its own
# schema, workflow/schemas/<section>.schema.yaml, which also fills in the defaults.
# A bad key or value stops the run here, before any job starts, with the key named.
validate(config, schema="../schemas/config.schema.yaml")
for _section in ("signal", "arrays", "population_models", "populations", "resolve"):
    try:
        validate(config[_section], schema=f"../schemas/{_section}.schema.yaml")
    except WorkflowError as _err:
        raise WorkflowError(f"Invalid config section '{_section}':\n{_err}") from None
