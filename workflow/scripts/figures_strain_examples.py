"""Rule figures_strain_examples: Fig. 7, the harmonics' h_c of two example binaries at e = 0, 0.5,
0.9 against the rms background per e0 and the SKA sensitivity curve (white + red noise)."""

import sys

sys.stderr = open(snakemake.log[0], "w")

import numpy as np

from eccpta.arrays.sensitivity import read_curves
from eccpta.constants import YR
from eccpta.figures.sources import nearest_values
from eccpta.figures.strain import (
    EXAMPLE_BINARIES,
    EXAMPLE_ECCENTRICITIES,
    harmonic_strain,
    plot_strain_examples,
)
from eccpta.figures.style import save
from eccpta.population.store import read_mean_background
from eccpta.provenance import atomic_output, write_csv

sm = snakemake
curves = read_curves(sm.input.ska)
span = float(curves["attrs"]["span_s"])
harmonics = harmonic_strain(EXAMPLE_BINARIES, EXAMPLE_ECCENTRICITIES, span, sm.params.cosmology, sm.params.nmax_factor)
write_csv(sm.output.csv, harmonics, float_format="%.6g")
background = read_mean_background(sm.input.background, array="ska", stat="rms_hc")
keep = np.isin(background["e0"], nearest_values(background["e0"]))
background = {"freqs": background["freqs"], "e0": background["e0"][keep], "hc_mean": background["hc_mean"][keep]}
sensitivity = {
    "freqs": curves["freqs"],
    "hc": curves["red"][f"hc_{sm.params.curve}"],
    "label": f"SKA {span / YR:.0f} yr, white + red noise (hasasia {sm.params.curve})",
}
print(harmonics.groupby(["binary", "e"])["hc"].agg(["size", "max"]).to_string(), file=sys.stderr)
with atomic_output(sm.output.png) as png, atomic_output(sm.output.pdf) as pdf:
    save(plot_strain_examples(harmonics, background, sensitivity), png, pdf)
