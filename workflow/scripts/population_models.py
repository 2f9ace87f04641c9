"""Build the population-model library: candidates.csv, models.csv and a provenance sidecar."""

import sys

from eccpta.population.model_library import build_library, table_csv
from eccpta.provenance import atomic_output, provenance, write_json
from eccpta.settings import population_models_settings

sys.stderr = open(snakemake.log[0], "w")

section = snakemake.params.section
out = snakemake.output
candidates, models, summary = build_library(population_models_settings(section))
with atomic_output(out.candidates) as tmp:
    tmp.write_text(table_csv(candidates))
with atomic_output(out.models) as tmp:
    tmp.write_text(table_csv(models))
write_json(out.provenance, provenance(config={"population_models": section}, summary=summary))
print(
    f"{summary['n_candidates']} candidates, {summary['n_in_range']} in range, "
    f"{summary['n_selected']} selected ({summary['n_completed']} completed)",
    file=sys.stderr,
)
