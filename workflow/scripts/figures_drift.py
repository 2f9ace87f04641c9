"""Rule figures_drift: Figs 9 (D_f) and 10 (D_gamma, full and the paper's gamma'') for the binaries
with h > h_th of the subsample and for the SKA-resolved sources, with their fractions above 1."""

import sys

sys.stderr = open(snakemake.log[0], "w")

import pandas as pd

from eccpta.constants import YR
from eccpta.figures.evolution import (
    combine_counts,
    drift_counts,
    drift_distribution,
    drift_values,
    plot_drift,
)
from eccpta.figures.style import save
from eccpta.provenance import atomic_output, write_csv
from eccpta.resolve.catalogue import read_resolved

sm = snakemake
sources = pd.concat([read_resolved(p)[0] for p in sm.input.resolved], ignore_index=True)
span = float(sm.params.span_yr) * YR
resolved = drift_counts(drift_values(sources[sources["array"] == "ska"], span), "ska_resolved")
table = drift_distribution(combine_counts([pd.read_csv(sm.input.candidates), resolved]))
title = f"SKA span {sm.params.span_yr:g} yr, {sm.wildcards.conventions} conventions"
# the paper's CDF colours: green in Fig. 9, blue in Fig. 10
for figure, quantities, colour in (
    ("fig09", ["D_f"], "tab:green"),
    ("fig10", ["D_gamma", "D_gamma_paper"], "tab:blue"),
):
    part = table[table["quantity"].isin(quantities)]
    write_csv(sm.output[f"{figure}_csv"], part, float_format="%.6g")
    print(
        part.groupby(["sample", "quantity"], sort=False)[["n_total", "frac_above_1"]].first().to_string(),
        file=sys.stderr,
    )
    with atomic_output(sm.output[f"{figure}_png"]) as png, atomic_output(sm.output[f"{figure}_pdf"]) as pdf:
        save(plot_drift(part, quantities, colour, title), png, pdf)
