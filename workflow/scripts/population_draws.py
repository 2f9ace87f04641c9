"""All populations of one (model chunk, C), one e0 after the other: per e0 an HDF5 per-population
store and a summary CSV."""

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
for e0, tracks_file, h5, csv in zip(sm.params.e0, sm.input.tracks, sm.output.h5, sm.output.csv, strict=True):
    record = provenance(
        config=sm.params.sections,
        e0=e0,
        C=sm.params.C,
        models=ids,
        seed_scheme="SeedSequence([seed, model, e0_index, C_index, draw])",
    )
    t0 = time.perf_counter()
    dist_rows, pop_rows = draw_chunk(
        h5,
        ids,
        keys,
        dens,
        load_tracks(tracks_file),
        e0,
        sm.params.C,
        study,
        record,
        log=sys.stderr,
        sources={"density": sm.input.density, "tracks": tracks_file, "sections": sm.params.sections},
    )
    table = pd.concat(
        [pd.DataFrame(pop_rows).assign(kind="population"), pd.DataFrame(dist_rows).assign(kind="distribution")],
        ignore_index=True,
    )
    write_csv(csv, table, float_format="%.7g")
    print(f"e0 = {e0:g}: {len(pop_rows)} populations in {time.perf_counter() - t0:.1f} s", file=sys.stderr)
