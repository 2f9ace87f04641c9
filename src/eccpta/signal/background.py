"""The binned GW background of a binary population, used as noise (docs/equations.md §5c).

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

from ..validation import require_eccentricity, require_finite, require_positive
from .amplitude import hc2_harmonic, orientation_factor
from .harmonics import n_max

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


def residual_psd(hc2, f):
    """S(f) = h_c^2(f) / (12 pi^2 f^3): the one-sided PSD of the timing residual [s^2/Hz] of a GW
    background (or harmonic) of characteristic strain squared ``hc2`` at frequency ``f`` [Hz]."""
    return hc2 / (12 * np.pi**2 * f**3)


def _bin_values(name, value, size, where):
    """``value`` as a float array of shape (size,), finite and >= 0, else TypeError/ValueError naming ``name``
    and ``where`` (the expected bin count). Float arrays are kept as they are (no copy)."""
    if isinstance(value, np.ndarray) and value.dtype.kind == "f":
        arr = value
    else:
        try:
            arr = np.asarray(value, dtype=float)
        except (TypeError, ValueError) as err:
            raise TypeError(f"{name} must be an array of floats with {where}, got {type(value).__name__}") from err
    if arr.shape != (size,):
        raise ValueError(f"{name} has shape {arr.shape}; expected ({size},): {where}")
    bad = np.flatnonzero(~np.isfinite(arr))
    if bad.size:
        raise ValueError(f"{name} must be finite ({where}); bin {bad[0]} is {float(arr[bad[0]])!r}")
    bad = np.flatnonzero(arr < 0)
    if bad.size:
        raise ValueError(f"{name} must be >= 0 ({where}); bin {bad[0]} is {float(arr[bad[0]])!r}")
    return arr


@dataclass(frozen=True)
class Background:
    """A binned background: h_c^2 and the variance-preserving S_h of bins i = 0..N.

    Attributes
    ----------
    span, cadence : float
        T and dt [s] of the array the bins belong to (T >= 4 dt, so that N >= 1).
    hc2 : array_like, shape (N + 1,)
        Characteristic strain squared per bin (dimensionless, finite, >= 0); a list is converted.
    sh_vp : array_like, shape (N + 1,), optional
        Variance-preserving PSD per bin [s^2/Hz] (finite, >= 0). Absent, it is derived from ``hc2`` as
        the bin-centre PSD h_c^2(f_i) / (12 pi^2 f_i^3), f_i = (i + 1/2)/T: without the harmonics'
        frequencies the power's position inside a bin is unknown, so both ``background_psd`` modes agree.

    Raises
    ------
    ValueError
        If a span or cadence is not positive, T < 4 dt, or ``hc2``/``sh_vp`` is not of shape (N + 1,),
        finite and non-negative; the message names the argument and N + 1.
    TypeError
        If ``hc2`` or ``sh_vp`` cannot be read as an array of floats.
    """

    span: float
    cadence: float
    hc2: np.ndarray
    sh_vp: np.ndarray | None = None

    def __post_init__(self):
        span, cadence = float(self.span), float(self.cadence)
        require_positive(span=span, cadence=cadence)
        size = n_bins(span, cadence) + 1
        if size < 2:
            raise ValueError(
                f"span ({span} s) must be at least four cadences ({4 * cadence} s): a background needs N >= 1 bins"
            )
        where = f"N + 1 = {size} bins for span {span} s and cadence {cadence} s"
        hc2 = _bin_values("hc2", self.hc2, size, where)
        sh = residual_psd(hc2, (np.arange(size) + 0.5) / span) if self.sh_vp is None else None
        sh = _bin_values("sh_vp", self.sh_vp, size, where) if sh is None else sh
        for name, value in (("span", span), ("cadence", cadence), ("hc2", hc2), ("sh_vp", sh)):
            object.__setattr__(self, name, value)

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
            sh += np.bincount(b, weights=residual_psd(h, f), minlength=sh.size)
        return cls(bg.span, bg.cadence, hc2, sh)

    @classmethod
    def from_spectrum(cls, hc, span, cadence):
        """The background of a continuous spectrum h_c(f) (:mod:`eccpta.signal.spectrum`).

        Parameters
        ----------
        hc : callable or (f, h_c) pair of array_like
            h_c(f) (dimensionless) of f [Hz], or samples of it interpolated log-log and 0 outside the
            sampled range (:func:`~eccpta.signal.spectrum.spectrum_function`).
        span, cadence : float
            T and dt [s] of the array.

        Returns
        -------
        Background
            Bin i's h_c^2 is h_c^2((i + 1/2)/T), the continuum at the bin centre; the population
            definition (docs/equations.md §5c, the sum of h_c,n^2 in the bin) is the bin average
            T int_bin h_c^2 df, which the centre value equals to O((i + 1/2)^-2) (-5.9% in bin 1,
            -0.1% from bin 10 on for h_c ~ f^(-2/3)). ``sh_vp`` is the bin average of the continuum
            PSD h_c^2 / (12 pi^2 f^3) (bin 0: the centre value).
        """
        from .spectrum import binned_spectrum

        require_positive(span=span, cadence=cadence)
        hc2, sh = binned_spectrum(hc, float(span), max(n_bins(span, cadence), 0))
        return cls(float(span), float(cadence), hc2, sh)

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
        for _, b, h, f in harmonic_contributions(zeta, fk, e, inc, self.span, self.cadence, nmax_factor=nmax_factor):
            hc2 -= np.bincount(b, weights=h, minlength=hc2.size)
            sh -= np.bincount(b, weights=residual_psd(h, f), minlength=sh.size)
        return Background(self.span, self.cadence, np.clip(hc2, 0, None), np.clip(sh, 0, None))

    def bin_psd(self, mode="bin_centre"):
        """S_h of each bin [s^2/Hz], shape (N + 1,); ``mode`` is one of :data:`PSD_MODES`."""
        if mode == "bin_centre":
            return residual_psd(self.hc2, self.bin_centres)
        if mode == "variance_preserving":
            return self.sh_vp
        raise ValueError(f"background_psd must be one of {PSD_MODES}, got {mode!r}")

    def psd(self, f, mode="bin_centre"):
        """S_h at frequencies f [Hz] (0 outside bins 0..N), shape of ``f``."""
        b = harmonic_bin(f, self.span)
        inside = (b >= 0) & (b <= self.n_bins)
        return np.where(inside, self.bin_psd(mode)[np.clip(b, 0, self.n_bins)], 0.0)


class GTable:
    """Tabulated g(n, e) for fast backgrounds of large populations.

    g(n, e) is tabulated on nodes uniform in u = -ln(1 - e) (dense where g changes fastest, at
    high e) for n = 1..n_max(e_max) and interpolated linearly in u. Entries with
    n > n_max(e_(j+1)) of row j are never used by a background (harmonics beyond n_max are not
    emitted) and are left at 0. Binaries with e > ``e_max`` are evaluated exactly with
    :func:`eccpta.signal.harmonics.g_ne`.

    Parameters
    ----------
    e_max : float
        Largest tabulated eccentricity, in (0, 1).
    du : float
        Node spacing in u = -ln(1 - e).
    nmax_factor : float
        The n_max convention of the backgrounds the table serves.

    Attributes
    ----------
    e : ndarray, shape (n_e,)
        Eccentricity nodes.
    values : ndarray, shape (n_e, n_cols)
        g(n, e_j) at column n - 1.
    """

    def __init__(self, e_max=0.99, du=0.005, nmax_factor=4.0):
        require_positive(du=du, nmax_factor=nmax_factor)
        if not 0 < e_max < 1:
            raise ValueError(f"e_max must lie in (0, 1), got {e_max!r}")
        from .harmonics import g_ne

        self.e_max = float(e_max)
        self.du = float(du)
        self.nmax_factor = float(nmax_factor)
        n_u = int(np.ceil(-np.log1p(-self.e_max) / self.du)) + 1
        self.u = self.du * np.arange(n_u + 1)
        self.e = -np.expm1(-self.u)
        need = np.asarray(n_max(np.minimum(self.e[np.r_[1 : self.e.size, -1]], 1 - 1e-12), nmax_factor))
        self.n_cols = int(need.max())
        self.values = np.zeros((self.e.size, self.n_cols))
        rows = np.repeat(np.arange(self.e.size), need)
        cols = np.arange(rows.size) - np.repeat(np.cumsum(need) - need, need)
        self.values[rows, cols] = g_ne(cols + 1, self.e[rows])
        self._flat = self.values.ravel()
        n = np.arange(1, self.n_cols + 1, dtype=float)
        zero = np.zeros((self.e.size, 1))
        # cumulative sums over n of g 4/n (h_c^2) and g 4/n^4 (S_h), column n = sum up to n
        self._cum1 = np.concatenate([zero, np.cumsum(self.values * (4 / n), axis=1)], axis=1).ravel()
        self._cum4 = np.concatenate([zero, np.cumsum(self.values * (4 / n**4), axis=1)], axis=1).ravel()

    def row_weights(self, e):
        """Lower node index (int64) and linear weight of eccentricities ``e`` (<= e_max)."""
        x = -np.log1p(-np.asarray(e, dtype=float)) / self.du
        j = np.clip(np.floor(x).astype(np.int64), 0, self.e.size - 2)
        return j, x - j

    def rounding_allowance(self, e):
        """Upper bound on the rounding error of the sums of :func:`table_bin_sums` (differences of
        cumulative sums) at eccentricities ``e`` (<= e_max): 1e-12 of the largest cumulative sums of
        the two rows interpolated; arrays (for s1, s4)."""
        j, _ = self.row_weights(e)
        nc = self.n_cols + 1
        last = [np.maximum(c[j * nc + nc - 1], c[(j + 1) * nc + nc - 1]) for c in (self._cum1, self._cum4)]
        return 1e-12 * last[0], 1e-12 * last[1]

    def __call__(self, n, e):
        """Interpolated g(n, e) for broadcast ``n`` (1 <= n <= n_cols) and e <= e_max."""
        n, e = np.broadcast_arrays(np.asarray(n, dtype=np.int64), np.asarray(e, dtype=float))
        if np.any(e > self.e_max) or np.any(e < 0):
            raise ValueError(f"e must lie in [0, e_max={self.e_max}]")
        if np.any(n < 1) or np.any(n > self.n_cols):
            raise ValueError(f"n must lie in [1, {self.n_cols}]")
        j, w = self.row_weights(e)
        k = j * self.n_cols + n - 1
        return (1 - w) * self._flat[k] + w * self._flat[k + self.n_cols]


def _harmonic_range(i, x, n_lo, n_hi, b_first, b_last):
    """Harmonics n in [n_lo, n_hi] of bin i for binaries with x = f_k T: the partition
    [ceil(i/x), ceil((i+1)/x) - 1] (bins sharing a threshold, so no harmonic is counted twice), with
    the binary's first bin b_first = floor(n_lo x) starting at n_lo and its last bin
    b_last = floor(n_hi x) ending at n_hi (so none is lost to rounding at the ends)."""
    n_a = np.where(i == b_first, n_lo, np.maximum(np.ceil(i / x).astype(np.int64), n_lo))
    n_b = np.where(i == b_last, n_hi, np.minimum(np.ceil((i + 1) / x).astype(np.int64) - 1, n_hi))
    return n_a, n_b


def table_amplitude(zeta, fk, orient):
    """h_c^2 per unit span [1/s] of a binary per unit s1 of :func:`table_bin_sums`:
    (A^2 + B^2)/2 / (8/5) 32/5 zeta^2 (2 pi f_k)^(4/3) f_k (docs/equations.md §5a, the sum over n of
    h_c,n^2 = that T g(n, e) 4/n), for ``orient`` = (A^2 + B^2)/2; shape of the arguments."""
    return orient / (8 / 5) * 32 / 5 * zeta**2 * (2 * np.pi * fk) ** (4 / 3) * fk


def table_bin_sums(fk, e, span, top, g_table, nmax_factor=4.0, chunk=2_000_000):
    """Yield, chunk by chunk, the sums over the harmonics n of each binary that fall in bin i < ``top``
    of g(n, e) 4/n (s1) and g(n, e) 4/n^4 (s4), from the cumulative sums of ``g_table``.

    Harmonics n = 1..n_max(e) are summed (n = 2 alone for e = 0: g(n != 2, 0) = 0 exactly);
    binaries with e > ``g_table.e_max`` are skipped (the table does not cover them).

    Parameters
    ----------
    fk, e : ndarray, shape (n_b,)
        Keplerian frequency [Hz] and eccentricity.
    span : float
        T [s]; bin i holds n f_k in [i/T, (i + 1)/T).
    top : int
        Bins 0..top-1 are summed.
    g_table : GTable
    nmax_factor : float
    chunk : int
        Upper bound on (binary, bin) pairs yielded at once.

    Yields
    ------
    binary, i : ndarray of int, shape (n_pairs,)
        Binary index and bin of every (binary, bin) pair with at least one harmonic.
    s1, s4 : ndarray, shape (n_pairs,)
        The two sums (dimensionless), interpolated linearly in u = -ln(1 - e) between table rows.
    """
    exact = e > g_table.e_max
    j, w = g_table.row_weights(np.where(exact, 0.0, e))
    nc = g_table.n_cols + 1
    n_in = np.ceil(top / (fk * span)).astype(np.int64)
    n_hi = np.minimum(np.asarray(n_max(e, nmax_factor)), n_in)
    circular = e == 0
    n_lo = np.where(circular, 2, 1)
    n_hi = np.where(circular, np.minimum(n_hi, 2), n_hi)
    tab = ~exact & (n_hi >= n_lo)
    idx = np.nonzero(tab)[0]
    x_all = fk * span
    b_lo = np.floor(n_lo[idx] * x_all[idx]).astype(np.int64)
    b_last = np.floor(n_hi[idx] * x_all[idx]).astype(np.int64)
    b_hi = np.minimum(b_last, top - 1)
    count = np.maximum(b_hi - b_lo + 1, 0)
    ends = np.cumsum(count)
    starts = ends - count
    lo = 0
    while lo < idx.size:
        hi = max(int(np.searchsorted(ends - starts[lo], chunk, side="right")), lo + 1)
        c = count[lo:hi]
        k = np.repeat(np.arange(lo, hi), c)
        binary = idx[k]
        i = np.arange(k.size) - np.repeat(starts[lo:hi] - starts[lo], c) + b_lo[k]
        n_a, n_b = _harmonic_range(i, x_all[binary], n_lo[binary], n_hi[binary], b_lo[k], b_last[k])
        ok = n_b >= n_a
        binary, i, n_a, n_b = binary[ok], i[ok], n_a[ok], n_b[ok]
        r0 = j[binary] * nc
        wb = w[binary]
        s1 = (1 - wb) * (g_table._cum1[r0 + n_b] - g_table._cum1[r0 + n_a - 1]) + wb * (
            g_table._cum1[r0 + nc + n_b] - g_table._cum1[r0 + nc + n_a - 1]
        )
        s4 = (1 - wb) * (g_table._cum4[r0 + n_b] - g_table._cum4[r0 + n_a - 1]) + wb * (
            g_table._cum4[r0 + nc + n_b] - g_table._cum4[r0 + nc + n_a - 1]
        )
        yield binary, i, s1, s4
        lo = hi


def binned_backgrounds(
    zeta, fk, e, inc, spans, cadence, *, g_table, nmax_factor=4.0, chunk=2_000_000, orientation=None
):
    """Backgrounds of one population for several spans at one cadence, with a g(n, e) table.

    The fast path of :meth:`Background.from_binaries`: the same bins, harmonics and h_c,n^2, but
    with g(n, e) interpolated from ``g_table`` and the harmonics of a binary that fall into the
    same bin summed at once from cumulative sums of the table (sum_n g 4/n for h_c^2 and
    sum_n g 4/n^4 for the variance-preserving S_h), so the work scales with the number of
    (binary, bin) pairs, not (binary, harmonic) pairs. Binaries with e = 0 emit only n = 2
    (g(n != 2, 0) = 0 exactly); binaries with e > g_table.e_max use the exact g(n, e) per
    harmonic.

    Parameters
    ----------
    zeta, fk, e, inc : array_like, shape (n_b,)
        Amplitude [s^(2/3)], observed Keplerian frequency [Hz], eccentricity, inclination [rad].
    spans : sequence of float
        Observing spans T [s].
    cadence : float
        Cadence dt [s] (common to all spans).
    g_table : GTable
        Table built with the same ``nmax_factor``.
    nmax_factor : float
        Harmonics n = 1..ceil(nmax_factor n_peak(e)) are emitted.
    chunk : int
        Upper bound on (binary, bin) pairs handled at once.
    orientation : array_like, shape (n_b,), optional
        (A^2 + B^2)/2 of each binary in place of the value from ``inc`` (e.g. its isotropic average
        8/5 for the expected background of many binaries); ``inc`` is then ignored.

    Returns
    -------
    list of Background
        One per span.
    """
    if orientation is not None:
        inc = np.zeros(np.shape(zeta))
    zeta, fk, e, inc = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (zeta, fk, e, inc))
    spans = [float(s) for s in spans]
    require_positive(spans=spans, cadence=cadence)
    if zeta.size:
        require_positive(zeta=zeta, fk=fk)
        require_eccentricity(e)
        require_finite(inc=inc)
    if float(g_table.nmax_factor) != float(nmax_factor):
        raise ValueError(f"g_table was built for nmax_factor={g_table.nmax_factor}, got {nmax_factor}")
    out = []
    exact = e > g_table.e_max
    orient = (
        orientation_factor(inc)
        if orientation is None
        else np.broadcast_to(np.asarray(orientation, dtype=float), zeta.shape)
    )
    amp = table_amplitude(zeta, fk, orient)
    for span in spans:
        top = n_bins(span, cadence) + 1
        hc2, sh = np.zeros(top), np.zeros(top)
        if zeta.size:
            for binary, i, s1, s4 in table_bin_sums(fk, e, span, top, g_table, nmax_factor, chunk):
                a = amp[binary] * span
                hc2 += np.bincount(i, weights=a * s1, minlength=top)
                sh += np.bincount(i, weights=residual_psd(a * s4, fk[binary]), minlength=top)
            if np.any(exact):
                # the exact path takes inc; rescale to the requested orientation factor
                scale = orient[exact] / orientation_factor(inc[exact])
                for k, b, h, f in harmonic_contributions(
                    zeta[exact], fk[exact], e[exact], inc[exact], span, cadence, nmax_factor=nmax_factor
                ):
                    h = h * scale[k]
                    hc2 += np.bincount(b, weights=h, minlength=top)
                    sh += np.bincount(b, weights=residual_psd(h, f), minlength=top)
        out.append(Background(span, float(cadence), hc2, sh))
    return out
