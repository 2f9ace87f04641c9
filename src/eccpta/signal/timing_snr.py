"""Exact finite-span SNRs of many sources in one PTA with a timing model (docs/equations.md §10).

Each source's residual polarisations s+ and sx are evaluated on the TOAs from every harmonic
n <= n_max(e) whose bin floor(n f_k T) is at most N (sub-band harmonics included; above the last bin
only with ``harmonics_above_nyquist``), transformed once, and every pulsar's SNR^2 is the projected
quadratic form of :class:`eccpta.signal.timing.TimingGrid` of F+ s+ + Fx sx.
"""

from __future__ import annotations

import numpy as np

from ..validation import check_sources
from .background import harmonic_bin
from .geometry import antenna_patterns
from .harmonics import bessel_table, n_max
from .timing import timing_grid
from .waveform import harmonic_series, polarisation_coefficients

__all__ = ["signal_harmonics", "polarisation_series", "TimingBatch"]


def signal_harmonics(fk, e, span, cadence, *, nmax_factor=4.0, harmonics_above_nyquist=False):
    """The number of harmonics n = 1..n_top in the exact signal of a source (they are always the
    first n_top: every harmonic below the last bin counts)."""
    n = np.arange(1, n_max(e, nmax_factor) + 1)
    if harmonics_above_nyquist:
        return int(n.size)
    return int(np.count_nonzero(harmonic_bin(n * fk, span) <= int(np.floor(span / (2 * cadence))) - 1))


def polarisation_series(src, t, n_top):
    """s+ and sx of one source (mapping of floats) at times t [s] from harmonics 1..n_top, shape (2, n_t) [s]."""
    if n_top == 0:
        return np.zeros((2, np.size(t)))
    n = np.arange(1, n_top + 1)
    A, B, J = (v[:n_top] for v in bessel_table(src["e"], n_top))
    pp, px, qp, qx = polarisation_coefficients(src["zeta"], src["fk"], src["e"], src["inc"], src["gamma"], n, A, B, J)
    return harmonic_series(src["l0"] + 2 * np.pi * src["fk"] * t, np.stack([pp, px]), np.stack([qp, qx]))


class TimingBatch:
    """The exact SNRs of many sources in one PTA with a timing model, for any background.

    Parameters
    ----------
    sources : pandas.DataFrame or mapping
        Columns :data:`eccpta.validation.SOURCE_KEYS`, shape (m,) each.
    pta : eccpta.arrays.pta.PTA
    timing_model : str
        A key of :data:`eccpta.signal.timing.TIMING_MODELS`.
    nmax_factor : float
    harmonics_above_nyquist : bool
        Also evaluate the harmonics above the last bin (they alias on the regular TOAs).
    subtract_t0 : bool
        Subtract s(t0) from the residuals (matters only for ``no_fit``: every other model fits an offset).

    Attributes
    ----------
    n_top : ndarray of int, shape (m,)
        Harmonics 1..n_top of each source in its signal.
    pattern_sums : ndarray, shape (3, m, n_groups)
        Sums of F+^2, F+ Fx and Fx^2 over the pulsars of each noise group.
    """

    def __init__(self, sources, pta, *, timing_model, nmax_factor=4.0, harmonics_above_nyquist=False,
                 subtract_t0=False):
        src = check_sources(sources)
        self.size = src["zeta"].size
        self.grid = timing_grid(pta.span, pta.cadence, timing_model)
        self.n_top = np.array([signal_harmonics(src["fk"][j], src["e"][j], pta.span, pta.cadence,
                                                nmax_factor=nmax_factor, harmonics_above_nyquist=harmonics_above_nyquist)
                               for j in range(self.size)], dtype=np.int64)
        series = np.stack([polarisation_series({k: v[j] for k, v in src.items()}, self.grid.t, self.n_top[j])
                           for j in range(self.size)]) if self.size else np.zeros((0, 2, self.grid.t.size))
        if subtract_t0:
            series = series - series[:, :, :1]
        #: rfft of s+ and sx, shape (m, n_f, 2)
        self.x = np.ascontiguousarray(np.moveaxis(self.grid.transform(series), 1, 2))
        rep, group = pta.noise_groups()
        self.white = pta.white_psd[rep]
        modes = np.arange(1, self.grid.n_bins + 1) / (self.grid.t.size * pta.cadence)
        self.red = pta.subset(rep).red_psd(modes)
        fplus, fcross = antenna_patterns(src["ra"], src["dec"], src["psi"], pta.unit_vectors)
        fplus, fcross = np.atleast_2d(fplus), np.atleast_2d(fcross)  # (m, n_psr)
        products = np.stack([fplus**2, fplus * fcross, fcross**2])  # (3, m, n_psr)
        self.pattern_sums = np.stack([np.stack([np.bincount(group, weights=row, minlength=rep.size) for row in p])
                                      for p in products]) if self.size else np.zeros((3, 0, rep.size))

    def subset(self, keep):
        """The batch of the sources selected by the boolean mask ``keep`` (shape (m,))."""
        keep = np.asarray(keep, dtype=bool)
        out = object.__new__(type(self))
        out.__dict__.update(self.__dict__)
        out.size, out.n_top, out.x = int(keep.sum()), self.n_top[keep], self.x[keep]
        out.pattern_sums = self.pattern_sums[:, keep]
        return out

    def snr2(self, sh=None):
        """SNR^2 of every source, shape (m,).

        Parameters
        ----------
        sh : array_like, shape (N,) or (m, N), optional
            Background PSD of bins 1..N [s^2/Hz], common or per source; None: no background.
        """
        if self.size == 0:
            return np.zeros(0)
        gram = self.grid.projected_gram(self.x, self.grid.inverse_noise(self.white, self.red, sh))  # (m, g, 2, 2)
        ps = self.pattern_sums
        return (ps[0] * gram[..., 0, 0] + 2 * ps[1] * gram[..., 0, 1] + ps[2] * gram[..., 1, 1]).sum(axis=1)
