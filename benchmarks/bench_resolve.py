"""Speed of the resolve-and-subtract step on stored populations (target: median
<= 0.1 s per population per array).

    python benchmarks/bench_resolve.py results/populations/draws/chunk~*.h5 --sample 300 [--reference]

For the populations of the given draws chunk files (all of them, or ``--sample`` of them drawn at
random over all files, so the candidate counts are those of the study) and each array it prints
the candidate count, N_res and the time of `resolve_sources`; then per array the median time and
the median candidate count. With ``--reference`` it also times the one-source-at-a-time reference
(the paper's procedure with one vectorised `snr()` call per candidate and per pass) on the first
population of each file, and with ``--literal K`` the same procedure with a literal loop over
pulsars and harmonics for every SNR (`bench_signal.literal_snr`) on the K timed populations with
the fewest candidates (it takes minutes per population); both check that they resolve the same set.
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import yaml  # noqa: E402
from bench_signal import literal_snr  # noqa: E402 (benchmarks/ is on sys.path when run as a script)

from eccpta.arrays.pta import ARRAY_NAMES  # noqa: E402
from eccpta.population.distribution import population_seed  # noqa: E402
from eccpta.population.store import DrawsFile  # noqa: E402
from eccpta.resolve.iterate import resolve_one_at_a_time  # noqa: E402
from eccpta.resolve.study import resolve_in_array  # noqa: E402
from eccpta.settings import StudySettings  # noqa: E402


def population_parser(description):
    """An argument parser for the draws chunk files, their config and a random ``--sample`` of them."""
    parser = argparse.ArgumentParser(description=description, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("chunks", nargs="+", help="draws chunk files (results/populations/draws/*.h5)")
    parser.add_argument("--config", default="config/config.yaml", help="config the chunks were made with")
    parser.add_argument("--sample", type=int, default=0, help="time this many random populations (0: all)")
    parser.add_argument("--seed", type=int, default=1, help="seed of --sample")
    return parser


def main(argv=None):
    parser = population_parser(__doc__)
    parser.add_argument("--reference", action="store_true", help="also time the one-at-a-time reference")
    parser.add_argument(
        "--literal",
        type=int,
        default=0,
        metavar="K",
        help="also time a literal per-pulsar, per-harmonic one-at-a-time resolution on K populations",
    )
    args = parser.parse_args(argv)
    settings = StudySettings.parse(yaml.safe_load(open(args.config)))
    study = settings.draws
    mpta = settings.arrays.array("mpta")
    times, candidates = {a: [] for a in ARRAY_NAMES}, {a: [] for a in ARRAY_NAMES}
    timed = []  # (candidates, time, resolved rows, population, background, pta, array)
    chosen = select(args.chunks, args.sample, args.seed)
    for path in args.chunks:
        if not chosen[path]:
            continue
        draws = DrawsFile(path)
        e0, C = draws.e0, draws.C
        for k in chosen[path]:
            rec = draws.records[k]
            pop = draws.binaries(k)
            seed = population_seed(study, int(rec["model"]), e0, C, int(rec["draw"])).entropy
            for array in ARRAY_NAMES:
                bg = draws.background(settings.arrays.background(array), k)
                pta = mpta if array == "mpta" else settings.arrays.array(array, seed=seed)
                t0 = time.perf_counter()
                res = resolve_in_array(pop, bg, array, pta, settings)
                dt = time.perf_counter() - t0
                times[array].append(dt)
                candidates[array].append(res.n_candidates)
                line = (
                    f"model {rec['model']:3d} e0 {e0:g} draw {rec['draw']} {array:9s} candidates "
                    f"{res.n_candidates:6d} N_res {res.index.size:3d} passes {res.n_iterations} {dt:7.3f} s"
                )
                if args.reference and k == chosen[path][0]:
                    t0 = time.perf_counter()
                    ref = resolve_one_at_a_time(
                        pop,
                        bg,
                        pta,
                        snr_threshold=settings.resolve.threshold(array),
                        h_threshold=settings.resolve.h_threshold,
                    )
                    slow = time.perf_counter() - t0
                    assert sorted(res.index.tolist()) == ref
                    line += f"  reference {slow:8.2f} s ({slow / dt:.0f}x, same set)"
                print(line, flush=True)
                timed.append((res.n_candidates, dt, sorted(res.index.tolist()), pop, bg, pta, array))
    for array, ts in times.items():
        print(
            f"{array:9s}: median {np.median(ts):.3f} s per population (target 0.1 s; mean {np.mean(ts):.3f}, "
            f"95% {np.percentile(ts, 95):.3f}), median {np.median(candidates[array]):.0f} candidates, "
            f"{len(ts)} populations"
        )
    for n_cand, dt, rows, pop, bg, pta, array in sorted(timed, key=lambda x: x[0])[: args.literal]:
        t0 = time.perf_counter()
        ref = resolve_one_at_a_time(
            pop,
            bg,
            pta,
            snr_threshold=settings.resolve.threshold(array),
            h_threshold=settings.resolve.h_threshold,
            snr_function=literal_snr,
        )
        slow = time.perf_counter() - t0
        assert ref == rows
        print(
            f"literal loops, {array:9s} {n_cand:5d} candidates, N_res {len(rows):3d}: {slow:8.1f} s "
            f"against {dt:.3f} s ({slow / dt:.0f}x, same set)",
            flush=True,
        )


def select(paths, n_sample, seed):
    """Row indices to time per file: all rows, or ``n_sample`` drawn at random over all files."""
    sizes = {path: len(DrawsFile(path).records) for path in paths}
    if n_sample <= 0:
        return {path: list(range(n)) for path, n in sizes.items()}
    flat = [(path, k) for path, n in sizes.items() for k in range(n)]
    pick = np.random.default_rng(seed).choice(len(flat), size=min(n_sample, len(flat)), replace=False)
    chosen = {path: [] for path in paths}
    for i in sorted(pick):
        chosen[flat[i][0]].append(flat[i][1])
    return chosen


if __name__ == "__main__":
    main()
