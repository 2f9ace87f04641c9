"""Rule fisher_chunk: Fisher errors of every source resolved in the subsample populations of a model
chunk (all e0 at one C), in the SKA and the MPTA, for one convention preset, from the resolve step's
catalogue and final backgrounds."""

import sys

sys.stderr = open(snakemake.log[0], "w")

import time

from eccpta.arrays.msp_population import MSPPool
from eccpta.fisher.study import fisher_chunk
from eccpta.provenance import write_csv
from eccpta.settings import StudySettings

sm = snakemake
settings = StudySettings.parse(sm.params.sections, conventions=sm.wildcards.conventions)
pool = MSPPool.from_hdf5(sm.input.pool)
t0 = time.perf_counter()
table = fisher_chunk(sm.input.resolved, settings, pool=pool)
dt = time.perf_counter() - t0
print(
    f"{sm.input.resolved}: {len(table)} resolved sources, {dt:.1f} s "
    f"({1e3 * dt / max(len(table), 1):.1f} ms per source)",
    file=sys.stderr,
)
write_csv(sm.output.csv, table, float_format="%.7g")
