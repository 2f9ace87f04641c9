"""Diagnostic: is N_res limited by pulsar noise or by the background?

Usage:  python diagnostics/noise_or_background.py DRAWS_H5 [config.yaml] [n_populations]
(a draws chunk file of rule population_draws, e.g.
results/populations/draws/chunk~1_C~1_e0~0.5.h5; default config/config.yaml, 10 populations).

For each population and array prints the candidates (h > resolve.h_threshold), how many of them
would pass the array's SNR threshold with no background at all (pulsar noise only: an upper
bound on N_res), how many are resolved with the background, and the largest no-background SNR.
Few viable candidates mean a noise-limited array; many viable but few resolved mean the
background (self-confusion) limits N_res.
"""

import sys
from pathlib import Path

import numpy as np
import yaml

from eccpta.arrays.pta import ARRAY_NAMES
from eccpta.population.distribution import population_seed
from eccpta.population.store import DrawsFile
from eccpta.resolve.study import resolve_in_array
from eccpta.settings import StudySettings
from eccpta.signal.snr import SourceBatch


def main(path, config_path, n_pop):
    settings = StudySettings.parse(yaml.safe_load(Path(config_path).read_text()))
    study = settings.draws
    draws = DrawsFile(path)
    recs, e0, C = draws.records, draws.e0, draws.C
    for k in np.linspace(0, len(recs) - 1, min(n_pop, len(recs))).astype(int):
        rec = recs[k]
        pop = draws.binaries(k)
        seed = population_seed(study, int(rec["model"]), e0, C, int(rec["draw"])).entropy
        cand = pop[pop["h"] > settings.resolve.h_threshold]
        parts = []
        for array in ARRAY_NAMES:
            pta = settings.arrays.array(array, seed=seed)
            snr0 = np.sqrt(SourceBatch(cand, pta).snr2()) if len(cand) else np.zeros(0)
            res = resolve_in_array(pop, draws.background(settings.arrays.background(array), k), array, pta, settings)
            parts.append(
                f"{array}: {len(cand)} candidates, {int((snr0 > settings.resolve.threshold(array)).sum())} "
                f"viable without background, {res.index.size} resolved, max SNR {snr0.max(initial=0):.1f}"
            )
        print(f"model {rec['model']} e0 {e0:g} C {C:g} draw {rec['draw']}: " + " | ".join(parts), flush=True)


if __name__ == "__main__":
    main(
        sys.argv[1],
        sys.argv[2] if len(sys.argv) > 2 else "config/config.yaml",
        int(sys.argv[3]) if len(sys.argv) > 3 else 10,
    )
