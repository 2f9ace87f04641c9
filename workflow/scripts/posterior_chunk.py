"""Rule posterior_chunk: two seeded posterior runs of every source of one job's share of the selection,
beside its Fisher errors (eccpta.fisher.posterior_study.posterior_row)."""

import sys

sys.stderr = open(snakemake.log[0], "w")

import pandas as pd

from eccpta.arrays.msp_population import MSPPool
from eccpta.fisher.posterior_study import posterior_row
from eccpta.provenance import write_csv
from eccpta.settings import StudySettings

sm = snakemake
post = sm.params.posterior
per_job, job = int(post["sources_per_job"]), int(sm.wildcards.job)
selection = pd.read_csv(sm.input.selection, keep_default_na=False, na_values=[""])
mine = selection.iloc[job * per_job : (job + 1) * per_job]
settings = StudySettings.parse(sm.params.sections, conventions=post["preset"])
pool = MSPPool.from_hdf5(sm.input.pool)
sampler = {k: post[k] for k in ("nlive", "sample", "dlogz", "maxcall", "zeta_decades", "e_max")}
rows = []
for _, row in mine.iterrows():
    out = posterior_row(row.to_dict(), int(row["source"]), sm.input.resolved, settings, sampler, pool=pool)
    print(
        f"source {out['source']} ({out['array']}, SNR {out['snr']:.1f}, e {out['e']:.2f}): {out['seconds']:.0f} s, "
        f"{out['n_likelihood_calls']} calls, converged {out['converged']}, runs agree to {out['run_agreement']:.1%}",
        file=sys.stderr,
        flush=True,
    )
    rows.append(out)
write_csv(sm.output.csv, pd.DataFrame(rows), float_format="%.7g")
