"""Benchmark: distributions, population draws and their binned backgrounds.

Usage:  /work/venv/bin/python benchmarks/bench_population.py [config.yaml] [n_repeat]
        /work/venv/bin/python benchmarks/bench_population.py --all-distributions [config.yaml]
(default config/config.yaml, 5 repeats; needs results/model_library/models.csv).  The second form
computes every distribution of the config (densities, tracks, cell counts) on one core and prints
the wall time and the expected numbers of binaries.  Prints wall times of
the pieces of a distribution (merger-rate density per model, tracks per (C, e0), cell counts per
(model, e0, C)), the median time of one draw + its MPTA and SKA backgrounds for the lowest-,
median- and highest-A_yr models at e0 = 0, 0.5, 0.9 (C = 1), the extrapolated cost of the 3240
distributions and of the 32400 populations, and the storage estimate of the full study.
"""

import sys
import time
from pathlib import Path

import numpy as np
import yaml

from eccpta.population.distribution import (
    Distribution,
    cell_grid,
    g_table_for,
    model_density,
    model_tracks,
    population_backgrounds,
    population_seed,
)
from eccpta.population.draws import load_models, population_record
from eccpta.population.store import BINARY_DTYPE
from eccpta.settings import StudySettings
from eccpta.signal.background import n_bins


def timed(fn, *args):
    t0 = time.perf_counter()
    out = fn(*args)
    return out, time.perf_counter() - t0


