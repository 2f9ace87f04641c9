"""Rule arrays_ska_pool: build the pool of SKA-detectable MSPs (eccpta.arrays.msp_population.build_pool)."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from eccpta.arrays.msp_population import build_pool
from eccpta.provenance import atomic_output, provenance

cfg = snakemake.params.arrays["ska_pool"]
pool = build_pool(cfg["size"], snakemake.params.seed, chunk=cfg["chunk"])
meta = {k: v for k, v in pool.meta.items() if k != "build_seconds"}  # keep the bytes reproducible
pool.meta = meta
print(
    f"pool: {len(pool)} pulsars from {meta['n_simulated']} simulated "
    f"(detected fraction {meta['detected_fraction']:.4f})",
    file=sys.stderr,
)
with atomic_output(snakemake.output.pool) as tmp:
    pool.to_hdf5(tmp, provenance=provenance(config={"seed": snakemake.params.seed, "arrays": snakemake.params.arrays}))
