"""All populations of one (model chunk, e0, C): HDF5 per-population store and a summary CSV."""

import sys
import time

import h5py
import pandas as pd

from eccpta import draws
from eccpta.provenance import atomic_output, provenance

sys.stderr = open(snakemake.log[0], "w")  # noqa: F821 (snakemake object)

sm = snakemake  # noqa: F821
study = draws.study_config(sm.params.sections)
with h5py.File(sm.input.density, "r") as h5:
    dens = h5["density"][()]
    ids = [int(i) for i in h5["model"][()]]
    keys = [k.decode() for k in h5["model_key"][()]]
tracks = draws.load_tracks(sm.input.tracks)
record = provenance(config=sm.params.sections, e0=sm.params.e0, C=sm.params.C, models=ids,
                    seed_scheme="SeedSequence([seed, model, e0_index, C_index, draw])")
t0 = time.perf_counter()
dist_rows, pop_rows = draws.write_chunk(sm.output.h5, ids, keys, dens, tracks, sm.params.e0, sm.params.C,
                                        study, record, log=sys.stderr)
table = pd.concat([pd.DataFrame(pop_rows).assign(kind="population"),
                   pd.DataFrame(dist_rows).assign(kind="distribution")], ignore_index=True)
with atomic_output(sm.output.csv) as tmp:
    table.to_csv(tmp, index=False, float_format="%.7g")
print(f"{len(pop_rows)} populations in {time.perf_counter() - t0:.1f} s", file=sys.stderr)
