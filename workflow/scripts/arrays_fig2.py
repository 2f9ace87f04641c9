"""Rule arrays_fig2: Fig. 2, hasasia sensitivity curves of the MPTA and the SKA (+ optional background)."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from eccpta.arrays.sensitivity import read_curves
from eccpta.figures.arrays import fig2_sensitivity
from eccpta.figures.style import save
from eccpta.population.store import read_mean_background
from eccpta.provenance import atomic_output

sm = snakemake
curves = {"mpta": read_curves(sm.input.mpta), "ska": read_curves(sm.input.ska)}
bg_path = sm.input.get("background", None)
background = read_mean_background(bg_path if isinstance(bg_path, str) else bg_path[0]) if bg_path else None
fig = fig2_sensitivity(curves, curve=sm.params.arrays["fig2"]["curve"], background=background)
with atomic_output(sm.output.png) as png, atomic_output(sm.output.pdf) as pdf:
    save(fig, png, pdf)
