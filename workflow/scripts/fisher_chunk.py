"""Rule fisher_chunk: Fisher errors of every source resolved in the subsample populations of a model
chunk's draws files (all e0 at one C), in the SKA and the MPTA, for one convention preset."""

import sys

sys.stderr = open(snakemake.log[0], "w")

import time

import pandas as pd

from eccpta.arrays.msp_population import MSPPool
from eccpta.fisher.study import fisher_chunk
from eccpta.provenance import write_csv
from eccpta.settings import StudySettings

sm = snakemake
settings = StudySettings.parse(sm.params.sections, conventions=sm.wildcards.conventions)
pool = MSPPool.from_hdf5(sm.input.pool)
t0 = time.perf_counter()
table = pd.concat([fisher_chunk(path, settings, pool=pool) for path in sm.input.draws], ignore_index=True)
dt = time.perf_counter() - t0
print(
    f"{len(sm.input.draws)} draws files: {len(table)} resolved sources, {dt:.1f} s "
    f"({1e3 * dt / max(len(table), 1):.1f} ms per source incl. resolving)",
    file=sys.stderr,
)
write_csv(sm.output.csv, table, float_format="%.7g")
