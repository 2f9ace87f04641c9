"""A binned background from a continuous characteristic-strain spectrum h_c(f) (docs/equations.md §5c).

A population's bin i holds h_c,i^2 = sum over its harmonics in [i/T, (i+1)/T) of h_c,n^2 = h_n^2 f_n T.
For a continuum, h_c^2(f) = dH/dln f with dH the sum of h_n^2 in df, so that sum is
T int_bin h_c^2(f) df: the bin *average* of h_c^2. :func:`binned_spectrum` takes the value at the bin
centre f_i = (i + 1/2)/T instead (the paper's bin-centre reading), which equals the average to second
order: for h_c^2 ~ f^a the ratio centre/average is 1 - a (a - 1) / (24 (i + 1/2)^2) + ..., i.e. -5.9%
in bin 1, -1.1% in bin 3 and -0.1% from bin 10 on for a = -4/3. The variance-preserving PSD is the
bin average of the continuum PSD, S_vp,i = T int_bin h_c^2(f) / (12 pi^2 f^3) df, the continuum limit of
sum h_c,n^2 / (12 pi^2 f_n^3).
"""

from __future__ import annotations

import numpy as np

__all__ = ["spectrum_function", "binned_spectrum"]

#: Gauss-Legendre nodes per bin of the variance-preserving bin average
NODES = 16


def spectrum_function(hc):
    """h_c(f) as a vectorised function of f [Hz].

    Parameters
    ----------
    hc : callable or (f, h_c) pair of array_like
        A callable h_c(f) (dimensionless) taking an array of frequencies; or frequencies f [Hz]
        (> 0, strictly increasing, >= 2 of them) and h_c (> 0) at them, interpolated linearly in
        (log f, log h_c) and **0 outside [f[0], f[-1]]** (no background where none is given).

    Returns
    -------
    callable
        f (array_like) -> h_c (ndarray of the shape of f).
    """
    if callable(hc):
        return hc
    try:
        f, h = (np.asarray(v, dtype=float) for v in hc)
    except (TypeError, ValueError) as err:
        raise TypeError(f"hc must be a callable h_c(f) or a pair (f, h_c) of arrays, got {type(hc).__name__}") from err
    if f.ndim != 1 or f.shape != h.shape or f.size < 2:
        raise ValueError(f"hc: f and h_c must be 1-d of the same length >= 2, got shapes {f.shape} and {h.shape}")
    if not (np.all(np.isfinite(f)) and np.all(f > 0) and np.all(np.diff(f) > 0)):
        raise ValueError("hc: f must be finite, > 0 and strictly increasing [Hz]")
    if not (np.all(np.isfinite(h)) and np.all(h > 0)):
        raise ValueError("hc: h_c must be finite and > 0 (it is interpolated in log h_c)")
    log_f, log_h = np.log(f), np.log(h)

    def interpolated(x):
        x = np.asarray(x, dtype=float)
        inside = (x >= f[0]) & (x <= f[-1])
        out = np.zeros(x.shape)
        out[inside] = np.exp(np.interp(np.log(x[inside]), log_f, log_h))
        return out

    return interpolated


def _evaluate(function, f):
    values = np.asarray(function(f), dtype=float)
    if values.shape != f.shape:
        values = np.broadcast_to(values, f.shape)
    if not np.all(np.isfinite(values)) or np.any(values < 0):
        bad = np.flatnonzero(~(np.isfinite(values) & (values >= 0)))[0]
        raise ValueError(f"hc(f) must be finite and >= 0; hc({f.flat[bad]:.6g} Hz) = {values.flat[bad]!r}")
    return values


def binned_spectrum(hc, span, n_bins):
    """h_c^2 at the bin centres and the variance-preserving PSD of bins i = 0..N.

    Parameters
    ----------
    hc : callable or (f, h_c)
        :func:`spectrum_function`.
    span : float
        T [s].
    n_bins : int
        N, the bins above 1/T.

    Returns
    -------
    hc2 : ndarray, shape (N + 1,)
        h_c^2((i + 1/2)/T).
    sh_vp : ndarray, shape (N + 1,)
        T int_bin h_c^2 / (12 pi^2 f^3) df [s^2/Hz] for i >= 1; bin 0 (where that integral diverges for
        any spectrum steeper than f^(3/2)) takes the bin-centre PSD.
    """
    function = spectrum_function(hc)
    centres = (np.arange(n_bins + 1) + 0.5) / span
    hc2 = _evaluate(function, centres) ** 2
    x, w = np.polynomial.legendre.leggauss(NODES)
    f = (np.arange(1, n_bins + 1)[:, None] + 0.5 * (x[None, :] + 1)) / span  # (N, NODES)
    psd = _evaluate(function, f) ** 2 / (12 * np.pi**2 * f**3)
    sh_vp = np.empty(n_bins + 1)
    sh_vp[0] = hc2[0] / (12 * np.pi**2 * centres[0] ** 3)
    sh_vp[1:] = 0.5 * psd @ w
    return hc2, sh_vp
