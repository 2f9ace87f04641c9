"""Rule posterior_selection: the validation sample of the posterior check, drawn (seeded) per array, SNR
bin and eccentricity class from the Fisher tables of resolve.posterior.preset."""

import sys

sys.stderr = open(snakemake.log[0], "w")

import pandas as pd

from eccpta.fisher.selection import select_sources
from eccpta.provenance import write_csv

sm = snakemake
post = sm.params.posterior
table = pd.concat([pd.read_csv(p, keep_default_na=False, na_values=[""]) for p in sm.input.csv], ignore_index=True)
picked = pd.concat(
    [select_sources(table, a, post["snr_edges"][a], post["per_bin"][a], sm.params.seed) for a in ("ska", "mpta")],
    ignore_index=True,
)
if post["max_sources"] is not None:
    picked = picked.iloc[: post["max_sources"]]
picked.insert(0, "source", range(len(picked)))
print(f"{len(table)} resolved sources, {len(picked)} selected:", file=sys.stderr)
print(picked.groupby(["array", "snr_bin", "e_class"]).size().to_string(), file=sys.stderr)
write_csv(sm.output.csv, picked, float_format="%.10g")
