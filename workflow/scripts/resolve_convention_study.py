"""Rule resolve_convention_study: N_res under each open convention on a seeded sample."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from eccpta.arrays.msp_population import MSPPool
from eccpta.provenance import write_csv
from eccpta.resolve.experiments import convention_study, convention_summary
from eccpta.settings import StudySettings

sm = snakemake
settings = StudySettings.parse(sm.params.sections)
study = settings.resolve.convention_study
table = convention_study(
    sm.input.draws,
    settings,
    n_populations=study.n_populations,
    arrays=study.arrays,
    pool=MSPPool.from_hdf5(sm.input.pool),
)
summary = convention_summary(table)
print(summary.to_string(index=False), file=sys.stderr)
write_csv(sm.output.table, table, float_format="%.10g")
write_csv(sm.output.summary, summary, float_format="%.6g")
