"""Signal-to-noise ratio of an eccentric binary in a PTA (docs/equations.md §6).

    SNR^2 = sum_k sum_{n in N} 2 I_n^(k) / S_k(n f_k),   I_n = int_0^T s_n(t)^2 dt,

with the exact finite-T integral of ``s_n = P_n sin(n l) + Q_n cos(n l)`` and per-pulsar noise
``S_k = S_h + S_p,k``. Default harmonic set N: the harmonics whose bin index floor(n f_k T)
lies in 1..N, i.e. 1/T <= n f_k < (N + 1)/T <= 1/(2 dt). Switches add the harmonics below 1/T
(noise from bin 0) and above the last bin (pulsar noise only).

When no harmonic of a source counts (e.g. every one below 1/T without ``harmonics_below_band``),
:func:`snr`, :func:`snr2_per_harmonic` and :func:`eccpta.fisher.fisher_matrix` return 0 and warn with
:class:`NoHarmonicsWarning`; the batch classes (:class:`SourceBatch`, the resolve step) do not warn.
"""

from __future__ import annotations

import warnings

import numpy as np

from ..validation import check_source
from .background import PSD_MODES
from .data_gls import DATA_TIMING_MODEL, data_pulsars, pulsar_grams
from .geometry import antenna_patterns
from .harmonic_terms import HarmonicTerms, harmonic_integrals, harmonic_selection
from .harmonics import n_max
from .timing import check_timing_model
from .timing_snr import TimingBatch, signal_harmonics
from .waveform import residual_polarisations

__all__ = [
    "HarmonicTerms",
    "NoHarmonicsWarning",
    "SourceBatch",
    "exact_background_psd",
    "harmonic_integrals",
    "harmonic_selection",
    "snr",
    "snr2_per_harmonic",
    "data_snr2",
    "SNR_CONVENTIONS",
    "STUDY_CONVENTIONS",
]

#: the convention keywords of :func:`snr` besides the background PSD (the ``signal`` config keys of the same names)
SNR_CONVENTIONS = ("subtract_t0", "harmonics_below_band", "harmonics_above_nyquist")
#: the convention keywords of a study's SNRs and Fisher errors: :data:`SNR_CONVENTIONS` and the timing model
STUDY_CONVENTIONS = (*SNR_CONVENTIONS, "timing_model")


class NoHarmonicsWarning(UserWarning):
    """No harmonic of a source counts in the array under the chosen conventions: its SNR is exactly 0."""


def warn_no_harmonics(src, pta, rule, quantity="SNR", stacklevel=3, nmax_factor=4.0):
    """Warn with :class:`NoHarmonicsWarning` that no harmonic of the checked source ``src`` counts under
    ``rule`` (the harmonic set, in words), so ``quantity`` is 0."""
    top = int(n_max(src["e"], nmax_factor))
    x = src["fk"] * pta.span
    warnings.warn(
        f"no harmonic of the source counts ({rule}): its harmonics n = 1..{top} lie at n f_k T = "
        f"{x:.3g}..{top * x:.3g} and the background bins are 1..N = {pta.n_bins} (n f_k T in [1, {pta.n_bins + 1})); "
        f"the {quantity} is 0",
        NoHarmonicsWarning,
        stacklevel=stacklevel,
    )


def harmonic_rule(conventions, timing_model=None):
    """The harmonic set of an SNR in words, for :func:`warn_no_harmonics`."""
    if timing_model is not None:
        return "every harmonic below the last bin, timing_model=" + repr(timing_model)
    return (
        f"harmonic sum, harmonics_below_band={conventions.get('harmonics_below_band', False)}, "
        f"harmonics_above_nyquist={conventions.get('harmonics_above_nyquist', False)}"
    )


