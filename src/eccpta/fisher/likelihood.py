"""The Gaussian likelihood whose curvature at the truth is the timing-preset Fisher matrix
(docs/fisher.md, "Posterior check"; docs/equations.md §10).

Zero-noise data d = s(theta0) in every pulsar, the noise and the timing model of
:mod:`eccpta.signal.timing`, so

    log L(theta) = -1/2 sum_k (s_k(theta) - s_k(theta0) | s_k(theta) - s_k(theta0)),

and the Hessian of log L at theta0 is -Gamma (:func:`eccpta.fisher.timing.timing_fisher_matrix`).
Pulsar k's residual is F+_k s+ + Fx_k sx, so with c_k = (F+_k, Fx_k, -F+_k(theta0), -Fx_k(theta0))
and the projected Gram matrix G_g of the four series (s+, sx, s0+, s0x) in noise group g,

    log L = -1/2 sum_g sum_ab G_g,ab S_g,ab,   S_g = sum_{k in g} c_k c_k^T.

One evaluation is the two polarisations on the TOAs (:func:`eccpta.signal.waveform.harmonic_series`
of the coefficients of :func:`eccpta.signal.waveform.polarisation_coefficients`), their rfft, and
two matrix products over the Fourier modes: the noise-weighted products (8, n_f) x (n_f, n_groups)
and the timing-model projections (2 m, 2 n_f) x (2 n_f, r) of the design-weighted transforms, with
the inverse noise of the groups written as a rank-r product U S V (its singular values above
:data:`SVD_TOL` of the largest; r ~ 20 for 61 SKA noise groups, 1-2 for the MPTA, whose pulsars
differ in white noise only), then lifted to the groups by U S and their Cholesky factors.
Everything of the truth and the noise is precomputed once per source.
"""

from __future__ import annotations

import numpy as np
from scipy import sparse

from ..signal.background import n_bins
from ..signal.geometry import antenna_patterns
from ..signal.harmonics import unchecked_bessel_terms
from ..signal.snr import exact_background_psd
from ..signal.timing import check_timing_model, timing_grid
from ..signal.timing_snr import unchecked_signal_harmonics
from ..signal.waveform import harmonic_series, polarisation_coefficients
from ..validation import check_source

__all__ = ["TimingLikelihood", "SVD_TOL"]

#: singular values of the (groups x modes) inverse-noise matrix kept, relative to the largest
SVD_TOL = 1e-15


