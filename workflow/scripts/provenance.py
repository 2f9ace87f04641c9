"""Write the run's provenance record (every installed version, git commit, validated config)."""

import sys

from eccpta.provenance import provenance, write_json

sys.stderr = open(snakemake.log[0], "w")
write_json(snakemake.output[0], provenance(config=snakemake.params.config, environment=True))
