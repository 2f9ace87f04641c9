"""Signal-to-noise ratio of an eccentric binary in a PTA (docs/equations.md §6).

    SNR^2 = sum_k sum_{n in N} 2 I_n^(k) / S_k(n f_k),   I_n = int_0^T s_n(t)^2 dt,

with the exact finite-T integral of ``s_n = P_n sin(n l) + Q_n cos(n l)`` and per-pulsar noise
``S_k = S_h + S_p,k``. Default harmonic set N: the harmonics whose bin index floor(n f_k T)
lies in 1..N, i.e. 1/T <= n f_k < (N + 1)/T <= 1/(2 dt). Switches add the harmonics below 1/T
(noise from bin 0) and above the last bin (pulsar noise only).
"""

from __future__ import annotations

import numpy as np

from ..validation import check_source, check_sources
from .amplitude import hc2_from_power
from .background import PSD_MODES, harmonic_bin, n_bins
from .geometry import antenna_patterns, unit_vector
from .harmonics import bessel_table, bessel_terms, n_max, power_from_terms
from .timing import check_timing_model
from .timing_snr import TimingBatch
from .waveform import polarisation_coefficients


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
    I = (P**2 + Q**2) * span / 2 + (Q**2 - P**2) * np.cos(mid) * sin_d_over_omega / 2 + P * Q * np.sin(mid) * sin_d_over_omega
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
    basis : ndarray, shape (3, n_pairs)
        I_n = F+^2 basis[0] + F+ Fx basis[1] + Fx^2 basis[2] of a pulsar with patterns F+, Fx [s^3].
    sources : dict of ndarray, shape (m,) each
    """

    def __init__(self, sources, span, cadence, *, subtract_t0=False, harmonics_below_band=False,
                 harmonics_above_nyquist=False, nmax_factor=4.0):
        src = check_sources(sources)
        self.sources, self.size, self.span, self.cadence = src, src["zeta"].size, span, cadence
        counts = np.atleast_1d(n_max(src["e"], nmax_factor)) if self.size else np.zeros(0, int)
        source = np.repeat(np.arange(self.size), counts)
        n = np.arange(source.size) - np.repeat(np.cumsum(counts) - counts, counts) + 1
        bins = harmonic_bin(n * src["fk"][source], span)
        keep = harmonic_selection(bins, n_bins(span, cadence), below_band=harmonics_below_band,
                                  above_nyquist=harmonics_above_nyquist)
        self.source, self.n, self.bins = source[keep], n[keep], bins[keep]
        self.f = self.n * src["fk"][self.source]
        if self.size == 1 and self.n.size:
            A, B, J = (v[self.n - 1] for v in bessel_table(src["e"][0], int(self.n.max())))
        else:
            A, B, J = (v[keep] for v in _all_bessel_terms(src["e"], n, source))
        pick = {k: v[self.source] for k, v in src.items()}
        #: h_c,n^2 of every pair (dimensionless; docs/equations.md §5a)
        self.hc2 = hc2_from_power(pick["zeta"], pick["fk"], pick["inc"], self.n,
                                  power_from_terms(self.n, pick["e"], A, B, J), span)
        pp, px, qp, qx = polarisation_coefficients(pick["zeta"], pick["fk"], pick["e"], pick["inc"],
                                                   pick["gamma"], self.n, A, B, J)
        i_plus, i_cross, i_both = harmonic_integrals(
            np.stack([pp, px, pp + px]), np.stack([qp, qx, qp + qx]), self.n * pick["l0"],
            2 * np.pi * self.f, span, subtract_t0=subtract_t0,
        )
        self.basis = np.stack([i_plus, i_both - i_plus - i_cross, i_cross])

    def subset(self, keep):
        """The terms of the sources selected by the boolean mask ``keep`` (shape (m,)), renumbered."""
        return self._subset(keep)[0]

    def _subset(self, keep):
        """:meth:`subset` and the mask of the pairs kept, shape (n_pairs,)."""
        keep = np.asarray(keep, dtype=bool)
        out = object.__new__(type(self))
        out.sources = {k: v[keep] for k, v in self.sources.items()}
        out.size, out.span, out.cadence = int(keep.sum()), self.span, self.cadence
        pairs = keep[self.source]
        out.source = (np.cumsum(keep) - 1)[self.source[pairs]]
        out.n, out.bins, out.f, out.hc2 = self.n[pairs], self.bins[pairs], self.f[pairs], self.hc2[pairs]
        out.basis = self.basis[:, pairs]
        return out, pairs

    def check_background(self, background):
        """Raise ValueError unless ``background`` belongs to this batch's span and cadence."""
        if not np.isclose(background.span, self.span) or not np.isclose(background.cadence, self.cadence):
            raise ValueError(
                f"background (span {background.span} s, cadence {background.cadence} s) does not belong "
                f"to this PTA (span {self.span} s, cadence {self.cadence} s)"
            )

    def snr2_bound(self, pta, sh=None, *, n_classes=8):
        """Upper bound on every source's SNR^2 in ``pta`` that costs O(n_classes) per pair
        instead of one term per noise group; shape (m,).

        Two bounds: I_n <= lambda_max |F|^2 with lambda_max the larger eigenvalue of the
        quadratic form ``basis`` and |F|^2 = F+^2 + Fx^2 = (1 + n.p)^2 / 4; and a pulsar's noise
        >= its white level, taken as the lowest in its class (``n_classes`` classes of equal
        size in white level, or one per level if there are at most ``n_classes``). ``sh`` (shape
        (n_pairs,)) is a lower bound on S_h at each pair [s^2/Hz]; None: no background. The bound
        is raised by 1e-9 (relative) against rounding.
        """
        if sh is None:
            sh = np.zeros(self.n.size)
        b0, b1, b2 = self.basis
        lam = (b0 + b2) / 2 + np.sqrt(((b0 - b2) / 2) ** 2 + b1**2 / 4)
        cos = unit_vector(self.sources["ra"], self.sources["dec"]) @ pta.unit_vectors.T  # (m, n_psr)
        response = 0.25 * (1 + cos) ** 2
        white = pta.white_psd
        levels, level_of = np.unique(white, return_inverse=True)
        if levels.size <= n_classes:  # e.g. one class for an array of one white level
            classes = [np.flatnonzero(level_of == k) for k in range(levels.size)]
        else:
            classes = np.array_split(np.argsort(white, kind="stable"), n_classes)
        weights = np.zeros(self.n.size)
        for members in classes:
            weights += response[:, members].sum(axis=1)[self.source] / (white[members].min() + sh)
        return np.bincount(self.source, weights=2 * lam * weights, minlength=self.size) * (1 + 1e-9)


