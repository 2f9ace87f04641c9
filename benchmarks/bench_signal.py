"""Speed of the signal core: residuals and SNR, against literal loops on the same inputs.

Targets: residuals of one e = 0.9 source (205 harmonics) on 200 pulsars x 783 TOAs
<= 5 ms; SNR of one source on 200 pulsars with a background <= 1 ms.

    python benchmarks/bench_signal.py [--repeat 200]

BLAS runs single-threaded (as in the workflow, where Snakemake sets OPENBLAS_NUM_THREADS to a
job's threads): multi-threaded BLAS on small matrices only measures contention.
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402 (after the thread settings)
from scipy.special import jv  # noqa: E402

from eccpta.arrays.pta import PTA  # noqa: E402
from eccpta.constants import DAY, YR  # noqa: E402
from eccpta.signal import residuals  # noqa: E402
from eccpta.signal.background import Background  # noqa: E402
from eccpta.signal.geometry import antenna_patterns  # noqa: E402
from eccpta.signal.harmonics import bessel_table, n_max  # noqa: E402
from eccpta.signal.snr import snr  # noqa: E402


def median_time(func, repeat):
    func()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        func()
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


def literal_coefficients(src, n):
    """P-type and Q-type polarisation coefficients of harmonic n, scalar code (docs/equations.md §2b)."""
    e = src["e"]
    x = n * e
    J = [jv(n + k, x) for k in (-2, -1, 0, 1, 2)]
    A = J[0] - 2 * J[2] + J[4]
    B = J[0] - 2 * e * J[1] + 2 / n * J[2] + 2 * e * J[3] - J[4]
    amp = src["zeta"] * (2 * np.pi * src["fk"]) ** (-1 / 3)
    alpha, beta, kappa = -amp * B, amp * np.sqrt(1 - e**2) * A, 2 / n * amp * J[2]
    c, c2g, s2g = np.cos(src["inc"]), np.cos(2 * src["gamma"]), np.sin(2 * src["gamma"])
    return (
        -(1 + c**2) * alpha * c2g + (1 - c**2) * kappa,
        2 * c * alpha * s2g,
        beta * (1 + c**2) * s2g,
        2 * c * beta * c2g,
    )


def literal_residuals(t, src, pta):
    """A literal double loop over pulsars and harmonics."""
    fp, fx = antenna_patterns(src["ra"], src["dec"], src["psi"], pta.unit_vectors)
    out = np.zeros((pta.n_psr, t.size))
    for k in range(pta.n_psr):
        for n in range(1, n_max(src["e"]) + 1):
            pp, px, qp, qx = literal_coefficients(src, n)
            phase = n * (src["l0"] + 2 * np.pi * src["fk"] * t)
            out[k] += (fp[k] * pp + fx[k] * px) * np.sin(phase) + (fp[k] * qp + fx[k] * qx) * np.cos(phase)
    return out


def literal_snr(src, pta, background):
    """A literal loop over pulsars and harmonics with the closed-form integral."""
    fp, fx = antenna_patterns(src["ra"], src["dec"], src["psi"], pta.unit_vectors)
    total, T = 0.0, pta.span
    for k in range(pta.n_psr):
        for n in range(1, n_max(src["e"]) + 1):
            f = n * src["fk"]
            if not 1 <= int(np.floor(f * T)) <= pta.n_bins:
                continue
            pp, px, qp, qx = literal_coefficients(src, n)
            P, Q = fp[k] * pp + fx[k] * px, fp[k] * qp + fx[k] * qx
            om, x0 = 2 * np.pi * f, n * src["l0"]
            x1 = x0 + om * T
            I = (
                (P**2 + Q**2) * T / 2
                + (Q**2 - P**2) * (np.sin(2 * x1) - np.sin(2 * x0)) / (4 * om)
                - P * Q * (np.cos(2 * x1) - np.cos(2 * x0)) / (2 * om)
            )
            noise = pta.noise_psd([f])[k, 0] + background.psd(f)
            total += 2 * I / noise
    return np.sqrt(total)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeat", type=int, default=200, help="timed repetitions per figure")
    args = parser.parse_args(argv)
    rng = np.random.default_rng(1)
    n_psr = 200
    ra, dec = rng.uniform(0, 2 * np.pi, n_psr), np.arcsin(rng.uniform(-1, 1, n_psr))
    red = np.where(rng.random(n_psr) < 0.3, rng.uniform(-15, -14, n_psr), np.nan)
    pta = PTA(ra, dec, 30 * YR, 14 * DAY, 1e-7, red_log10_A=red, red_gamma=np.where(np.isfinite(red), 4.0, np.nan))
    t = np.arange(783) * 14 * DAY
    m = 5000
    bg = Background.from_binaries(
        10 ** rng.uniform(-13, -11, m),
        10 ** rng.uniform(-9.5, -7.5, m),
        rng.uniform(0, 0.9, m),
        np.arccos(rng.uniform(-1, 1, m)),
        pta.span,
        pta.cadence,
    )
    rows = []
    src = dict(zeta=1e-11, fk=5e-9, e=0.9, inc=0.7, psi=0.3, l0=1.0, gamma=2.0, ra=1.0, dec=0.3)
    slow = median_time(lambda: literal_residuals(t, src, pta), 1)
    assert np.allclose(residuals(t, src, ra, dec), literal_residuals(t, src, pta), rtol=1e-9, atol=1e-20)

    def cold_residuals():
        bessel_table.cache_clear()
        return residuals(t, src, ra, dec)

    rows.append(
        (
            "residuals, 200 psr x 783 TOAs, e=0.9 (205 harmonics), new",
            median_time(cold_residuals, args.repeat),
            5e-3,
            slow,
        )
    )
    warm = median_time(lambda: residuals(t, src, ra, dec), args.repeat)
    rows.append(("residuals, same, repeat (cached Bessel)", warm, 5e-3, slow))
    for e in (0.1, 0.5, 0.9):
        s = dict(src, e=e)
        slow = median_time(lambda: literal_snr(s, pta, bg), 1)
        assert np.isclose(snr(s, pta, bg), literal_snr(s, pta, bg), rtol=1e-9)

        def cold():
            bessel_table.cache_clear()  # a source never seen before: Bessel terms computed
            return snr(s, pta, bg)

        rows.append((f"SNR, 200 psr + background, e={e}, new source", median_time(cold, args.repeat), 1e-3, slow))
        warm = median_time(lambda: snr(s, pta, bg), args.repeat)
        rows.append((f"SNR, 200 psr + background, e={e}, repeat (cached Bessel)", warm, 1e-3, slow))
    print(f"{'figure (f_k = 5 nHz)':58s} {'median':>10s} {'target':>8s} {'literal loop':>13s} {'speed-up':>9s}")
    for name, fast, target, slow in rows:
        flag = "ok" if fast <= target else "OVER"
        print(f"{name:58s} {fast * 1e3:8.3f}ms {target * 1e3:6.1f}ms {slow * 1e3:11.1f}ms {slow / fast:8.0f}x {flag}")


if __name__ == "__main__":
    main()
