"""Rule fisher_figures: Fig. 8 (SKA) or Fig. A1 (MPTA) and the table of medians per (SNR, e) bin."""

import sys

sys.stderr = open(snakemake.log[0], "w")

import pandas as pd

from eccpta.figures.fisher import error_medians, plot_fisher_errors
from eccpta.figures.style import save
from eccpta.provenance import atomic_output, write_csv

sm = snakemake
table = pd.concat([pd.read_csv(p, keep_default_na=False, na_values=[""]) for p in sm.input.csv], ignore_index=True)
medians = error_medians(table, sm.params.array, sm.params.snr_threshold)
write_csv(sm.output.table, medians, float_format="%.4g")
print(medians.to_string(index=False), file=sys.stderr)
with atomic_output(sm.output.png) as png, atomic_output(sm.output.pdf) as pdf:
    save(plot_fisher_errors(medians, sm.params.array, sm.params.title), png, pdf)
