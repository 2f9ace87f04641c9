"""Study summaries: distributions, populations, the A_yr distribution per e0 and C, and the mean
background per e0 (Fig. 2)."""

import json
import sys

import pandas as pd

from eccpta.population.summaries import a_yr_table, mean_backgrounds
from eccpta.provenance import provenance, write_csv, write_json

sys.stderr = open(snakemake.log[0], "w")

sm = snakemake
table = pd.concat([pd.read_csv(p) for p in sm.input.csv], ignore_index=True)
pops = table[table["kind"] == "population"].dropna(axis=1, how="all").drop(columns="kind")
dists = table[table["kind"] == "distribution"].dropna(axis=1, how="all").drop(columns="kind")
pops = pops.sort_values(["model", "e0", "C", "draw"]).reset_index(drop=True)
dists = dists.sort_values(["model", "e0", "C"]).reset_index(drop=True)
a_yr = a_yr_table(pops)
for out, df in ((sm.output.populations, pops), (sm.output.distributions, dists), (sm.output.a_yr, a_yr)):
    write_csv(out, df, float_format="%.7g")
record = provenance(config=sm.config, n_populations=len(pops), n_distributions=len(dists))
mean_backgrounds(
    sm.input.h5, sm.output.background, attrs={"provenance": json.dumps(record, sort_keys=True, default=str)}
)
summary = {
    "n_populations": int(len(pops)),
    "n_distributions": int(len(dists)),
    "binaries_per_population": pops["n_binaries"].describe().to_dict(),
    "stored_per_population": pops["n_stored"].describe().to_dict(),
    "a_yr": a_yr.to_dict(orient="records"),
}
write_json(sm.output.provenance, provenance(config=sm.config, summary=summary))
print(a_yr.to_string(), file=sys.stderr)
