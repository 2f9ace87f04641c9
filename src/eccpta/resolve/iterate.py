"""Resolving individual binaries by iterative SNR evaluation and background subtraction
(paper Sect. 4.3; docs/equations.md §5c, 6).

Candidates are the binaries with threshold amplitude h > h_th. The SNR of candidate j uses
the population's binned background with j's own contributions removed (self-exclusion) and
with the contributions of every source already resolved removed. A candidate whose SNR
exceeds the array's threshold is resolved; the procedure repeats until no candidate is left
above threshold.

Removing background can only raise an SNR, so the map R -> {j : SNR_j(B - R - j) > threshold}
is monotone, and any procedure that adds only candidates above threshold and stops when none
is left reaches its least fixed point. The one-at-a-time procedure in rank order (the paper's)
and the fast form used here — resolve every candidate above threshold at once, subtract them
all, re-evaluate — therefore give the same set (tested against each other). The reported SNR of
a resolved source is evaluated once more against the final background (all *other* resolved
sources subtracted), which does not depend on the order either.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, replace

import numpy as np

from ..signal.amplitude import hc2_harmonic
from ..signal.background import PSD_MODES, Background, harmonic_contributions, residual_psd
from ..signal.harmonic_terms import _BESSEL_MEMO
from ..signal.snr import SNR_CONVENTIONS, HarmonicTerms, NoHarmonicsWarning, SourceBatch
from ..signal.timing import check_timing_model, timing_grid
from ..signal.timing_snr import TimingBatch
from ..validation import SOURCE_KEYS, require_positive
from .prescreen import table_snr2_bound


@dataclass(frozen=True)
class Resolution:
    """Outcome of :func:`resolve_sources`.

    Attributes
    ----------
    index : ndarray of int
        Row positions (in the candidates' ranking order) of the resolved binaries in the input table.
    snr : ndarray
        Their final SNRs.
    harmonics, snr2 : list of ndarray
        Per resolved source, the harmonics that count and their SNR^2 (with a timing model: the
        harmonics in the signal and NaN, since the SNR^2 has no per-harmonic split).
    n_candidates, n_iterations : int
        Candidates examined and passes of the fast form.
    background : Background
        The background left after subtracting every resolved source.
    bound_excess : float
        With a timing model: the largest exact floor SNR^2 over the harmonic bound among the
        candidates whose exact floor SNR^2 passes the threshold (:func:`timing_bound`, without the
        margin; 0 if there are none). A candidate is pruned wrongly only where this ratio would exceed
        the margin; from :data:`TIMING_BOUND_WARN` times the margin on, the resolve warns
        (:class:`TimingBoundWarning`) and is done again without the bound, so its sources are those of
        every candidate's exact SNR. NaN without a timing model or without the bound.
    """

    index: np.ndarray
    snr: np.ndarray
    harmonics: list
    snr2: list
    n_candidates: int
    n_iterations: int
    background: Background
    bound_excess: float = float("nan")


class TimingBoundWarning(UserWarning):
    """A timing-model resolve whose bound excess (:attr:`Resolution.bound_excess`) reached
    :data:`TIMING_BOUND_WARN` times the harmonic bound's margin: candidates that the margin cut may
    have been resolvable, so it was done again without the bound."""


def _own_contributions(table, background, nmax_factor):
    """Each candidate's own h_c^2 and variance-preserving S_h per bin, shape (m, N + 1) each (``table``:
    a DataFrame or mapping of the candidates' columns)."""
    size = background.hc2.size
    cells = np.asarray(table["zeta"]).size * size
    own_hc2, own_sh = np.zeros(cells), np.zeros(cells)
    for binary, b, h, f in harmonic_contributions(
        *(np.asarray(table[c], dtype=float) for c in ("zeta", "fk", "e", "inc")),
        background.span,
        background.cadence,
        nmax_factor=nmax_factor,
    ):
        flat = binary * size + b
        own_hc2 += np.bincount(flat, weights=h, minlength=cells)
        own_sh += np.bincount(flat, weights=residual_psd(h, f), minlength=cells)
    return own_hc2.reshape(-1, size), own_sh.reshape(-1, size)


def _own_from_terms(terms, background):
    """:func:`_own_contributions` of the sources of ``terms`` from their pairs, or None unless the pairs
    are every harmonic of the background's bins 0..N (sub-band harmonics counted, the same span and
    cadence): then the same numbers, without the Bessel terms again."""
    if not (terms.below_band and terms.span == background.span and terms.cadence == background.cadence):
        return None
    size = background.hc2.size
    inside = terms.bins < size
    flat = terms.source[inside] * size + terms.bins[inside]
    h, cells = terms.hc2[inside], terms.size * size
    own_hc2 = np.bincount(flat, weights=h, minlength=cells)
    own_sh = np.bincount(flat, weights=residual_psd(h, terms.f[inside]), minlength=cells)
    return own_hc2.reshape(-1, size), own_sh.reshape(-1, size)


def clear_memos():
    """Forget the memoised rank orders, table bounds, candidate terms, timing candidates and Bessel terms of the
    last population (they are reused across its arrays; a new process starts without them)."""
    for memo in (_RANK_MEMO, _PRESCREEN_MEMO, _TERMS_MEMO, _CANDIDATES_MEMO, _BESSEL_MEMO):
        memo.clear()


_RANK_MEMO = {}


def _rows(columns, rows):
    """The rows ``rows`` (int array) of a mapping of column arrays, as a dict."""
    return {c: v[rows] for c, v in columns.items()}


def _ranked(columns, rows):
    """The rows ``rows`` of the column arrays ``columns`` (a dict) in descending :func:`rank_strain`
    (stable), memoised for the last population: its arrays rank the same candidates."""
    key = (rows.tobytes(), *(columns[c][rows].tobytes() for c in ("zeta", "fk", "e", "inc")))
    if key not in _RANK_MEMO:
        _RANK_MEMO.clear()
        ranked = rows[np.argsort(-rank_strain(_rows(columns, rows)), kind="stable")]
        ranked.flags.writeable = False
        _RANK_MEMO[key] = ranked
    return _RANK_MEMO[key]


_PRESCREEN_MEMO = {}


def _prescreen(table, pta, background, background_psd, nmax_factor, conventions):
    """:func:`eccpta.resolve.prescreen.table_snr2_bound` of the candidates ``table``, memoised for the
    last call: the SKA with and without red noise share it (the bound sees only white noise)."""
    key = (
        pta.span,
        pta.cadence,
        pta.white_psd.tobytes(),
        pta.unit_vectors.tobytes(),
        background.hc2.tobytes(),
        background.sh_vp.tobytes(),
        background_psd,
        nmax_factor,
        tuple(sorted(conventions.items())),
        *(np.asarray(table[c], dtype=float).tobytes() for c in SOURCE_KEYS),
    )
    if key not in _PRESCREEN_MEMO:
        _PRESCREEN_MEMO.clear()
        _PRESCREEN_MEMO[key] = table_snr2_bound(
            table,
            pta,
            background,
            background_psd=background_psd,
            nmax_factor=nmax_factor,
            subtract_t0=conventions.get("subtract_t0", False),
            harmonics_below_band=conventions.get("harmonics_below_band", False),
        )
    return _PRESCREEN_MEMO[key]


_TERMS_MEMO = {}


def _candidate_terms(table, pta, nmax_factor, conventions):
    """:class:`HarmonicTerms` of the candidates ``table`` for ``pta``'s span and cadence, memoised for
    the last candidates: arrays of one span (the SKA with and without red noise) share them."""
    key = (
        pta.span,
        pta.cadence,
        nmax_factor,
        tuple(sorted(conventions.items())),
        *(np.asarray(table[c], dtype=float).tobytes() for c in SOURCE_KEYS),
    )
    if key not in _TERMS_MEMO:
        _TERMS_MEMO.clear()
        _TERMS_MEMO[key] = HarmonicTerms(table, pta.span, pta.cadence, nmax_factor=nmax_factor, **conventions)
    return _TERMS_MEMO[key]


def _floor_background(terms, background):
    """h_c^2 and variance-preserving S_h per bin (shape (N + 1,) each) of ``background`` without
    every source of ``terms``. Only the bins where harmonics count matter, and every harmonic
    of a source in such a bin is one of its pairs, so the pairs' sums are the sources' total there."""
    size = background.hc2.size
    inside = terms.bins < size
    b, h, f = terms.bins[inside], terms.hc2[inside], terms.f[inside]
    return (
        np.clip(background.hc2 - np.bincount(b, weights=h, minlength=size), 0.0, None),
        np.clip(background.sh_vp - np.bincount(b, weights=residual_psd(h, f), minlength=size), 0.0, None),
    )


def _pair_levels(batch, hc2, sh_vp, mode, own=None):
    """S_h at every (candidate, harmonic) pair of ``batch`` for the background (hc2, sh_vp),
    with each candidate's own contribution ``own = (own_hc2, own_sh)`` removed if given;
    0 above the last bin."""
    size = hc2.size
    inside = batch.bins < size
    b = np.minimum(batch.bins, size - 1)
    if mode == "bin_centre":
        level = hc2[b] - (own[0][batch.source, b] if own is not None else 0.0)
        level = _centre_psd(level, b, batch.span)
    else:
        level = np.clip(sh_vp[b] - (own[1][batch.source, b] if own is not None else 0.0), 0.0, None)
    return np.where(inside, level, 0.0)


def _bin_levels(hc2, sh_vp, mode, span, own=None):
    """S_h of bins 1..N of the background (hc2, sh_vp): shape (N,), or (m, N) with each source's own
    contribution ``own = (own_hc2, own_sh)`` (shape (m, N + 1) each) removed."""
    if mode == "bin_centre":
        level = hc2[1:] - own[0][:, 1:] if own is not None else hc2[1:]
        return _centre_psd(level, np.arange(1, hc2.size), span)
    level = sh_vp[1:] - own[1][:, 1:] if own is not None else sh_vp[1:]
    return np.clip(level, 0.0, None)


def _centre_psd(hc2, bins, span):
    """S_h = h_c^2 / (12 pi^2 f^3) at the centres f = (i + 1/2)/T of ``bins`` i (h_c^2 clipped at 0)."""
    return residual_psd(np.clip(hc2, 0.0, None), (bins + 0.5) / span)


class _Evaluator:
    """SNR^2 of a batch of candidates against a background (hc2, sh_vp) in a background-PSD mode."""

    def __init__(self, batch, mode):
        self.batch, self.mode = batch, mode

    def subset(self, keep):
        return type(self)(self.batch.subset(keep), self.mode)


class _HarmonicSNR(_Evaluator):
    """The harmonic closed form (:class:`SourceBatch`)."""

    def snr2(self, hc2, sh_vp, own=None):
        """SNR^2 of every candidate, shape (m,) (``own``: remove each one's own contribution)."""
        return self.batch.snr2(_pair_levels(self.batch, hc2, sh_vp, self.mode, own))

    def final(self, hc2, sh_vp, rows):
        """Total SNR, harmonics and per-harmonic SNR^2 of the candidates ``rows`` (int array)."""
        pairs = self.batch.snr2_pairs(_pair_levels(self.batch, hc2, sh_vp, self.mode))
        total = np.bincount(self.batch.source, weights=pairs, minlength=self.batch.size)
        return (
            np.sqrt(total[rows]),
            [self.batch.n[self.batch.source == j] for j in rows],
            [pairs[self.batch.source == j] for j in rows],
        )


class _TimingSNR(_Evaluator):
    """The exact SNR with a timing model (:class:`TimingBatch`)."""

    def snr2(self, hc2, sh_vp, own=None):
        span = self.batch.grid.span
        common = _bin_levels(hc2, sh_vp, self.mode, span)
        if own is None:
            return self.batch.snr2(common)
        # each candidate's background differs from the common one only in the bins of its own harmonics
        part = own[0] if self.mode == "bin_centre" else own[1]
        source, bins = np.nonzero(part[:, 1:] > 0)
        bins = bins + 1
        if self.mode == "bin_centre":
            level = _centre_psd(hc2[bins] - part[source, bins], bins, span)
        else:
            level = np.clip(sh_vp[bins] - part[source, bins], 0.0, None)
        return self.batch.snr2_excluding(common, source, bins, level)

    def final(self, hc2, sh_vp, rows):
        chosen = np.zeros(self.batch.size, dtype=bool)  # only the rows' exact SNRs
        chosen[rows] = True
        total = np.clip(self.subset(chosen).snr2(hc2, sh_vp)[np.searchsorted(np.flatnonzero(chosen), rows)], 0.0, None)
        harmonics = [np.arange(1, self.batch.n_top[j] + 1) for j in rows]
        return np.sqrt(total), harmonics, [np.full(h.size, np.nan) for h in harmonics]


#: the harmonic bound that prunes the candidates of a timing-model resolve before the exact SNRs:
#: each pair's noise is the lower floor background of its own bin and the bin TIMING_BOUND_SHIFT above
#: (at least bin 1; a harmonic of bin b lies between the Fourier modes b and b + 1, which carry the
#: noise of bins b and b + 1, and its power goes to both; the background usually falls with
#: frequency, but the candidates' subtraction can empty a bin), a sub-band pair's
#: power is scaled by the timing model's largest transmission at its frequency, the harmonics of a
#: source in one bin add in amplitude (they are closer than 1/T), and the bound is multiplied by
#: TIMING_BOUND_MARGIN. Over the 9720 timing-preset resolutions of the study's subsample the exact SNR^2
#: stays below 1.37 times the bound but in one population with an emptied bin, which falls back
#: (docs/resolve.md; :func:`timing_bound_excess`, benchmarks/bench_timing.py --check). Every
#: resolve measures its own excess (:attr:`Resolution.bound_excess`); from TIMING_BOUND_WARN times
#: the margin on it warns and resolves again with every candidate's exact SNR
TIMING_BOUND_SHIFT = 1
TIMING_BOUND_MARGIN = 2.0
TIMING_BOUND_WARN = 0.75
#: timing models without a spin-down fit: the harmonic bound does not hold (a sub-band harmonic's
#: slow trend stands against white noise only), so every candidate gets the exact SNR
_UNBOUNDED_MODELS = ("no_fit", "offset")


def timing_bound(terms, pta, floor, background_psd, timing_model, *, integrals=True):
    """The harmonic bound on the exact SNR^2 with ``timing_model`` of every source of ``terms`` against
    the background ``floor = (hc2, sh_vp)`` (module constants above, without the margin); shape (m,):
    each class's I_n summed over its pulsars (``patterns``). ``integrals=False``: the looser form
    without the integrals I_n, from lambda_max |F|^2 (:meth:`HarmonicTerms.snr2_bound`)."""
    levels = _bin_levels(*floor, background_psd, terms.span)
    own = np.minimum(np.maximum(terms.bins, 1), levels.size) - 1
    shifted = np.minimum(levels[own], levels[np.minimum(own + TIMING_BOUND_SHIFT, levels.size - 1)])
    shifted = np.where(terms.bins <= levels.size, shifted, 0.0)
    grid = timing_grid(pta.span, pta.cadence, timing_model)
    return terms.snr2_bound(
        pta,
        shifted,
        transmission=grid.transmission(terms.f),
        coherent_bins=True,
        integrals=integrals,
        patterns=integrals,
    )


def timing_bound_excess(
    binaries,
    background,
    pta,
    *,
    snr_threshold,
    h_threshold,
    timing_model,
    background_psd="bin_centre",
    nmax_factor=4.0,
    reach=100.0,
    **conventions,
):
    """How close the harmonic bound comes to failing in one population: the exact SNR^2 against the
    floor background over the bound :func:`timing_bound` (no margin) of every candidate whose exact
    floor SNR^2 exceeds the threshold (those the bound must keep, which it does while the ratio stays
    below :data:`TIMING_BOUND_MARGIN`); shape (n,). Exact SNRs are computed for the candidates whose
    bound times ``reach`` passes the threshold, so a ratio above ``reach`` would go unseen."""
    h = binaries["h"].to_numpy(float)
    columns = {c: binaries[c].to_numpy(float) for c in SOURCE_KEYS}
    order = _ranked(columns, np.flatnonzero(h > h_threshold))
    terms = _candidate_terms(_rows(columns, order), pta, nmax_factor, {**conventions, "harmonics_below_band": True})
    floor = _floor_background(terms, background)
    bound = timing_bound(terms, pta, floor, background_psd, timing_model)
    near = reach * bound > snr_threshold**2
    batch = TimingBatch.from_terms(
        terms.subset(near), pta, timing_model=timing_model, subtract_t0=conventions.get("subtract_t0", False)
    )
    exact = _TimingSNR(batch, background_psd).snr2(*floor)
    above = exact > snr_threshold**2
    return exact[above] / bound[near][above]


_CANDIDATES_MEMO = {}


def _timing_candidates(terms, pta, floor, background_psd, timing_model, threshold2, bound_margin, subtract_t0):
    """The candidates of ``terms`` left by the bounds of a timing-model resolve (boolean mask, shape
    (m,)), their :class:`TimingBatch` in ``pta`` and their harmonic bound (:func:`timing_bound`,
    shape (k,); None where it is not used).

    Bounds in turn: the harmonic bound without and with the integrals (:func:`timing_bound`, times
    ``bound_margin``), then the exact SNR against the floor background with white classes and no red
    noise. None of them sees the red noise, so arrays that differ only in it (the SKA with and without)
    share them: the last call is memoised, and a call for such an array only regroups the noise.
    """
    key = (
        id(terms),
        pta.span,
        pta.cadence,
        pta.white_psd.tobytes(),
        pta.unit_vectors.tobytes(),
        *(level.tobytes() for level in floor),
        background_psd,
        timing_model,
        threshold2,
        bound_margin,
        subtract_t0,
    )
    if key in _CANDIDATES_MEMO and _CANDIDATES_MEMO[key][0] is terms:
        _, keep, batch, bound = _CANDIDATES_MEMO[key]
        return keep, batch.for_array(pta), bound
    keep = np.ones(terms.size, dtype=bool)
    left, bound = terms, None
    if timing_model not in _UNBOUNDED_MODELS and np.isfinite(bound_margin):
        for integrals in (False, True):
            bound = timing_bound(left, pta, floor, background_psd, timing_model, integrals=integrals)
            possible = bound_margin * bound > threshold2
            keep[keep], left, bound = possible, left.subset(possible), bound[possible]
    batch = TimingBatch.from_terms(left, pta, timing_model=timing_model, subtract_t0=subtract_t0)
    possible = batch.snr2_bound(_bin_levels(*floor, background_psd, terms.span)) > threshold2
    keep[keep], batch = possible, batch.subset(possible)
    bound = None if bound is None else bound[possible]
    _CANDIDATES_MEMO.clear()
    _CANDIDATES_MEMO[key] = (terms, keep, batch, bound)
    return keep, batch, bound


def resolve_sources(
    binaries,
    background,
    pta,
    *,
    snr_threshold,
    h_threshold,
    background_psd="bin_centre",
    nmax_factor=4.0,
    timing_model=None,
    **conventions,
):
    """Resolve the binaries of one population in one PTA (fast form, see the module docstring).

    Parameters
    ----------
    binaries : pandas.DataFrame
        The population: columns of :data:`eccpta.validation.SOURCE_KEYS` and ``h`` (threshold
        amplitude), e.g. from :func:`eccpta.population.draw_population`.
    background : eccpta.signal.background.Background
        The binned background of *all* binaries of the population for this array's span.
    pta : eccpta.arrays.pta.PTA
    snr_threshold : float
        A source is resolved when its SNR exceeds this value (3 for MPTA, 5 for SKA).
    h_threshold : float
        Only binaries with h > h_threshold are candidates.
    background_psd : {"bin_centre", "variance_preserving"}
    nmax_factor : float
    timing_model : str, optional
        None: the harmonic closed-form SNR; a key of :data:`eccpta.signal.timing.TIMING_MODELS`: the
        exact SNR with that timing model marginalised (:func:`eccpta.snr.snr`).
    **conventions
        ``subtract_t0``, ``harmonics_below_band``, ``harmonics_above_nyquist`` (config ``signal``).

    Returns
    -------
    Resolution

    Notes
    -----
    Removing background only raises an SNR, so bounds drop candidates that can never be resolved
    before the iterations: an upper bound on the SNR against the background without any candidate
    that costs no sum over noise groups (:meth:`HarmonicTerms.snr2_bound`; with a timing model it is
    the bound of the harmonic sum with the sub-band harmonics against white noise, times
    :data:`TIMING_BOUND_MARGIN`), taken first in its looser form without the integrals I_n
    (:meth:`HarmonicTerms.integral_bound`), so that the integrals are formed only for the candidates
    it leaves, then the SNR without any background (with a timing model: the exact
    SNR against that lowest background), then the SNR against the background minus every remaining
    candidate (:func:`floor_snr2`). The first leaves about 1% of the candidates of a heavy
    population (SKA: 99-154 of 12,000; MPTA: 20-42), so the noise-group sums, the costly part,
    are formed for few sources.
    """
    return resolve_sweep(
        binaries,
        background,
        pta,
        snr_threshold=snr_threshold,
        h_thresholds=[h_threshold],
        background_psd=background_psd,
        nmax_factor=nmax_factor,
        timing_model=timing_model,
        **conventions,
    )[0]


def resolve_sweep(
    binaries,
    background,
    pta,
    *,
    snr_threshold,
    h_thresholds,
    background_psd="bin_centre",
    nmax_factor=4.0,
    timing_model=None,
    bound_margin=TIMING_BOUND_MARGIN,
    **conventions,
):
    """:func:`resolve_sources` for several candidate thresholds at once (the h_th study).

    The SNR terms of the candidates above the lowest threshold are computed once; each threshold
    then resolves its own candidate subset, so the results equal separate
    :func:`resolve_sources` calls (tested). ``bound_margin`` (timing models only; inf: no pruning
    by the harmonic bound) is the factor of the first bound.

    Returns
    -------
    list of Resolution
        One per entry of ``h_thresholds``, in the given order.
    """
    h_thresholds = np.atleast_1d(np.asarray(h_thresholds, dtype=float))
    require_positive(snr_threshold=snr_threshold, h_threshold=h_thresholds)
    if background_psd not in PSD_MODES:
        raise ValueError(f"background_psd must be one of {PSD_MODES}, got {background_psd!r}")
    check_timing_model(timing_model)
    unknown = set(conventions) - set(SNR_CONVENTIONS)
    if unknown:
        raise ValueError(f"unknown SNR conventions {sorted(unknown)}; expected {list(SNR_CONVENTIONS)}")
    missing = [c for c in (*SOURCE_KEYS, "h") if c not in binaries.columns]
    if missing:
        raise ValueError(f"binaries lacks columns {missing}")
    h = binaries["h"].to_numpy(float)
    columns = {c: binaries[c].to_numpy(float) for c in SOURCE_KEYS}  # once, not a DataFrame per step
    order = _ranked(columns, np.flatnonzero(h > h_thresholds.min()))
    candidates = h[order]
    threshold2 = snr_threshold**2
    excess = float("nan")  # the bound's excess (timing models only)
    if timing_model is None:
        if not conventions.get("harmonics_above_nyquist", False):  # the table bound first, no Bessel terms
            order = order[
                _prescreen(_rows(columns, order), pta, background, background_psd, nmax_factor, conventions)
                > threshold2
            ]
        terms = _candidate_terms(_rows(columns, order), pta, nmax_factor, conventions)
    else:  # the bound's harmonic set: every harmonic below the last bin
        below = {**conventions, "harmonics_below_band": True}
        terms = _candidate_terms(_rows(columns, order), pta, nmax_factor, below)
    terms.check_background(background)
    floor = _floor_background(terms, background)
    if timing_model is None:
        levels = _pair_levels(terms, *floor, background_psd)
        # the bound without the integrals first, then with them for the candidates left
        possible = terms.snr2_bound(pta, levels, integrals=False) > threshold2
        order, (terms, pairs) = order[possible], terms.subset_with_pairs(possible)
        possible = terms.snr2_bound(pta, levels[pairs]) > threshold2
        order, terms = order[possible], terms.subset(possible)
        snrs = _HarmonicSNR(SourceBatch.from_terms(terms, pta), background_psd)
        viable = snrs.batch.snr2() > threshold2
        terms = terms.subset(viable)
    else:
        subtract_t0 = conventions.get("subtract_t0", False)
        possible, batch, bound = _timing_candidates(
            terms, pta, floor, background_psd, timing_model, threshold2, bound_margin, subtract_t0
        )
        order, snrs = order[possible], _TimingSNR(batch, background_psd)
        at_floor = snrs.snr2(*floor)
        viable = at_floor > threshold2
        if bound is not None:
            excess = _bound_excess(at_floor[viable], bound[viable], bound_margin)
            if excess >= TIMING_BOUND_WARN * bound_margin:  # the bound came near failing: resolve without it
                every = resolve_sweep(
                    binaries,
                    background,
                    pta,
                    snr_threshold=snr_threshold,
                    h_thresholds=h_thresholds,
                    background_psd=background_psd,
                    nmax_factor=nmax_factor,
                    timing_model=timing_model,
                    bound_margin=np.inf,
                    **conventions,
                )
                return [replace(res, bound_excess=excess) for res in every]
        kept = possible.copy()  # ``possible`` is memoised for the next array
        kept[possible] = viable
        terms = terms.subset(kept)
    order, snrs = order[viable], snrs.subset(viable)
    own = _own_from_terms(terms, background)
    if own is None:
        own = _own_contributions(_rows(columns, order), background, nmax_factor)
    out = []
    for h_th in h_thresholds:
        keep = h[order] > h_th
        keep &= floor_snr2(snrs.batch, own, keep, background, background_psd) > threshold2
        res = _iterate(order[keep], snrs.subset(keep), (own[0][keep], own[1][keep]), background, snr_threshold)
        out.append(replace(res, n_candidates=int((candidates > h_th).sum()), bound_excess=excess))
    return out


def _bound_excess(exact, bound, margin):
    """The largest ``exact`` / ``bound`` (shape (k,) each; 0 if empty); warns (:class:`TimingBoundWarning`)
    when it reaches TIMING_BOUND_WARN times ``margin``, where the resolve is done again without the bound."""
    excess = float(np.max(exact / bound, initial=0.0))
    if excess >= TIMING_BOUND_WARN * margin:
        warnings.warn(
            f"the exact floor SNR^2 reached {excess:.3g} times the harmonic bound, at least "
            f"{TIMING_BOUND_WARN:g} of its margin {margin:g}: resolved again with every candidate's exact SNR "
            "(docs/resolve.md, the timing preset)",
            TimingBoundWarning,
            stacklevel=3,
        )
    return excess


def floor_snr2(batch, own, members, background, background_psd):
    """SNR^2 of every source of ``batch`` (:class:`SourceBatch` or :class:`TimingBatch`) against the
    lowest background it can face while the sources ``members`` (boolean mask, shape (m,)) are
    resolved: ``background`` minus the contributions ``own = (own_hc2, own_sh)`` (shape (m, N + 1)
    each) of all members.

    Every state of the iterations has subtracted a subset of the members and the source itself,
    and an SNR only grows as background is removed, so no member whose floor SNR is below the
    threshold can ever be resolved (tested); shape (m,)."""
    floor = [
        np.clip(level - part[members].sum(axis=0), 0.0, None)
        for level, part in zip((background.hc2, background.sh_vp), own)
    ]
    return _evaluator(batch, background_psd).snr2(*floor)


def _evaluator(batch, mode):
    """The SNR evaluator of a :class:`SourceBatch` or :class:`TimingBatch`."""
    return (_TimingSNR if isinstance(batch, TimingBatch) else _HarmonicSNR)(batch, mode)


def _iterate(order, snrs, own, background, snr_threshold):
    """The fast form's passes over viable candidates ``order`` (rows, rank order) with SNR evaluator
    ``snrs`` and own contributions ``own = (own_hc2, own_sh)``; n_candidates left at 0."""
    own_hc2, own_sh = own
    hc2, sh = background.hc2.copy(), background.sh_vp.copy()
    resolved = np.zeros(order.size, dtype=bool)
    iterations = 0
    while True:
        iterations += 1
        todo = np.flatnonzero(~resolved)  # a resolved source stays resolved: only the others are evaluated
        snr2 = snrs.subset(~resolved).snr2(hc2, sh, own=(own_hc2[todo], own_sh[todo]))
        new = todo[snr2 > snr_threshold**2]
        if new.size == 0:
            break
        resolved[new] = True
        hc2 = np.clip(hc2 - own_hc2[new].sum(axis=0), 0.0, None)
        sh = np.clip(sh - own_sh[new].sum(axis=0), 0.0, None)
    # final SNR of a resolved source: the final background already lacks it and every other
    # resolved source, so no further self-exclusion
    final = np.flatnonzero(resolved)
    snr, harmonics, snr2_split = snrs.final(hc2, sh, final)
    return Resolution(
        index=order[final],
        snr=snr,
        harmonics=harmonics,
        snr2=snr2_split,
        n_candidates=0,
        n_iterations=iterations,
        background=Background(background.span, background.cadence, hc2, sh),
    )


def resolve_one_at_a_time(binaries, background, pta, *, snr_threshold, h_threshold, snr_function=None, **snr_options):
    """The paper's procedure, literally (reference for tests and benchmarks; slow).

    In rank order, compute each remaining candidate's SNR (``snr_function(source, pta, background,
    **snr_options)``, default :func:`eccpta.signal.snr.snr`; background minus resolved sources minus
    itself); resolve the first one above threshold, subtract it, and start again from the top.
    Returns the sorted row positions of the resolved binaries.
    """
    from ..signal.snr import snr as default_snr

    snr = snr_function or default_snr
    with warnings.catch_warnings():  # a candidate without a counting harmonic is simply not resolved
        warnings.simplefilter("ignore", NoHarmonicsWarning)
        return _one_at_a_time(binaries, background, pta, snr, snr_threshold, h_threshold, snr_options)


def _one_at_a_time(binaries, background, pta, snr, snr_threshold, h_threshold, snr_options):
    """The loop of :func:`resolve_one_at_a_time`."""
    cand = np.flatnonzero(binaries["h"].to_numpy(float) > h_threshold)
    cand = list(cand[np.argsort(-rank_strain(binaries.iloc[cand]), kind="stable")])
    current, resolved = background, []
    while True:
        for j in cand:
            row = binaries.iloc[j]
            own = current.without(row.zeta, row.fk, row.e, row.inc, nmax_factor=snr_options.get("nmax_factor", 4.0))
            if snr({k: row[k] for k in SOURCE_KEYS}, pta, own, **snr_options) > snr_threshold:
                resolved.append(int(j))
                cand.remove(j)
                current = own
                break
        else:
            return sorted(resolved)


def rank_strain(binaries):
    """Ranking amplitude of each binary: its n = 2 characteristic strain squared per unit span,
    (A^2 + B^2)/2 zeta^2 (2 pi f_k)^(4/3) g(2, e) 2 f_k (the factor T is common to all)."""
    return hc2_harmonic(*(np.asarray(binaries[c], dtype=float) for c in ("zeta", "fk", "e", "inc")), 2, 1.0)


def resolved_table(binaries, resolution):
    """The resolved binaries as a DataFrame: the input columns plus ``snr`` and ``f2`` = 2 f_k."""
    out = binaries.iloc[resolution.index].copy()
    out["snr"] = resolution.snr
    out["f2"] = 2 * out["fk"]
    return out.reset_index(drop=True)
