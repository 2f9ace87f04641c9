"""Rule figures_candidate_drift: counts of D_f and D_gamma (full and the paper's gamma'') in log10
bins for the binaries with h > h_th of the subsample populations (every draws file)."""

import sys

sys.stderr = open(snakemake.log[0], "w")

import numpy as np

from eccpta.constants import YR
from eccpta.figures.evolution import combine_counts, drift_counts, drift_values
from eccpta.population.store import DrawsFile
from eccpta.provenance import write_csv

sm = snakemake
span = float(sm.params.span_yr) * YR
parts = []
for path in sm.input.draws:
    draws = DrawsFile(path)
    rows = np.flatnonzero(np.isin(draws.records["draw"], sm.params.draws))
    for k in rows:
        binaries = draws.binaries(k)
        candidates = binaries[binaries["h"] > sm.params.h_threshold]
        parts.append(drift_counts(drift_values(candidates, span), "h_above_threshold"))
    print(f"{path}: {rows.size} populations", file=sys.stderr, flush=True)
counts = combine_counts(parts)
write_csv(sm.output.counts, counts, float_format="%.10g")
