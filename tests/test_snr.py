"""SNR: closed-form integrals (I17-I19, I12), white-noise consistency (I20), harmonic vs
brute-force time-domain SNR, the harmonic-set rule, and invariances."""

import numpy as np
import pytest
from helpers import approx
from scipy.integrate import quad

from eccpta.arrays.pta import PTA
from eccpta.constants import DAY, YR
from eccpta.signal import residuals
from eccpta.signal.amplitude import hc2_harmonic, mean_square_strain
from eccpta.signal.background import Background
from eccpta.signal.harmonics import n_max
from eccpta.signal.snr import (
    HarmonicTerms,
    NoHarmonicsWarning,
    SourceBatch,
    harmonic_integrals,
    harmonic_selection,
    snr,
    snr2_per_harmonic,
)

T30, DT = 30 * YR, 14 * DAY


def quad_integral(P, Q, x0, omega, span, offset):
    def s2(t):
        s = P * np.sin(x0 + omega * t) + Q * np.cos(x0 + omega * t)
        return (s - (P * np.sin(x0) + Q * np.cos(x0)) * offset) ** 2

    edges = np.linspace(0, span, int(np.ceil(omega * span / np.pi)) + 2)
    return sum(quad(s2, a, b, epsabs=0, epsrel=1e-13, limit=200)[0] for a, b in zip(edges[:-1], edges[1:]))


@pytest.mark.parametrize("nft", [0.05, 0.3, 0.8, 1.0, 3.7, 50.2])
@pytest.mark.parametrize("offset", [False, True])
def test_closed_form_matches_quadrature(nft, offset):
    """I17: the closed-form I_n (with and without the s(t0) offset) equals adaptive quadrature."""
    P, Q, x0, span = 1.3, -0.7, 2.1, 1.0
    omega = 2 * np.pi * nft / span
    closed = harmonic_integrals(
        np.array([P]), np.array([Q]), np.array([x0]), np.array([omega]), span, subtract_t0=offset
    )[0]
    assert closed == approx(quad_integral(P, Q, x0, omega, span, offset), rel=1e-12)


def test_limits_of_the_integral(rng):
    """I18: (a) |I/(R^2 T/2) - 1| <= 1/(2 pi n f T), tight; (b) n f T -> 0: I -> s(t0)^2 T;
    (c) integer n f T: I = R^2 T / 2 exactly."""
    m = 20_000
    P, Q, x0 = rng.normal(size=m), rng.normal(size=m), rng.uniform(0, 2 * np.pi, m)
    nft = rng.uniform(0.05, 20, m)
    omega = 2 * np.pi * nft
    I = harmonic_integrals(P, Q, x0, omega, 1.0)
    dev = np.abs(I / ((P**2 + Q**2) / 2) - 1) * np.pi * nft
    assert dev.max() <= 0.5 + 1e-12
    assert dev.max() > 0.49
    tiny = harmonic_integrals(P[:100], Q[:100], x0[:100], np.full(100, 2 * np.pi * 1e-4), 1.0)
    s0 = P[:100] * np.sin(x0[:100]) + Q[:100] * np.cos(x0[:100])
    big = np.abs(s0) > 0.5 * np.hypot(P[:100], Q[:100])  # relative slope correction <= 2 omega T
    np.testing.assert_allclose(tiny[big], s0[big] ** 2, rtol=2e-3)
    whole = harmonic_integrals(P[:100], Q[:100], x0[:100], 2 * np.pi * rng.integers(1, 40, 100).astype(float), 1.0)
    np.testing.assert_allclose(whole, (P[:100] ** 2 + Q[:100] ** 2) / 2, rtol=0, atol=1e-12)


def test_offset_doubles_the_power_on_average(rng):
    """I12: for n f T >> 1 the s(t0) offset raises I_n by 2 on average, within [1, 3]."""
    m = 20_000
    R, delta, x0 = 1.0, rng.uniform(0, 2 * np.pi, m), rng.uniform(0, 2 * np.pi, m)
    P, Q = R * np.cos(delta), R * np.sin(delta)
    omega = np.full(m, 2 * np.pi * 200.25)
    ratio = harmonic_integrals(P, Q, x0, omega, 1.0, subtract_t0=True) / harmonic_integrals(P, Q, x0, omega, 1.0)
    assert ratio.mean() == approx(2.0, abs=0.02)
    assert ratio.min() > 0.99 and ratio.max() < 3.01


