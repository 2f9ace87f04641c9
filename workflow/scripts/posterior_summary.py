"""Rule posterior_summary: the posterior check's per-source table, the medians per array and SNR bin, the
SNR above which each Fisher error is within 20% of the posterior width, and the figure of posterior
width / Fisher error against SNR."""

import sys

sys.stderr = open(snakemake.log[0], "w")

import pandas as pd
from pandas.errors import EmptyDataError

from eccpta.figures.posterior import plot_posterior_ratios
from eccpta.figures.style import save
from eccpta.fisher.posterior_study import median_table, trust_limits
from eccpta.provenance import atomic_output, write_csv


def read(path):
    try:
        return pd.read_csv(path, keep_default_na=False, na_values=[""])
    except EmptyDataError:  # a job with no source of the selection
        return pd.DataFrame()


sm = snakemake
table = pd.concat([read(p) for p in sm.input.csv], ignore_index=True)
medians = median_table(table)
trust = trust_limits(medians)
write_csv(sm.output.table, table, float_format="%.7g")
write_csv(sm.output.medians, medians, float_format="%.4g")
write_csv(sm.output.trust, trust, float_format="%.4g")
print(medians.to_string(index=False), trust.to_string(index=False), sep="\n\n", file=sys.stderr)
with atomic_output(sm.output.png) as png, atomic_output(sm.output.pdf) as pdf:
    save(plot_posterior_ratios(table), png, pdf)