class TimingLikelihood:
    """log L of a source in ``pta`` (module docstring), callable on physical parameter vectors.

    Parameters
    ----------
    source : mapping
        The truth theta0 (keys of :data:`eccpta.validation.SOURCE_KEYS`).
    pta : eccpta.arrays.pta.PTA
    background : eccpta.signal.background.Background, optional
        The background without the source (noise); None: pulsar noise only.
    timing_model : str
        A key of :data:`eccpta.signal.timing.TIMING_MODELS`.
    background_psd, nmax_factor, harmonics_above_nyquist, subtract_t0
        As for :func:`eccpta.fisher.fisher_errors` with the same ``timing_model`` (the harmonics
        1..n_top of :func:`eccpta.signal.timing_snr.signal_harmonics` at each theta).

    Attributes
    ----------
    n_calls : int
        Evaluations so far.
    """

    def __init__(
        self,
        source,
        pta,
        background=None,
        *,
        timing_model="astrometric",
        background_psd="bin_centre",
        nmax_factor=4.0,
        harmonics_above_nyquist=False,
        subtract_t0=False,
    ):
        check_timing_model(timing_model)
        if timing_model is None:
            raise ValueError("the posterior likelihood needs a timing_model (a key of TIMING_MODELS)")
        self.truth = check_source(source)
        self.pta = pta
        self._options = dict(nmax_factor=nmax_factor, harmonics_above_nyquist=harmonics_above_nyquist)
        self._subtract_t0 = bool(subtract_t0)
        self.grid = grid = timing_grid(pta.span, pta.cadence, timing_model)
        sh = None if background is None else exact_background_psd(background, pta, background_psd)
        rep, group = pta.noise_groups()
        modes = np.arange(1, grid.n_bins + 1) / (grid.t.size * pta.cadence)
        w = grid.inverse_noise(pta.white_psd[rep], pta.subset(rep).red_psd(modes), sh)  # (G, n_f)
        self._w = w
        n_groups, m = w.shape[0], grid.n_model
        self._m = m
        if m:
            a = (w @ grid.mm).reshape(n_groups, m, m)
            chol = np.linalg.cholesky(np.linalg.inv(a))  # L L^T = a^-1: the correction is |L^T b|^2
            # w = U V over the groups, to SVD_TOL: the projections cost rank x m x 2 n_f, not n_groups x ...
            u, sv, vt = np.linalg.svd(w, full_matrices=False)
            rank = int(np.count_nonzero(sv > SVD_TOL * sv[0]))
            #: the design rows (m, 2 n_f), the weight vectors V^T (2 n_f, r), U S (G, r) and L_g
            #: (G, m, m): x^T C_g^-1 M L_g = sum_r (U S)_gr sum_i x_i M_i V_ri L_g
            self._xm = np.ascontiguousarray(np.concatenate([grid.xm.real, grid.xm.imag]).T)
            self._v2 = np.ascontiguousarray(np.concatenate([vt[:rank], vt[:rank]], axis=1).T)
            self._us = u[:, :rank] * sv[:rank]
            self._chol = chol
        self._last_bin = n_bins(pta.span, pta.cadence)
        self._onehot = sparse.csr_matrix(
            (np.ones(pta.n_psr), (group, np.arange(pta.n_psr))), shape=(n_groups, pta.n_psr)
        )
        self._x0 = self._transform(self.truth)  # (2, 2 n_f)
        self._b0 = self._projections(self._x0)  # (G, 2, m)
        self._raw00 = self._raw(self._x0, self._x0)  # (G, 2, 2)
        self._f0 = np.stack(antenna_patterns(self.truth["ra"], self.truth["dec"], self.truth["psi"], pta.unit_vectors))
        self.n_calls = 0

    def _transform(self, src):
        """Real and imaginary parts of the rfft of s+ and sx, side by side: shape (2, 2 n_f) [s]."""
        n_top = unchecked_signal_harmonics(src["fk"], src["e"], self.pta.span, self._last_bin, **self._options)
        n_f = self.grid.weights.size
        if n_top == 0:
            return np.zeros((2, 2 * n_f))
        n = np.arange(1, n_top + 1)
        coef = polarisation_coefficients(
            src["zeta"], src["fk"], src["e"], src["inc"], src["gamma"], n, *unchecked_bessel_terms(n, src["e"])
        )
        series = harmonic_series(
            src["l0"] + 2 * np.pi * src["fk"] * self.grid.t, np.stack(coef[:2]), np.stack(coef[2:])
        )  # (2, n_t)
        if self._subtract_t0:
            series = series - series[:, :1]
        x = np.fft.rfft(series, axis=-1)
        return np.concatenate([x.real, x.imag], axis=1)

    def _projections(self, x):
        """x^T C_g^-1 M L_g of the series ``x`` (shape (q, 2 n_f)), shape (G, q, m)."""
        n_groups, m, q = self._w.shape[0], self._m, x.shape[0]
        if not m:
            return np.zeros((n_groups, q, 0))
        weighted = (x[:, None, :] * self._xm[None, :, :]).reshape(q * m, -1) @ self._v2  # (q m, r)
        return np.matmul((self._us @ weighted.T).reshape(n_groups, q, m), self._chol)

    def _raw(self, x, y):
        """sum_i w_gi Re(conj(X_ai) Y_bi) of the transforms x (q, 2 n_f), y (q', 2 n_f), shape (G, q, q')."""
        n_f = self._w.shape[1]
        prod = x[:, None, :n_f] * y[None, :, :n_f] + x[:, None, n_f:] * y[None, :, n_f:]  # (q, q', n_f)
        return (prod.reshape(-1, n_f) @ self._w.T).T.reshape(-1, x.shape[0], y.shape[0])

    def gram(self, src):
        """Projected Gram matrices of (s+, sx, s0+, s0x) in every noise group, shape (G, 4, 4) [s^2 / s^2]."""
        x = self._transform(src)
        top = self._raw(x, np.concatenate([x, self._x0]))  # (G, 2, 4): with itself and the truth
        out = np.empty((top.shape[0], 4, 4))
        out[:, :2] = top
        out[:, 2:, :2] = np.swapaxes(top[:, :, 2:], 1, 2)
        out[:, 2:, 2:] = self._raw00
        if self._m:
            bb = np.concatenate([self._projections(x), self._b0], axis=1)  # (G, 4, m)
            out -= np.matmul(bb, bb.transpose(0, 2, 1))
        return out

    def chi2(self, src):
        """sum_k (s_k(src) - s_k(theta0) | same) of a source mapping ``src`` (unchecked keys of
        :data:`eccpta.validation.SOURCE_KEYS`) = -2 log L."""
        fp, fx = antenna_patterns(src["ra"], src["dec"], src["psi"], self.pta.unit_vectors)
        c = np.concatenate([np.stack([fp, fx]), -self._f0])  # (4, n_psr)
        pattern_sums = (self._onehot @ (c[:, None, :] * c[None, :, :]).reshape(16, -1).T).reshape(-1, 4, 4)
        return float(np.sum(self.gram(src) * pattern_sums))

    def __call__(self, theta):
        """log L at theta = (zeta, f_k, e, inc, psi, l0, gamma, phi, theta_colat) in the units of
        :data:`eccpta.fisher.PARAMETERS` (phi = RA, theta_colat = pi/2 - DEC)."""
        self.n_calls += 1
        zeta, fk, e, inc, psi, l0, gamma, phi, colat = theta
        src = dict(zeta=zeta, fk=fk, e=e, inc=inc, psi=psi, l0=l0, gamma=gamma, ra=phi, dec=0.5 * np.pi - colat)
        return -0.5 * self.chi2(src)