def _one_pulsar(span):
    return PTA([0.7], [0.2], span, DT, 1e-7)


@pytest.mark.parametrize("fkt, bound", [(1.5, 0.5 / 1.5), (5.25, 0.5 / 5.25), (20.6, 0.5 / 20.6)])
def test_harmonic_orthogonality(fkt, bound):
    """I19: sum_n I_n / int (sum_n s_n)^2 -> 1 as f_k T grows: |r - 1| < 0.5/(f_k T)."""
    span = 1.0
    src = dict(zeta=1.0, fk=fkt / span, e=0.6, inc=0.9, psi=0.3, l0=1.2, gamma=0.5, ra=2.0, dec=0.4)
    t = np.linspace(0, span, 200_001)
    s = residuals(t, src, [0.7], [0.2])[0]
    total = np.sum((s[1:] ** 2 + s[:-1] ** 2) / 2 * np.diff(t))
    pta = PTA([0.7], [0.2], span, 1e-9, 1.0)
    n, snr2 = snr2_per_harmonic(src, pta, harmonics_below_band=True, harmonics_above_nyquist=True)
    ratio = snr2.sum() / (2 / pta.white_psd[0]) / total
    assert abs(ratio - 1) < bound


@pytest.mark.parametrize("ft", [3.0, 7.3, 20.0])
def test_white_noise_consistency(ft):
    """I20: (2/S_w) int s^2 dt = sum_i s(t_i)^2 / sigma^2 with S_w = PTA.white_psd (30 yr, 14 d)."""
    src = dict(zeta=1e-12, fk=ft / T30 / 2, e=0.0, inc=0.5, psi=0.2, l0=0.3, gamma=0.9, ra=1.0, dec=0.1)
    sigma = 1e-7
    toas = np.arange(int(T30 / DT)) * DT
    td = np.sum(residuals(toas, src, [2.0], [-0.3]) ** 2) / sigma**2
    t = np.linspace(0, toas[-1] + DT, 100_001)
    s = residuals(t, src, [2.0], [-0.3])[0]
    integral = np.sum((s[1:] ** 2 + s[:-1] ** 2) / 2 * np.diff(t))
    assert 2 / PTA([2.0], [-0.3], T30, DT, sigma).white_psd[0] * integral == approx(td, rel=2e-3)


@pytest.mark.parametrize("fkt, e", [(5.5, 0.0), (5.5, 0.3), (5.5, 0.7), (19.0, 0.5)])
def test_harmonic_snr_matches_time_domain(fkt, e, rng):
    """Harmonic SNR equals sqrt(sum_i s(t_i)^2 / sigma^2) on the TOAs within 2% for f_k T > 5."""
    ra, dec = rng.uniform(0, 2 * np.pi, 20), np.arcsin(rng.uniform(-1, 1, 20))
    pta = PTA(ra, dec, T30, DT, 1e-7)
    toas = np.arange(int(np.floor(T30 / DT))) * DT
    for _ in range(5):
        src = dict(
            zeta=1e-12,
            fk=fkt / T30,
            e=e,
            inc=rng.uniform(0, np.pi),
            psi=rng.uniform(0, np.pi),
            l0=rng.uniform(0, 2 * np.pi),
            gamma=rng.uniform(0, 2 * np.pi),
            ra=rng.uniform(0, 2 * np.pi),
            dec=np.arcsin(rng.uniform(-1, 1)),
        )
        n, _ = snr2_per_harmonic(src, pta)
        np.testing.assert_array_equal(n, np.arange(1, n_max(e) + 1))  # every emitted harmonic is in band
        td = np.sqrt(np.sum(residuals(toas, src, ra, dec) ** 2) / 1e-14)
        assert snr(src, pta) == approx(td, rel=0.02)


