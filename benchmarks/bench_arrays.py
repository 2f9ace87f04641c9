"""Timing of the array steps: SKA pool build, MPTA and SKA hasasia curves.

    /work/venv/bin/python benchmarks/bench_arrays.py [--pool-size 100000] [--n-freq 300] [--skip-curves]

Prints one line per step and writes benchmarks/out/bench_arrays.json (git-ignored).
"""

import argparse
import json
import time
from pathlib import Path

from eccpta.arrays.msp_population import build_pool
from eccpta.arrays.pta import SKA_POOL_DEFAULTS, mpta, ska
from eccpta.arrays.sensitivity import array_curves


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--pool-size", type=int, default=SKA_POOL_DEFAULTS["size"])
    parser.add_argument("--n-freq", type=int, default=300)
    parser.add_argument("--skip-curves", action="store_true")
    args = parser.parse_args()
    out = {}
    t0 = time.perf_counter()
    pool = build_pool(args.pool_size, SKA_POOL_DEFAULTS["base_seed"], chunk=SKA_POOL_DEFAULTS["chunk"])
    out["pool_seconds"] = time.perf_counter() - t0
    out["pool_size"] = len(pool)
    out["pool_simulated"] = pool.meta["n_simulated"]
    print(f"pool: {len(pool)} detected of {pool.meta['n_simulated']} simulated in {out['pool_seconds']:.1f} s")
    if not args.skip_curves:
        for name, pta in (("mpta", mpta()), ("ska", ska([SKA_POOL_DEFAULTS["base_seed"], 0], pool=pool))):
            c = array_curves(pta, n_freq=args.n_freq)
            out[f"{name}_white_seconds"] = c["white"]["seconds"]
            out[f"{name}_red_seconds"] = c["red"]["seconds"] if c["red_noise_available"] else 0.0
            print(
                f"{name}: {pta.n_psr} pulsars, n_freq {args.n_freq}: white {c['white']['seconds']:.1f} s, "
                f"white+red {out[f'{name}_red_seconds']:.1f} s"
            )
    path = Path(__file__).parent / "out" / "bench_arrays.json"
    path.parent.mkdir(exist_ok=True)
    path.write_text(json.dumps(out, indent=2) + "\n")


if __name__ == "__main__":
    main()
