"""Rule figures_strain_examples: Fig. 7, the harmonics' h_c of two example binaries at e = 0, 0.5,
0.9 against the rms background per e0 and the SKA sensitivity curve (white + red noise)."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: F821 (snakemake object)

import numpy as np  # noqa: E402

from eccpta.arrays.sensitivity import read_curves  # noqa: E402
from eccpta.constants import YR  # noqa: E402
from eccpta.figures.sources import nearest_values  # noqa: E402
from eccpta.figures.strain import (  # noqa: E402
    EXAMPLE_BINARIES,
    EXAMPLE_ECCENTRICITIES,
    harmonic_strain,
    plot_strain_examples,
)
from eccpta.figures.style import save  # noqa: E402
from eccpta.population.store import read_mean_background  # noqa: E402
from eccpta.provenance import atomic_output, write_csv  # noqa: E402

sm = snakemake  # noqa: F821
curves = read_curves(sm.input.ska)
span = float(curves["attrs"]["span_s"])
harmonics = harmonic_strain(EXAMPLE_BINARIES, EXAMPLE_ECCENTRICITIES, span, sm.params.cosmology,
                            sm.params.nmax_factor)
write_csv(sm.output.csv, harmonics, float_format="%.6g")
background = read_mean_background(sm.input.background, array="ska", stat="rms_hc")
keep = np.isin(background["e0"], nearest_values(background["e0"]))
background = {"freqs": background["freqs"], "e0": background["e0"][keep], "hc_mean": background["hc_mean"][keep]}
sensitivity = {"freqs": curves["freqs"], "hc": curves["red"][f"hc_{sm.params.curve}"],
               "label": f"SKA {span / YR:.0f} yr, white + red noise (hasasia {sm.params.curve})"}
print(harmonics.groupby(["binary", "e"])["hc"].agg(["size", "max"]).to_string(), file=sys.stderr)
with atomic_output(sm.output.png) as png, atomic_output(sm.output.pdf) as pdf:
    save(plot_strain_examples(harmonics, background, sensitivity), png, pdf)