def exact_signal_harmonics(
    src, pta, timing_model, quantity="SNR", *, nmax_factor=4.0, harmonics_above_nyquist=False, stacklevel=4
):
    """n_top (:func:`eccpta.signal.timing_snr.signal_harmonics`) of the checked source ``src`` in ``pta``,
    with a :class:`NoHarmonicsWarning` that ``quantity`` is 0 when it is 0; ``stacklevel`` as seen by the caller."""
    n_top = signal_harmonics(
        src["fk"],
        src["e"],
        pta.span,
        pta.cadence,
        nmax_factor=nmax_factor,
        harmonics_above_nyquist=harmonics_above_nyquist,
    )
    if n_top == 0:
        warn_no_harmonics(src, pta, harmonic_rule({}, timing_model), quantity, stacklevel + 1, nmax_factor)
    return n_top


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
            raise ValueError(
                f"terms made for span {terms.span} s and cadence {terms.cadence} s, not this PTA's "
                f"{pta.span} s and {pta.cadence} s"
            )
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
        out, pairs = self.subset_with_pairs(keep)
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
        raise ValueError(
            f"background (span {background.span} s, cadence {background.cadence} s) does not belong "
            f"to this PTA (span {pta.span} s, cadence {pta.cadence} s)"
        )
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
        raise ValueError(
            f"timing_model={timing_model!r}: with a timing model the harmonics are not orthogonal over "
            "the span and the SNR^2 has no per-harmonic split; use snr()"
        )
    if background_psd not in PSD_MODES:
        raise ValueError(f"background_psd must be one of {PSD_MODES}, got {background_psd!r}")
    src = check_source(source)
    batch = SourceBatch({k: [v] for k, v in src.items()}, pta, **conventions)
    if batch.n.size == 0:
        warn_no_harmonics(src, pta, harmonic_rule(conventions), nmax_factor=conventions.get("nmax_factor", 4.0))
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
        counts (``harmonics_below_band`` does not apply) and s(t0) drops out. ``"from_data"``: the
        same on each pulsar's own TOAs, uncertainties and design matrix (``pta.toas``;
        :mod:`eccpta.signal.data_gls`).

    Warns
    -----
    NoHarmonicsWarning
        When no harmonic counts (the SNR is then 0).
    """
    if timing_model is None:
        _, snr2 = snr2_per_harmonic(source, pta, background, background_psd=background_psd, **conventions)
        return float(np.sqrt(snr2.sum()))
    if timing_model != DATA_TIMING_MODEL:
        check_timing_model(timing_model)
    if background_psd not in PSD_MODES:
        raise ValueError(f"background_psd must be one of {PSD_MODES}, got {background_psd!r}")
    conventions.pop("harmonics_below_band", None)
    src = check_source(source)
    sh = None if background is None else exact_background_psd(background, pta, background_psd)
    if timing_model == DATA_TIMING_MODEL:
        return float(np.sqrt(max(data_snr2(src, pta, sh, **conventions), 0.0)))
    batch = TimingBatch({k: [v] for k, v in src.items()}, pta, timing_model=timing_model, **conventions)
    if batch.n_top[0] == 0:
        warn_no_harmonics(
            src, pta, harmonic_rule(conventions, timing_model), nmax_factor=conventions.get("nmax_factor", 4.0)
        )
    return float(np.sqrt(max(batch.snr2(sh)[0], 0.0)))


def data_snr2(src, pta, sh=None, *, nmax_factor=4.0, harmonics_above_nyquist=False, subtract_t0=False):
    """SNR^2 of the checked source ``src`` on each pulsar's own TOAs with its design matrix marginalised
    (:mod:`eccpta.signal.data_gls`); ``sh``: background PSD of bins 1..N [s^2/Hz], shape (N,), or None.
    The signal is every harmonic below the last bin (:func:`eccpta.signal.timing_snr.signal_harmonics`)."""
    n_top = exact_signal_harmonics(
        src, pta, DATA_TIMING_MODEL, nmax_factor=nmax_factor, harmonics_above_nyquist=harmonics_above_nyquist
    )
    if n_top == 0:
        return 0.0
    grams = pulsar_grams(
        data_pulsars(pta, sh),
        lambda t: np.stack(residual_polarisations(t, src, nmax=n_top, subtract_t0=subtract_t0)),
    )
    fplus, fcross = antenna_patterns(src["ra"], src["dec"], src["psi"], pta.unit_vectors)
    return float(np.sum(fplus**2 * grams[:, 0, 0] + 2 * fplus * fcross * grams[:, 0, 1] + fcross**2 * grams[:, 1, 1]))
