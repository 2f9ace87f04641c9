"""All populations of one (model chunk, e0, C): HDF5 per-population store and a summary CSV."""

import sys
import time

import pandas as pd

from eccpta.population.draws import draw_chunk
from eccpta.population.store import load_tracks, read_densities
from eccpta.provenance import provenance, write_csv
from eccpta.settings import draw_settings

sys.stderr = open(snakemake.log[0], "w")

sm = snakemake
study = draw_settings(sm.params.sections)
ids, keys, dens = read_densities(sm.input.density)
tracks = load_tracks(sm.input.tracks)
record = provenance(
    config=sm.params.sections,
    e0=sm.params.e0,
    C=sm.params.C,
    models=ids,
    seed_scheme="SeedSequence([seed, model, e0_index, C_index, draw])",
)
t0 = time.perf_counter()
dist_rows, pop_rows = draw_chunk(
    sm.output.h5,
    ids,
    keys,
    dens,
    tracks,
    sm.params.e0,
    sm.params.C,
    study,
    record,
    log=sys.stderr,
    sources={"density": sm.input.density, "tracks": sm.input.tracks, "sections": sm.params.sections},
)
table = pd.concat(
    [pd.DataFrame(pop_rows).assign(kind="population"), pd.DataFrame(dist_rows).assign(kind="distribution")],
    ignore_index=True,
)
write_csv(sm.output.csv, table, float_format="%.7g")
print(f"{len(pop_rows)} populations in {time.perf_counter() - t0:.1f} s", file=sys.stderr)
