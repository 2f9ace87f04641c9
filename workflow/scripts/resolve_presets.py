"""Rule resolve_presets: N_res per array and e0 in every convention preset (all populations and
the subsample) beside the paper's headline numbers; table and Fig. 4."""

import sys

sys.stderr = open(snakemake.log[0], "w")

import pandas as pd

from eccpta.figures.resolve import plot_nres_vs_e0
from eccpta.figures.style import save
from eccpta.paper import NRES
from eccpta.provenance import atomic_output, write_csv
from eccpta.resolve.study import preset_table

sm = snakemake
decomposition = pd.read_csv(sm.input.decomposition)
nres = {preset: pd.read_csv(path) for preset, path in zip(sm.params.presets, sm.input.nres)}
table = preset_table(nres, sm.params.subsample_draws)
print(table.to_string(index=False), file=sys.stderr)
write_csv(sm.output.table, table, float_format="%.6g")
with atomic_output(sm.output.png) as png, atomic_output(sm.output.pdf) as pdf:
    save(plot_nres_vs_e0(table, NRES, decomposition, sm.params.presets[0]), png, pdf)
