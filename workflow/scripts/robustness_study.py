"""Rule robustness_study: the robustness table, the resolved sources of every library and the figure."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from eccpta.arrays.msp_population import MSPPool
from eccpta.figures.robustness import plot_robustness
from eccpta.provenance import atomic_output, provenance, write_csv, write_json
from eccpta.resolve.robustness import robustness_study

sm = snakemake
config = sm.params.config
rob = config["robustness"]
table, sources = robustness_study(
    config, rob, pool=MSPPool.from_hdf5(sm.input.pool), workers=sm.threads, log=sys.stderr
)
write_csv(sm.output.table, table)
write_csv(sm.output.sources, sources)
with atomic_output(sm.output.png) as png, atomic_output(sm.output.pdf) as pdf:
    plot_robustness(table, png, pdf, rob["presets"][0])
write_json(sm.output.provenance, provenance(config=config, variants=list(dict.fromkeys(table["variant"]))))
print(table.T.to_string(), file=sys.stderr)
