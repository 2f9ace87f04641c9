"""Rule resolve_threshold_study: N_res against h_th on seeded deep-stored catalogues; Fig. 3."""

import sys

sys.stderr = open(snakemake.log[0], "w")

from eccpta.arrays.msp_population import MSPPool
from eccpta.figures.resolve import plot_threshold_study
from eccpta.provenance import atomic_output, write_csv
from eccpta.resolve.experiments import threshold_study, threshold_summary
from eccpta.settings import StudySettings

sm = snakemake
settings = StudySettings.parse(sm.params.sections)
study = settings.resolve.threshold_study
table = threshold_study(
    sm.input.draws,
    settings,
    h_thresholds=study.h_thresholds,
    n_per_e0=study.n_per_e0,
    array=study.array,
    pool=MSPPool.from_hdf5(sm.input.pool),
)
summary = threshold_summary(table)
print(summary.to_string(index=False), file=sys.stderr)
write_csv(sm.output.table, table, float_format="%.10g")
write_csv(sm.output.summary, summary, float_format="%.6g")
with atomic_output(sm.output.png) as png, atomic_output(sm.output.pdf) as pdf:
    plot_threshold_study(summary, png, pdf, h_default=settings.resolve.h_threshold, array=study.array)
