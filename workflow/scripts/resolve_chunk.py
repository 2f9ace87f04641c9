"""Rule resolve_chunk: resolve every population of a model chunk's draws files (all e0 at one C)
in the three arrays; N_res per population (CSV) and the resolved sources with the subsample's final
backgrounds (HDF5)."""

import sys

sys.stderr = open(snakemake.log[0], "w")

import time

import pandas as pd

from eccpta.arrays.msp_population import MSPPool
from eccpta.provenance import provenance, write_csv
from eccpta.resolve.catalogue import write_resolved
from eccpta.resolve.study import resolve_chunk
from eccpta.settings import StudySettings

sm = snakemake
settings = StudySettings.parse(sm.params.sections, conventions=sm.wildcards.conventions)
pool = MSPPool.from_hdf5(sm.input.pool)
parts = []
for path in sm.input.draws:
    t0 = time.perf_counter()
    parts.append(resolve_chunk(path, settings, draws=sm.params.draws, pool=pool))
    print(
        f"{path}: {len(parts[-1].nres)} (population, array) pairs, {len(parts[-1].sources)} resolved, "
        f"{time.perf_counter() - t0:.1f} s",
        file=sys.stderr,
        flush=True,
    )
nres = pd.concat([p.nres for p in parts], ignore_index=True)
write_csv(sm.output.csv, nres, float_format="%.10g")
write_csv(sm.output.candidates, pd.concat([p.candidates for p in parts], ignore_index=True))
write_resolved(
    sm.output.h5,
    [p.sources for p in parts],
    [p.harmonics for p in parts],
    provenance(config=sm.params.sections, conventions=sm.wildcards.conventions, draws=sm.params.draws),
    [p.final_backgrounds for p in parts],
)