def test_harmonic_snr_is_not_time_domain_snr_below_one_cycle(rng):
    """For f_k T < 1 the harmonics are not orthogonal over the span: the harmonic sum (with the
    harmonics below 1/T switched on) misestimates the time-domain SNR by up to ~20%, in either
    direction (docs/equations.md §6, caveat i), never by a factor; by default those harmonics do not
    count at all."""
    ra, dec = rng.uniform(0, 2 * np.pi, 20), np.arcsin(rng.uniform(-1, 1, 20))
    pta = PTA(ra, dec, T30, DT, 1e-7)
    toas = np.arange(int(np.floor(T30 / DT))) * DT
    devs = []
    for _ in range(20):
        src = dict(
            zeta=1e-12,
            fk=0.3 / T30,
            e=0.6,
            inc=rng.uniform(0, np.pi),
            psi=rng.uniform(0, np.pi),
            l0=rng.uniform(0, 2 * np.pi),
            gamma=rng.uniform(0, 2 * np.pi),
            ra=rng.uniform(0, 2 * np.pi),
            dec=np.arcsin(rng.uniform(-1, 1)),
        )
        td = np.sqrt(np.sum(residuals(toas, src, ra, dec) ** 2) / 1e-14)
        devs.append(snr(src, pta, harmonics_below_band=True) / td - 1)
        assert snr(src, pta) < snr(src, pta, harmonics_below_band=True)
    assert min(devs) < -0.05 and max(devs) > 0.05 and np.max(np.abs(devs)) < 0.3


def test_sky_averaged_snr_normalisation(rng):
    """Per pulsar, <SNR_n^2> = T h_n^2 / (12 pi^2 f_n^2 S) over sky and orientation (I16 + Sect. 6)."""
    pta = PTA([1.0], [0.3], T30, DT, 1e-7)
    e, fk = 0.5, 10 / T30
    vals = []
    for _ in range(3000):
        src = dict(
            zeta=1e-12,
            fk=fk,
            e=e,
            inc=np.arccos(rng.uniform(-1, 1)),
            psi=rng.uniform(0, np.pi),
            l0=rng.uniform(0, 2 * np.pi),
            gamma=rng.uniform(0, 2 * np.pi),
            ra=rng.uniform(0, 2 * np.pi),
            dec=np.arcsin(rng.uniform(-1, 1)),
        )
        vals.append(snr(src, pta) ** 2)
    n = np.arange(1, 18)
    n = n[(n * fk * T30 >= 1) & (n * fk * T30 < pta.n_bins + 1)]
    expected = np.sum(T30 * mean_square_strain(1e-12, fk, e, n) / (12 * np.pi**2 * (n * fk) ** 2 * pta.white_psd[0]))
    assert np.mean(vals) == approx(expected, rel=0.05)


def test_harmonic_set_rule():
    """A harmonic counts iff 1 <= floor(n f_k T) <= N; the switches add bin 0 and bins > N."""
    bins = np.array([0, 1, 5, 390, 391, 1000])
    np.testing.assert_array_equal(harmonic_selection(bins, 390), [0, 1, 1, 1, 0, 0])
    np.testing.assert_array_equal(harmonic_selection(bins, 390, below_band=True), [1, 1, 1, 1, 0, 0])
    np.testing.assert_array_equal(harmonic_selection(bins, 390, above_nyquist=True), [0, 1, 1, 1, 1, 1])
    pta = _one_pulsar(T30)
    src = dict(zeta=1e-12, fk=0.4 / T30, e=0.5, inc=0.3, psi=0.2, l0=0.1, gamma=0.4, ra=0.5, dec=0.2)
    n, _ = snr2_per_harmonic(src, pta)
    np.testing.assert_array_equal(n, np.arange(3, 18))  # n = 1, 2 have n f_k T < 1
    src_hi = dict(src, fk=300 / T30)
    n_hi, _ = snr2_per_harmonic(src_hi, pta)
    np.testing.assert_array_equal(n_hi, [1])  # 2 f_k T = 600 > N = 390
    with pytest.warns(NoHarmonicsWarning):
        assert snr2_per_harmonic(dict(src, fk=0.01 / T30), pta)[0].size == 0