def main(path: str, n_repeat: int) -> None:
    config = yaml.safe_load(Path(path).read_text())
    study = StudySettings.parse(config).draws
    p = study.populations
    models = load_models(p.models_csv)
    order = models.sort_values("A_yr").index.to_numpy()
    picks = [int(order[0]), int(order[len(order) // 2]), int(order[-1])]
    e0s, C = [0.0, 0.5, 0.9], 1.0
    print(
        f"config: {path}; cells {cell_grid(study).shape}; models {picks} "
        f"(A_yr {[float(models.loc[m, 'A_yr']) for m in picks]})"
    )
    _, t_table = timed(g_table_for, study)
    print(f"g(n, e) table: {t_table:.2f} s (once per job)")
    dens, t_dens = {}, []
    for m in picks:
        dens[m], t = timed(model_density, models.loc[m, "model_key"], study)
        t_dens.append(t)
    tracks, t_tracks = {}, []
    for e0 in e0s:
        tracks[e0], t = timed(model_tracks, C, e0, study)
        t_tracks.append(t)
    print(f"density per model: {np.mean(t_dens):.2f} s; tracks per (C, e0): {np.mean(t_tracks):.2f} s")
    t_counts, t_total, rows = [], [], []
    n_arr = {k: n_bins(a.span, a.cadence) + 1 for k, a in study.arrays.items()}
    for m in picks:
        for e0 in e0s:
            t0 = time.perf_counter()
            dist = Distribution(dens[m], tracks[e0], study)
            faint = dist.faint_backgrounds
            t = time.perf_counter() - t0
            t_counts.append(t)
            times, pops = [], []
            for r in range(n_repeat):
                seed = population_seed(study, m, e0, C, 1 + r % (p.n_draws - 1))  # not a deep draw
                t0 = time.perf_counter()
                pop = dist.sample(seed, "individual")
                t1 = time.perf_counter()
                bgs = population_backgrounds(pop, study, faint=faint)
                t2 = time.perf_counter()
                times.append((t1 - t0, t2 - t1))
                pops.append(
                    population_record(pop, bgs, study, dist.faint_counts(seed), dist.faint_mean_e())
                    | {
                        "n_regular": int((pop["h"] >= p.storage_h_min).sum()),
                        "n_deep": dist.expected_above(p.deep_h_min),
                    }
                )
            times = np.asarray(times)
            t_total.extend(times.sum(axis=1))
            rec = pops[0]
            rows.append(rec | {"model": m, "e0": e0})
            print(
                f"model {m:3d} e0 {e0:.1f}: {rec['n_binaries']:7d} binaries, {rec['n_individual']} drawn "
                f"(SKA band {rec['n_band_ska']}, MPTA band {rec['n_band_mpta']}), h>=6e-17 "
                f"{rec['n_regular']}, h>=1e-17 {rec['n_deep']:.0f} expected; A_yr SKA {rec['A_yr_ska']:.3g} "
                f"MPTA {rec['A_yr_mpta']:.3g}; counts + faint backgrounds {t:.2f} s; draw median "
                f"{np.median(times[:, 0]) * 1e3:.0f} ms, backgrounds median {np.median(times[:, 1]) * 1e3:.0f} ms"
            )
    n_models = len(p.models) if p.models is not None else int(study.population_models.n_models)
    n_e0, n_c = len(p.e0_values), len(p.C_values)
    n_dist = n_models * n_e0 * n_c
    t_dist = n_models * np.mean(t_dens) + n_e0 * n_c * np.mean(t_tracks) + n_dist * np.mean(t_counts)
    amortised = np.median(t_total) + np.median(t_counts) / p.n_draws
    print(
        f"one draw + two backgrounds: median {np.median(t_total) * 1e3:.0f} ms over "
        f"{len(t_total)}; with the distribution (counts + faint backgrounds) shared by its "
        f"{p.n_draws} draws: {amortised * 1e3:.0f} ms (budget 50 ms)"
    )
    print(
        f"all {n_dist} distributions (densities + tracks + counts), one core: {t_dist / 60:.1f} min; "
        f"two cores: {t_dist / 120:.1f} min (budget 15 min)"
    )
    n_pop = n_dist * p.n_draws
    print(
        f"all {n_pop} populations (draw + backgrounds), one core: "
        f"{n_pop * np.mean(t_total) / 3600:.1f} h; two cores: {n_pop * np.mean(t_total) / 7200:.1f} h"
    )
    # storage: 52 bytes per stored binary, backgrounds (2 x float64 per bin and array), e histogram
    per_bin = 8 * 2 * sum(n_arr.values()) + 8 * p.n_e_hist + 200
    reg = np.mean([r["n_regular"] for r in rows])
    deep = np.mean([r["n_deep"] for r in rows])
    n_deep = n_models * len(p.deep_draws) * len(p.deep_e0_values) * len(p.deep_C_values)
    size = (n_pop - n_deep) * (reg * BINARY_DTYPE.itemsize + per_bin) + n_deep * (
        deep * BINARY_DTYPE.itemsize + per_bin
    )
    print(
        f"storage estimate: {reg:.0f} binaries stored per population (h >= {p.storage_h_min:g}), "
        f"{deep:.0f} in the {n_deep} deep ones (h >= {p.deep_h_min:g}); "
        f"{per_bin / 1e3:.1f} kB backgrounds per population; total {size / 1e9:.2f} GB"
    )


def all_distributions(path: str) -> None:
    config = yaml.safe_load(Path(path).read_text())
    study = StudySettings.parse(config).draws
    p = study.populations
    models = load_models(p.models_csv)
    ids = list(p.models) if p.models is not None else list(models.index)
    t0 = time.perf_counter()
    tracks = {(C, e0): model_tracks(C, e0, study) for C in p.C_values for e0 in p.e0_values}
    t1 = time.perf_counter()
    totals = {}
    for m in ids:
        dens = model_density(models.loc[m, "model_key"], study)
        for (C, e0), tr in tracks.items():
            totals[(m, C, e0)] = Distribution(dens, tr, study).total
    t2 = time.perf_counter()
    tot = np.array(list(totals.values()))
    print(
        f"{len(totals)} distributions: tracks {t1 - t0:.0f} s, densities + counts {t2 - t1:.0f} s, "
        f"total {(t2 - t0) / 60:.1f} min on one core (budget 15 min on two)"
    )
    print(f"expected binaries per population: min {tot.min():.3g}, median {np.median(tot):.3g}, max {tot.max():.3g}")
    for e0 in p.e0_values:
        v = [t for (m, C, e), t in totals.items() if e == e0]
        print(
            f"  e0 {e0:.1f}: median {np.median(v):.3g} (5-95%: {np.quantile(v, 0.05):.3g}-{np.quantile(v, 0.95):.3g})"
        )


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "--all-distributions":
        all_distributions(sys.argv[2] if len(sys.argv) > 2 else "config/config.yaml")
        sys.exit()
    main(sys.argv[1] if len(sys.argv) > 1 else "config/config.yaml", int(sys.argv[2]) if len(sys.argv) > 2 else 5)
