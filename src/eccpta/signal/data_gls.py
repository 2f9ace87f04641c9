"""Exact SNR and Fisher matrix on each pulsar's own TOAs with its own timing model (``timing_model="from_data"``).

Pulsar k brings its TOAs t_j (any sampling), their uncertainties sigma_j and its design matrix M
(:class:`eccpta.arrays.toas.PulsarTOAs`). Its noise is the Gaussian process of docs/equations.md §10 on
these TOAs,

    C = diag(sigma_j^2) + F Phi F^T,   Phi_i = (P_k(f_i) + S_h,i) / T_F,   f_i = i / T_F,  i = 1..N,

with F the sine and cosine columns at f_i, T_F = n_t dt the period of the array's regular TOA grid
(§10), P_k the pulsar's red + DM PSD and S_h,i the background PSD of bin i. The timing model is
marginalised under a flat prior, (a | b) = a^T C^-1 b - (M^T C^-1 a)^T (M^T C^-1 M)^-1 (M^T C^-1 b).

C^-1 is applied with the Woodbury identity in the form N^-1 - N^-1 F G (I + G F^T N^-1 F G)^-1 G F^T N^-1,
N = diag(sigma^2), G = Phi^(1/2) (Phi_i = 0 allowed), at a cost O(n_toa N^2) per pulsar. M is first
orthonormalised (columns scaled to unit norm, SVD, directions with singular value below 1e-10 of the
largest dropped), so degenerate or badly scaled timing parameters are marginalised once. On a regular
grid with a named model's design matrix this is the inner product of :mod:`eccpta.signal.timing`.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import cho_factor, cho_solve

from .timing import toa_times

__all__ = ["DATA_TIMING_MODEL", "DataPulsar", "data_pulsars", "pulsar_grams"]

#: the ``timing_model`` of :func:`eccpta.snr.snr` and :func:`eccpta.fisher.fisher_matrix` that uses each
#: pulsar's own TOAs and design matrix
DATA_TIMING_MODEL = "from_data"
#: relative singular value below which a direction of the design matrix is dropped
SINGULAR_CUT = 1e-10


class DataPulsar:
    """The projected inner product of one pulsar's data.

    Parameters
    ----------
    toas : eccpta.arrays.toas.PulsarTOAs
    phi : ndarray, shape (N,)
        P_k(f_i) + S_h,i at the modes f_i = i / T_F [s^2/Hz].
    fundamental : float
        T_F [s].
    """

    def __init__(self, toas, phi, fundamental):
        self.t = toas.t
        self.weight = toas.sigma**-2.0
        f = np.arange(1, phi.size + 1) / fundamental
        on = phi > 0
        x = 2 * np.pi * np.outer(self.t, f[on])
        g = np.sqrt(np.tile(phi[on] / fundamental, 2))
        self._fg = np.concatenate([np.sin(x), np.cos(x)], axis=1) * g  # F G, (n_toa, 2 n_on)
        self._wfg = self.weight[:, None] * self._fg
        self._inner = cho_factor(np.eye(self._fg.shape[1]) + self._fg.T @ self._wfg) if on.any() else None
        design = toas.design
        norms = np.linalg.norm(design, axis=0)
        design = design[:, norms > 0] / norms[norms > 0]
        if design.shape[1]:
            u, s, _ = np.linalg.svd(design, full_matrices=False)
            design = u[:, s > SINGULAR_CUT * s.max()]
        self._q = design
        self._cq = self.inverse_noise(design)
        self._a = design.T @ self._cq

    def inverse_noise(self, y):
        """C^-1 y for series y of shape (n_toa, q)."""
        wy = self.weight[:, None] * y
        if self._inner is None:
            return wy
        return wy - self._wfg @ cho_solve(self._inner, self._fg.T @ wy)

    def gram(self, series):
        """(a | b) of every pair of series, shape (q, q), for ``series`` of shape (q, n_toa)."""
        y = np.asarray(series, dtype=float).T
        raw = y.T @ self.inverse_noise(y)
        if not self._q.shape[1]:
            return raw
        b = self._cq.T @ y
        return raw - b.T @ np.linalg.solve(self._a, b)


def data_pulsars(pta, sh=None):
    """One :class:`DataPulsar` per pulsar of ``pta`` (which must carry ``toas``).

    Parameters
    ----------
    pta : eccpta.arrays.pta.PTA
    sh : array_like, shape (N,), optional
        Background PSD of bins 1..N [s^2/Hz]; None: no background.
    """
    if pta.toas is None:
        raise ValueError(
            f'timing_model="{DATA_TIMING_MODEL}" needs a PTA with TOAs (PTA.from_toas, eccpta.arrays.from_pint)'
        )
    fundamental = toa_times(pta.span, pta.cadence).size * pta.cadence
    phi = pta.red_psd(np.arange(1, pta.n_bins + 1) / fundamental)
    if sh is not None:
        phi = phi + np.asarray(sh, dtype=float)[None, :]
    return [DataPulsar(toas, phi[k], fundamental) for k, toas in enumerate(pta.toas)]


def pulsar_grams(pulsars, series):
    """Projected Gram matrices of each pulsar's series, shape (n_psr, q, q).

    Parameters
    ----------
    pulsars : list of DataPulsar
    series : callable
        t (shape (n_toa,)) -> series of shape (q, n_toa) on those TOAs.
    """
    return np.stack([p.gram(series(p.t)) for p in pulsars])
