"""The exact finite-span SNR and Fisher matrix with a timing model (docs/equations.md §10), against a
dense generalised-least-squares reference on the TOAs, its limits, and hasasia's transmission function."""

from functools import lru_cache

import numpy as np
import pandas as pd
import pytest
from hasasia.sensitivity import get_Tf
from helpers import approx, random_population

from eccpta.arrays.pta import PTA
from eccpta.constants import DAY, YR
from eccpta.fisher import fisher_errors, fisher_matrix
from eccpta.fisher.derivatives import PARAMETERS
from eccpta.resolve.iterate import resolve_one_at_a_time, resolve_sources
from eccpta.signal import timing_snr
from eccpta.signal.amplitude import threshold_amplitude
from eccpta.signal.background import Background, n_bins
from eccpta.signal.harmonics import n_max
from eccpta.signal.snr import snr, snr2_per_harmonic
from eccpta.signal.timing import TIMING_MODELS, design_matrix, timing_grid, toa_times
from eccpta.signal.timing_snr import TimingBatch, signal_harmonics
from eccpta.signal.waveform import residuals

SPAN, CAD = 10 * YR, 14 * DAY


def small_pta(red=True, n=5, seed=3):
    """n pulsars, 10 yr, 14 d; the first two with red noise (A = 10^-14.3, gamma = 4) if ``red``."""
    rng = np.random.default_rng(seed)
    first = np.arange(n) < 2
    kw = dict(red_log10_A=np.where(first, -14.3, np.nan), red_gamma=np.where(first, 4.0, np.nan)) if red else {}
    return PTA(
        rng.uniform(0, 2 * np.pi, n), np.arcsin(rng.uniform(-1, 1, n)), SPAN, CAD, rng.uniform(0.5e-7, 2e-7, n), **kw
    )


def powerlaw_background(pta, amplitude=2.4e-15):
    """A binned background with h_c = A (f yr)^(-2/3) at the bin centres."""
    centres = (np.arange(pta.n_bins + 1) + 0.5) / pta.span
    hc2 = (amplitude * (centres * YR) ** (-2 / 3)) ** 2
    return Background(pta.span, pta.cadence, hc2, hc2 / (12 * np.pi**2 * centres**3))


def source(fk_t, e, zeta=3e-12, **over):
    out = dict(zeta=zeta, fk=fk_t / SPAN, e=e, inc=1.1, psi=0.4, l0=2.3, gamma=0.8, ra=4.0, dec=-0.5)
    out.update(over)
    return out


@lru_cache(maxsize=8)
def reference_projectors(red, timing_model):
    """:func:`dense_projectors` of ``small_pta(red)`` with its power-law background (cached)."""
    pta = small_pta(red)
    return dense_projectors(pta, powerlaw_background(pta) if red else None, timing_model)


def dense_projectors(pta, background, timing_model):
    """Per pulsar, C^-1 - C^-1 M (M^T C^-1 M)^-1 M^T C^-1 with the covariance written out on the TOAs:
    sigma^2 I + F Phi F^T, F the sine and cosine columns at i / (n_t dt), i = 1..N."""
    t = toa_times(pta.span, pta.cadence)
    fundamental = t.size * pta.cadence
    f = np.arange(1, pta.n_bins + 1) / fundamental
    F = np.concatenate([np.sin(2 * np.pi * np.outer(t, f)), np.cos(2 * np.pi * np.outer(t, f))], axis=1)
    sh = np.zeros(f.size) if background is None else background.bin_psd()[1:]
    red = pta.red_psd(f)
    M = design_matrix(t, pta.span, timing_model)
    out = []
    for k in range(pta.n_psr):
        phi = np.tile((red[k] + sh) / fundamental, 2)
        inv = np.linalg.inv(pta.sigma_w[k] ** 2 * np.eye(t.size) + (F * phi) @ F.T)
        if M.shape[1]:
            inv = inv - inv @ M @ np.linalg.solve(M.T @ inv @ M, M.T @ inv)
        out.append(inv)
    return t, np.array(out)


def dense_snr2(src, pta, timing_model):
    """The SNR^2 of ``src`` in ``small_pta(red)`` (``pta``) on the TOAs with the dense projectors."""
    t, proj = reference_projectors(pta.has_red_noise.any(), timing_model)
    s = residuals(t, src, pta.psr_ra, pta.psr_dec, nmax=signal_harmonics(src["fk"], src["e"], SPAN, CAD))
    return float(np.einsum("kt,kts,ks->", s, proj, s))


