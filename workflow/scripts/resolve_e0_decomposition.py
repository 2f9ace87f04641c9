"""Rule resolve_e0_decomposition: candidates and resolved sources per population in bins of f_k
and of Mc, per preset, array and e0 (where N_res changes with e0)."""

import sys

sys.stderr = open(snakemake.log[0], "w")

import pandas as pd

from eccpta.provenance import write_csv
from eccpta.resolve.catalogue import read_resolved
from eccpta.resolve.decomposition import e0_decomposition

sm = snakemake
resolved = {
    preset: pd.concat([read_resolved(path)[0] for path in sm.input[f"resolved_{preset}"]], ignore_index=True)
    for preset in sm.params.presets
}
candidates = pd.concat([pd.read_csv(path) for path in sm.input.candidates], ignore_index=True)
table = e0_decomposition(
    candidates,
    resolved,
    subsample_draws=sm.params.subsample_draws,
    arrays=sm.params.arrays,
)
write_csv(sm.output.table, table, float_format="%.6g")
print(
    table[table["binning"] == "fk"]
    .pivot_table(index=["conventions", "populations", "array", "e0"], columns="bin", values="mean_per_population")
    .to_string(),
    file=sys.stderr,
)