class SourceBatch(HarmonicTerms):
    """Everything of the SNRs of many sources in one PTA that does not depend on the background.

    The (source, harmonic) pairs that count are flattened into arrays of length n_pairs
    (:class:`HarmonicTerms`). Pulsars with identical noise are grouped, so the sum over pulsars
    costs one term per noise group (one group for an array of white-noise pulsars of one level).

    Parameters
    ----------
    sources : pandas.DataFrame or mapping
        Columns :data:`eccpta.validation.SOURCE_KEYS`, shape (m,) each.
    pta : eccpta.arrays.pta.PTA
    subtract_t0, harmonics_below_band, harmonics_above_nyquist, nmax_factor
        Conventions; see the module docstring and config/config.yaml ``signal``.
    """

    def __init__(self, sources, pta, **conventions):
        super().__init__(sources, pta.span, pta.cadence, **conventions)
        self._add_pulsars(pta)

    @classmethod
    def from_terms(cls, terms, pta):
        """The batch of precomputed :class:`HarmonicTerms` (made for ``pta``'s span and cadence) in ``pta``."""
        if not (np.isclose(terms.span, pta.span) and np.isclose(terms.cadence, pta.cadence)):
            raise ValueError(f"terms made for span {terms.span} s and cadence {terms.cadence} s, not this PTA's "
                             f"{pta.span} s and {pta.cadence} s")
        out = object.__new__(cls)
        out.__dict__.update(terms.__dict__)
        out._add_pulsars(pta)
        return out

    def _add_pulsars(self, pta):
        """Antenna-pattern sums and pulsar noise of each noise group at each pair."""
        src = self.sources
        fplus, fcross = antenna_patterns(src["ra"], src["dec"], src["psi"], pta.unit_vectors)
        fplus, fcross = np.atleast_2d(fplus), np.atleast_2d(fcross)  # (m, n_psr)
        rep, group = pta.noise_groups()
        n_groups = rep.size
        products = np.stack([fplus**2, fplus * fcross, fcross**2])  # (3, m, n_psr)
        sums = np.zeros((3, self.size, n_groups))
        members = np.bincount(group, minlength=n_groups)
        alone = members[group] == 1  # pulsars with a noise of their own: no sum needed
        sums[:, :, group[alone]] = products[:, :, alone]
        for g in np.flatnonzero(members > 1):
            sums[:, :, g] = products[:, :, group == g].sum(axis=2)
        #: pattern sums of each noise group at each pair, shape (3, n_groups, n_pairs)
        self.pattern_sums = np.moveaxis(sums[:, self.source, :], 2, 1)
        #: pulsar noise of each group at each pair, shape (n_groups, n_pairs) [s^2/Hz]
        self.group_noise = pta.subset(rep).noise_psd(self.f) if self.n.size else np.zeros((n_groups, 0))

    def subset(self, keep):
        """The batch of the sources selected by the boolean mask ``keep`` (shape (m,)), renumbered."""
        out, pairs = self._subset(keep)
        out.pattern_sums, out.group_noise = self.pattern_sums[:, :, pairs], self.group_noise[:, pairs]
        return out

    def snr2_pairs(self, sh=None):
        """SNR^2 of every pair, summed over pulsars, shape (n_pairs,).

        Parameters
        ----------
        sh : array_like, shape (n_pairs,), optional
            Background PSD S_h at each pair [s^2/Hz]; None: no background.
        """
        noise = self.group_noise if sh is None else self.group_noise + np.asarray(sh, dtype=float)[None, :]
        weights = np.einsum("bgp,gp->bp", self.pattern_sums, 1.0 / noise)  # (3, n_pairs)
        return 2 * np.einsum("bp,bp->p", self.basis, weights)

    def snr2(self, sh=None):
        """Total SNR^2 of every source, shape (m,)."""
        return np.bincount(self.source, weights=self.snr2_pairs(sh), minlength=self.size)


