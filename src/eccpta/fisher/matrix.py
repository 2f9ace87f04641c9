"""The 9-parameter Fisher matrix of an eccentric binary in a PTA (paper Sect. 3.2; docs/equations.md §9).

    Gamma_ij = sum_k sum_{n in N} (2 / S_k(f_n)) int_0^T d_i s_n^(k) d_j s_n^(k) dt,
    lambda = (zeta, f_k, e, inc, psi, l0, gamma, phi, theta),

with the harmonic set N, the conventions and the noise S_k = pulsar noise + background of the SNR
(:func:`eccpta.snr.snr`), so Gamma_zeta,zeta zeta^2 = SNR^2. phi = RA and theta = pi/2 - DEC (the
colatitude). Each harmonic of pulsar k is s_n = P sin x + Q cos x [- s_n(0)] with x = n (l0 + 2 pi f_k t),
so every derivative is a combination of the five functions (sin x, cos x, t sin x, t cos x, 1):

* zeta: s/zeta; f_k: the amplitude factor omega^(-1/3) gives -s/(3 f_k) and the phase gives
  2 pi n t (P cos x - Q sin x); l0: n (P cos x - Q sin x) -- all exact.
* inc and gamma: analytic derivatives of the coefficients P, Q (docs/equations.md §2b).
* psi: F+ and Fx rotate by 2 psi, dF+/dpsi = -2 Fx, dFx/dpsi = 2 F+ (exact).
* phi, theta: central differences of the antenna patterns (step 1e-5 max(|lambda|, 1) rad).
* e: central differences of the Bessel coefficients with delta_e = 1e-5 max(e, 1e-2) (the series is
  analytic through e = 0, so the difference is central there too), kept below e + delta_e < 1.

The time integrals of the products of the five functions are computed once per harmonic with
Gauss-Legendre quadrature on enough nodes to resolve its 2 n f_k T oscillations (exact to ~1e-13).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..signal.data_gls import DATA_TIMING_MODEL
from ..signal.snr import SourceBatch, exact_background_psd, harmonic_rule, warn_no_harmonics
from ..signal.timing import check_timing_model
from ..validation import check_source
from .derivatives import PARAMETERS, coefficient_derivatives, derivative_step, pattern_derivatives
from .timing import data_fisher_matrix, timing_fisher_matrix

__all__ = ["PARAMETERS", "fisher_matrix", "derivative_step"]


@lru_cache(maxsize=64)
def _legendre(n_nodes):
    return np.polynomial.legendre.leggauss(n_nodes)


def _products(x0, omega, span):
    """M_n[a, b] = int_0^T b_a(t) b_b(t) dt for the basis (sin x, cos x, t sin x, t cos x, 1),
    x = x0 + omega t, of each harmonic; shape (n_h, 5, 5) [s, s^2, s^3]."""
    out = np.empty((x0.size, 5, 5))
    for k, (a, w) in enumerate(zip(x0, omega)):
        cycles = w * span / np.pi  # half-periods of the products' 2 omega oscillation
        nodes, weights = _legendre(int(32 * np.ceil((1.6 * cycles + 40) / 32)))
        t = 0.5 * span * (nodes + 1)
        x = a + w * t
        s, c = np.sin(x), np.cos(x)
        basis = np.stack([s, c, t * s, t * c, np.ones_like(t)])
        out[k] = (basis * (0.5 * span * weights)) @ basis.T
    return out


def fisher_matrix(
    source, pta, background=None, *, background_psd="bin_centre", rel_step=1e-5, timing_model=None, **conventions
):
    """Fisher matrix of ``source`` in ``pta`` (module docstring).

    Parameters
    ----------
    source, pta, background, background_psd, **conventions
        As for :func:`eccpta.snr.snr2_per_harmonic` (``background`` without the source's own
        contributions; conventions ``subtract_t0``, ``harmonics_below_band``,
        ``harmonics_above_nyquist``, ``nmax_factor``), so the matrix belongs to the same SNR.
    rel_step : float
        Relative step of the central differences (:func:`derivative_step`).
    timing_model : str, optional
        None: the harmonic sum above. A key of :data:`eccpta.signal.timing.TIMING_MODELS`: the exact
        finite-span matrix with that timing model marginalised (:mod:`eccpta.fisher.timing`;
        ``harmonics_below_band`` does not apply: every harmonic below the last bin counts).
        ``"from_data"``: the same on each pulsar's own TOAs and design matrix (``pta.toas``).

    Returns
    -------
    gamma : ndarray, shape (9, 9)
        Gamma in the units of :data:`PARAMETERS` (zeta [s^(2/3)], f_k [Hz], angles [rad]).
    names : tuple of str
        :data:`PARAMETERS`.
    """
    src = check_source(source)
    if not src["e"] + derivative_step("e", src["e"], rel_step) < 1:
        raise ValueError(f"e = {src['e']} leaves no room for the e derivative step below 1")
    if timing_model is not None:
        if timing_model != DATA_TIMING_MODEL:
            check_timing_model(timing_model)
        sh = None if background is None else exact_background_psd(background, pta, background_psd)
        conventions.pop("harmonics_below_band", None)
        if timing_model == DATA_TIMING_MODEL:
            return data_fisher_matrix(src, pta, sh, rel_step=rel_step, **conventions), PARAMETERS
        return timing_fisher_matrix(
            src, pta, sh, timing_model=timing_model, rel_step=rel_step, **conventions
        ), PARAMETERS
    batch = SourceBatch({k: [v] for k, v in src.items()}, pta, **conventions)
    n = batch.n
    if n.size == 0:
        warn_no_harmonics(src, pta, harmonic_rule(conventions), "Fisher matrix", 3, conventions.get("nmax_factor", 4.0))
        return np.zeros((9, 9)), PARAMETERS
    noise = pta.noise_psd(batch.f)  # (n_psr, n_h)
    if background is not None:
        batch.check_background(background)
        noise = noise + background.psd(batch.f, background_psd)[None, :]
    weight = 2.0 / noise
    coef = coefficient_derivatives(src, n, derivative_step("e", src["e"], rel_step))
    pat = pattern_derivatives(src, pta.unit_vectors, rel_step)
    fp, fx = pat["value"]

    def combine(c, f):  # P, Q (n_psr, n_h) from coefficients c (4, n_h) and patterns f
        return f[0][:, None] * c[0] + f[1][:, None] * c[1], f[0][:, None] * c[2] + f[1][:, None] * c[3]

    P, Q = combine(coef["value"], (fp, fx))
    dPQ = {"zeta": (P / src["zeta"], Q / src["zeta"]), "fk": (-P / (3 * src["fk"]), -Q / (3 * src["fk"]))}
    for name in ("e", "inc", "gamma"):
        dPQ[name] = combine(coef[name], (fp, fx))
    for name in ("psi", "phi", "theta"):
        dPQ[name] = combine(coef["value"], pat[name])
    x0 = n * src["l0"]
    omega = 2 * np.pi * n * src["fk"]
    shape = P.shape
    coeffs = np.zeros((9, 5) + shape)  # (parameter, basis function, pulsar, harmonic)
    for i, name in enumerate(PARAMETERS):
        if name == "l0":
            coeffs[i, 0], coeffs[i, 1] = -n * Q, n * P
        elif name in dPQ:
            coeffs[i, 0], coeffs[i, 1] = dPQ[name]
        if name == "fk":  # the phase x = n (l0 + 2 pi f_k t)
            coeffs[i, 2], coeffs[i, 3] = -2 * np.pi * n * Q, 2 * np.pi * n * P
    if conventions.get("subtract_t0", False):
        # derivative of the offset -s_n(0) = -(P sin x0 + Q cos x0), x0 = n l0: a constant, the
        # same combination of the derivative's sin and cos coefficients (for l0 too)
        coeffs[:, 4] = -(coeffs[:, 0] * np.sin(x0) + coeffs[:, 1] * np.cos(x0))
    M = _products(x0, omega, pta.span)  # (n_h, 5, 5)
    # the pulsar sum first (one matrix product per harmonic), then the time integrals
    pulsar_sum = np.einsum("iakn,jbkn->niajb", coeffs * weight, coeffs, optimize=True)
    gamma = np.einsum("niajb,nab->ij", pulsar_sum, M, optimize=True)
    return 0.5 * (gamma + gamma.T), PARAMETERS
