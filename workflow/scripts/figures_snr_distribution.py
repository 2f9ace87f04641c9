"""Rule figures_snr_distribution: Fig. 5, the SNR distribution of the SKA detections per e0 (CDF and
the count per SNR bin relative to e0 = 0) and the fraction with SNR < 15."""

import sys

sys.stderr = open(snakemake.log[0], "w")

import pandas as pd

from eccpta.figures.sources import plot_snr_distribution, snr_distribution, snr_edges
from eccpta.figures.style import save
from eccpta.provenance import atomic_output, write_csv
from eccpta.resolve.catalogue import read_resolved

sm = snakemake
sources = pd.concat([read_resolved(p)[0] for p in sm.input.resolved], ignore_index=True)
ska = sources[sources["array"] == "ska"]
edges = snr_edges(sm.params.snr_threshold, float(ska["snr"].max()) if len(ska) else sm.params.snr_threshold)
table = snr_distribution(sources, sm.params.e0, edges, array="ska")
write_csv(sm.output.csv, table, float_format="%.6g")
print(table.groupby("e0")[["n_sources", "frac_snr_below_15"]].first().to_string(), file=sys.stderr)
with atomic_output(sm.output.png) as png, atomic_output(sm.output.pdf) as pdf:
    save(
        plot_snr_distribution(
            table, f"SKA detections (SNR > {sm.params.snr_threshold:g}), {sm.wildcards.conventions} conventions"
        ),
        png,
        pdf,
    )
