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

import h5py
import numpy as np
import yaml

from eccpta import draws, resolve
from eccpta.background import Background
from eccpta.pta import ARRAY_NAMES, array_from_config
from eccpta.snr import SourceBatch


def main(path, config_path, n_pop):
    config = yaml.safe_load(Path(config_path).read_text())
    study = draws.study_config(config)
    settings = resolve.resolve_settings(config)
    with h5py.File(path, "r") as h5:
        recs = h5["populations"][()]
        e0, C = float(h5.attrs["e0"]), float(h5.attrs["C"])
        bgs = {name: (h5[f"bg/{name}/hc2"][()], h5[f"bg/{name}/sh_vp"][()], float(h5[f"bg/{name}"].attrs["span"]),
                      float(h5[f"bg/{name}"].attrs["cadence"])) for name in h5["bg"]}
    for k in np.linspace(0, len(recs) - 1, min(n_pop, len(recs))).astype(int):
        rec = recs[k]
        pop, _ = draws.read_population(path, int(rec["model"]), int(rec["draw"]))
        seed = draws.population_seed(study, int(rec["model"]), e0, C, int(rec["draw"])).entropy
        cand = pop[pop["h"] > settings["h_threshold"]]
        parts = []
        for array in ARRAY_NAMES:
            pta = array_from_config(array, config.get("arrays"), seed=seed)
            hc2, sh, span, cadence = bgs[resolve.ARRAY_BACKGROUND[array]]
            snr0 = np.sqrt(SourceBatch(cand, pta).snr2()) if len(cand) else np.zeros(0)
            res = resolve.resolve_in_array(pop, Background(span, cadence, hc2[k], sh[k]), array, pta, config)
            parts.append(f"{array}: {len(cand)} candidates, {int((snr0 > settings['snr_threshold'][array]).sum())} "
                         f"viable without background, {res.index.size} resolved, max SNR {snr0.max(initial=0):.1f}")
        print(f"model {rec['model']} e0 {e0:g} C {C:g} draw {rec['draw']}: " + " | ".join(parts), flush=True)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else "config/config.yaml",
         int(sys.argv[3]) if len(sys.argv) > 3 else 10)