def dense_fisher(src, pta, timing_model):
    """Central differences of the residuals on the TOAs in (zeta, f_k, e, inc, psi, l0, gamma, RA, colatitude)."""
    t, proj = reference_projectors(pta.has_red_noise.any(), timing_model)
    n_top = signal_harmonics(src["fk"], src["e"], SPAN, CAD)
    values = {**src, "phi": src["ra"], "theta": np.pi / 2 - src["dec"]}

    def res(v):
        full = {**v, "ra": v["phi"], "dec": np.pi / 2 - v["theta"]}
        return residuals(t, full, pta.psr_ra, pta.psr_dec, nmax=n_top)

    derivs = []
    for name in PARAMETERS:
        h = 1e-5 * (abs(values[name]) if name in ("zeta", "fk") else max(abs(values[name]), 1.0))
        hi, lo = dict(values), dict(values)
        hi[name] += h
        lo[name] -= h
        derivs.append((res(hi) - res(lo)) / (2 * h))
    d = np.array(derivs)
    return np.einsum("ikt,kts,jks->ij", d, proj, d)


@pytest.mark.parametrize("model", list(TIMING_MODELS))
@pytest.mark.parametrize("e", [0.0, 0.5, 0.9])
@pytest.mark.parametrize("fk_t", [0.4, 1.5, 6.3, 20.7])
def test_snr_equals_the_dense_gls(model, e, fk_t):
    pta = small_pta()
    bg = powerlaw_background(pta)
    src = source(fk_t, e)
    expected = dense_snr2(src, pta, model)
    assert snr(src, pta, bg, timing_model=model) ** 2 == approx(expected, 1e-9)


@pytest.mark.parametrize("model", ["quadratic", "astrometric"])
def test_snr_equals_the_dense_gls_in_white_noise(model):
    pta = small_pta(red=False)
    src = source(2.2, 0.3)
    assert snr(src, pta, timing_model=model) ** 2 == approx(dense_snr2(src, pta, model), 1e-9)


@pytest.mark.parametrize("model", ["no_fit", "astrometric"])
@pytest.mark.parametrize("e, fk_t", [(0.05, 0.8), (0.5, 3.1), (0.9, 1.5), (0.5, 20.7)])
def test_fisher_matrix_equals_the_dense_gls(model, e, fk_t):
    pta = small_pta()
    bg = powerlaw_background(pta)
    src = source(fk_t, e, zeta=3e-10)
    gamma, _ = fisher_matrix(src, pta, bg, timing_model=model)
    expected = dense_fisher(src, pta, model)
    scale = np.sqrt(np.outer(np.diag(expected), np.diag(expected)))
    assert np.max(np.abs(gamma - expected) / scale) < 2e-5  # the reference's central differences
    assert gamma[0, 0] * src["zeta"] ** 2 == approx(snr(src, pta, bg, timing_model=model) ** 2, 1e-9)


@pytest.mark.parametrize("e", [0.0, 0.5])
@pytest.mark.parametrize("model", ["quadratic", "astrometric"])
def test_high_frequency_gives_the_harmonic_sum(e, model):
    """f_k T >= 10 (away from the 1/yr and 2/yr astrometric lines): the corrected harmonic SNR within 1%."""
    pta = small_pta()
    bg = powerlaw_background(pta)
    for fk_t in (13.7, 23.3):
        src = source(fk_t, e)
        assert snr(src, pta, bg, timing_model=model) == approx(snr(src, pta, bg), 1e-2)


def test_terms_in_the_span_of_the_timing_model_change_nothing():
    """Adding a constant, linear or quadratic term to the residual leaves the projected products unchanged."""
    grid = timing_grid(SPAN, CAD, "quadratic")
    x = grid.t / SPAN
    rng = np.random.default_rng(5)
    s = rng.normal(size=(2, x.size)) * 1e-7
    shifted = s + np.array([[3e-7, -2e-7, 5e-7], [1e-7, 4e-7, -3e-7]]) @ np.stack([np.ones_like(x), x, x**2])
    inverse = grid.inverse_noise(np.array([2.4e-8, 1e-7]), None, 10 ** rng.uniform(-10, -6, grid.n_bins))
    before = grid.projected_gram(grid.transform(s).T[None], inverse)
    after = grid.projected_gram(grid.transform(shifted).T[None], inverse)
    assert np.allclose(after, before, rtol=1e-8, atol=1e-8 * np.abs(before).max())


