"""Rule arrays_sensitivity: hasasia curves of the 10-yr MPTA or of one 30-yr SKA draw."""

import sys

sys.stderr = open(snakemake.log[0], "w")

import dataclasses
import json

import numpy as np

from eccpta.arrays.pta import red_noise_relation
from eccpta.arrays.sensitivity import array_curves, write_curves
from eccpta.provenance import atomic_output, provenance
from eccpta.settings import ArraysSettings

sm = snakemake
cfg = sm.params.arrays
settings = ArraysSettings.parse(cfg)
name = sm.wildcards.array
if name == "mpta":
    pta = settings.array("mpta")
    extra = {"white_noise": settings.mpta.white_noise}
else:
    s = settings.ska
    if cfg["curves"].get("n_psr") is not None:  # a smaller draw for the curves alone
        cfg = {**cfg, "ska": {**cfg["ska"], "n_psr": cfg["curves"]["n_psr"]}}
        settings = dataclasses.replace(settings, ska=dataclasses.replace(s, n_psr=cfg["curves"]["n_psr"]))
    pta = settings.array("ska", seed=[sm.params.seed, s.curve_draw], pool=sm.input.pool)
    rel = red_noise_relation(gamma_min=s.red_fit_gamma_min)
    extra = {
        "curve_draw": s.curve_draw,
        "red_relation": json.dumps({k: rel[k] for k in ("slope", "intercept", "n", "rms")}),
    }
curves = array_curves(pta, n_freq=cfg["curves"]["n_freq"], f_min_factor=cfg["curves"]["f_min_factor"])
red_time = (
    f"{curves['red']['seconds']:.1f} s" if curves["red_noise_available"] else "not computed (no red noise: = white)"
)
print(f"{name}: {pta}; hasasia white {curves['white']['seconds']:.1f} s, white + red {red_time}", file=sys.stderr)
with atomic_output(sm.output.h5) as tmp:
    write_curves(
        tmp,
        curves,
        provenance=provenance(config={"seed": sm.params.seed, "arrays": cfg}),
        array=name,
        psr_names=np.array(pta.names, dtype="S"),
        psr_ra=pta.psr_ra,
        psr_dec=pta.psr_dec,
        sigma_w=pta.sigma_w,
        red_log10_A=pta.red_log10_A,
        red_gamma=pta.red_gamma,
        **extra,
    )
