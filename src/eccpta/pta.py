"""Pulsar timing arrays: pulsar positions, time span, cadence and per-pulsar noise.

The noise model is equations.md Sect. 7 (one-sided residual PSDs in s^2/Hz):
``S_p,k(f) = S_w,k + S_red,k(f) [+ S_DM,k(f)]`` with ``S_w = 2 dt sigma_w^2`` and
``S_red = A^2 / (12 pi^2) (f / f_yr)^-gamma yr^3``. The GW background S_h is not part of
the pulsar noise; it is added by :mod:`eccpta.snr` from a :class:`eccpta.background.Background`.
"""

from __future__ import annotations

import numpy as np

from .constants import F_YR, YR
from .geometry import unit_vector
from .validation import require_finite, require_positive


def powerlaw_psd(f, log10_A, gamma):
    """Power-law residual PSD ``A^2/(12 pi^2) (f/f_yr)^-gamma yr^3`` [s^2/Hz].

    Parameters
    ----------
    f : array_like, shape (n_f,)
        Frequencies [Hz].
    log10_A, gamma : array_like, shape (n_psr,)
        Amplitude (at f = 1/yr, strain-like convention) and spectral index; NaN means
        "no such noise" and gives 0.

    Returns
    -------
    ndarray, shape (n_psr, n_f)
    """
    f = np.asarray(f, dtype=float)
    log10_A = np.atleast_1d(np.asarray(log10_A, dtype=float))[:, None]
    gamma = np.atleast_1d(np.asarray(gamma, dtype=float))[:, None]
    psd = 10.0 ** (2 * log10_A) / (12 * np.pi**2) * (f[None, :] / F_YR) ** (-gamma) * YR**3
    return np.where(np.isfinite(psd), psd, 0.0)


