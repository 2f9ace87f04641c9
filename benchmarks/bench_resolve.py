"""Speed of the resolve-and-subtract step on stored populations (issue 6 target: median
<= 0.1 s per population per array).

    python benchmarks/bench_resolve.py results/populations/draws/chunk~0_C~1_e0~0.5.h5 [...]

For every population of the given draws chunk files and each array it prints the candidate
count, N_res and the time of `resolve_sources`; then the median per array, and the ratio
against a one-source-at-a-time reference (the paper's procedure with one `snr()` call per
candidate and per pass) on the first population of each file.
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import h5py  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402

from eccpta import draws  # noqa: E402
from eccpta.background import Background  # noqa: E402
from eccpta.pta import ARRAY_NAMES, array_from_config  # noqa: E402
from eccpta.resolve import ARRAY_BACKGROUND, resolve_in_array, resolve_one_at_a_time, resolve_settings  # noqa: E402


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("chunks", nargs="+", help="draws chunk files (results/populations/draws/*.h5)")
    parser.add_argument("--config", default="config/config.yaml", help="config the chunks were made with")
    parser.add_argument("--reference", action="store_true", help="also time the one-at-a-time reference")
    args = parser.parse_args(argv)
    config = yaml.safe_load(open(args.config))
    settings = resolve_settings(config)
    study = draws.study_config(config)
    mpta = array_from_config("mpta", config.get("arrays"))
    times = {a: [] for a in ARRAY_NAMES}
    for path in args.chunks:
        with h5py.File(path, "r") as h5:
            e0, C = float(h5.attrs["e0"]), float(h5.attrs["C"])
            recs = h5["populations"][()]
            bgs = {k: (h5[f"bg/{k}/hc2"][()], h5[f"bg/{k}/sh_vp"][()], h5[f"bg/{k}"].attrs["span"],
                       h5[f"bg/{k}"].attrs["cadence"]) for k in ("mpta", "ska")}
        for k, rec in enumerate(recs):
            pop, _ = draws.read_population(path, rec["model"], rec["draw"])
            seed = draws.population_seed(study, int(rec["model"]), e0, C, int(rec["draw"])).entropy
            for array in ARRAY_NAMES:
                hc2, sh, span, cad = bgs[ARRAY_BACKGROUND[array]]
                bg = Background(span, cad, hc2[k], sh[k])
                pta = mpta if array == "mpta" else array_from_config(array, config.get("arrays"), seed=seed)
                t0 = time.perf_counter()
                res = resolve_in_array(pop, bg, array, pta, config)
                dt = time.perf_counter() - t0
                times[array].append(dt)
                line = (f"model {rec['model']:3d} e0 {e0:g} draw {rec['draw']} {array:9s} candidates "
                        f"{res.n_candidates:6d} N_res {res.index.size:3d} passes {res.n_iterations} {dt:7.3f} s")
                if args.reference and k == 0:
                    t0 = time.perf_counter()
                    ref = resolve_one_at_a_time(pop, bg, pta, snr_threshold=settings["snr_threshold"][array],
                                                h_threshold=settings["h_threshold"])
                    slow = time.perf_counter() - t0
                    assert sorted(res.index.tolist()) == ref
                    line += f"  reference {slow:8.2f} s ({slow / dt:.0f}x, same set)"
                print(line, flush=True)
    for array, ts in times.items():
        print(f"{array:9s}: median {np.median(ts):.3f} s per population (target 0.1 s), {len(ts)} populations")


if __name__ == "__main__":
    main()
