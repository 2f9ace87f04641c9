"""Exact finite-span SNRs of many sources in one PTA with a timing model (docs/equations.md §10).

A source's residual polarisations are s_a(t_j) = sum_n p_a,n sin(x_n,j) + q_a,n cos(x_n,j), a = +, x,
x_n,j = n l0 + omega_n j with omega_n = 2 pi n f_k dt, over every harmonic n <= n_max(e) whose bin
floor(n f_k T) is at most N (sub-band harmonics included; above the last bin only with
``harmonics_above_nyquist``): the harmonic set of :class:`eccpta.signal.snr.HarmonicTerms` with the
sub-band harmonics. Their discrete Fourier transforms are sums of Dirichlet kernels in closed form,

    X_k = (q - i p) e^(i phi) D(omega - 2 pi k / n_t) / 2 + (q + i p) e^(-i phi) D(-omega - 2 pi k / n_t) / 2,
    D(theta) = sum_j e^(i theta j) = e^(i theta (n_t - 1) / 2) sin(n_t theta / 2) / sin(theta / 2),

so no series is evaluated on the TOAs. Every pulsar's SNR^2 is the projected quadratic form of
:class:`eccpta.signal.timing.TimingGrid` of F+ s+ + Fx sx, summed over the pulsars of each noise group.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import sparse

from ..validation import check_sources, require_eccentricity
from .background import n_bins
from .geometry import antenna_patterns
from .harmonic_terms import HarmonicTerms, white_classes
from .harmonics import unchecked_n_peak
from .timing import timing_grid

__all__ = ["signal_harmonics", "unchecked_signal_harmonics", "dirichlet_transform", "TimingBatch"]

#: numbers per block of noise groups in :meth:`TimingBatch.snr2_excluding` (its memory, 8 bytes each)
CHANGE_BLOCK = 1 << 21


def signal_harmonics(fk, e, span, cadence, *, nmax_factor=4.0, harmonics_above_nyquist=False):
    """The number n_top of harmonics in the exact signal of a source: they are always n = 1..n_top
    (every harmonic below the last bin counts): n_max(e), or the largest n <= n_max(e) with
    floor(n f_k T) <= N (f_k [Hz], T = ``span`` [s], N = the last bin of ``cadence`` [s])."""
    require_eccentricity(e)
    return unchecked_signal_harmonics(fk, e, span, n_bins(span, cadence), nmax_factor, harmonics_above_nyquist)


def unchecked_signal_harmonics(fk, e, span, last_bin, nmax_factor=4.0, harmonics_above_nyquist=False):
    """:func:`signal_harmonics` of floats without the check of ``e``, with the last bin N given (for the
    inner loop of a sampler): a search from N / (f_k T), as floor(n f_k T) rises with n."""
    nm = math.ceil(nmax_factor * unchecked_n_peak(e) - 1e-9)
    if harmonics_above_nyquist:
        return nm

    def inside(n):
        return math.floor(n * fk * span) <= last_bin

    n = min(nm, int(last_bin / (fk * span)) + 1)
    while n > 0 and not inside(n):
        n -= 1
    while n < nm and inside(n + 1):
        n += 1
    return n


def _dirichlet(theta, n_t):
    """D(theta) = sum_{j < n_t} e^(i theta j), shape of ``theta``; at theta = 2 pi k the ratio's
    limit n_t (-1)^(k (n_t - 1))."""
    half = np.sin(0.5 * theta)
    small = np.abs(half) < 1e-12
    turns = np.round(theta / (2 * np.pi))
    limit = n_t * np.where((turns * (n_t - 1)) % 2 == 1, -1.0, 1.0)
    ratio = np.where(small, limit, np.sin(0.5 * n_t * theta) / np.where(small, 1.0, half))
    return np.exp(0.5j * (n_t - 1) * theta) * ratio


def _block_rows(data, indices, counts, n_blocks):
    """CSR matrix of ``n_blocks`` blocks of rows, row b * len(counts) + s holding ``counts[s]`` entries:
    ``data`` and column ``indices`` (shape (n_blocks * counts.sum(),)) already in row order."""
    indptr = np.zeros(n_blocks * counts.size + 1, dtype=np.int64)
    np.cumsum(np.tile(counts, n_blocks), out=indptr[1:])
    return sparse.csr_matrix((data, indices, indptr), shape=(n_blocks * counts.size, int(counts.sum())))


def dirichlet_transform(coefficients, phase, omega, source, n_sources, n_t):
    """rfft over n_t regular samples of the sums over pairs of p sin(phase + omega j) + q cos(phase + omega j).

    With sin(n_t theta / 2) = (-1)^k sin(n_t omega / 2) at theta = omega - 2 pi k / n_t, every kernel is
    a pair factor times a mode factor over sin(omega / 2 -+ pi k / n_t), so the work is one product
    per (pair, mode) and no trigonometric function of both.

    Parameters
    ----------
    coefficients : ndarray, shape (4, n_pairs)
        p and q of two series: rows (p_0, p_1, q_0, q_1) [s].
    phase, omega : ndarray, shape (n_pairs,)
        Phase at j = 0 [rad] and phase per sample [rad].
    source : ndarray of int, shape (n_pairs,)
        The sum each pair belongs to (0..n_sources-1).
    n_sources, n_t : int

    Returns
    -------
    ndarray, shape (n_sources, n_f, 2), n_f = n_t // 2 + 1
    """
    k = np.arange(n_t // 2 + 1)
    half_step = np.pi * k / n_t
    mode = np.exp(-1j * half_step * (n_t - 1)) * np.where(k % 2, -1.0, 1.0)
    sw, cw = np.sin(0.5 * omega), np.cos(0.5 * omega)
    amp = np.sin(0.5 * n_t * omega)
    turn = np.exp(0.5j * (n_t - 1) * omega)
    cos_step, sin_step = np.cos(half_step), np.sin(half_step)
    along, across = np.outer(sw, cos_step), np.outer(cw, sin_step)
    buffer = np.empty_like(along)
    # rows a * n_sources + s (a: Re, Im of series 0 and 1) sum the pairs of sum s, in pair order
    order = np.argsort(source, kind="stable")
    pick = _block_rows(np.ones(4 * source.size), np.tile(order, 4), np.bincount(source, minlength=n_sources), 4)
    out = np.zeros((4 * n_sources, k.size))  # rows: Re and Im of series 0, then Re and Im of series 1
    cycles = n_t * omega / (2 * np.pi)
    limits = []
    for sign, rot in ((-1.0, turn * np.exp(1j * phase)), (1.0, np.conj(turn) * np.exp(-1j * phase))):
        inverse = np.subtract(along, across, out=buffer) if sign < 0 else np.add(along, across, out=buffer)
        # the sine vanishes only at the mode k = -+ n_t omega / (2 pi) (mod n_t): test that one mode per pair
        near = np.mod(np.rint(-sign * cycles), n_t).astype(np.int64)
        on = np.flatnonzero(near < k.size)
        on = on[np.abs(sw[on] * cos_step[near[on]] + sign * cw[on] * sin_step[near[on]]) < 1e-10]
        with np.errstate(divide="ignore"):
            np.divide(1.0, inverse, out=inverse)  # 1 / sin(omega / 2 -+ pi k / n_t), shape (n_pairs, n_f)
        inverse[on, near[on]] = 0.0
        c = [
            0.5 * (coefficients[a + 2] + sign * 1j * coefficients[a]) * rot for a in (0, 1)
        ]  # (q -+ i p) e^(+-i phase)
        pick.data[:] = np.concatenate([part[order] for ca in c for part in ((ca * amp).real, (ca * amp).imag)])
        out += pick @ inverse
        # a harmonic on a Fourier mode: the kernel's limit (the mode factor is applied below, so divide it out)
        for p_, k_ in zip(on, near[on]):
            d = _dirichlet(-sign * omega[p_] - 2 * np.pi * k_ / n_t, n_t) / (
                mode[k_] * rot[p_] / np.exp(-sign * 1j * phase[p_])
            )
            limits += [(source[p_], k_, a, c[a][p_] * d) for a in (0, 1)]
    result = np.stack(
        [
            out[0:n_sources] + 1j * out[n_sources : 2 * n_sources],
            out[2 * n_sources : 3 * n_sources] + 1j * out[3 * n_sources :],
        ],
        axis=2,
    )
    for src_, k_, a, value in limits:
        result[src_, k_, a] += value
    return result * mode[None, :, None]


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
        Also include the harmonics above the last bin (they alias on the regular TOAs).
    subtract_t0 : bool
        Subtract s(t0) from the residuals (matters only for ``no_fit``: every other model fits an offset).

    Attributes
    ----------
    n_top : ndarray of int, shape (m,)
        Harmonics 1..n_top of each source in its signal.
    stacked : ndarray, shape (2, 2, n_f, m)
        Real and imaginary parts of the rfft of s+ and sx on the TOAs (:meth:`TimingGrid.stack`).
    pair_products : ndarray, shape (3, n_f, m)
        Their :meth:`TimingGrid.pair_products`.
    pattern_sums : ndarray, shape (3, m, n_groups)
        Sums of F+^2, F+ Fx and Fx^2 over the pulsars of each noise group.
    """

    def __init__(
        self, sources, pta, *, timing_model, nmax_factor=4.0, harmonics_above_nyquist=False, subtract_t0=False
    ):
        terms = HarmonicTerms(
            check_sources(sources),
            pta.span,
            pta.cadence,
            harmonics_below_band=True,
            harmonics_above_nyquist=harmonics_above_nyquist,
            nmax_factor=nmax_factor,
        )
        self._build(terms, pta, timing_model, subtract_t0)

    @classmethod
    def from_terms(cls, terms, pta, *, timing_model, subtract_t0=False):
        """The batch of precomputed :class:`eccpta.signal.snr.HarmonicTerms` made with the sub-band
        harmonics (``harmonics_below_band=True``) for ``pta``'s span and cadence."""
        if not (np.isclose(terms.span, pta.span) and np.isclose(terms.cadence, pta.cadence)):
            raise ValueError(
                f"terms made for span {terms.span} s and cadence {terms.cadence} s, not this PTA's "
                f"{pta.span} s and {pta.cadence} s"
            )
        out = object.__new__(cls)
        out._build(terms, pta, timing_model, subtract_t0)
        return out

    def _build(self, terms, pta, timing_model, subtract_t0, chunk=500):
        src = terms.sources
        self.size = terms.size
        self.grid = grid = timing_grid(pta.span, pta.cadence, timing_model)
        n_t = grid.t.size
        self.n_top = np.bincount(terms.source, minlength=self.size).astype(np.int64)
        x = np.zeros((self.size, grid.weights.size, 2), dtype=complex)
        phase = terms.n * src["l0"][terms.source]
        omega = 2 * np.pi * terms.f * pta.cadence
        for lo in range(0, terms.n.size, chunk):  # the pairs are sorted by source: each chunk a run of sources
            part = slice(lo, lo + chunk)
            first, last = terms.source[part][0], terms.source[part][-1] + 1
            x[first:last] += dirichlet_transform(
                terms.coefficients[:, part], phase[part], omega[part], terms.source[part] - first, last - first, n_t
            )
        if subtract_t0:  # s(t0) = sum_n (p sin phi + q cos phi), a constant: mode 0 only
            s0 = np.stack(
                [
                    np.bincount(
                        terms.source,
                        weights=terms.coefficients[a] * np.sin(phase) + terms.coefficients[a + 2] * np.cos(phase),
                        minlength=self.size,
                    )
                    for a in (0, 1)
                ],
                axis=1,
            )
            x[:, 0, :] -= n_t * s0
        self.stacked = grid.stack(x)
        self.pair_products = grid.pair_products(self.stacked)
        fplus, fcross = antenna_patterns(src["ra"], src["dec"], src["psi"], pta.unit_vectors)
        fplus, fcross = np.atleast_2d(fplus), np.atleast_2d(fcross)  # (m, n_psr)
        #: F+^2, F+ Fx, Fx^2 of every source and pulsar, shape (3, m, n_psr)
        self.products = np.stack([fplus**2, fplus * fcross, fcross**2]) if self.size else np.zeros((3, 0, pta.n_psr))
        self.unit_vectors = pta.unit_vectors
        self._set_noise(pta)

    def _set_noise(self, pta):
        """The noise groups of ``pta`` and the pattern sums over them."""
        rep, group = pta.noise_groups()
        self.white = pta.white_psd[rep]
        modes = np.arange(1, self.grid.n_bins + 1) / (self.grid.t.size * pta.cadence)
        self.red = pta.subset(rep).red_psd(modes)
        self.pattern_sums = self._sums(group, rep.size)
        self.pulsar_white = pta.white_psd

    def for_array(self, pta):
        """The same sources in ``pta``, an array of the same span, cadence and pulsar positions with
        other noise (e.g. the SKA without its red noise): only the noise groups are new."""
        if not (
            np.isclose(pta.span, self.grid.span)
            and np.isclose(pta.cadence, self.grid.cadence)
            and np.array_equal(pta.unit_vectors, self.unit_vectors)
        ):
            raise ValueError("for_array needs a PTA of the same span, cadence and pulsar positions")
        out = object.__new__(type(self))
        out.__dict__.update(self.__dict__)
        out._set_noise(pta)
        return out

    def _sums(self, member_of, n_sets):
        """Pattern products summed over the pulsars of each of ``n_sets`` sets, shape (3, m, n_sets)."""
        onehot = sparse.csr_matrix(
            (np.ones(member_of.size), member_of, np.arange(member_of.size + 1)), shape=(member_of.size, n_sets)
        )
        return np.stack([np.asarray(p @ onehot) for p in self.products]) if self.size else np.zeros((3, 0, n_sets))

    def subset(self, keep):
        """The batch of the sources selected by the boolean mask ``keep`` (shape (m,))."""
        keep = np.asarray(keep, dtype=bool)
        out = object.__new__(type(self))
        out.__dict__.update(self.__dict__)
        out.size, out.n_top, out.stacked = int(keep.sum()), self.n_top[keep], self.stacked[..., keep]
        out.pair_products = self.pair_products[..., keep]
        out.pattern_sums, out.products = self.pattern_sums[:, keep], self.products[:, keep]
        return out

    def snr2_bound(self, sh=None, n_classes=8):
        """Upper bound on :meth:`snr2` at the cost of ``n_classes`` noise groups: every pulsar's noise
        lowered to the lowest white level of its class (:func:`eccpta.signal.harmonic_terms.white_classes`), no red
        noise; shape (m,)."""
        if self.size == 0:
            return np.zeros(0)
        classes = white_classes(self.pulsar_white, n_classes)
        member_of = np.zeros(self.pulsar_white.size, dtype=np.int64)
        for k, members in enumerate(classes):
            member_of[members] = k
        white = np.array([self.pulsar_white[members].min() for members in classes])
        inverse = self.grid.inverse_noise(white, None, sh)
        gram = self.grid.finish_gram(self.grid.projected_parts(self.stacked, inverse, self.pair_products))
        return self._combine(gram, self._sums(member_of, len(classes)))

    def _combine(self, gram, pattern_sums=None):
        """SNR^2 from the projected Gram matrices of s+, sx (shape (m, n_groups, 2, 2)) and the
        pattern sums of the groups (default :attr:`pattern_sums`)."""
        ps = self.pattern_sums if pattern_sums is None else pattern_sums
        return (ps[0] * gram[..., 0, 0] + 2 * ps[1] * gram[..., 0, 1] + ps[2] * gram[..., 1, 1]).sum(axis=1)

    def snr2(self, sh=None):
        """SNR^2 of every source, shape (m,).

        Parameters
        ----------
        sh : array_like, shape (N,) or (m, N), optional
            Background PSD of bins 1..N [s^2/Hz], common or per source; None: no background.
        """
        if self.size == 0:
            return np.zeros(0)
        inverse = self.grid.inverse_noise(self.white, self.red, sh)
        return self._combine(
            self.grid.finish_gram(self.grid.projected_parts(self.stacked, inverse, self.pair_products))
        )

    def snr2_excluding(self, sh, source, bins, sh_own):
        """SNR^2 of every source against the common background ``sh`` (shape (N,)) changed to
        ``sh_own`` in a few bins of its own, shape (m,).

        Parameters
        ----------
        sh : ndarray, shape (N,)
            Background PSD of bins 1..N [s^2/Hz].
        source, bins : ndarray of int, shape (n_changes,)
            Source and bin (1..N) of every change.
        sh_own : ndarray, shape (n_changes,)
            The source's background PSD in that bin [s^2/Hz].

        Notes
        -----
        Equal to :meth:`snr2` with one background row per source, at the cost of the changed bins:
        each projected product is the common one plus the change of the inverse noise in the
        source's bins times the products' terms there.
        """
        if self.size == 0:
            return np.zeros(0)
        grid, m = self.grid, self.grid.n_model
        base = grid.inverse_noise(self.white, self.red, sh)  # (n_groups, n_f)
        gram = grid.projected_parts(self.stacked, base, self.pair_products)
        gram["a"] = np.broadcast_to(gram["a"], (self.size,) + gram["a"].shape).copy()
        if source.size:
            by_source = np.argsort(source, kind="stable")
            source, bins, sh_own = source[by_source], bins[by_source], np.asarray(sh_own)[by_source]
            band = self.white[:, None] + self.red[:, bins - 1]  # (n_groups, n_changes)
            delta = grid.weights[bins] * 2 * grid.cadence * (1 / (band + sh_own) - 1 / (band + sh[bins - 1]))
            xs = (self.stacked[:, 0, bins, source] + 1j * self.stacked[:, 1, bins, source]).T  # (n_changes, 2)
            xx = np.real(xs.conj()[:, :, None] * xs[:, None, :]).reshape(-1, 4)
            xm = np.real(grid.xm[bins].conj()[:, :, None] * xs[:, None, :]).reshape(-1, 2 * m)
            terms = np.concatenate([xx, xm, grid.mm[bins]], axis=1)  # (n_changes, 4 + 2m + m^2)
            # sorted by source, the changes are the CSR entries in order: row g * m_src + s sums the changes
            # of source s weighted by group g's delta; groups in blocks of at most ~CHANGE_BLOCK output numbers
            counts = np.bincount(source, minlength=self.size)
            n_groups = base.shape[0]
            step = max(1, CHANGE_BLOCK // max(1, self.size * terms.shape[1]))
            for lo in range(0, n_groups, step):
                hi = min(lo + step, n_groups)
                pick = _block_rows(delta[lo:hi].ravel(), np.tile(np.arange(source.size), hi - lo), counts, hi - lo)
                change = np.moveaxis((pick @ terms).reshape(hi - lo, self.size, -1), 0, 1)  # (m_src, groups, width)
                gram["raw"][:, lo:hi] += change[..., :4].reshape(self.size, hi - lo, 2, 2)
                if m:
                    gram["b"][:, lo:hi] += change[..., 4 : 4 + 2 * m].reshape(self.size, hi - lo, m, 2)
                    gram["a"][:, lo:hi] += change[..., 4 + 2 * m :].reshape(self.size, hi - lo, m, m)
        return self._combine(grid.finish_gram(gram))