def test_invariances_and_scaling(source, white_pta):
    base = snr(source, white_pta)
    assert base > 0
    for key, shift in (("psi", np.pi), ("gamma", np.pi), ("l0", 2 * np.pi)):
        assert snr(dict(source, **{key: source[key] + shift}), white_pta) == approx(base, rel=1e-10)
    assert snr(dict(source, zeta=3 * source["zeta"]), white_pta) == approx(3 * base, rel=1e-12)


def test_background_lowers_snr_and_must_match_the_array(source, white_pta):
    bg = Background.from_binaries([1e-10], [source["fk"]], [source["e"]], [0.3], white_pta.span, white_pta.cadence)
    assert snr(source, white_pta, bg) < snr(source, white_pta)
    assert snr(source, white_pta, bg, background_psd="variance_preserving") < snr(source, white_pta)
    other = Background.empty(30 * YR, white_pta.cadence)
    with pytest.raises(ValueError, match="does not belong"):
        snr(source, white_pta, other)
    with pytest.raises(ValueError, match="background_psd"):
        snr(source, white_pta, bg, background_psd="mean")


def test_offset_switch_raises_snr(source, white_pta):
    """The paper's literal s(t0) offset adds power (I12) for a source with many cycles."""
    src = dict(source, fk=20 / white_pta.span)
    assert snr(src, white_pta, subtract_t0=True) > snr(src, white_pta)


@pytest.mark.parametrize("nft", [0.5, 1.0, 2.0, 5.0])
def test_timing_fit_absorbs_harmonics_below_one_cycle(nft, rng):
    """I21: a least-squares quadratic (1, t, t^2) timing fit leaves of a circular source's residual
    (f_2 T = nft) the SNR^2 of the harmonic sum times 1 - sum_k c_k^2 / int s^2, c_k its projections on
    the first three Legendre polynomials (Gauss-Legendre); below one cycle that is ~1 %, which is why
    such harmonics do not count by default."""
    pta = _one_pulsar(T30)
    toas = np.arange(int(T30 / DT)) * DT
    design = np.vander(toas / T30, 3)
    x, w = np.polynomial.legendre.leggauss(64)
    legendre = np.array([np.sqrt(2 * k + 1) * np.polynomial.legendre.Legendre.basis(k)(x) for k in range(3)])
    for _ in range(3):
        src = dict(
            zeta=1e-12,
            fk=nft / (2 * T30),
            e=0.0,
            inc=rng.uniform(0, np.pi),
            psi=rng.uniform(0, np.pi),
            l0=rng.uniform(0, 2 * np.pi),
            gamma=rng.uniform(0, 2 * np.pi),
            ra=rng.uniform(0, 2 * np.pi),
            dec=0.2,
        )
        s = residuals(toas, src, pta.psr_ra, pta.psr_dec)[0]
        post_fit = np.sum((s - design @ np.linalg.lstsq(design, s, rcond=None)[0]) ** 2) / pta.sigma_w[0] ** 2
        s_gl = residuals(T30 * (x + 1) / 2, src, pta.psr_ra, pta.psr_dec)[0]
        fraction = 1 - np.sum((legendre @ (w / 2 * s_gl)) ** 2) / np.sum(w / 2 * s_gl**2)
        assert post_fit == approx(snr(src, pta, harmonics_below_band=True) ** 2 * fraction, rel=0.03)
        assert (snr(src, pta) > 0) == (nft >= 1)
        assert fraction < 0.02 if nft < 1 else fraction > 0.05


