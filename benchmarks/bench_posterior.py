"""Speed of the posterior check: one evaluation of eccpta.fisher.likelihood.TimingLikelihood against a
direct time-domain evaluation of the same log L, and one source's posterior (eccpta.fisher.posterior_errors).

Targets (docs/fisher.md, "Posterior check"): one likelihood evaluation <= 1 ms on 200 SKA pulsars
with a background; one source's posterior <= 5 min on one core. The direct evaluation writes each
noise group's projector C^-1 - C^-1 M (M^T C^-1 M)^-1 M^T C^-1 out on the TOAs (dense n_t x n_t,
built once, not timed) and evaluates sum_k r_k^T P_k r_k of the residual differences of
eccpta.signal.waveform.residuals.

    python benchmarks/bench_posterior.py [--repeat 200] [--posterior] [--pool results/arrays/ska_pool.h5]
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402 (after the thread settings)
from bench_fisher import ska_with_background  # noqa: E402 (benchmarks/ is on sys.path)
from bench_signal import median_time  # noqa: E402

from eccpta.fisher import fisher_errors, posterior_errors  # noqa: E402
from eccpta.fisher.likelihood import TimingLikelihood  # noqa: E402
from eccpta.signal.timing import design_matrix  # noqa: E402
from eccpta.signal.timing_snr import signal_harmonics  # noqa: E402
from eccpta.signal.waveform import residuals  # noqa: E402

TIMING = "astrometric"


def dense_projectors(like):
    """Each noise group's projected inverse covariance on the TOAs, shape (n_groups, n_t, n_t), from
    the Fourier variances of :meth:`eccpta.signal.timing.TimingGrid.inverse_noise` (as weights)."""
    grid, pta = like.grid, like.pta
    x = np.fft.rfft(np.eye(grid.t.size), axis=1)  # (n_t, n_f): the rfft of every unit vector
    M = design_matrix(grid.t, pta.span, grid.timing_model)
    out = []
    for w in like._w:  # (n_f,): a^T C^-1 b = sum_i w_i Re(conj(A_i) B_i)
        cinv = np.real((x.conj() * w) @ x.T)
        if M.shape[1]:
            cinv = cinv - cinv @ M @ np.linalg.solve(M.T @ cinv @ M, M.T @ cinv)
        out.append(cinv)
    return np.array(out)


def direct_chi2(like, proj, group, src):
    """sum_k (s_k(src) - s_k(truth))^T P_g(k) (same) with the residuals on the TOAs."""
    pta, t = like.pta, like.grid.t

    def res(s):
        n_top = signal_harmonics(s["fk"], s["e"], pta.span, pta.cadence)
        return residuals(t, s, pta.psr_ra, pta.psr_dec, nmax=n_top)

    d = res(src) - res(like.truth)
    return float(np.einsum("kt,kts,ks->", d, proj[group], d, optimize=True))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeat", type=int, default=200)
    parser.add_argument("--posterior", action="store_true", help="also time one source's posterior")
    parser.add_argument("--pool", default="results/arrays/ska_pool.h5", help="SKA pool (default pool if absent)")
    args = parser.parse_args(argv)
    pta, bg = ska_with_background(args.pool)
    print(f"{pta}; background of 3000 binaries; timing model {TIMING}")
    _, group = pta.noise_groups()
    for e in (0.05, 0.3, 0.6, 0.8):
        truth = dict(zeta=5e-11, fk=5e-9, e=e, inc=1.1, psi=0.4, l0=2.3, gamma=0.8, ra=4.0, dec=-0.5)
        trial = dict(truth, zeta=5.2e-11, fk=5.0005e-9, e=e + 0.01, psi=0.41, dec=-0.49)
        t0 = time.perf_counter()
        like = TimingLikelihood(truth, pta, bg, timing_model=TIMING)
        setup = time.perf_counter() - t0
        fast = median_time(lambda: like.chi2(trial), args.repeat)
        proj = dense_projectors(like)
        slow = median_time(lambda: direct_chi2(like, proj, group, trial), 3)
        ours, direct = like.chi2(trial), direct_chi2(like, proj, group, trial)
        print(
            f"e = {e}: log L in {1e3 * fast:.2f} ms (target 1 ms; set-up {1e3 * setup:.0f} ms), direct "
            f"time-domain {1e3 * slow:.0f} ms ({slow / fast:.0f}x); chi2 {ours:.6g} vs {direct:.6g} "
            f"(rel. difference {abs(ours / direct - 1):.1e})",
            flush=True,
        )
    if args.posterior:
        truth = dict(zeta=5e-11, fk=5e-9, e=0.3, inc=1.1, psi=0.4, l0=2.3, gamma=0.8, ra=4.0, dec=-0.5)
        snr = fisher_errors(truth, pta, bg, timing_model=TIMING)["snr"]
        truth["zeta"] *= 10.0 / snr  # SNR 10
        out = posterior_errors(truth, pta, bg, timing_model=TIMING, seed=0)
        print(
            f"posterior of an SNR-10 source (e = 0.3): {out['seconds']:.0f} s, {out['n_likelihood_calls']} "
            f"likelihood calls ({1e3 * out['seconds'] / out['n_likelihood_calls']:.2f} ms per call incl. the "
            f"sampler), ESS {out['ess']:.0f}, converged {out['converged']} (target 5 min)"
        )


if __name__ == "__main__":
    main()
