"""Rule posterior_summary: the posterior check's per-source table, the medians per array and SNR bin, the
SNR above which each Fisher error is within 20% of the posterior width, both again per e class, and the
figure of posterior width / Fisher error against SNR."""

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
medians_by_e = median_table(table, by=("array", "e_class", "snr_bin"))
trust_by_e = trust_limits(medians_by_e)
write_csv(sm.output.table, table, float_format="%.7g")
summaries = {"medians": medians, "trust": trust, "medians_by_e": medians_by_e, "trust_by_e": trust_by_e}
for name, frame in summaries.items():
    write_csv(getattr(sm.output, name), frame, float_format="%.4g")
print(*(f.to_string(index=False) for f in summaries.values()), sep="\n\n", file=sys.stderr)
with atomic_output(sm.output.png) as png, atomic_output(sm.output.pdf) as pdf:
    save(plot_posterior_ratios(table), png, pdf)
