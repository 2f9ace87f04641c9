"""Rule figures_source_properties: Fig. 6, chirp mass, redshift, f_2 and inclination of the sources
the SKA, the MPTA and each custom array resolve per e0, and the summary numbers the paper quotes."""

import sys

sys.stderr = open(snakemake.log[0], "w")

import pandas as pd

from eccpta.constants import YR
from eccpta.figures.sources import plot_source_properties, property_histograms, property_summary
from eccpta.figures.style import save
from eccpta.provenance import atomic_output, write_csv
from eccpta.resolve.catalogue import read_resolved

sm = snakemake
sources = pd.concat([read_resolved(p)[0] for p in sm.input.resolved], ignore_index=True)
spans = {array: float(years) * YR for array, years in sm.params.span_yr.items()}
# the SKA and the MPTA (the paper's), then the custom arrays
arrays = ("ska", "mpta", *(a for a in spans if a not in ("ska", "mpta")))
summary = property_summary(sources, sm.params.e0, spans, arrays=arrays)
write_csv(sm.output.csv, summary, float_format="%.6g")
print(summary.to_string(index=False), file=sys.stderr)
with atomic_output(sm.output.png) as png, atomic_output(sm.output.pdf) as pdf:
    save(
        plot_source_properties(
            property_histograms(sources, sm.params.e0, arrays=arrays),
            spans,
            f"resolved sources, {sm.wildcards.conventions} conventions",
        ),
        png,
        pdf,
    )