class PTA:
    """A pulsar timing array with white, red and DM noise per pulsar.

    Parameters
    ----------
    psr_ra, psr_dec : array_like, shape (n_psr,)
        Right ascension and declination of each pulsar [rad].
    span : float
        Observing time span T [s].
    cadence : float
        Time between observations of one pulsar, Delta t_cad [s].
    sigma_w : float or array_like, shape (n_psr,)
        White-noise rms per TOA [s].
    red_log10_A, red_gamma : array_like, shape (n_psr,), optional
        Achromatic red-noise power law per pulsar (NaN: none). Default: none.
    dm_log10_A, dm_gamma : array_like, shape (n_psr,), optional
        DM-noise power law per pulsar, evaluated at the reference frequency 1400 MHz
        (chromatic factor 1, equations.md Sect. 7). Default: none.
    names : sequence of str, optional
        Pulsar names (J-names), for tables and plots.
    """

    def __init__(
        self,
        psr_ra,
        psr_dec,
        span,
        cadence,
        sigma_w,
        *,
        red_log10_A=None,
        red_gamma=None,
        dm_log10_A=None,
        dm_gamma=None,
        names=None,
    ):
        self.psr_ra = np.atleast_1d(np.asarray(psr_ra, dtype=float))
        self.psr_dec = np.atleast_1d(np.asarray(psr_dec, dtype=float))
        n = self.psr_ra.size
        if self.psr_dec.shape != (n,):
            raise ValueError(f"psr_dec has shape {self.psr_dec.shape}, psr_ra has ({n},)")
        require_finite(psr_ra=self.psr_ra, psr_dec=self.psr_dec)
        if np.any(np.abs(self.psr_dec) > np.pi / 2):
            raise ValueError("psr_dec must lie in [-pi/2, pi/2] rad")
        self.span = float(span)
        self.cadence = float(cadence)
        require_positive(span=self.span, cadence=self.cadence)
        if self.cadence >= self.span:
            raise ValueError(f"cadence ({self.cadence} s) must be shorter than span ({self.span} s)")
        self.sigma_w = self._per_pulsar("sigma_w", sigma_w, n)
        require_positive(sigma_w=self.sigma_w)
        self.red_log10_A = self._per_pulsar("red_log10_A", red_log10_A, n)
        self.red_gamma = self._per_pulsar("red_gamma", red_gamma, n)
        self.dm_log10_A = self._per_pulsar("dm_log10_A", dm_log10_A, n)
        self.dm_gamma = self._per_pulsar("dm_gamma", dm_gamma, n)
        for key in ("red", "dm"):
            a, g = getattr(self, f"{key}_log10_A"), getattr(self, f"{key}_gamma")
            if np.any(np.isnan(a) != np.isnan(g)):
                raise ValueError(f"{key}_log10_A and {key}_gamma must be NaN for the same pulsars")
        self.names = list(names) if names is not None else [f"PSR{i:03d}" for i in range(n)]
        if len(self.names) != n:
            raise ValueError(f"names has {len(self.names)} entries for {n} pulsars")
        #: pulsar unit vectors p_k, shape (n_psr, 3)
        self.unit_vectors = unit_vector(self.psr_ra, self.psr_dec)

    @staticmethod
    def _per_pulsar(name, value, n):
        if value is None:
            return np.full(n, np.nan)
        arr = np.asarray(value, dtype=float)
        if arr.ndim == 0:
            return np.full(n, float(arr))
        if arr.shape != (n,):
            raise ValueError(f"{name} has shape {arr.shape}; expected a scalar or ({n},)")
        return arr.copy()

    @property
    def n_psr(self) -> int:
        """Number of pulsars."""
        return self.psr_ra.size

    @property
    def f_nyquist(self) -> float:
        """Nyquist frequency 1/(2 Delta t_cad) [Hz]."""
        return 0.5 / self.cadence

    @property
    def n_bins(self) -> int:
        """Number of background bins N = floor(T / (2 dt)) - 1 (equations.md Sect. 5c)."""
        return int(np.floor(self.span / (2 * self.cadence))) - 1

    @property
    def white_psd(self):
        """White-noise PSD S_w = 2 dt sigma_w^2 per pulsar [s^2/Hz], shape (n_psr,)."""
        return 2 * self.cadence * self.sigma_w**2

    @property
    def has_red_noise(self):
        """Boolean mask of pulsars with achromatic red noise, shape (n_psr,)."""
        return np.isfinite(self.red_log10_A)

    def noise_psd(self, f):
        """Per-pulsar noise PSD (background excluded) [s^2/Hz].

        Parameters
        ----------
        f : array_like, shape (n_f,)
            Frequencies [Hz], > 0.

        Returns
        -------
        ndarray, shape (n_psr, n_f)
        """
        f = np.atleast_1d(np.asarray(f, dtype=float))
        if np.any(~(f > 0)):
            raise ValueError("noise_psd needs frequencies f > 0")
        psd = np.broadcast_to(self.white_psd[:, None], (self.n_psr, f.size)).copy()
        if np.any(self.has_red_noise):
            psd += powerlaw_psd(f, self.red_log10_A, self.red_gamma)
        if np.any(np.isfinite(self.dm_log10_A)):
            psd += powerlaw_psd(f, self.dm_log10_A, self.dm_gamma)
        return psd

    def subset(self, index):
        """A new PTA of the pulsars selected by ``index`` (mask or integer array)."""
        idx = np.arange(self.n_psr)[index]
        return PTA(
            self.psr_ra[idx],
            self.psr_dec[idx],
            self.span,
            self.cadence,
            self.sigma_w[idx],
            red_log10_A=self.red_log10_A[idx],
            red_gamma=self.red_gamma[idx],
            dm_log10_A=self.dm_log10_A[idx],
            dm_gamma=self.dm_gamma[idx],
            names=[self.names[i] for i in idx],
        )

    def white_only(self):
        """The same pulsars with red and DM noise removed."""
        return PTA(self.psr_ra, self.psr_dec, self.span, self.cadence, self.sigma_w, names=self.names)

    def __repr__(self):
        return (
            f"PTA(n_psr={self.n_psr}, span={self.span / YR:.3g} yr, cadence={self.cadence / 86400:.3g} d, "
            f"red-noise pulsars={int(self.has_red_noise.sum())})"
        )
