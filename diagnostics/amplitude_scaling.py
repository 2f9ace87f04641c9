"""Diagnostic: how N_res responds to the population's overall amplitude.

Usage:  python diagnostics/amplitude_scaling.py [config.yaml] [n_draws]
(default config/config.yaml, 6 draws; needs results/model_library/models.csv).

Scales the merger-rate density of the median-A_yr model by k = 1, 2.5 and 5.76 (A_yr grows as
sqrt(k): 5.76 = (2.4e-15 / 1e-15)^2 brings our populations' A_yr to the NANOGrav 15-yr value),
draws populations at C = 1 and e0 = 0, 0.5, 0.9 exactly as the workflow does (individual cells
drawn, faint cells as their expected background) and resolves them in the three arrays. Prints
one line per population and the medians of A_yr (SKA bins) and N_res per (e0, k).
"""

import sys
from pathlib import Path

import pandas as pd
import yaml

from eccpta.arrays.pta import ARRAY_NAMES
from eccpta.population.distribution import (
    Distribution,
    model_density,
    model_tracks,
    population_backgrounds,
    population_seed,
)
from eccpta.population.draws import a_yr_from_background, load_models
from eccpta.resolve.study import resolve_in_array
from eccpta.settings import StudySettings

SCALES = (1.0, 2.5, 5.76)


def main(path: str, n_draws: int) -> None:
    config = yaml.safe_load(Path(path).read_text())
    settings = StudySettings.parse(config)
    study = settings.draws
    models = load_models(study.populations.models_csv)
    model = int(models.sort_values("A_yr").index[len(models) // 2])
    dens = model_density(models.loc[model, "model_key"], study)
    rows = []
    for e0 in (0.0, 0.5, 0.9):
        tracks = model_tracks(1.0, e0, study)
        for k in SCALES:
            dist = Distribution(dens * k, tracks, study)
            for d in range(1, n_draws + 1):  # draw 0 may be a deep (threshold-study) population
                seed = population_seed(study, model, e0, 1.0, d)
                pop = dist.sample(seed, "individual")
                bgs = population_backgrounds(pop, study, faint=dist.faint_backgrounds)
                rec = {
                    "model": model,
                    "e0": e0,
                    "k": k,
                    "draw": d,
                    "A_yr_ska": a_yr_from_background(bgs["ska"], study.populations.a_yr_f_max),
                }
                for array in ARRAY_NAMES:
                    pta = settings.arrays.array(array, seed=seed.entropy)
                    res = resolve_in_array(pop, bgs[settings.arrays.background(array)], array, pta, settings)
                    rec[f"n_res_{array}"] = int(res.index.size)
                rows.append(rec)
                print(rec, flush=True)
    table = pd.DataFrame(rows)
    print(table.groupby(["e0", "k"])[["A_yr_ska"] + [f"n_res_{a}" for a in ARRAY_NAMES]].median().to_string())


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "config/config.yaml", int(sys.argv[2]) if len(sys.argv) > 2 else 6)