def test_offset_never_matters_with_a_timing_model():
    pta, src = small_pta(), source(0.7, 0.6)
    bg = powerlaw_background(pta)
    for model in ("offset", "quadratic", "astrometric"):
        assert snr(src, pta, bg, timing_model=model, subtract_t0=True) == approx(
            snr(src, pta, bg, timing_model=model), 1e-9
        )
    assert snr(src, pta, bg, timing_model="no_fit", subtract_t0=True) != approx(
        snr(src, pta, bg, timing_model="no_fit"), 1e-3
    )


def test_a_yearly_sinusoid_is_absorbed_by_the_astrometric_model():
    grid, quadratic = timing_grid(SPAN, CAD, "astrometric"), timing_grid(SPAN, CAD, "quadratic")
    t = grid.t
    inverse = grid.inverse_noise(np.array([2.4e-8]))
    for phase in (0.0, 1.1):
        s = np.stack([1e-7 * np.sin(2 * np.pi * t / YR + phase), 1e-7 * np.cos(4 * np.pi * t / YR + phase)])
        kept = grid.projected_gram(grid.transform(s).T[None], inverse)[0, 0]
        seen = quadratic.projected_gram(quadratic.transform(s).T[None], inverse)[0, 0]
        assert np.all(np.abs(np.diag(kept)) < 1e-10 * np.diag(seen))


def test_timing_model_errors_never_below_the_no_fit_errors():
    """Nested models (no_fit < offset < quadratic < astrometric) only add nuisance parameters."""
    pta = small_pta(n=8)
    bg = powerlaw_background(pta)
    keys = ("d_zeta_rel", "d_fk_rel", "d_e", "d_inc", "d_psi", "d_l0", "d_gamma", "sky_area_deg2")
    for fk_t, e in ((0.9, 0.5), (3.3, 0.3), (12.1, 0.7)):
        src = source(fk_t, e, zeta=1e-10)
        errors = [fisher_errors(src, pta, bg, timing_model=m) for m in TIMING_MODELS]
        for a, b in zip(errors, errors[1:]):
            for k in keys:
                assert b[k] >= a[k] * (1 - 1e-7), (fk_t, e, k)


@pytest.mark.parametrize("model", ["quadratic", "astrometric"])
def test_white_noise_transmission_equals_hasasia(model):
    """e = 0, white noise: the phase-averaged SNR^2(timing) / SNR^2(no timing model) is hasasia's
    transmission function T(f) (same TOAs and design matrix) at f = 2 f_k."""
    pta = small_pta(red=False, n=3)
    t = toa_times(SPAN, CAD)
    for f2_t in (0.7, 1.3, 2.5, 5.2, 15.3):
        ratios = []
        for l0 in (0.0, np.pi / 4, np.pi / 2, 3 * np.pi / 4):  # 2 l0 on four equally spaced phases
            src = source(f2_t / 2, 0.0, l0=l0)
            ratios.append((snr(src, pta, timing_model=model) ** 2, snr(src, pta, harmonics_below_band=True) ** 2))
        ratio = np.sum([r[0] for r in ratios]) / np.sum([r[1] for r in ratios])
        tf, _, _ = get_Tf(design_matrix(t, SPAN, model), t, freqs=np.array([f2_t / SPAN]))
        assert ratio == approx(float(tf[0]), 1e-2), f2_t


def test_timing_batch_equals_single_source_snrs():
    pta = small_pta()
    bg = powerlaw_background(pta)
    rng = np.random.default_rng(2)
    sources = pd.DataFrame([source(v, e) for v, e in zip(rng.uniform(0.3, 30, 6), rng.uniform(0, 0.9, 6))])
    batch = TimingBatch(sources, pta, timing_model="astrometric")
    sh = bg.bin_psd()[1:]
    together = batch.snr2(sh)
    alone = [snr(row.to_dict(), pta, bg, timing_model="astrometric") ** 2 for _, row in sources.iterrows()]
    assert together == approx(alone, 1e-10)
    per_source = batch.snr2(np.tile(sh, (6, 1)) * np.linspace(1, 2, 6)[:, None])
    assert per_source[0] == approx(together[0], 1e-12) and np.all(per_source[1:] < together[1:])
    assert batch.subset(np.arange(6) % 2 == 0).snr2(sh) == approx(together[::2], 1e-12)


