"""Evolution tracks e(f_r) and residence times of one (C, e0) on the (log10 M, q) cell grid."""

import json
import sys
import time

from eccpta.population.distribution import model_tracks
from eccpta.population.store import save_tracks
from eccpta.provenance import provenance
from eccpta.settings import StudySettings

sys.stderr = open(snakemake.log[0], "w")

sm = snakemake
study = StudySettings.parse(sm.params.sections).draws
t0 = time.perf_counter()
tracks = model_tracks(sm.params.C, sm.params.e0, study)
record = provenance(config=sm.params.sections, C=sm.params.C, e0=sm.params.e0)
save_tracks(sm.output[0], tracks, attrs={"provenance": json.dumps(record, sort_keys=True, default=str)})
print(
    f"tracks C={sm.params.C} e0={sm.params.e0}: shape {tracks.e.shape}, {time.perf_counter() - t0:.1f} s",
    file=sys.stderr,
)
