"""One pulsar's real timing data: its TOAs, their uncertainties and its timing model's design matrix,
for the exact SNR and Fisher matrix on the data (``timing_model="from_data"``, :mod:`eccpta.signal.data_gls`)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["PulsarTOAs", "epoch_white_noise"]


@dataclass(frozen=True)
class PulsarTOAs:
    """TOAs, uncertainties and design matrix of one pulsar.

    Attributes
    ----------
    t : ndarray, shape (n_toa,)
        TOAs [s] since the array's start t0 (where the source's l0 is defined), >= 0.
    sigma : ndarray, shape (n_toa,)
        White-noise rms of each TOA [s], > 0.
    design : ndarray, shape (n_toa, m)
        Design matrix of the timing model, d(residual)/d(parameter) (any column scaling; m may be 0).
    name : str
        Pulsar name (for messages).
    """

    t: np.ndarray
    sigma: np.ndarray
    design: np.ndarray
    name: str = "pulsar"

    def __post_init__(self):
        t = np.atleast_1d(np.asarray(self.t, dtype=float))
        sigma = np.asarray(self.sigma, dtype=float)
        design = np.asarray(self.design, dtype=float).reshape(t.size, -1)
        if t.ndim != 1 or sigma.shape != t.shape:
            raise ValueError(f"{self.name}: t and sigma must be 1-d of one length, got {t.shape} and {sigma.shape}")
        if not (np.all(np.isfinite(t)) and np.all(t >= 0)):
            raise ValueError(f"{self.name}: TOAs t must be finite and >= 0 s (since the array's start)")
        if not (np.all(np.isfinite(sigma)) and np.all(sigma > 0)):
            raise ValueError(f"{self.name}: TOA uncertainties sigma must be finite and > 0 s")
        if not np.all(np.isfinite(design)):
            raise ValueError(f"{self.name}: the design matrix must be finite")
        for key, value in (("t", t), ("sigma", sigma), ("design", design)):
            object.__setattr__(self, key, value)

    @property
    def span(self) -> float:
        """Time from the first to the last TOA [s]."""
        return float(self.t.max() - self.t.min())


def epoch_white_noise(toas, cadence):
    """Per-epoch white-noise rms of each pulsar [s], shape (n_psr,): sigma_w^2 = n_epochs / sum_j sigma_j^-2
    with n_epochs = span / cadence + 1, the TOAs averaged into epochs of the array's cadence. The white PSD
    2 dt sigma_w^2 of the harmonic-sum SNR is then that of the data; a regular grid of equal sigma gives
    sigma_w = sigma."""
    return np.array([np.sqrt((p.span / cadence + 1) / np.sum(p.sigma**-2.0)) for p in toas])