def test_no_per_harmonic_split_with_a_timing_model():
    with pytest.raises(ValueError, match="per-harmonic"):
        snr2_per_harmonic(source(3.0, 0.5), small_pta(), timing_model="quadratic")


def test_unknown_timing_model_is_named():
    with pytest.raises(ValueError, match="timing_model"):
        snr(source(3.0, 0.5), small_pta(), timing_model="cubic")


@pytest.mark.parametrize("psd", ["bin_centre", "variance_preserving"])
def test_timing_resolve_equals_one_at_a_time(psd):
    rng = np.random.default_rng(11)
    pop, pta = random_population(rng, 120, fk=(5e-10, 2e-8)), small_pta(n=12, seed=4)
    bg = Background.from_binaries(pop["zeta"], pop["fk"], pop["e"], pop["inc"], SPAN, CAD)
    res = resolve_sources(
        pop, bg, pta, snr_threshold=3.0, h_threshold=1e-16, background_psd=psd, timing_model="astrometric"
    )
    reference = resolve_one_at_a_time(
        pop, bg, pta, snr_threshold=3.0, h_threshold=1e-16, background_psd=psd, timing_model="astrometric"
    )
    assert len(reference) >= 3 and res.n_iterations >= 3  # the subtraction matters
    assert sorted(res.index.tolist()) == reference
    assert np.all(res.snr > 3.0)
    assert all(np.isnan(s).all() for s in res.snr2)


def test_timing_resolve_does_not_depend_on_the_bound():
    """The harmonic bound (times its margin) prunes no candidate that the exact SNR would resolve."""
    rng = np.random.default_rng(12)
    pop, pta = random_population(rng, 300, fk=(5e-10, 2e-8)), small_pta(n=12, seed=5)
    bg = Background.from_binaries(pop["zeta"], pop["fk"], pop["e"], pop["inc"], SPAN, CAD)
    kw = dict(snr_threshold=3.0, h_thresholds=[1e-16], timing_model="quadratic")
    from eccpta.resolve.iterate import resolve_sweep

    (pruned,) = resolve_sweep(pop, bg, pta, **kw)
    (full,) = resolve_sweep(pop, bg, pta, bound_margin=np.inf, **kw)
    assert pruned.index.tolist() == full.index.tolist() and len(full.index) >= 3
    assert pruned.snr == approx(full.snr, 1e-12)


def test_bound_excess_stays_below_the_margin():
    """timing_bound_excess: the exact floor SNR^2 over the harmonic bound of the candidates above the
    threshold, positive and below TIMING_BOUND_MARGIN on a small population; none without candidates."""
    from eccpta.resolve.iterate import TIMING_BOUND_MARGIN, timing_bound_excess

    rng = np.random.default_rng(12)
    pop, pta = random_population(rng, 300, fk=(5e-10, 2e-8)), small_pta(n=12, seed=5)
    bg = Background.from_binaries(pop["zeta"], pop["fk"], pop["e"], pop["inc"], SPAN, CAD)
    kw = dict(snr_threshold=3.0, timing_model="astrometric")
    ratios = timing_bound_excess(pop, bg, pta, h_threshold=1e-16, **kw)
    assert ratios.size >= 3 and np.all(ratios > 0) and ratios.max() < TIMING_BOUND_MARGIN
    assert timing_bound_excess(pop, bg, pta, h_threshold=1.0, **kw).size == 0


