"""Exact finite-span inner products with each pulsar's timing model marginalised (docs/equations.md §10).

The TOAs are the regular grid t_j = j dt, j = 0..J, J = floor(T / dt) (n_t = J + 1). Pulsar k's noise
is the Gaussian process

    C_k = sigma_k^2 I + F Phi_k F^T,   Phi_k,i = (P_k(f_i) + S_h,i) / T_F,   f_i = i / T_F,  i = 1..N,

with F the sine and cosine columns of the N background bins, P_k the pulsar's red (and DM) PSD and
S_h,i the background PSD of bin i. The fundamental frequency is that of the grid, T_F = n_t dt
(T_F / T - 1 = 4e-4 for both study arrays), so that F is the grid's discrete Fourier basis and C_k
is diagonal in it: mode i has variance (S_w,k + P_k(f_i) + S_h,i) / (2 dt) for 1 <= i <= N and
sigma_k^2 = S_w,k / (2 dt) otherwise. The timing model is marginalised with a flat prior on its
parameters (design matrix M), so the inner product of two residuals a, b is

    (a | b) = a^T C^-1 b - (M^T C^-1 a)^T (M^T C^-1 M)^-1 (M^T C^-1 b),

and SNR^2 = sum_k (s_k | s_k), Gamma_ij = sum_k (d_i s_k | d_j s_k). Every quantity is evaluated on
the TOAs, so no orthogonality of the harmonics over the span is assumed, and any term in the span of
M (the s(t0) offset for every model but ``no_fit``) drops out exactly.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..constants import YR
from .background import n_bins

__all__ = ["TIMING_MODELS", "toa_times", "design_matrix", "TimingGrid", "timing_grid"]

#: timing models: the columns of the design matrix M (x = t / T, w = 2 pi t / yr)
TIMING_MODELS = {
    "no_fit": (),
    "offset": ("1",),
    "quadratic": ("1", "x", "x^2"),
    "astrometric": ("1", "x", "x^2", "sin w", "cos w", "x sin w", "x cos w", "sin 2w", "cos 2w"),
}


def check_timing_model(timing_model):
    """Raise ValueError unless ``timing_model`` is None or a key of :data:`TIMING_MODELS`."""
    if timing_model is not None and timing_model not in TIMING_MODELS:
        raise ValueError(f"timing_model must be None or one of {list(TIMING_MODELS)}, got {timing_model!r}")


def toa_times(span, cadence):
    """The TOAs t_j = j dt, j = 0..floor(T / dt) [s], shape (n_t,)."""
    return np.arange(int(np.floor(span / cadence + 1e-9)) + 1) * float(cadence)


def design_matrix(t, span, timing_model):
    """Design matrix of ``timing_model`` at times ``t`` [s], shape (n_t, m) (:data:`TIMING_MODELS`):
    a phase offset, spin frequency and spin-down (1, t/T, (t/T)^2); ``astrometric`` adds position
    (sin, cos 2 pi t/yr), proper motion ((t/T) sin, (t/T) cos 2 pi t/yr) and parallax (sin, cos 4 pi t/yr)."""
    check_timing_model(timing_model)
    t = np.asarray(t, dtype=float)
    x, w = t / span, 2 * np.pi * t / YR
    columns = {
        "1": np.ones_like(t),
        "x": x,
        "x^2": x**2,
        "sin w": np.sin(w),
        "cos w": np.cos(w),
        "x sin w": x * np.sin(w),
        "x cos w": x * np.cos(w),
        "sin 2w": np.sin(2 * w),
        "cos 2w": np.cos(2 * w),
    }
    names = TIMING_MODELS[timing_model]
    return np.stack([columns[c] for c in names], axis=1) if names else np.zeros((t.size, 0))


def _pairs(q):
    """The pairs (i, j), i <= j, of q series in the order of :meth:`TimingGrid.pair_products`."""
    return [(i, j) for i in range(q) for j in range(i, q)]


class TimingGrid:
    """What the exact inner products share for one span, cadence and timing model: the TOAs, the
    weights of the real discrete Fourier transform and the transform of the (orthonormalised)
    design matrix.

    Parameters
    ----------
    span, cadence : float
        T and dt [s].
    timing_model : str
        A key of :data:`TIMING_MODELS`.

    Attributes
    ----------
    t : ndarray, shape (n_t,)
        TOAs [s].
    n_bins : int
        N, the noise bins (= the background bins above 1/T).
    weights : ndarray, shape (n_f,)
        a^T b = sum_i weights_i Re(conj(A_i) B_i) for the rfft A, B of real a, b (n_f = n_t // 2 + 1).
    xm : ndarray, shape (n_f, m)
        rfft of the orthonormalised columns of M.
    """

    def __init__(self, span, cadence, timing_model):
        self.span, self.cadence, self.timing_model = float(span), float(cadence), timing_model
        self.t = toa_times(span, cadence)
        n_t = self.t.size
        self.n_bins = n_bins(span, cadence)
        if not self.n_bins < (n_t + 1) // 2:
            raise ValueError(f"{self.n_bins} noise bins do not fit the {n_t} TOAs' Fourier modes")
        n_f = n_t // 2 + 1
        self.weights = np.full(n_f, 2.0 / n_t)
        self.weights[0] = 1.0 / n_t
        if n_t % 2 == 0:
            self.weights[-1] = 1.0 / n_t
        M = design_matrix(self.t, span, timing_model)
        self._basis = np.linalg.qr(M)[0] if M.shape[1] else M  # orthonormal columns spanning M, (n_t, m)
        self.xm = np.fft.rfft(self._basis, axis=0)
        #: Re(conj(xm_ia) xm_ib), shape (n_f, m * m)
        self.mm = np.real(self.xm.conj()[:, :, None] * self.xm[:, None, :]).reshape(n_f, -1)
        self._transmission = None

    def transmission(self, f):
        """Largest fraction of a sinusoid's power at frequency f [Hz] (over its phase) that the timing
        model leaves in white noise, for 0 <= f <= 1/T (1 above); the larger of the two nearest nodes
        of a table on 2001 frequencies, shape of ``f``."""
        if self._transmission is None:
            nodes = np.linspace(0.0, 1.0 / self.span, 2001)
            x = 2 * np.pi * np.outer(nodes, self.t)
            s, c = np.sin(x), np.cos(x)
            qs, qc = s @ self._basis, c @ self._basis

            def product(u, qu, v, qv):  # u^T (I - Q Q^T) v per node
                return (u * v).sum(axis=1) - (qu * qv).sum(axis=1)

            g00, g11, g01 = product(s, qs, s, qs), product(c, qc, c, qc), product(s, qs, c, qc)
            lam = (g00 + g11) / 2 + np.sqrt(((g00 - g11) / 2) ** 2 + g01**2)
            table = np.clip(lam / (self.t.size / 2), 0.0, None)
            self._transmission = (nodes, np.maximum(table, np.append(table[1:], table[-1])))
        nodes, table = self._transmission
        f = np.asarray(f, dtype=float)
        out = np.ones(f.shape)
        below = f * self.span < 1.0
        out[below] = table[np.clip(np.floor(f[below] / nodes[1]).astype(np.int64), 0, nodes.size - 1)]
        return out

    @property
    def n_model(self):
        """m, the timing-model parameters."""
        return self.xm.shape[1]

    def transform(self, series):
        """rfft of real series over their last axis (shape (..., n_t) -> (..., n_f))."""
        return np.fft.rfft(series, axis=-1)

    def inverse_noise(self, white_psd, red_psd=None, sh=None):
        """weights_i / variance_i of each Fourier mode, shape (n_groups, [n_src,] n_f) [1/s^2].

        Parameters
        ----------
        white_psd : array_like, shape (n_groups,)
            S_w = 2 dt sigma^2 [s^2/Hz].
        red_psd : array_like, shape (n_groups, N), optional
            Red (and DM) PSD at the modes i = 1..N [s^2/Hz].
        sh : array_like, shape ([n_src,] N), optional
            Background PSD of bins 1..N [s^2/Hz] (one row per source: each its own background).
        """
        white = np.asarray(white_psd, dtype=float)
        band = np.broadcast_to(white[:, None], (white.size, self.n_bins)).copy()
        if red_psd is not None:
            band += red_psd
        if sh is not None:
            sh = np.asarray(sh, dtype=float)
            band = band[:, None, :] + sh[None] if sh.ndim == 2 else band + sh[None]
        shape = band.shape[:-1] + (self.weights.size,)
        variance = np.broadcast_to(white.reshape((-1,) + (1,) * (len(shape) - 1)), shape).copy()
        variance[..., 1 : self.n_bins + 1] = band
        return self.weights * (2 * self.cadence) / variance

    @staticmethod
    def stack(x):
        """The layout of :meth:`projected_parts` of the rfft ``x`` (shape (n_src, n_f, q)): per series its real
        and imaginary parts, shape (q, 2, n_f, n_src)."""
        xt = np.moveaxis(np.asarray(x), (2, 1, 0), (0, 1, 2))  # (q, n_f, n_src)
        return np.ascontiguousarray(np.stack([xt.real, xt.imag], axis=1))

    @staticmethod
    def pair_products(stacked):
        """Re(conj(a_i) b_i) of every pair (a, b) of the series ``stacked`` (:meth:`stack`, shape (q, 2, n_f,
        n_src)), pairs (0, 0), (0, 1), ..., (q - 1, q - 1) in order; shape (q (q + 1) / 2, n_f, n_src)."""
        s = stacked
        return np.stack([s[i, 0] * s[j, 0] + s[i, 1] * s[j, 1] for i, j in _pairs(len(s))])

    def projected_parts(self, stacked, inverse_noise, products=None):
        """The three products of :meth:`projected_gram` of the series ``stacked`` (:meth:`stack`, shape
        (q, 2, n_f, n_src)): ``raw`` = sum_i w_i Re(conj(a_i) b_i) of every pair of series (n_src, n_groups,
        q, q), ``b`` = the same between the design matrix's columns and the series (n_src, n_groups, m,
        q), ``a`` = between the columns ((n_groups, m, m) for a common noise, else (n_src, n_groups, m, m)).
        ``products``: the series' :meth:`pair_products`, if computed already."""
        q, _, n_f, n_src = stacked.shape
        m = self.n_model
        xm = np.concatenate([self.xm.real, self.xm.imag])  # (2 n_f, m): Re(conj(xm) x) = xm.re x.re + xm.im x.im
        products = self.pair_products(stacked) if products is None else products  # (n_pairs, n_f, n_src)
        series = stacked.reshape(q, 2 * n_f, n_src)
        if inverse_noise.ndim == 2:  # one noise for every source
            w = inverse_noise
            n_groups = w.shape[0]
            raw_pairs = [w @ p for p in products]  # (n_groups, n_src) each
            wm = np.concatenate([w, w], axis=1)[:, None, :] * xm.T[None]  # (n_groups, m, 2 n_f)
            wm = wm.reshape(n_groups * m, 2 * n_f)
            b = np.stack([(wm @ series[i]).reshape(n_groups, m, n_src) for i in range(q)], axis=-1)
            b = np.ascontiguousarray(np.moveaxis(b, 2, 0))  # (n_src, n_groups, m, q)
            a = (w @ self.mm).reshape(n_groups, m, m)
        else:
            w = np.moveaxis(inverse_noise, 0, 1)  # (n_src, n_groups, n_f)
            n_groups = w.shape[1]
            raw_pairs = [np.einsum("sgk,ks->gs", w, p) for p in products]
            w2 = np.concatenate([w, w], axis=2)
            b = np.stack([np.einsum("sgk,km,ks->sgm", w2, xm, series[i], optimize=True) for i in range(q)], axis=-1)
            a = (w @ self.mm).reshape(n_src, n_groups, m, m)
        raw = np.empty((n_src, n_groups, q, q))
        for (i, j), r in zip(_pairs(q), raw_pairs, strict=True):
            raw[:, :, i, j] = raw[:, :, j, i] = r.T
        return {"raw": raw, "b": b, "a": a}

    @staticmethod
    def finish_gram(parts):
        """raw - b^T a^-1 b of :meth:`projected_parts`."""
        if parts["b"].shape[2] == 0:
            return parts["raw"]
        a, b = parts["a"], parts["b"]
        if a.ndim == 3:  # one noise for every source: invert once per group
            return parts["raw"] - np.einsum("sgma,gmn,sgnb->sgab", b, np.linalg.inv(a), b, optimize=True)
        return parts["raw"] - np.einsum("sgma,sgmb->sgab", b, np.linalg.solve(a, b))

    def projected_gram(self, x, inverse_noise):
        """(a | b) of every pair of series of each source in each noise group.

        Parameters
        ----------
        x : ndarray, shape (n_src, n_f, q)
            rfft of q series per source.
        inverse_noise : ndarray, shape (n_groups, n_src, n_f) or (n_groups, n_f)
            :meth:`inverse_noise`.

        Returns
        -------
        ndarray, shape (n_src, n_groups, q, q)
        """
        return self.finish_gram(self.projected_parts(self.stack(x), inverse_noise))


@lru_cache(maxsize=16)
def timing_grid(span, cadence, timing_model):
    """The :class:`TimingGrid` of (span, cadence, timing_model), cached."""
    return TimingGrid(span, cadence, timing_model)