def test_batch_equals_single_source_snr(rng):
    """SourceBatch over many sources (noise groups, flattened pairs) equals per-source snr()."""
    n = 30
    ra, dec = rng.uniform(0, 2 * np.pi, n), np.arcsin(rng.uniform(-1, 1, n))
    red = np.where(rng.random(n) < 0.3, rng.uniform(-15, -14, n), np.nan)
    sigma = np.where(rng.random(n) < 0.5, 1e-7, 3e-7)
    pta = PTA(ra, dec, T30, DT, sigma, red_log10_A=red, red_gamma=np.where(np.isfinite(red), 4.5, np.nan))
    m = 12
    sources = {
        "zeta": 10 ** rng.uniform(-11, -9, m),
        "fk": 10 ** rng.uniform(-9.5, -7.5, m),
        "e": rng.uniform(0, 0.9, m),
        "inc": rng.uniform(0, np.pi, m),
        "psi": rng.uniform(0, np.pi, m),
        "l0": rng.uniform(0, 2 * np.pi, m),
        "gamma": rng.uniform(0, 2 * np.pi, m),
        "ra": rng.uniform(0, 2 * np.pi, m),
        "dec": np.arcsin(rng.uniform(-1, 1, m)),
    }
    for kwargs in ({}, {"subtract_t0": True, "harmonics_below_band": True}):
        batch = SourceBatch(sources, pta, **kwargs)
        single = [snr({k: v[j] for k, v in sources.items()}, pta, **kwargs) ** 2 for j in range(m)]
        np.testing.assert_allclose(batch.snr2(), single, rtol=1e-10)


def test_snr2_bound_is_attained_by_a_face_on_circular_source():
    """Face-on and circular, over whole cycles, I_n = lambda |F|^2 exactly (circular polarisation), and
    |F|^2 = (1 + n.p)^2 / 4: with one white level the bound is the SNR^2 itself (times 1 + 1e-9)."""
    pta = PTA([0.3, 2.0, 4.1], [0.5, -0.2, 1.0], T30, DT, 1e-7)
    src = {
        k: [v]
        for k, v in dict(zeta=1e-12, fk=10 / T30, e=0.0, inc=0.0, psi=0.4, l0=1.0, gamma=0.3, ra=1.0, dec=0.2).items()
    }
    batch = SourceBatch(src, pta)
    assert batch.snr2_bound(pta)[0] == approx(batch.snr2()[0] * (1 + 1e-9), rel=1e-9)


def test_two_source_batch_equals_single_source_snr(rng):
    """Two sources of different e (a batch of one takes another path to its Bessel terms)."""
    pta = PTA(rng.uniform(0, 2 * np.pi, 8), np.arcsin(rng.uniform(-1, 1, 8)), T30, DT, 1e-7)
    sources = {k: v[:2] for k, v in _random_sources(rng, 2).items()}
    sources["e"] = np.array([0.2, 0.7])
    single = [snr({k: v[j] for k, v in sources.items()}, pta) ** 2 for j in range(2)]
    np.testing.assert_allclose(SourceBatch(sources, pta).snr2(), single, rtol=1e-12)


def test_batch_subset_keeps_the_selected_sources(rng):
    pta = PTA(rng.uniform(0, 2 * np.pi, 10), np.arcsin(rng.uniform(-1, 1, 10)), T30, DT, 1e-7)
    m = 8
    sources = {
        "zeta": 10 ** rng.uniform(-11, -9, m),
        "fk": 10 ** rng.uniform(-9.5, -7.5, m),
        "e": rng.uniform(0, 0.9, m),
        "inc": rng.uniform(0, np.pi, m),
        "psi": rng.uniform(0, np.pi, m),
        "l0": rng.uniform(0, 2 * np.pi, m),
        "gamma": rng.uniform(0, 2 * np.pi, m),
        "ra": rng.uniform(0, 2 * np.pi, m),
        "dec": np.arcsin(rng.uniform(-1, 1, m)),
    }
    batch = SourceBatch(sources, pta)
    keep = np.array([True, False, True, True, False, False, True, False])
    sub = batch.subset(keep)
    np.testing.assert_allclose(sub.snr2(), batch.snr2()[keep], rtol=1e-13)
    np.testing.assert_allclose(
        sub.snr2(), SourceBatch({k: v[keep] for k, v in sources.items()}, pta).snr2(), rtol=1e-13
    )


