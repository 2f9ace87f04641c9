"""A bound on the harmonic-sum SNR^2 of every candidate from tabulated g(n, e), before any Bessel function.

The resolve step's first bound (:meth:`eccpta.signal.harmonic_terms.HarmonicTerms.snr2_bound` without
the integrals) needs the Bessel terms and polarisation coefficients of every (candidate, harmonic)
pair, and about 95 % of the candidates of a population fail it. This bound needs only the
cumulative sums of the g(n, e) table of the backgrounds, per (candidate, bin)
(:func:`eccpta.signal.background.table_bin_sums`), so the pairs' Bessel terms are computed only for
the candidates that pass it (docs/equations.md §6, bounds; docs/resolve.md, "Cost of the paper preset"):

* each harmonic's coefficients obey p+^2 + px^2 + q+^2 + qx^2 <= K(i) zeta^2 omega^(-2/3) 32 g(n, e) / n^4
  with K(i) = max(2 (1 + cos^2 i), 6 sin^2 i) (tested);
* its integral factor tau_n = (T + min(T, 1/omega_n)) / 2 is at most that of the lowest frequency of
  its bin, i/T (T in bin 0);
* the noise of a bin is at least the pulsar's white level plus the background with every
  candidate's contribution (from the table, raised by the margin) removed, the lowest it can be.

The table underestimates g(n, e) by at most 4.2e-5 relative (measured over 1.3e6 (n, e) pairs,
``tests/test_prescreen.py``); :data:`TABLE_MARGIN` covers it, and
:meth:`~eccpta.signal.background.GTable.rounding_allowance` the rounding of the differences of
cumulative sums (which loses harmonics below 1e-16 of a source's total). Candidates with e above
the table's range are never pruned.
"""

from __future__ import annotations

import functools

import numpy as np

from ..signal.amplitude import orientation_factor
from ..signal.background import (
    GTable,
    harmonic_contributions,
    n_bins,
    residual_psd,
    table_amplitude,
    table_bin_sums,
)
from ..signal.harmonic_terms import class_response, white_classes
from ..validation import check_sources

__all__ = ["TABLE_MARGIN", "coefficient_bound_factor", "table_snr2_bound"]

#: factor on the tabulated sums (the table's largest measured underestimate is 4.2e-5)
TABLE_MARGIN = 1.01
#: the g(n, e) table of the bound: largest e and node spacing in -ln(1 - e)
TABLE_E_MAX, TABLE_DU = 0.97, 0.005


@functools.lru_cache(maxsize=4)
def _table(nmax_factor):
    return GTable(TABLE_E_MAX, TABLE_DU, nmax_factor)


def coefficient_bound_factor(inc):
    """K(i) = max(2 (1 + cos^2 i), 6 sin^2 i): p+^2 + px^2 + q+^2 + qx^2 <= K zeta^2 omega^(-2/3) 32 g(n, e)/n^4."""
    c2 = np.cos(np.asarray(inc, dtype=float)) ** 2
    return np.maximum(2 * (1 + c2), 6 * (1 - c2))


def table_snr2_bound(
    sources,
    pta,
    background,
    *,
    background_psd="bin_centre",
    nmax_factor=4.0,
    subtract_t0=False,
    harmonics_below_band=False,
    n_classes=8,
):
    """Upper bound on the harmonic-sum SNR^2 in ``pta`` of every source, at any state of the
    iterative subtraction of these sources from ``background``; shape (m,).

    Parameters
    ----------
    sources : pandas.DataFrame or mapping
        Columns :data:`eccpta.validation.SOURCE_KEYS`, shape (m,) each: every candidate that can be
        subtracted.
    pta : PTA
    background : Background
        The population's background in ``pta``'s span and cadence, with the sources in it.
    background_psd, nmax_factor, subtract_t0, harmonics_below_band
        The conventions of the SNR bounded (harmonics above the Nyquist frequency not counted).
    n_classes : int
        White-noise classes (:func:`eccpta.signal.harmonic_terms.white_classes`).

    Returns
    -------
    ndarray, shape (m,)
        The bound on SNR^2 (dimensionless); inf for sources with e above the table's range.
    """
    src = check_sources(sources)
    zeta, fk, e, inc = (src[k] for k in ("zeta", "fk", "e", "inc"))
    span, table = pta.span, _table(float(nmax_factor))
    top = n_bins(span, pta.cadence) + 1
    out = np.zeros(zeta.size)
    if zeta.size == 0:
        return out
    pairs = [np.concatenate(part) for part in zip(*table_bin_sums(fk, e, span, top, table, nmax_factor))]
    source, bins, s1, s4 = pairs if pairs else (np.zeros(0, np.int64),) * 2 + (np.zeros(0),) * 2
    beyond = e > table.e_max
    slack1, slack4 = table.rounding_allowance(np.where(beyond, 0.0, e))
    s1, s4 = s1 + slack1[source], s4 + slack4[source]
    # the lowest background: every source's contribution removed (as binned_backgrounds adds it)
    amp = table_amplitude(zeta, fk, orientation_factor(inc)) * span * TABLE_MARGIN
    hc2 = background.hc2 - np.bincount(bins, weights=amp[source] * s1, minlength=top)
    sh_vp = background.sh_vp - np.bincount(bins, weights=residual_psd(amp[source] * s4, fk[source]), minlength=top)
    for _, b, h, f in harmonic_contributions(
        zeta[beyond], fk[beyond], e[beyond], inc[beyond], span, pta.cadence, nmax_factor=nmax_factor
    ):
        hc2 -= np.bincount(b, weights=h, minlength=top)
        sh_vp -= np.bincount(b, weights=residual_psd(h, f), minlength=top)
    centres = (np.arange(top) + 0.5) / span
    level = (
        residual_psd(np.clip(hc2, 0.0, None), centres) if background_psd == "bin_centre" else np.clip(sh_vp, 0, None)
    )
    counted = (bins >= 1) | (harmonics_below_band & (bins == 0))
    source, bins, s4 = source[counted], bins[counted], s4[counted]
    tau = np.where(bins >= 1, (span + span / (2 * np.pi * np.maximum(bins, 1))) / 2, span)
    if subtract_t0:
        tau = (np.sqrt(tau) + np.sqrt(span)) ** 2
    power = coefficient_bound_factor(inc) * zeta**2 * (2 * np.pi * fk) ** (-2 / 3) * 8 * TABLE_MARGIN
    power = power[source] * s4 * tau  # the most sum of I_n over a bin, per unit |F|^2
    white = pta.white_psd
    classes = white_classes(white, n_classes)
    response = class_response(src["ra"], src["dec"], pta.unit_vectors, classes)
    for members, r in zip(classes, response):
        out += np.bincount(
            source, weights=2 * power * r[source] / (white[members].min() + level[bins]), minlength=out.size
        )
    out[beyond] = np.inf
    return out
