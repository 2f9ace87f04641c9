"""Speed of the Fisher matrix: eccpta.fisher.fisher_errors against a literal implementation of the
paper's formula on the same inputs.

Target (issue: parameter estimation): <= 20 ms per resolved source on 200 pulsars with a
background. The literal version follows the paper's Sect. 3.2 as printed: for every pulsar and
every harmonic, the residual harmonic s_n(t) on a time grid, derivatives by central differences with
the paper's step 1e-5 lambda, and the time integrals by the trapezoid rule.

    python benchmarks/bench_fisher.py [--repeat 20] [--pool results/arrays/ska_pool.h5]
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402 (after the thread settings)
from bench_signal import literal_coefficients, median_time  # noqa: E402 (benchmarks/ is on sys.path)

from eccpta.arrays.msp_population import MSPPool  # noqa: E402
from eccpta.arrays.pta import ska  # noqa: E402
from eccpta.fisher import PARAMETERS, fisher_errors, fisher_matrix  # noqa: E402
from eccpta.signal.background import Background  # noqa: E402
from eccpta.signal.geometry import antenna_patterns  # noqa: E402
from eccpta.signal.snr import SourceBatch  # noqa: E402


def literal_fisher(src, pta, background, samples_per_cycle=20):
    """The paper's formula with loops over pulsars and harmonics (no offset, white + red noise and
    the background at f_n); parameters phi = RA, theta = pi/2 - DEC."""
    batch = SourceBatch({k: [v] for k, v in src.items()}, pta)
    noise = pta.noise_psd(batch.f) + background.psd(batch.f)[None, :]
    gamma = np.zeros((9, 9))
    base = dict(src, phi=src["ra"], theta=np.pi / 2 - src["dec"])
    for j, n in enumerate(batch.n):
        t = np.linspace(0.0, pta.span, int(samples_per_cycle * n * src["fk"] * pta.span) + 64)
        for k in range(pta.n_psr):

            def s_n(p):
                fp, fx = antenna_patterns(p["phi"], np.pi / 2 - p["theta"], p["psi"], pta.unit_vectors[k : k + 1])
                pp, px, qp, qx = literal_coefficients(p, n)
                x = n * (p["l0"] + 2 * np.pi * p["fk"] * t)
                return (fp[0] * pp + fx[0] * px) * np.sin(x) + (fp[0] * qp + fx[0] * qx) * np.cos(x)

            d = []
            for name in PARAMETERS:
                h = 1e-5 * base[name]
                hi, lo = dict(base), dict(base)
                hi[name] += h
                lo[name] -= h
                d.append((s_n(hi) - s_n(lo)) / (2 * h))
            d = np.array(d)
            gamma += 2 / noise[k, j] * np.trapezoid(d[:, None, :] * d[None, :, :], t, axis=2)
    return gamma


def ska_with_background(pool_path):
    """The benchmarks' SKA draw (200 pulsars, 30% with red noise; the pool at ``pool_path``, or the
    default pool if absent) and a background of 3000 seeded random binaries on its bins."""
    pool = MSPPool.from_hdf5(pool_path) if os.path.exists(pool_path) else None
    pta = ska([20240917, 3], pool=pool)
    rng = np.random.default_rng(5)
    bg = Background.from_binaries(
        10 ** rng.uniform(-12, -10.5, 3000),
        10 ** rng.uniform(-9.3, -7.5, 3000),
        rng.uniform(0, 0.8, 3000),
        np.arccos(rng.uniform(-1, 1, 3000)),
        pta.span,
        pta.cadence,
    )
    return pta, bg


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeat", type=int, default=20)
    parser.add_argument("--pool", default="results/arrays/ska_pool.h5", help="SKA pool (default pool if absent)")
    args = parser.parse_args(argv)
    pta, bg = ska_with_background(args.pool)
    print(f"{pta}; background of 3000 binaries")
    for e in (0.05, 0.3, 0.6, 0.8):
        src = dict(zeta=5e-11, fk=5e-9, e=e, inc=1.1, psi=0.4, l0=2.3, gamma=0.8, ra=4.0, dec=-0.5)
        dt = median_time(lambda: fisher_errors(src, pta, bg), args.repeat)
        n_h = SourceBatch({k: [v] for k, v in src.items()}, pta).n.size
        print(f"e = {e}: {n_h:3d} harmonics, {1e3 * dt:6.1f} ms per source (target 20 ms)", flush=True)
    src = dict(zeta=5e-11, fk=5e-9, e=0.3, inc=1.1, psi=0.4, l0=2.3, gamma=0.8, ra=4.0, dec=-0.5)
    t0 = time.perf_counter()
    lit = literal_fisher(src, pta, bg)
    slow = time.perf_counter() - t0
    fast = median_time(lambda: fisher_matrix(src, pta, bg), args.repeat)
    ours = fisher_matrix(src, pta, bg)[0]
    d = np.sqrt(np.outer(np.diag(ours), np.diag(ours)))
    print(
        f"literal loops (paper's formula, step 1e-5 lambda): {slow:.1f} s against {1e3 * fast:.1f} ms "
        f"({slow / fast:.0f}x); largest difference {np.max(np.abs(lit - ours) / d):.1e} of sqrt(G_ii G_jj)"
    )


if __name__ == "__main__":
    main()