def _random_sources(rng, m):
    return {
        "zeta": 10 ** rng.uniform(-11, -9, m),
        "fk": 10 ** rng.uniform(-9.7, -7.5, m),
        "e": rng.uniform(0, 0.9, m),
        "inc": rng.uniform(0, np.pi, m),
        "psi": rng.uniform(0, np.pi, m),
        "l0": rng.uniform(0, 2 * np.pi, m),
        "gamma": rng.uniform(0, 2 * np.pi, m),
        "ra": rng.uniform(0, 2 * np.pi, m),
        "dec": np.arcsin(rng.uniform(-1, 1, m)),
    }


@pytest.mark.parametrize("kwargs", [{}, {"subtract_t0": True, "harmonics_below_band": True}])
def test_snr2_bound_is_an_upper_bound_and_not_loose(rng, kwargs):
    """HarmonicTerms.snr2_bound >= the exact SNR^2 (red noise, several white levels, a background),
    within a factor a few of it (its use: dropping hopeless candidates cheaply)."""
    n = 40
    red = np.where(rng.random(n) < 0.3, rng.uniform(-15, -14, n), np.nan)
    sigma = 10 ** rng.uniform(-7.5, -6, n)
    pta = PTA(
        rng.uniform(0, 2 * np.pi, n),
        np.arcsin(rng.uniform(-1, 1, n)),
        T30,
        DT,
        sigma,
        red_log10_A=red,
        red_gamma=np.where(np.isfinite(red), 4.5, np.nan),
    )
    sources = _random_sources(rng, 200)
    batch = SourceBatch(sources, pta, **kwargs)
    sh = 10 ** rng.uniform(-13, -11, batch.n.size)
    for level in (None, sh):
        exact, bound = batch.snr2(level), batch.snr2_bound(pta, level)
        assert np.all(bound >= exact)
        assert np.median(bound / exact) < 10
    # one white level: a single class, and the sky part of the bound alone (|F|^2 >= F.M.F / lambda)
    white = PTA(pta.psr_ra, pta.psr_dec, T30, DT, 1e-7)
    wb = SourceBatch(sources, white, **kwargs)
    assert np.all(wb.snr2_bound(white) >= wb.snr2())


@pytest.mark.parametrize("coherent", [False, True])
def test_pattern_bound_lies_between_the_exact_snr_and_the_eigenvalue_bound(rng, coherent):
    """snr2_bound(patterns=True), each class's I_n summed over its pulsars exactly: >= the exact SNR^2
    (several white levels and a background), <= the lambda_max |F|^2 bound, strictly below it for most
    sources (only circular polarisation attains lambda_max), and equal to the SNR^2 for a face-on
    circular source in pulsars of one white level."""
    n = 40
    pta = PTA(rng.uniform(0, 2 * np.pi, n), np.arcsin(rng.uniform(-1, 1, n)), T30, DT, 10 ** rng.uniform(-7.5, -6, n))
    batch = SourceBatch(_random_sources(rng, 200), pta, harmonics_below_band=True)
    sh = 10 ** rng.uniform(-13, -11, batch.n.size)
    exact = batch.snr2(sh)
    patterns = batch.snr2_bound(pta, sh, coherent_bins=coherent, patterns=True)
    eigen = batch.snr2_bound(pta, sh, coherent_bins=coherent)
    assert np.all(patterns >= exact) and np.all(patterns <= eigen * (1 + 1e-12))
    assert np.mean(patterns < 0.95 * eigen) > 0.5
    face_on = {
        k: [v]
        for k, v in dict(zeta=1e-12, fk=10 / T30, e=0.0, inc=0.0, psi=0.4, l0=1.0, gamma=0.3, ra=1.0, dec=0.2).items()
    }
    white = PTA([0.3, 2.0, 4.1], [0.5, -0.2, 1.0], T30, DT, 1e-7)
    one = SourceBatch(face_on, white)
    assert one.snr2_bound(white, patterns=True)[0] == approx(one.snr2()[0] * (1 + 1e-9), rel=1e-9)
    with pytest.raises(ValueError, match="patterns=True needs the integrals"):
        batch.snr2_bound(pta, sh, patterns=True, integrals=False)


