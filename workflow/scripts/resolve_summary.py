"""Rule resolve_summary: N_res of every population and array; medians and 16/84 percentiles per
(array, e0) beside the paper's headline numbers."""

import sys

sys.stderr = open(snakemake.log[0], "w")

import pandas as pd

from eccpta.provenance import write_csv
from eccpta.resolve.study import nres_summary

sm = snakemake
nres = pd.concat([pd.read_csv(p) for p in sm.input.csv], ignore_index=True)
nres = nres.sort_values(["model", "e0", "C", "draw", "array"], kind="stable").reset_index(drop=True)
summary = nres_summary(nres)
print(summary.to_string(index=False), file=sys.stderr)
write_csv(sm.output.nres, nres, float_format="%.10g")
write_csv(sm.output.summary, summary, float_format="%.6g")
