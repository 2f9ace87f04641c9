"""Diagnostic: which binaries does each reading of the open conventions resolve in the MPTA?

Usage:  python diagnostics/sub_band_route.py [config.yaml] [n_files] [every]
(the first n_files draws chunk files at C = 1 for e0 = 0 and e0 = 0.9, every `every`-th
population; defaults 4 and 4).

For the presets and each switch alone (corrected; offset only; harmonics below 1/T only; paper)
prints N_res per population, the fraction of the resolved sources with f_2 = 2 f_k < 1/T, and the
median log10 f_2 and e of the resolved sources.
"""

import dataclasses
import glob
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from eccpta.population.store import DrawsFile
from eccpta.resolve.iterate import resolved_table
from eccpta.resolve.study import resolve_in_array
from eccpta.settings import StudySettings

VARIANTS = {
    "corrected": {"conventions": "corrected"},
    "offset only": {"conventions": "corrected", "subtract_t0": True},
    "below 1/T only": {"conventions": "corrected", "harmonics_below_band": True},
    "paper": {"conventions": "paper"},
}


def main(config_path, n_files, every):
    settings = StudySettings.parse(yaml.safe_load(Path(config_path).read_text()))
    pta = settings.arrays.array("mpta")
    rows, n_pop = [], {}
    for e0 in ("0", "0.9"):
        for path in sorted(glob.glob(f"results/populations/draws/chunk~*_C~1_e0~{e0}.h5"))[:n_files]:
            f = DrawsFile(path)
            for k in range(0, len(f.records), every):
                n_pop[f.e0] = n_pop.get(f.e0, 0) + 1
                pop, bg = f.binaries(k), f.background("mpta", k)
                for name, switches in VARIANTS.items():
                    variant = dataclasses.replace(settings, signal=settings.signal.variant(**switches))
                    table = resolved_table(pop, resolve_in_array(pop, bg, "mpta", pta, variant))
                    rows.append(table.assign(variant=name, e0=f.e0))
    df = pd.concat(rows, ignore_index=True)
    for (e0, name), g in df.groupby(["e0", "variant"], sort=False):
        print(
            f"e0 = {e0:g}, {name:15s}: N_res per population {len(g) / n_pop[e0]:.2f} ({n_pop[e0]} populations); "
            f"f_2 < 1/T: {np.mean(g['f2'] < 1 / pta.span):.0%}; median log10 f_2 {np.log10(g['f2']).median():.2f}, "
            f"median e {g['e'].median():.2f}"
        )


if __name__ == "__main__":
    main(
        sys.argv[1] if len(sys.argv) > 1 else "config/config.yaml",
        int(sys.argv[2]) if len(sys.argv) > 2 else 4,
        int(sys.argv[3]) if len(sys.argv) > 3 else 4,
    )