def exact_background_psd(background, pta, mode="bin_centre"):
    """S_h of bins 1..N of ``background`` for the exact inner products (docs/equations.md §10),
    shape (N,) [s^2/Hz]; it must belong to ``pta``'s span and cadence."""
    if not np.isclose(background.span, pta.span) or not np.isclose(background.cadence, pta.cadence):
        raise ValueError(f"background (span {background.span} s, cadence {background.cadence} s) does not belong "
                         f"to this PTA (span {pta.span} s, cadence {pta.cadence} s)")
    return background.bin_psd(mode)[1 : pta.n_bins + 1]


def snr2_per_harmonic(source, pta, background=None, *, background_psd="bin_centre", timing_model=None, **conventions):
    """Per-harmonic SNR^2 summed over the pulsars of ``pta``.

    Parameters
    ----------
    source : mapping
        Source parameters (see :mod:`eccpta.signal`).
    pta : eccpta.arrays.pta.PTA
    background : eccpta.signal.background.Background, optional
        GW background added to each pulsar's noise (None: no background). It must belong to
        the same span and cadence as ``pta``; remove the source's own contribution first
        (:meth:`~eccpta.signal.background.Background.without`).
    background_psd : {"bin_centre", "variance_preserving"}
        How a bin's S_h is formed (:meth:`~eccpta.signal.background.Background.bin_psd`).
    timing_model : None
        Only the harmonic sum has a per-harmonic split: with a timing model (:func:`snr`) the
        harmonics are not orthogonal over the span, so this raises ValueError.
    **conventions
        ``subtract_t0``, ``harmonics_below_band``, ``harmonics_above_nyquist``, ``nmax_factor``
        (see :class:`SourceBatch`).

    Returns
    -------
    n : ndarray of int, shape (n_sel,)
        The harmonics that count.
    snr2 : ndarray, shape (n_sel,)
        Their SNR^2.
    """
    if timing_model is not None:
        raise ValueError(f"timing_model={timing_model!r}: with a timing model the harmonics are not orthogonal over "
                         "the span and the SNR^2 has no per-harmonic split; use snr()")
    if background_psd not in PSD_MODES:
        raise ValueError(f"background_psd must be one of {PSD_MODES}, got {background_psd!r}")
    batch = SourceBatch({k: [v] for k, v in check_source(source).items()}, pta, **conventions)
    if background is None:
        return batch.n, batch.snr2_pairs()
    batch.check_background(background)
    return batch.n, batch.snr2_pairs(background.psd(batch.f, background_psd))


def snr(source, pta, background=None, *, background_psd="bin_centre", timing_model=None, **conventions):
    """Total SNR of ``source`` in ``pta``.

    Parameters
    ----------
    source, pta, background, background_psd, **conventions
        As for :func:`snr2_per_harmonic`; ``background=None`` means no GW background in the noise.
    timing_model : str, optional
        None (default): the harmonic closed form, the quadrature sum over pulsars and harmonics
        (docs/equations.md §6). A key of :data:`eccpta.signal.timing.TIMING_MODELS` (``"quadratic"``,
        ``"astrometric"``, ...): the exact finite-span SNR on the TOAs with that timing model
        marginalised in every pulsar (docs/equations.md §10); every harmonic below the last bin
        counts (``harmonics_below_band`` does not apply) and s(t0) drops out.
    """
    if timing_model is None:
        _, snr2 = snr2_per_harmonic(source, pta, background, background_psd=background_psd, **conventions)
        return float(np.sqrt(snr2.sum()))
    check_timing_model(timing_model)
    if background_psd not in PSD_MODES:
        raise ValueError(f"background_psd must be one of {PSD_MODES}, got {background_psd!r}")
    conventions.pop("harmonics_below_band", None)
    batch = TimingBatch({k: [v] for k, v in check_source(source).items()}, pta, timing_model=timing_model,
                        **conventions)
    sh = None if background is None else exact_background_psd(background, pta, background_psd)
    return float(np.sqrt(max(batch.snr2(sh)[0], 0.0)))