def _largest_eigenvalue(terms):
    b0, b1, b2 = terms.basis
    return (b0 + b2) / 2 + np.sqrt(((b0 - b2) / 2) ** 2 + b1**2 / 4)


@pytest.mark.parametrize("subtract_t0", [False, True])
def test_integral_bound_bounds_the_integrals_from_f_T_0_1_to_100(rng, subtract_t0):
    """HarmonicTerms.integral_bound (no integrals) >= the largest eigenvalue of each pair's I_n, for
    spans of 0.1 to 100 orbits and any phase; its median excess stays below a factor 4; and so the
    SNR^2 bound without the integrals bounds the one with them."""
    sources = _random_sources(rng, 300)
    sources["fk"] = 10 ** rng.uniform(-1, 2, 300) / T30
    terms = HarmonicTerms(sources, T30, DT, subtract_t0=subtract_t0, harmonics_below_band=True)
    ratio = terms.integral_bound() / _largest_eigenvalue(terms)
    assert ratio.min() >= 1 - 1e-12 and np.median(ratio) < 4
    pta = PTA(
        rng.uniform(0, 2 * np.pi, 20), np.arcsin(rng.uniform(-1, 1, 20)), T30, DT, 10 ** rng.uniform(-7.5, -6, 20)
    )
    sh = 10 ** rng.uniform(-13, -11, terms.n.size)
    for coherent in (False, True):
        exact = terms.snr2_bound(pta, sh, coherent_bins=coherent)
        assert np.all(terms.snr2_bound(pta, sh, coherent_bins=coherent, integrals=False) >= exact)


def test_integral_bound_of_a_face_on_circular_source():
    """Face-on and circular, the two polarisations carry equal power: the coefficients' squared norm
    is twice the largest a_n^2 / |F|^2, which over whole cycles is the largest eigenvalue over T/2;
    with tau = (T + 1/omega) / 2 the bound is 2 (1 + 1 / (omega T)) times the eigenvalue."""
    src = {k: [v] for k, v in dict(zeta=1e-12, fk=10 / T30, e=0.0, inc=0.0, psi=0.4, l0=1.0, gamma=0.3).items()}
    terms = HarmonicTerms({**src, "ra": [1.0], "dec": [0.2]}, T30, DT)
    n2 = terms.n == 2  # the only harmonic of a circular orbit
    omega = 2 * np.pi * terms.f[n2]
    ratio = terms.integral_bound()[n2] / _largest_eigenvalue(terms)[n2]
    np.testing.assert_allclose(ratio, 2 * (1 + 1 / (omega * T30)), rtol=1e-9)


def test_harmonic_terms_strain_and_from_terms(rng):
    """HarmonicTerms.hc2 equals hc2_harmonic per pair; a SourceBatch made from terms equals a direct one."""
    pta = PTA(rng.uniform(0, 2 * np.pi, 10), np.arcsin(rng.uniform(-1, 1, 10)), T30, DT, 1e-7)
    sources = _random_sources(rng, 20)
    terms = HarmonicTerms(sources, pta.span, pta.cadence, harmonics_below_band=True)
    k = terms.source
    expect = hc2_harmonic(sources["zeta"][k], sources["fk"][k], sources["e"][k], sources["inc"][k], terms.n, T30)
    np.testing.assert_allclose(terms.hc2, expect, rtol=1e-12)
    keep = rng.random(20) < 0.5
    direct = SourceBatch({key: v[keep] for key, v in sources.items()}, pta, harmonics_below_band=True)
    np.testing.assert_allclose(SourceBatch.from_terms(terms.subset(keep), pta).snr2(), direct.snr2(), rtol=1e-13)
    other = PTA(pta.psr_ra, pta.psr_dec, T30 / 3, DT, 1e-7)
    with pytest.raises(ValueError, match="terms made for span"):
        SourceBatch.from_terms(terms, other)