def test_harmonic_bound_sees_a_bin_the_subtraction_emptied():
    """Loud candidates alone in bin 3, between bins 2 and 4 filled by binaries below h_th: the floor
    background of bin 3 is empty, so the exact SNR of a candidate there stands against white noise.
    The harmonic bound takes the lower level of the own bin and the one above (with bin 4's alone the
    exact floor SNR^2 reaches 36 times the bound) and prunes no candidate the exact SNR resolves."""
    from eccpta.resolve.iterate import TIMING_BOUND_MARGIN, resolve_sweep, timing_bound_excess

    rng = np.random.default_rng(21)
    pta = small_pta(red=False, n=12, seed=5)
    filler = random_population(rng, 2000, log_zeta=(-11.3, -11.0), e_max=1e-9)
    filler["fk"] = np.where(np.arange(2000) % 2, 2.5, 4.5) / (2 * SPAN) * rng.uniform(0.95, 1.05, 2000)
    loud = random_population(rng, 30, log_zeta=(-10.6, -10.0), e_max=1e-9)
    loud["fk"] = rng.uniform(3.2, 3.8, 30) / (2 * SPAN)
    pop = pd.concat([filler, loud], ignore_index=True)
    pop["e"], pop["h"] = 0.0, threshold_amplitude(pop["zeta"], pop["fk"])
    filler, loud = pop.iloc[:2000], pop.iloc[2000:]
    bg = Background.from_binaries(pop["zeta"], pop["fk"], pop["e"], pop["inc"], SPAN, CAD)
    h_th = 0.9 * loud["h"].min()
    assert filler["h"].max() < h_th
    kw = dict(snr_threshold=3.0, timing_model="astrometric")
    ratios = timing_bound_excess(pop, bg, pta, h_threshold=h_th, **kw)
    assert ratios.size >= 5 and ratios.max() < 1.5
    (pruned,) = resolve_sweep(pop, bg, pta, h_thresholds=[h_th], **kw)
    (full,) = resolve_sweep(pop, bg, pta, h_thresholds=[h_th], bound_margin=np.inf, **kw)
    assert pruned.index.tolist() == full.index.tolist() and len(full.index) >= 3
    assert pruned.bound_excess < TIMING_BOUND_MARGIN


def test_resolution_reports_its_bound_excess_and_warns_near_the_margin():
    """Resolution.bound_excess is the largest exact floor SNR^2 over the bound of timing_bound_excess
    (no candidate above the threshold is cut here); NaN without a timing model or without the bound; a
    margin of which the excess is TIMING_BOUND_WARN or more warns and resolves again without the bound:
    with a margin of 0.1, which alone prunes one of the six sources, it still finds all six."""
    from eccpta.resolve.iterate import TIMING_BOUND_WARN, TimingBoundWarning, resolve_sweep, timing_bound_excess

    rng = np.random.default_rng(12)
    pop, pta = random_population(rng, 300, fk=(5e-10, 2e-8)), small_pta(n=12, seed=5)
    bg = Background.from_binaries(pop["zeta"], pop["fk"], pop["e"], pop["inc"], SPAN, CAD)
    kw = dict(snr_threshold=3.0, timing_model="astrometric")
    largest = timing_bound_excess(pop, bg, pta, h_threshold=1e-16, **kw).max()
    (res,) = resolve_sweep(pop, bg, pta, h_thresholds=[1e-16], **kw)
    assert res.bound_excess == approx(largest, 1e-12)
    (full,) = resolve_sweep(pop, bg, pta, h_thresholds=[1e-16], bound_margin=np.inf, **kw)
    (harmonic,) = resolve_sweep(pop, bg, pta, h_thresholds=[1e-16], snr_threshold=3.0)
    assert np.isnan(full.bound_excess) and np.isnan(harmonic.bound_excess)
    with pytest.warns(TimingBoundWarning, match="harmonic bound"):
        (near,) = resolve_sweep(
            pop, bg, pta, h_thresholds=[1e-16], bound_margin=0.99 * largest / TIMING_BOUND_WARN, **kw
        )
    assert near.index.tolist() == full.index.tolist()
    with pytest.warns(TimingBoundWarning, match="resolved again"):
        (cut,) = resolve_sweep(pop, bg, pta, h_thresholds=[1e-16], bound_margin=0.1, **kw)
    assert cut.index.tolist() == full.index.tolist() and len(full.index) == 6
    assert cut.bound_excess >= TIMING_BOUND_WARN * 0.1


def test_for_array_regroups_the_noise_only():
    """TimingBatch.for_array: the batch of one array in another of the same pulsars with other noise
    (the SKA without its red noise) equals a batch built for it; a PTA of other pulsars is refused."""
    rng = np.random.default_rng(7)
    pta = small_pta(n=12, seed=3)
    sources = pd.DataFrame([source(v, e) for v, e in zip(10 ** rng.uniform(-0.5, 1.5, 8), rng.uniform(0, 0.9, 8))])
    batch = TimingBatch(sources, pta, timing_model="astrometric")
    white = pta.white_only()
    sh = powerlaw_background(pta).bin_psd()[1:]
    expected = TimingBatch(sources, white, timing_model="astrometric").snr2(sh)
    assert batch.for_array(white).snr2(sh) == approx(expected, 1e-13)
    assert batch.snr2(sh) == approx(TimingBatch(sources, pta, timing_model="astrometric").snr2(sh), 1e-13)
    with pytest.raises(ValueError, match="same span, cadence and pulsar positions"):
        batch.for_array(small_pta(n=12, seed=4))


