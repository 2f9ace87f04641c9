"""Rule resolve_summary: N_res of every population and array; medians and 16/84 percentiles per
(array, e0) beside the paper's headline numbers."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: F821 (snakemake object)

import pandas as pd  # noqa: E402

from eccpta.provenance import atomic_output  # noqa: E402
from eccpta.resolve import nres_summary  # noqa: E402

sm = snakemake  # noqa: F821
nres = pd.concat([pd.read_csv(p) for p in sm.input.csv], ignore_index=True)
nres = nres.sort_values(["model", "e0", "C", "draw", "array"], kind="stable").reset_index(drop=True)
summary = nres_summary(nres)
print(summary.to_string(index=False), file=sys.stderr)
with atomic_output(sm.output.nres) as tmp:
    nres.to_csv(tmp, index=False, float_format="%.10g")
with atomic_output(sm.output.summary) as tmp:
    summary.to_csv(tmp, index=False, float_format="%.6g")
