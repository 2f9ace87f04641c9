"""The (source, harmonic) pairs of many sources that count in a PTA of span T and cadence dt and
their polarisation integrals I_n over the span in closed form (docs/equations.md §6): the part of the
harmonic SNR that depends on neither the pulsars nor the background, and the cheap SNR bounds of the
resolve step.
"""

from __future__ import annotations

import functools

import numpy as np

from ..validation import check_sources
from .amplitude import hc2_from_power
from .background import harmonic_bin, n_bins
from .geometry import antenna_patterns, unit_vector
from .harmonics import bessel_table, bessel_terms, n_max, power_from_terms
from .waveform import polarisation_coefficients

__all__ = ["harmonic_integrals", "harmonic_selection", "white_classes", "class_response", "HarmonicTerms"]


def harmonic_integrals(P, Q, x0, omega, span, *, subtract_t0=False):
    """Exact integral of s_n(t)^2 over the span (docs/equations.md §6 closed form).

    Parameters
    ----------
    P, Q : array_like, shape (..., n_h)
        Coefficients of sin(x) and cos(x), x = x0 + omega t [s].
    x0 : array_like, shape (n_h,)
        Phase n l0 at t = 0 [rad].
    omega : array_like, shape (n_h,)
        Angular frequency 2 pi n f_k [rad/s].
    span : float
        T [s].
    subtract_t0 : bool
        Integrate (s_n(t) - s_n(0))^2 instead (the paper's offset, docs/equations.md §2b).

    Returns
    -------
    ndarray, shape of ``P``
        I_n [s^3].
    """
    P, Q = np.asarray(P, dtype=float), np.asarray(Q, dtype=float)
    delta = omega * span  # x1 - x0
    mid = 2 * x0 + delta  # x1 + x0
    # [sin 2x] = 2 cos(x1 + x0) sin(x1 - x0) and [cos 2x] = -2 sin(x1 + x0) sin(x1 - x0):
    # well conditioned for delta -> 0.
    sin_d_over_omega = np.sin(delta) / omega
    I = (
        (P**2 + Q**2) * span / 2
        + (Q**2 - P**2) * np.cos(mid) * sin_d_over_omega / 2
        + P * Q * np.sin(mid) * sin_d_over_omega
    )
    if subtract_t0:
        C = -(P * np.sin(x0) + Q * np.cos(x0))
        half = 2 * np.sin(delta / 2) / omega
        # int_0^T s_n dt = (-P [cos x] + Q [sin x]) / omega
        integral_s = P * np.sin(mid / 2) * half + Q * np.cos(mid / 2) * half
        I = I + C**2 * span + 2 * C * integral_s
    return I


def harmonic_selection(bins, n_bins, *, below_band=False, above_nyquist=False):
    """Mask of harmonics that count, from their bin indices floor(n f_k T).

    Default: 1 <= bin <= n_bins. ``below_band`` adds bin 0, ``above_nyquist`` adds bins > n_bins.
    """
    bins = np.asarray(bins)
    mask = (bins >= 1) & (bins <= n_bins)
    if below_band:
        mask |= bins == 0
    if above_nyquist:
        mask |= bins > n_bins
    return mask


def white_classes(white, n_classes=8):
    """Pulsars in classes of their white level: one class per level if there are at most
    ``n_classes`` levels, else ``n_classes`` classes of equal size in rank; list of index arrays."""
    levels, level_of = np.unique(white, return_inverse=True)
    if levels.size <= n_classes:  # e.g. one class for an array of one white level
        return [np.flatnonzero(level_of == k) for k in range(levels.size)]
    return np.array_split(np.argsort(white, kind="stable"), n_classes)


_BESSEL_MEMO = {}


def _all_bessel_terms(e, n, source):
    """A_n, B_n, J_n(ne) of every (source, harmonic) pair n = 1..n_max(e) of a batch, memoised for
    the last batch of eccentricities: the same candidates are evaluated in several arrays."""
    key = (e.tobytes(), n.tobytes())
    if key not in _BESSEL_MEMO:
        _BESSEL_MEMO.clear()
        _BESSEL_MEMO[key] = bessel_terms(n, e[source]) if n.size else (np.zeros(0),) * 3
    return _BESSEL_MEMO[key]


