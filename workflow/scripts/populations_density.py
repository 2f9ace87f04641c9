"""Merger-rate densities d3n/(dz dlog10M dq) of one model chunk on the population cell grid."""

import json
import sys
import time

import numpy as np

from eccpta import draws
from eccpta.provenance import provenance

sys.stderr = open(snakemake.log[0], "w")  # noqa: F821 (snakemake object)

sm = snakemake  # noqa: F821
study = draws.study_config(sm.params.sections)
study["populations"]["models_csv"] = sm.input.models
models = draws.load_models(study)
ids = list(sm.params.models)
missing = [i for i in ids if i not in models.index]
if missing:
    raise ValueError(f"populations.models: ids {missing} are not rows of {sm.input.models}")
t0 = time.perf_counter()
dens = np.stack([draws.model_density(models.loc[i, "model_key"], study) for i in ids])
record = provenance(config=sm.params.sections, models=ids)
draws.save_arrays(sm.output[0], {"provenance": json.dumps(record, sort_keys=True, default=str)},
                  density=dens, model=np.asarray(ids, dtype=np.int64),
                  model_key=np.asarray([models.loc[i, "model_key"] for i in ids], dtype="S"))
print(f"{len(ids)} models, density shape {dens.shape}, {time.perf_counter() - t0:.1f} s", file=sys.stderr)
