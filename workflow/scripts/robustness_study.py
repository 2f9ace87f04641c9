"""Rule robustness_study: the robustness table, the resolved sources of every library and the figure."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from eccpta.arrays.msp_population import MSPPool
from eccpta.figures.robustness import plot_robustness
from eccpta.population.store import load_tracks
from eccpta.provenance import atomic_output, provenance, write_csv, write_json
from eccpta.resolve.robustness import robustness_study

sm = snakemake
config = sm.params.config
rob = config["robustness"]
# the study's tracks, in the order of robustness_tracks_files
keys = [(float(c), float(e)) for c in rob["C_values"] for e in rob["e0_values"]]
tracks = dict(zip(keys, map(load_tracks, sm.input.tracks), strict=True))
table, sources = robustness_study(
    config, rob, pool=MSPPool.from_hdf5(sm.input.pool), tracks=tracks, workers=sm.threads, log=sys.stderr
)
write_csv(sm.output.table, table)
write_csv(sm.output.sources, sources)
with atomic_output(sm.output.png) as png, atomic_output(sm.output.pdf) as pdf:
    plot_robustness(table, png, pdf, rob["presets"][0])
write_json(sm.output.provenance, provenance(config=config, variants=list(dict.fromkeys(table["variant"]))))
print(table.T.to_string(), file=sys.stderr)