def test_a_subset_keeps_the_pair_products_of_its_sources():
    """TimingBatch keeps its series' pair products (TimingGrid.pair_products) for the projected parts of
    every evaluation; a subset's are those of its own series, and the SNRs equal those computed from the
    series alone, bit for bit."""
    rng = np.random.default_rng(9)
    pta = small_pta(n=12, seed=3)
    sources = pd.DataFrame([source(v, e) for v, e in zip(10 ** rng.uniform(-0.5, 1.5, 9), rng.uniform(0, 0.9, 9))])
    batch = TimingBatch(sources, pta, timing_model="astrometric").subset(np.arange(9) % 3 != 1)
    grid, sh = batch.grid, powerlaw_background(pta).bin_psd()[1:]
    np.testing.assert_array_equal(batch.pair_products, grid.pair_products(batch.stacked))
    s = batch.stacked
    assert batch.pair_products.shape == (3,) + s.shape[2:]
    np.testing.assert_array_equal(batch.pair_products[1], s[0, 0] * s[1, 0] + s[0, 1] * s[1, 1])
    inverse = grid.inverse_noise(batch.white, batch.red, sh)
    from_series = batch._combine(grid.finish_gram(grid.projected_parts(batch.stacked, inverse)))
    np.testing.assert_array_equal(batch.snr2(sh), from_series)


def test_resolve_without_red_noise_shares_the_bounds_of_the_array_with_it():
    """Resolving an array and then the same pulsars without red noise reuses the bounds' candidates
    and transforms (memoised) and gives exactly what a fresh process gives."""
    from eccpta.resolve.iterate import clear_memos

    rng = np.random.default_rng(12)
    pop, pta = random_population(rng, 300, fk=(5e-10, 2e-8)), small_pta(n=12, seed=5)
    bg = Background.from_binaries(pop["zeta"], pop["fk"], pop["e"], pop["inc"], SPAN, CAD)
    kw = dict(snr_threshold=3.0, h_threshold=1e-16, timing_model="astrometric")
    resolve_sources(pop, bg, pta, **kw)
    shared = resolve_sources(pop, bg, pta.white_only(), **kw)
    clear_memos()
    fresh = resolve_sources(pop, bg, pta.white_only(), **kw)
    assert shared.index.tolist() == fresh.index.tolist() and fresh.index.size >= 3
    assert np.array_equal(shared.snr, fresh.snr)


def test_dirichlet_transform_equals_the_fft_of_the_series():
    """Including harmonics exactly on a Fourier mode, at zero frequency and above the Nyquist frequency."""
    from eccpta.signal.timing_snr import dirichlet_transform

    rng = np.random.default_rng(4)
    for n_t in (261, 262):
        j = np.arange(n_t)
        omega = np.r_[rng.uniform(0, 3, 3), 2 * np.pi * 7 / n_t, 2 * np.pi * (n_t + 3) / n_t, 0.0]
        phase, coef = rng.uniform(0, 6, 6), rng.normal(size=(4, 6))
        owner = np.array([0, 0, 1, 2, 2, 2]) if n_t % 2 else np.array([2, 0, 1, 2, 0, 2])  # any order of the pairs
        x = dirichlet_transform(coef, phase, omega, owner, 3, n_t)
        for c in range(3):
            for a in range(2):
                series = sum(
                    coef[a, p] * np.sin(phase[p] + omega[p] * j) + coef[a + 2, p] * np.cos(phase[p] + omega[p] * j)
                    for p in np.flatnonzero(owner == c)
                )
                expected = np.fft.rfft(series)
                assert np.abs(x[c, :, a] - expected).max() < 1e-12 * np.abs(expected).max()