class HarmonicTerms:
    """The (source, harmonic) pairs of many sources that count in a PTA of span T and cadence dt, and
    their polarisation integrals: everything of the SNRs that depends on neither the pulsars nor
    the background.

    Parameters
    ----------
    sources : pandas.DataFrame or mapping
        Columns :data:`eccpta.validation.SOURCE_KEYS`, shape (m,) each.
    span, cadence : float
        T and dt [s]; the background bins above 1/T number N = floor(T / (2 dt)) - 1.
    subtract_t0, harmonics_below_band, harmonics_above_nyquist, nmax_factor
        Conventions; see the module docstring and config/config.yaml ``signal``.

    Attributes
    ----------
    source, n, f, bins, hc2 : ndarray, shape (n_pairs,)
        Source index, harmonic number, frequency n f_k [Hz], background bin floor(n f_k T) and
        characteristic strain squared h_c,n^2 of every pair that counts.
    bessel : ndarray, shape (3, n_pairs)
        A_n, B_n, J_n(n e) of every pair.
    coefficients, basis : ndarray, shape (4, n_pairs) and (3, n_pairs)
        The polarisation coefficients and the integrals I_n, computed on first use (the resolve step
        needs them only for the candidates that pass :meth:`snr2_bound` without them).
    sources : dict of ndarray, shape (m,) each
    below_band : bool
        Whether the sub-band harmonics (bin 0) are among the pairs.
    """

    def __init__(
        self,
        sources,
        span,
        cadence,
        *,
        subtract_t0=False,
        harmonics_below_band=False,
        harmonics_above_nyquist=False,
        nmax_factor=4.0,
    ):
        src = check_sources(sources)
        self.sources, self.size, self.span, self.cadence = src, src["zeta"].size, span, cadence
        counts = np.atleast_1d(n_max(src["e"], nmax_factor)) if self.size else np.zeros(0, int)
        source = np.repeat(np.arange(self.size), counts)
        n = np.arange(source.size) - np.repeat(np.cumsum(counts) - counts, counts) + 1
        bins = harmonic_bin(n * src["fk"][source], span)
        keep = harmonic_selection(
            bins, n_bins(span, cadence), below_band=harmonics_below_band, above_nyquist=harmonics_above_nyquist
        )
        self.source, self.n, self.bins = source[keep], n[keep], bins[keep]
        self.below_band = bool(harmonics_below_band)
        self.f = self.n * src["fk"][self.source]
        if self.size == 1 and self.n.size:
            A, B, J = (v[self.n - 1] for v in bessel_table(src["e"][0], int(self.n.max())))
        else:
            A, B, J = (v[keep] for v in _all_bessel_terms(src["e"], n, source))
        self._subtract_t0 = subtract_t0
        #: A_n, B_n, J_n(n e) of every pair (:func:`eccpta.signal.harmonics.bessel_terms`), shape (3, n_pairs)
        self.bessel = np.stack([A, B, J])
        pick = {k: v[self.source] for k, v in src.items()}
        #: h_c,n^2 of every pair (dimensionless; docs/equations.md §5a)
        self.hc2 = hc2_from_power(
            pick["zeta"], pick["fk"], pick["inc"], self.n, power_from_terms(self.n, pick["e"], A, B, J), span
        )

    @functools.cached_property
    def coefficients(self):
        """p_plus, p_cross, q_plus, q_cross of every pair, shape (4, n_pairs) [s] (computed on first use)."""
        pick = {k: self.sources[k][self.source] for k in ("zeta", "fk", "e", "inc", "gamma")}
        return np.stack(polarisation_coefficients(*pick.values(), self.n, *self.bessel))

    @functools.cached_property
    def basis(self):
        """I_n = F+^2 basis[0] + F+ Fx basis[1] + Fx^2 basis[2] of a pulsar with patterns F+, Fx, shape
        (3, n_pairs) [s^3] (computed on first use)."""
        pp, px, qp, qx = self.coefficients
        i_plus, i_cross, i_both = harmonic_integrals(
            np.stack([pp, px, pp + px]),
            np.stack([qp, qx, qp + qx]),
            self.n * self.sources["l0"][self.source],
            2 * np.pi * self.f,
            self.span,
            subtract_t0=self._subtract_t0,
        )
        return np.stack([i_plus, i_both - i_plus - i_cross, i_cross])

    def integral_bound(self):
        """Upper bound on the larger eigenvalue of every pair's quadratic form :attr:`basis` (the most
        I_n of a pulsar with F+^2 + Fx^2 = 1) from the coefficients alone, without the integrals
        (docs/equations.md §6, bounds); shape (n_pairs,) [s^3].

        |s_n| <= a_n = sqrt(P^2 + Q^2), and the oscillating part of the closed form is at most
        a_n^2 min(T, 1/omega) / 2, so I_n <= a_n^2 tau_n with tau_n = (T + min(T, 1/omega_n)) / 2;
        with the s(0) offset subtracted, sqrt(I_n) grows by at most a_n sqrt(T). By Cauchy-Schwarz
        a_n^2 <= (p+^2 + px^2 + q+^2 + qx^2)(F+^2 + Fx^2).
        """
        tau = (self.span + np.minimum(self.span, 1 / (2 * np.pi * self.f))) / 2
        if self._subtract_t0:
            tau = (np.sqrt(tau) + np.sqrt(self.span)) ** 2
        return tau * np.square(self.coefficients).sum(axis=0)

    def subset(self, keep):
        """The terms of the sources selected by the boolean mask ``keep`` (shape (m,)), renumbered."""
        return self.subset_with_pairs(keep)[0]

    def subset_with_pairs(self, keep):
        """:meth:`subset` and the mask of the pairs kept, shape (n_pairs,)."""
        keep = np.asarray(keep, dtype=bool)
        out = object.__new__(type(self))
        out.sources = {k: v[keep] for k, v in self.sources.items()}
        out.size, out.span, out.cadence, out._subtract_t0 = int(keep.sum()), self.span, self.cadence, self._subtract_t0
        out.below_band = self.below_band
        pairs = keep[self.source]
        out.source = (np.cumsum(keep) - 1)[self.source[pairs]]
        out.n, out.bins, out.f, out.hc2 = self.n[pairs], self.bins[pairs], self.f[pairs], self.hc2[pairs]
        out.bessel = self.bessel[:, pairs]
        for name in ("coefficients", "basis"):  # those computed already
            if name in self.__dict__:
                out.__dict__[name] = self.__dict__[name][:, pairs]
        return out, pairs

    def check_background(self, background):
        """Raise ValueError unless ``background`` belongs to this batch's span and cadence."""
        if not np.isclose(background.span, self.span) or not np.isclose(background.cadence, self.cadence):
            raise ValueError(
                f"background (span {background.span} s, cadence {background.cadence} s) does not belong "
                f"to this PTA (span {self.span} s, cadence {self.cadence} s)"
            )

    def snr2_bound(
        self, pta, sh=None, *, n_classes=8, transmission=None, coherent_bins=False, integrals=True, patterns=False
    ):
        """Upper bound on every source's SNR^2 in ``pta`` that costs O(n_classes) per pair
        instead of one term per noise group; shape (m,).

        Two bounds: I_n <= lambda_max |F|^2 with lambda_max the larger eigenvalue of the
        quadratic form ``basis`` and |F|^2 = F+^2 + Fx^2 = (1 + n.p)^2 / 4; and a pulsar's noise
        >= its white level, taken as the lowest in its class (:func:`white_classes`). ``sh`` (shape
        (n_pairs,)) is a lower bound on S_h at each pair [s^2/Hz]; None: no background.
        ``transmission`` (shape (n_pairs,)) scales each pair's I_n (the fraction a timing model
        leaves). ``coherent_bins``: the harmonics of a source in one bin (closer than 1/T, so not
        orthogonal over the span) add in amplitude, (sum of square roots)^2 per bin by Cauchy-Schwarz,
        instead of in power. ``integrals=False``: lambda_max from :meth:`integral_bound` instead, a
        looser bound that needs no integrals. ``patterns`` (needs the integrals): each class's sum of
        I_n over its pulsars exactly, from the sums of F+^2, F+ Fx and Fx^2 over them, instead of
        lambda_max |F|^2 (tighter, by about 2 for a linearly polarised source; O(m n_psr) more work).
        The bound is raised by 1e-9 (relative) against rounding.
        """
        if sh is None:
            sh = np.zeros(self.n.size)
        if patterns and not integrals:
            raise ValueError("patterns=True needs the integrals (integrals=True)")
        white = pta.white_psd
        classes = white_classes(white, n_classes)
        total = np.zeros(self.size)
        if self.n.size == 0:
            return total
        # each class's power of every pair: sum over its pulsars of I_n, or lambda_max times sum |F|^2
        if patterns:
            powers = self._class_pattern_powers(pta, classes)
        else:
            if integrals:
                b0, b1, b2 = self.basis
                lam = (b0 + b2) / 2 + np.sqrt(((b0 - b2) / 2) ** 2 + b1**2 / 4)
            else:
                lam = self.integral_bound()
            powers = (lam * r[self.source] for r in self._class_response(pta, classes))
        if transmission is not None:
            powers = (power * transmission for power in powers)
        ratios = (2 * power / (white[members].min() + sh) for members, power in zip(classes, powers))
        if not coherent_bins:
            return np.bincount(self.source, weights=sum(ratios), minlength=self.size) * (1 + 1e-9)
        # the pairs sort by source and then harmonic, so each (source, bin) is one run of pairs; per
        # pulsar (sum of square roots)^2 per bin, summed over a class's pulsars by Minkowski
        first = np.flatnonzero(np.r_[True, (np.diff(self.source) != 0) | (np.diff(self.bins) != 0)])
        for ratio in ratios:
            amplitude = np.add.reduceat(np.sqrt(ratio), first)
            total += np.bincount(self.source[first], weights=amplitude**2, minlength=self.size)
        return total * (1 + 1e-9)

    def _class_pattern_powers(self, pta, classes):
        """Sum over the pulsars of each class of I_n (F+^2 basis[0] + F+ Fx basis[1] + Fx^2 basis[2]) of
        every pair, from the class's sums of F+^2, F+ Fx and Fx^2 per source; one array of shape
        (n_pairs,) [s^3] per class."""
        fplus, fcross = antenna_patterns(self.sources["ra"], self.sources["dec"], self.sources["psi"], pta.unit_vectors)
        fplus, fcross = fplus.reshape(self.size, -1), fcross.reshape(self.size, -1)  # (m, n_psr)
        for members in classes:
            fp, fx = fplus[:, members], fcross[:, members]
            sums = np.stack([(fp * fp).sum(axis=1), (fp * fx).sum(axis=1), (fx * fx).sum(axis=1)])  # (3, m)
            yield np.clip(np.einsum("kp,kp->p", self.basis, sums[:, self.source]), 0.0, None)

    def _class_response(self, pta, classes):
        """:func:`class_response` of this batch's sources."""
        return class_response(self.sources["ra"], self.sources["dec"], pta.unit_vectors, classes)


def class_response(ra, dec, unit_vectors, classes):
    """Sum over the pulsars of each class of |F|^2 = F+^2 + Fx^2 = (1 + n.p)^2 / 4 for every source at
    (ra, dec) [rad] (shape (m,) each), from the class's moments sum p and sum p p^T (no sum over
    source-pulsar pairs); ``unit_vectors`` shape (n_psr, 3), ``classes`` index arrays
    (:func:`white_classes`); shape (n_classes, m)."""
    n = unit_vector(ra, dec).reshape(-1, 3)  # (m, 3)
    out = []
    for members in classes:
        p = unit_vectors[members]  # (k, 3)
        out.append(0.25 * (members.size + 2 * n @ p.sum(axis=0) + np.einsum("si,ij,sj->s", n, p.T @ p, n)))
    return np.clip(np.array(out).reshape(len(classes), -1), 0.0, None)
