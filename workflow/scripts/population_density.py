"""Merger-rate densities d3n/(dz dlog10M dq) of one model chunk on the population cell grid."""

import json
import sys
import time

import numpy as np

from eccpta.population.distribution import model_density
from eccpta.population.draws import load_models
from eccpta.population.store import save_densities
from eccpta.provenance import provenance
from eccpta.settings import StudySettings

sys.stderr = open(snakemake.log[0], "w")

sm = snakemake
study = StudySettings.parse(sm.params.sections).draws
models = load_models(sm.input.models)
ids = list(sm.params.models)
missing = [i for i in ids if i not in models.index]
if missing:
    raise ValueError(f"populations.models: ids {missing} are not rows of {sm.input.models}")
t0 = time.perf_counter()
# each model's merger-rate density times its calibration factor (models.csv density_scale)
dens = np.stack([model_density(models.loc[i, "model_key"], study) * float(models.loc[i, "density_scale"]) for i in ids])
record = provenance(config=sm.params.sections, models=ids)
save_densities(
    sm.output[0],
    ids,
    [models.loc[i, "model_key"] for i in ids],
    dens,
    {"provenance": json.dumps(record, sort_keys=True, default=str)},
)
print(f"{len(ids)} models, density shape {dens.shape}, {time.perf_counter() - t0:.1f} s", file=sys.stderr)