def test_class_bound_bounds_the_exact_snr():
    """TimingBatch.snr2_bound (the lowest white level of each class, no red noise) >= snr2."""
    rng = np.random.default_rng(6)
    pta = PTA(
        rng.uniform(0, 2 * np.pi, 30),
        np.arcsin(rng.uniform(-1, 1, 30)),
        SPAN,
        CAD,
        rng.uniform(0.5e-7, 3e-7, 30),
        red_log10_A=np.where(np.arange(30) < 10, -14.5, np.nan),
        red_gamma=np.where(np.arange(30) < 10, 4.0, np.nan),
    )
    sources = pd.DataFrame([source(v, e) for v, e in zip(10 ** rng.uniform(-0.5, 1.5, 20), rng.uniform(0, 0.9, 20))])
    batch = TimingBatch(sources, pta, timing_model="astrometric")
    sh = powerlaw_background(pta).bin_psd()[1:]
    exact, bound = batch.snr2(sh), batch.snr2_bound(sh)
    assert np.all(bound >= exact * (1 - 1e-12)) and np.any(bound > 1.05 * exact)


def test_transmission_bounds_the_projected_power_of_a_sinusoid():
    """For sub-band frequencies, the fraction of a sinusoid's power left by the timing model in white
    noise never exceeds TimingGrid.transmission, whatever its phase."""
    grid = timing_grid(SPAN, CAD, "quadratic")
    q = np.linalg.qr(design_matrix(grid.t, SPAN, "quadratic"))[0]
    for f in np.linspace(0.01, 0.99, 23) / SPAN:
        for phase in np.linspace(0, np.pi, 7):
            s = np.sin(2 * np.pi * f * grid.t + phase)
            left = (s @ s - np.sum((q.T @ s) ** 2)) / (grid.t.size / 2)
            assert left <= grid.transmission(f) * (1 + 1e-9) + 1e-15
    assert grid.transmission(2.0 / SPAN) == 1.0


@pytest.mark.parametrize("block", [timing_snr.CHANGE_BLOCK, 1])
def test_self_exclusion_in_a_few_bins_equals_a_background_per_source(block, monkeypatch):
    """Also with one noise group per block of the changes' sums."""
    monkeypatch.setattr(timing_snr, "CHANGE_BLOCK", block)
    pta = small_pta()
    rng = np.random.default_rng(8)
    sources = pd.DataFrame([source(v, e) for v, e in zip(rng.uniform(0.5, 20, 5), rng.uniform(0, 0.8, 5))])
    batch = TimingBatch(sources, pta, timing_model="astrometric")
    sh = powerlaw_background(pta).bin_psd()[1:]
    owner = np.array([0, 0, 2, 3, 3, 3])
    bins = np.array([1, 4, 2, 3, 9, 40])
    own = sh[bins - 1] * rng.uniform(0.0, 0.9, bins.size)
    rows = np.tile(sh, (5, 1))
    rows[owner, bins - 1] = own
    assert batch.snr2_excluding(sh, owner, bins, own) == approx(batch.snr2(rows), 1e-10)
    shuffled = np.random.default_rng(9).permutation(owner.size)  # the changes in any order
    assert batch.snr2_excluding(sh, owner[shuffled], bins[shuffled], own[shuffled]) == approx(batch.snr2(rows), 1e-10)


def test_projected_gram_equals_the_dense_products():
    """TimingGrid.projected_gram of three series, for a common noise and a noise per source, against
    the products written out over the Fourier modes."""
    grid = timing_grid(SPAN, CAD, "astrometric")
    rng = np.random.default_rng(10)
    x = grid.transform(rng.normal(size=(4, 3, grid.t.size))).swapaxes(1, 2)  # (n_src, n_f, q)
    weights = rng.uniform(0.5, 2.0, (2, 4, grid.weights.size))
    for inverse in (weights[:, 0], weights):
        w = np.broadcast_to(inverse[:, None], weights.shape) if inverse.ndim == 2 else inverse
        raw = np.real(np.einsum("gsk,ska,skb->sgab", w, x.conj(), x))
        b = np.real(np.einsum("gsk,km,ska->sgma", w, grid.xm.conj(), x))
        a = np.real(np.einsum("gsk,km,kn->sgmn", w, grid.xm.conj(), grid.xm))
        expected = raw - np.einsum("sgma,sgmn,sgnb->sgab", b, np.linalg.inv(a), b)
        assert grid.projected_gram(x, inverse) == approx(expected, 1e-9)


