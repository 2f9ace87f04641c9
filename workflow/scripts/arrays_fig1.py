"""Rule arrays_fig1: Fig. 1, sky positions of the MPTA pulsars and of the SKA pool."""

import sys

sys.stderr = open(snakemake.log[0], "w")

import numpy as np

from eccpta.arrays.msp_population import MSPPool
from eccpta.arrays.pta import mpta
from eccpta.arrays.sensitivity import read_curves
from eccpta.figures.arrays import fig1_sky
from eccpta.figures.style import save
from eccpta.provenance import atomic_output

sm = snakemake
m = mpta()
pool = MSPPool.from_hdf5(sm.input.pool)
ska = read_curves(sm.input.ska)["attrs"]  # the SKA draw of Fig. 2 (arrays.ska.curve_draw)
fig = fig1_sky(
    m.psr_ra, m.psr_dec, np.deg2rad(pool["ra_deg"]), np.deg2rad(pool["dec_deg"]), ska["psr_ra"], ska["psr_dec"]
)
with atomic_output(sm.output.png) as png, atomic_output(sm.output.pdf) as pdf:
    save(fig, png, pdf)
