"""Rule arrays_catalogue_comparison: the pool's population model vs PsrPopPy's known Galactic MSPs."""

import sys

sys.stderr = open(snakemake.log[0], "w")

import numpy as np

from eccpta.arrays.msp_population import (
    MSPPool,
    catalogue_like_survey,
    compare_with_catalogue,
    read_galmsps,
)
from eccpta.figures.arrays import fig_catalogue_comparison
from eccpta.figures.style import save
from eccpta.provenance import atomic_output, provenance, write_json

sm = snakemake
cfg = sm.params.arrays["comparison"]
pool = MSPPool.from_hdf5(sm.input.pool)
cat = read_galmsps()
gains = np.logspace(cfg["log10_gain_min"], cfg["log10_gain_max"], cfg["n_gain"])
fit = catalogue_like_survey(sm.params.seed, cfg["n_sim"], gains, catalogue=cat)
stats = {
    "pool": compare_with_catalogue(pool["b_deg"], pool["dm"], cat),
    "catalogue_like": fit["best"],
    "catalogue_like_gain_K_per_Jy": fit["best_gain"],
    "gain_grid": {
        "gains": fit["gains"].tolist(),
        "ks_abs_b": fit["ks_abs_b"].tolist(),
        "ks_log10_dm": fit["ks_log10_dm"].tolist(),
        "n_detected": fit["n_detected"].tolist(),
    },
    "n_sim": fit["n_sim"],
    "ks_tolerance": cfg["ks_tolerance"],
    "catalogue_like_within_tolerance": bool(
        fit["best"]["abs_b"]["ks"] <= cfg["ks_tolerance"] and fit["best"]["log10_dm"]["ks"] <= cfg["ks_tolerance"]
    ),
    "provenance": provenance(config={"seed": sm.params.seed, "arrays": sm.params.arrays}),
}
print(
    f"best gain {fit['best_gain']:.4g} K/Jy: KS |b| {fit['best']['abs_b']['ks']:.3f}, "
    f"log DM {fit['best']['log10_dm']['ks']:.3f}; pool KS |b| {stats['pool']['abs_b']['ks']:.3f}, "
    f"log DM {stats['pool']['log10_dm']['ks']:.3f}",
    file=sys.stderr,
)
write_json(sm.output.json, stats)
fig = fig_catalogue_comparison(cat, pool["b_deg"], pool["dm"], fit["b_deg"], fit["dm"], fit["best_gain"], stats)
with atomic_output(sm.output.png) as png, atomic_output(sm.output.pdf) as pdf:
    save(fig, png, pdf)