def test_harmonic_bound_adds_the_harmonics_of_one_bin_coherently():
    """Sub-band eccentric sources (f_k T < 0.5): their harmonics in one bin are closer than 1/T and add
    coherently. With per-bin amplitude sums the bound of the exact astrometric SNR^2 holds in white
    noise for all 200 sources; summing their powers instead, it is exceeded several times."""
    from eccpta.signal.harmonic_terms import HarmonicTerms

    pta = small_pta(red=False, n=20)
    rng = np.random.default_rng(0)
    rows = [
        source(
            fk_t,
            e,
            l0=rng.uniform(0, 2 * np.pi),
            gamma=rng.uniform(0, 2 * np.pi),
            psi=rng.uniform(0, np.pi),
            inc=rng.uniform(0, np.pi),
        )
        for fk_t in np.linspace(0.05, 0.5, 10)
        for e in (0.3, 0.5, 0.7, 0.9)
        for _ in range(5)
    ]
    sources = pd.DataFrame(rows)
    terms = HarmonicTerms(sources, SPAN, CAD, harmonics_below_band=True)
    exact = TimingBatch(sources, pta, timing_model="astrometric").snr2()
    transmission = timing_grid(SPAN, CAD, "astrometric").transmission(terms.f)
    coherent = terms.snr2_bound(pta, np.zeros(terms.n.size), transmission=transmission, coherent_bins=True)
    powers = terms.snr2_bound(pta, np.zeros(terms.n.size), transmission=transmission)
    assert np.all(exact <= coherent)
    assert np.max(exact / powers) > 3


def test_timing_resolve_of_a_population_without_candidates():
    """No binary above h_th: nothing to resolve, in either bound (no error on the empty pair set)."""
    pta = small_pta()
    population = pd.DataFrame([source(2.0, 0.3)]).assign(h=1e-20)
    res = resolve_sources(
        population, powerlaw_background(pta), pta, snr_threshold=3.0, h_threshold=1e-17, timing_model="astrometric"
    )
    assert res.index.size == 0 and res.n_candidates == 0


def test_class_response_from_moments_equals_the_sum_over_pulsars():
    """HarmonicTerms._class_response: sum over a class's pulsars of (1 + n.p)^2 / 4, from the class's
    moments sum p and sum p p^T, equals the sum written out over every source-pulsar pair."""
    from eccpta.signal.geometry import unit_vector
    from eccpta.signal.harmonic_terms import HarmonicTerms, white_classes

    pta = small_pta(n=30)
    rng = np.random.default_rng(11)
    sources = pd.DataFrame(
        [source(2.0, 0.3, ra=rng.uniform(0, 2 * np.pi), dec=np.arcsin(rng.uniform(-1, 1))) for _ in range(15)]
    )
    terms = HarmonicTerms(sources, SPAN, CAD)
    classes = white_classes(pta.white_psd, 4)
    cos = unit_vector(sources["ra"], sources["dec"]) @ pta.unit_vectors.T
    direct = np.array([(0.25 * (1 + cos[:, members]) ** 2).sum(axis=1) for members in classes])
    assert terms._class_response(pta, classes) == approx(direct, 1e-12)


def test_signal_harmonics_equals_the_count_over_every_harmonic():
    """The search of signal_harmonics gives the number of n <= n_max(e) with floor(n f_k T) <= N
    counted over all of them, also at f_k T near an integer or a divisor of N, and n_max(e) with the
    harmonics above the Nyquist frequency; the unchecked form gives the same."""
    span, cadence = 10 * YR, 14 * DAY
    last = n_bins(span, cadence)
    rng = np.random.default_rng(8)
    fk_t = np.concatenate([10 ** rng.uniform(-1.5, np.log10(last), 3000), last / np.arange(1, 40), np.arange(1, 40.0)])
    for x, e in zip(fk_t, rng.choice([0.0, 0.01, 0.5, 0.9, 0.97], fk_t.size)):
        fk, n = x / span, np.arange(1, n_max(e) + 1)
        assert signal_harmonics(fk, e, span, cadence) == np.count_nonzero(np.floor(n * fk * span) <= last)
        assert signal_harmonics(fk, e, span, cadence, harmonics_above_nyquist=True) == n.size
        assert timing_snr.unchecked_signal_harmonics(fk, e, span, last) == signal_harmonics(fk, e, span, cadence)
    with pytest.raises(ValueError, match="e must lie"):
        signal_harmonics(1e-8, 1.0, span, cadence)
