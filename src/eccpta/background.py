"""The binned GW background of a binary population, used as noise (equations.md Sect. 5c).

Bins are Delta f_i = [i/T, (i+1)/T) for i = 0..N, N = floor(T / (2 dt)) - 1. Bins 1..N are the
paper's; bin 0 (below 1/T) is kept so that the convention "count harmonics below 1/T" has a
noise level. Every binary of a population contributes h_c,n^2 of each harmonic n to the bin
containing n f_k, and the bin's PSD is

    bin_centre:          S_h,i = h_c^2(f_i) / (12 pi^2 f_i^3),  f_i = (i + 1/2)/T   (paper)
    variance_preserving: S_h,i = sum_(j,n in i) h_c,n,j^2 / (12 pi^2 f_n,j^3)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .harmonics import n_max
from .strain import hc2_harmonic
from .validation import require_eccentricity, require_finite, require_positive

PSD_MODES = ("bin_centre", "variance_preserving")


def n_bins(span, cadence):
    """Number of background bins above 1/T, N = floor(T / (2 dt)) - 1."""
    return int(np.floor(span / (2 * cadence))) - 1


def harmonic_bin(f, span):
    """Index i = floor(f T) of the bin holding frequency f [Hz] (int array)."""
    return np.floor(np.asarray(f, dtype=float) * span).astype(np.int64)


def harmonic_contributions(zeta, fk, e, inc, span, cadence, *, nmax_factor=4.0, chunk=2_000_000):
    """Yield the background contributions of binaries, chunk by chunk.

    Parameters
    ----------
    zeta, fk, e, inc : array_like, shape (n_b,)
        Amplitude [s^(2/3)], observed Keplerian frequency [Hz], eccentricity, inclination [rad].
    span, cadence : float
        Observing span T and cadence dt [s].
    nmax_factor : float
        Harmonics n = 1..ceil(nmax_factor n_peak(e)) are emitted.
    chunk : int
        Upper bound on (binary, harmonic) pairs handled at once (memory bound).

    Yields
    ------
    binary, bin, hc2, f : ndarray, shape (n_pairs,)
        Index of the binary, bin index (0..N), h_c,n^2, and frequency n f_k [Hz] of every
        harmonic that falls in a bin.
    """
    zeta, fk, e, inc = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (zeta, fk, e, inc))
    require_positive(zeta=zeta, fk=fk, span=span, cadence=cadence)
    require_eccentricity(e)
    require_finite(inc=inc)
    top = n_bins(span, cadence) + 1  # harmonics with n f_k T >= N + 1 fall in no bin
    n_emit = np.minimum(n_max(e, nmax_factor), np.ceil(top / (fk * span)).astype(np.int64))
    n_emit = np.maximum(np.atleast_1d(n_emit), 0)
    ends = np.cumsum(n_emit)
    starts = ends - n_emit
    lo = 0
    while lo < zeta.size:
        hi = int(np.searchsorted(ends - starts[lo], chunk, side="right"))
        hi = max(hi, lo + 1)
        counts = n_emit[lo:hi]
        binary = np.repeat(np.arange(lo, hi), counts)
        n = np.arange(binary.size) - np.repeat(starts[lo:hi] - starts[lo], counts) + 1
        f = n * fk[binary]
        b = harmonic_bin(f, span)
        keep = b < top
        binary, n, f, b = binary[keep], n[keep], f[keep], b[keep]
        hc2 = hc2_harmonic(zeta[binary], fk[binary], e[binary], inc[binary], n, span)
        yield binary, b, hc2, f
        lo = hi


@dataclass(frozen=True)
class Background:
    """A binned background: h_c^2 and the variance-preserving S_h of bins i = 0..N.

    Attributes
    ----------
    span, cadence : float
        T and dt [s] of the array the bins belong to.
    hc2 : ndarray, shape (N + 1,)
        Characteristic strain squared per bin (dimensionless).
    sh_vp : ndarray, shape (N + 1,)
        Variance-preserving PSD per bin [s^2/Hz].
    """

    span: float
    cadence: float
    hc2: np.ndarray
    sh_vp: np.ndarray

    @classmethod
    def empty(cls, span, cadence):
        """A background with no power."""
        size = n_bins(span, cadence) + 1
        return cls(float(span), float(cadence), np.zeros(size), np.zeros(size))

    @classmethod
    def from_binaries(cls, zeta, fk, e, inc, span, cadence, *, nmax_factor=4.0):
        """Accumulate the background of a population (arrays of shape (n_b,), see
        :func:`harmonic_contributions`)."""
        bg = cls.empty(span, cadence)
        hc2, sh = bg.hc2.copy(), bg.sh_vp.copy()
        for _, b, h, f in harmonic_contributions(zeta, fk, e, inc, span, cadence, nmax_factor=nmax_factor):
            hc2 += np.bincount(b, weights=h, minlength=hc2.size)
            sh += np.bincount(b, weights=h / (12 * np.pi**2 * f**3), minlength=sh.size)
        return cls(bg.span, bg.cadence, hc2, sh)

    @property
    def n_bins(self):
        """N, the number of bins above 1/T."""
        return self.hc2.size - 1

    @property
    def bin_centres(self):
        """f_i = (i + 1/2)/T for i = 0..N [Hz]."""
        return (np.arange(self.hc2.size) + 0.5) / self.span

    def without(self, zeta, fk, e, inc, *, nmax_factor=4.0):
        """The background with the contributions of the given binaries removed (clipped at 0)."""
        hc2, sh = self.hc2.copy(), self.sh_vp.copy()
        for _, b, h, f in harmonic_contributions(
            zeta, fk, e, inc, self.span, self.cadence, nmax_factor=nmax_factor
        ):
            hc2 -= np.bincount(b, weights=h, minlength=hc2.size)
            sh -= np.bincount(b, weights=h / (12 * np.pi**2 * f**3), minlength=sh.size)
        return Background(self.span, self.cadence, np.clip(hc2, 0, None), np.clip(sh, 0, None))

    def bin_psd(self, mode="bin_centre"):
        """S_h of each bin [s^2/Hz], shape (N + 1,); ``mode`` is one of :data:`PSD_MODES`."""
        if mode == "bin_centre":
            return self.hc2 / (12 * np.pi**2 * self.bin_centres**3)
        if mode == "variance_preserving":
            return self.sh_vp
        raise ValueError(f"background_psd must be one of {PSD_MODES}, got {mode!r}")

    def psd(self, f, mode="bin_centre"):
        """S_h at frequencies f [Hz] (0 outside bins 0..N), shape of ``f``."""
        b = harmonic_bin(f, self.span)
        inside = (b >= 0) & (b <= self.n_bins)
        return np.where(inside, self.bin_psd(mode)[np.clip(b, 0, self.n_bins)], 0.0)
