"""The exact finite-span Fisher matrix with each pulsar's timing model marginalised (docs/equations.md §10).

    Gamma_ij = sum_k (d_i s_k | d_j s_k)

with the projected inner product of :mod:`eccpta.signal.timing`. Every derivative of pulsar k's
residual is a combination of twelve series of the source alone, for a in (+, x): s_a and its
derivatives in f_k, e, inc, l0 and gamma (d s_a / d zeta = s_a / zeta; psi and the sky position act
on the antenna patterns only). The twelve series are evaluated on the TOAs and transformed once, so
the pulsar sum costs one 12 x 12 projected Gram matrix per noise group. The derivatives are those
of :mod:`eccpta.fisher.matrix` (analytic, central differences in e and the sky position); f_k enters
through the amplitude, -s_a / (3 f_k), and the phase, 2 pi t d s_a / d l0.
"""

from __future__ import annotations

import numpy as np

from ..signal.data_gls import DATA_TIMING_MODEL, data_pulsars, pulsar_grams
from ..signal.snr import exact_signal_harmonics
from ..signal.timing import timing_grid
from ..signal.waveform import harmonic_series
from .derivatives import PARAMETERS, coefficient_derivatives, derivative_step, pattern_derivatives

__all__ = ["timing_fisher_matrix", "data_fisher_matrix", "combine_series_grams", "derivative_series"]

#: the series, in order: (name, polarisation) for name in SERIES_NAMES and polarisation in (+, x)
SERIES_NAMES = ("value", "fk", "e", "inc", "l0", "gamma")


def derivative_series(src, t, n_top, delta_e, *, subtract_t0=False):
    """The twelve series of the module docstring at times t [s], shape (12, n_t) [s or s per unit]."""
    n = np.arange(1, n_top + 1)
    coef = coefficient_derivatives(src, n, delta_e)  # each (4, n_h): p+, px, q+, qx
    phase = src["l0"] + 2 * np.pi * src["fk"] * t
    sin = {k: coef[k][:2] for k in ("value", "e", "inc", "gamma")}
    cos = {k: coef[k][2:] for k in ("value", "e", "inc", "gamma")}
    sin["l0"], cos["l0"] = -n * coef["value"][2:], n * coef["value"][:2]
    names = ("value", "e", "inc", "gamma", "l0")
    out = harmonic_series(phase, np.concatenate([sin[k] for k in names]), np.concatenate([cos[k] for k in names]))
    series = dict(zip(names, out.reshape(len(names), 2, -1)))
    series["fk"] = -series["value"] / (3 * src["fk"]) + 2 * np.pi * t * series["l0"]
    stacked = np.concatenate([series[k] for k in SERIES_NAMES])
    return stacked - stacked[:, :1] if subtract_t0 else stacked


def timing_fisher_matrix(
    src, pta, sh=None, *, timing_model, nmax_factor=4.0, harmonics_above_nyquist=False, subtract_t0=False, rel_step=1e-5
):
    """Fisher matrix of a checked source ``src`` in ``pta`` with ``timing_model`` marginalised.

    Parameters
    ----------
    src : mapping of float
        :func:`eccpta.validation.check_source` output.
    pta : eccpta.arrays.pta.PTA
    sh : array_like, shape (N,), optional
        Background PSD of bins 1..N [s^2/Hz]; None: no background.
    timing_model : str
        A key of :data:`eccpta.signal.timing.TIMING_MODELS`.
    nmax_factor, harmonics_above_nyquist, subtract_t0
        As for :class:`eccpta.signal.timing_snr.TimingBatch`.
    rel_step : float
        Relative step of the central differences (:func:`eccpta.fisher.derivatives.derivative_step`).

    Returns
    -------
    ndarray, shape (9, 9)
        Gamma in the order and units of :data:`eccpta.fisher.derivatives.PARAMETERS`.
    """
    grid = timing_grid(pta.span, pta.cadence, timing_model)
    n_top = exact_signal_harmonics(
        src,
        pta,
        timing_model,
        "Fisher matrix",
        nmax_factor=nmax_factor,
        harmonics_above_nyquist=harmonics_above_nyquist,
    )
    if n_top == 0:
        return np.zeros((9, 9))
    series = derivative_series(src, grid.t, n_top, derivative_step("e", src["e"], rel_step), subtract_t0=subtract_t0)
    rep, group = pta.noise_groups()
    modes = np.arange(1, grid.n_bins + 1) / (grid.t.size * pta.cadence)
    inverse = grid.inverse_noise(pta.white_psd[rep], pta.subset(rep).red_psd(modes), sh)
    gram = grid.projected_gram(grid.transform(series).T[None], inverse)[0]  # (n_groups, 12, 12)
    return combine_series_grams(src, pta, gram[group], rel_step)


def data_fisher_matrix(
    src, pta, sh=None, *, nmax_factor=4.0, harmonics_above_nyquist=False, subtract_t0=False, rel_step=1e-5
):
    """Fisher matrix of a checked source ``src`` on each pulsar's own TOAs with its design matrix
    marginalised (``timing_model="from_data"``, :mod:`eccpta.signal.data_gls`); arguments as for
    :func:`timing_fisher_matrix`; shape (9, 9)."""
    n_top = exact_signal_harmonics(
        src,
        pta,
        DATA_TIMING_MODEL,
        "Fisher matrix",
        nmax_factor=nmax_factor,
        harmonics_above_nyquist=harmonics_above_nyquist,
    )
    if n_top == 0:
        return np.zeros((9, 9))
    delta_e = derivative_step("e", src["e"], rel_step)
    grams = pulsar_grams(
        data_pulsars(pta, sh), lambda t: derivative_series(src, t, n_top, delta_e, subtract_t0=subtract_t0)
    )
    return combine_series_grams(src, pta, grams, rel_step)


def combine_series_grams(src, pta, gram, rel_step=1e-5):
    """Gamma_ij = sum_k c_ki^T G_k c_kj from the projected Gram matrices G_k of the twelve series in each
    pulsar (shape (n_psr, 12, 12)) and the coefficients c_ki of each parameter's derivative in them
    (antenna patterns and their derivatives); shape (9, 9)."""
    pat = pattern_derivatives(src, pta.unit_vectors, rel_step)
    fp, fx = pat["value"]
    index = {name: k for k, name in enumerate(SERIES_NAMES)}
    coeffs = np.zeros((pta.n_psr, 9, 2 * len(SERIES_NAMES)))  # (pulsar, parameter, series)
    for i, name in enumerate(PARAMETERS):
        if name in ("psi", "phi", "theta"):
            coeffs[:, i, 0], coeffs[:, i, 1] = pat[name]
        else:
            k = 0 if name == "zeta" else index[name]
            scale = 1 / src["zeta"] if name == "zeta" else 1.0
            coeffs[:, i, 2 * k], coeffs[:, i, 2 * k + 1] = scale * fp, scale * fx
    fisher = np.einsum("kia,kab,kjb->ij", coeffs, gram, coeffs, optimize=True)
    return 0.5 * (fisher + fisher.T)
