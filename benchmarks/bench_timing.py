"""Cost of the timing preset against the paper preset on the same stored populations (targets: at
most 2x per population and array; the timing-preset Fisher errors at most 40 ms per source on 200
pulsars with a background).

    python benchmarks/bench_timing.py results/populations/draws/chunk~*.h5 --sample 60 [--check] [--fisher 20]

For ``--sample`` populations drawn at random over the given draws chunk files (all with 0) it
resolves every array in the paper and the timing preset and prints both times, N_res and their
medians and ratio per array and over all arrays. Each population is resolved in the three arrays
with one preset, then with the other, the per-process memos cleared in between, as the workflow's
jobs (one preset each) resolve it. ``--check`` resolves each timing case again with no pruning by the
harmonic bound (``bound_margin=inf``), asserts the same resolved set and prints how close the bound
comes to failing (:func:`eccpta.resolve.iterate.timing_bound_excess`). ``--fisher K`` times the
timing-preset Fisher errors of up to K resolved SKA and K MPTA sources.
"""

from __future__ import annotations

import os
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import yaml  # noqa: E402
from bench_resolve import population_parser, select  # noqa: E402 (benchmarks/ is on sys.path as a script)

from eccpta.arrays.pta import ARRAY_NAMES  # noqa: E402
from eccpta.fisher import fisher_errors  # noqa: E402
from eccpta.population.distribution import population_seed  # noqa: E402
from eccpta.population.store import DrawsFile  # noqa: E402
from eccpta.resolve.iterate import TIMING_BOUND_MARGIN, clear_memos, resolve_sweep, timing_bound_excess  # noqa: E402
from eccpta.resolve.study import resolve_in_array  # noqa: E402
from eccpta.settings import StudySettings  # noqa: E402


def main(argv=None):
    parser = population_parser(__doc__)
    parser.add_argument("--check", action="store_true", help="also resolve without the harmonic bound and compare")
    parser.add_argument(
        "--fisher", type=int, default=0, metavar="K", help="time the Fisher errors of K sources per array"
    )
    args = parser.parse_args(argv)
    settings = StudySettings.parse(yaml.safe_load(open(args.config)))
    study, presets = settings.draws, {p: settings.with_conventions(p) for p in ("paper", "timing")}
    mpta = settings.arrays.array("mpta")
    times = {(a, p): [] for a in ARRAY_NAMES for p in ("paper", "timing")}
    fisher_cases = {"ska": [], "mpta": []}
    excess = {a: [] for a in ARRAY_NAMES}
    chosen = select(args.chunks, args.sample, args.seed)
    for path in args.chunks:
        draws = DrawsFile(path)
        for k in chosen[path]:
            rec = draws.records[k]
            pop = draws.binaries(k)
            seed = population_seed(study, int(rec["model"]), draws.e0, draws.C, int(rec["draw"])).entropy
            arrays = {
                a: (
                    draws.background(settings.arrays.background(a), k),
                    mpta if a == "mpta" else settings.arrays.array(a, seed=seed),
                )
                for a in ARRAY_NAMES
            }
            head = f"model {rec['model']:3d} e0 {draws.e0:g} C {draws.C:g} draw {rec['draw']}"
            lines = {a: f"{head} {a:9s}" for a in arrays}
            timing = {}
            for preset in ("paper", "timing"):  # as the workflow's jobs: each preset its own memos
                clear_memos()
                for array, (bg, pta) in arrays.items():
                    t0 = time.perf_counter()
                    res = resolve_in_array(pop, bg, array, pta, presets[preset])
                    times[(array, preset)].append(time.perf_counter() - t0)
                    lines[array] += f" {preset} N_res {res.index.size:3d} {times[(array, preset)][-1]:6.3f} s"
                    timing[array] = res
            for array, (bg, pta) in arrays.items():
                res = timing[array]
                print(lines[array] + f" (candidates {res.n_candidates})", flush=True)
                if args.check:
                    (full,) = resolve_sweep(
                        pop,
                        bg,
                        pta,
                        snr_threshold=settings.resolve.threshold(array),
                        h_thresholds=[settings.resolve.h_threshold],
                        bound_margin=np.inf,
                        **presets["timing"].signal.snr_options,
                    )
                    assert full.index.tolist() == res.index.tolist(), (path, k, array)
                    excess[array].append(
                        timing_bound_excess(
                            pop,
                            bg,
                            pta,
                            snr_threshold=settings.resolve.threshold(array),
                            h_threshold=settings.resolve.h_threshold,
                            **presets["timing"].signal.snr_options,
                        )
                    )
                if array in fisher_cases:
                    fisher_cases[array] += [(pop.iloc[j].to_dict(), pta, res.background) for j in res.index]
    for array in ARRAY_NAMES:
        paper, exact = np.array(times[(array, "paper")]), np.array(times[(array, "timing")])
        if paper.size:
            print(
                f"{array:9s} {paper.size} populations: median paper {np.median(paper):.3f} s, timing "
                f"{np.median(exact):.3f} s; totals {paper.sum():.1f} s and {exact.sum():.1f} s "
                f"(ratio {exact.sum() / paper.sum():.2f})"
            )
    total = {p: sum(sum(times[(a, p)]) for a in ARRAY_NAMES) for p in ("paper", "timing")}
    ratio = total["timing"] / total["paper"]
    print(f"all arrays: totals {total['paper']:.1f} s and {total['timing']:.1f} s (ratio {ratio:.2f})")
    if args.check:
        print("check: every timing-preset resolution equals the one without the harmonic bound")
        for array, ratios in excess.items():
            ratios = np.concatenate(ratios) if ratios else np.zeros(0)
            if ratios.size:
                print(
                    f"{array:9s} exact floor SNR^2 / harmonic bound of the {ratios.size} candidates above the "
                    f"threshold: median {np.median(ratios):.3f}, 99% {np.quantile(ratios, 0.99):.3f}, "
                    f"largest {ratios.max():.3f} (margin {TIMING_BOUND_MARGIN:g})"
                )
    options = presets["timing"].signal.snr_options
    for array, cases in fisher_cases.items():
        cases = cases[: args.fisher]
        if not cases:
            continue
        t0 = time.perf_counter()
        for src, pta, bg in cases:
            fisher_errors(src, pta, bg, **options)
        print(
            f"Fisher errors, timing preset, {array} ({cases[0][1].n_psr} pulsars): "
            f"{1e3 * (time.perf_counter() - t0) / len(cases):.1f} ms per source ({len(cases)} sources)"
        )


if __name__ == "__main__":
    main()
