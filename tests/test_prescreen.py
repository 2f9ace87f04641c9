"""The table bound of the resolve step (eccpta.resolve.prescreen): each of its inequalities, and the
bound itself above the resolve step's first bound, so pruning by it loses no source."""

import numpy as np
import pandas as pd
import pytest
from helpers import random_population

from eccpta.arrays.pta import PTA
from eccpta.constants import DAY, YR
from eccpta.resolve.iterate import _candidate_terms, _floor_background, _pair_levels, resolve_sources
from eccpta.resolve.prescreen import TABLE_DU, TABLE_E_MAX, TABLE_MARGIN, coefficient_bound_factor, table_snr2_bound
from eccpta.signal.amplitude import threshold_amplitude
from eccpta.signal.background import GTable, binned_backgrounds
from eccpta.signal.harmonics import bessel_terms, g_ne, n_max
from eccpta.signal.waveform import polarisation_coefficients

SPAN, CAD = 12 * YR, 14 * DAY


def _pairs(e):
    """Every (source, harmonic) pair n = 1..n_max(e): source index and n."""
    nm = n_max(e, 4.0)
    source = np.repeat(np.arange(e.size), nm)
    return source, np.arange(source.size) - np.repeat(np.cumsum(nm) - nm, nm) + 1


def test_the_table_never_underestimates_g_by_more_than_its_margin():
    """Linear interpolation in -ln(1 - e) of g(n, e) against the exact value over every harmonic up to
    n_max of 20000 eccentricities (uniform, and log-uniform down to 1e-6)."""
    rng = np.random.default_rng(1)
    e = np.concatenate([rng.uniform(0, TABLE_E_MAX, 15000), 10 ** rng.uniform(-6, -1, 5000)])
    source, n = _pairs(e)
    exact = g_ne(n, e[source])
    tab = GTable(TABLE_E_MAX, TABLE_DU, 4.0)(n, e[source])
    ratio = tab[exact > 0] / exact[exact > 0]
    assert ratio.min() > 1 - 1e-4  # measured 1 - 4.2e-5
    assert ratio.min() * TABLE_MARGIN > 1.009


def test_the_coefficient_bound_holds_and_is_attained():
    rng = np.random.default_rng(2)
    m = 100000
    e, n = rng.uniform(0, 0.95, m), rng.integers(1, 40, m)
    inc, gamma = np.arccos(rng.uniform(-1, 1, m)), rng.uniform(0, np.pi, m)
    zeta, fk = 10 ** rng.uniform(-10, -6, m), 10 ** rng.uniform(-9, -7, m)
    pp, px, qp, qx = polarisation_coefficients(zeta, fk, e, inc, gamma, n, *bessel_terms(n, e))
    bound = coefficient_bound_factor(inc) * zeta**2 * (2 * np.pi * fk) ** (-2 / 3) * 32 * g_ne(n, e) / n**4
    ratio = (pp**2 + px**2 + qp**2 + qx**2) / bound
    assert ratio.max() <= 1 + 1e-12 and ratio.max() > 0.999


def _population(rng, m, e_max=0.8):
    """Random binaries over f_k T = 0.1-12, a tenth of them circular."""
    pop = random_population(rng, m, fk=(10**-10.5, 10**-7.5), e_max=e_max)
    pop.loc[rng.random(m) < 0.1, "e"] = 0.0
    return pop


def _array(rng, n=30):
    """Pulsars of white levels spread over a decade (several white classes)."""
    return PTA(
        rng.uniform(0, 2 * np.pi, n), np.arcsin(rng.uniform(-1, 1, n)), SPAN, CAD, 10 ** rng.uniform(-7.5, -6.5, n)
    )


@pytest.mark.parametrize("psd", ["bin_centre", "variance_preserving"])
@pytest.mark.parametrize(
    "conventions",
    [{}, {"subtract_t0": True, "harmonics_below_band": True}, {"harmonics_below_band": True}],
)
def test_the_table_bound_lies_above_the_first_harmonic_bound(psd, conventions):
    """Against the bound it precedes (HarmonicTerms.snr2_bound without the integrals, exact floor
    background) for every source of populations whose background they make, with circular sources
    and sources of e above the table (never pruned)."""
    rng = np.random.default_rng(5)
    pop = pd.concat([_population(rng, 600), _population(rng, 5, e_max=0.99).assign(e=0.98)], ignore_index=True)
    pta = _array(rng)
    bg = binned_backgrounds(
        pop["zeta"], pop["fk"], pop["e"], pop["inc"], [SPAN], CAD, g_table=GTable(0.99, 0.005, 4.0)
    )[0]
    terms = _candidate_terms(pop, pta, 4.0, {"harmonics_above_nyquist": False, **conventions})
    levels = _pair_levels(terms, *_floor_background(terms, bg), psd)
    first = terms.snr2_bound(pta, levels, integrals=False)
    table = table_snr2_bound(pop, pta, bg, background_psd=psd, **conventions)
    beyond = pop["e"].to_numpy() > TABLE_E_MAX
    assert np.all(np.isinf(table[beyond]))
    table, first = table[~beyond], first[~beyond]
    counts = first > 0
    assert counts.mean() > 0.6 and np.all(table[counts] >= first[counts])
    assert np.median(table[counts] / first[counts]) < 10  # a bound that still prunes
    assert np.all(table[~counts] == 0)  # no harmonic counts: nothing to resolve


def test_the_table_bound_prunes_without_changing_what_is_resolved():
    """resolve_sources with the table bound (harmonics above Nyquist not counted) against the same
    resolve with it bypassed (above-Nyquist harmonics counted but none present: every f_k low)."""
    rng = np.random.default_rng(8)
    pop, pta = _population(rng, 800), _array(rng)
    pop["fk"] = pop["fk"] * 5e-9 / pop["fk"].max()
    pop["h"] = threshold_amplitude(pop["zeta"], pop["fk"])
    bg = binned_backgrounds(
        pop["zeta"], pop["fk"], pop["e"], pop["inc"], [SPAN], CAD, g_table=GTable(0.99, 0.005, 4.0)
    )[0]
    assert (pop["fk"] * n_max(pop["e"].to_numpy())).max() < 1 / (2 * CAD)  # none reaches the Nyquist frequency
    kwargs = dict(snr_threshold=3.0, h_threshold=1e-17, harmonics_below_band=True)
    with_table = resolve_sources(pop, bg, pta, harmonics_above_nyquist=False, **kwargs)
    without = resolve_sources(pop, bg, pta, harmonics_above_nyquist=True, **kwargs)
    assert with_table.index.size > 3
    np.testing.assert_array_equal(with_table.index, without.index)
    np.testing.assert_array_equal(with_table.snr, without.snr)
    table = table_snr2_bound(pop[pop["h"] > 1e-17], pta, bg, harmonics_below_band=True)
    assert (table <= 9).sum() > 20  # candidates the table bound prunes
