"""Backgrounds the user gives: the checks of Background's bins, Background.from_spectrum against the
binned background of a population whose expected spectrum is known in closed form, and the warning when no
harmonic of a source counts (NoHarmonicsWarning), which the study's batch resolve loop never emits."""

import warnings

import numpy as np
import pandas as pd
import pytest
from helpers import approx

from eccpta.arrays.pta import PTA
from eccpta.constants import DAY, YR
from eccpta.fisher import fisher_matrix
from eccpta.resolve.iterate import resolve_one_at_a_time, resolve_sources
from eccpta.signal.amplitude import threshold_amplitude
from eccpta.signal.background import Background
from eccpta.signal.snr import NoHarmonicsWarning
from eccpta.snr import snr, snr2_per_harmonic

SPAN, CAD = 10 * YR, 14 * DAY
N1 = int(np.floor(SPAN / (2 * CAD)))  # N + 1 = 130 bins


def small_pta(n=6, seed=2):
    rng = np.random.default_rng(seed)
    return PTA(rng.uniform(0, 2 * np.pi, n), np.arcsin(rng.uniform(-1, 1, n)), SPAN, CAD, rng.uniform(1e-7, 3e-7, n))


# ------------------------------------------------------------------------------------ constructor checks


@pytest.mark.parametrize(
    "kwargs,error,fragments",
    [
        (dict(hc2=np.ones(N1 - 1)), ValueError, ["hc2", f"N + 1 = {N1}", f"({N1 - 1},)"]),
        (dict(hc2=np.ones(N1 + 1)), ValueError, ["hc2", f"N + 1 = {N1}"]),
        (dict(hc2=-np.ones(N1)), ValueError, ["hc2", ">= 0", f"N + 1 = {N1}"]),
        (dict(hc2=np.r_[np.ones(N1 - 1), np.nan]), ValueError, ["hc2", "finite", f"bin {N1 - 1}"]),
        (dict(hc2=np.ones(N1), sh_vp=np.ones(3)), ValueError, ["sh_vp", f"N + 1 = {N1}"]),
        (dict(hc2=np.ones(N1), sh_vp=-np.ones(N1)), ValueError, ["sh_vp", ">= 0"]),
        (dict(hc2="abc"), TypeError, ["hc2", f"N + 1 = {N1}"]),
        (dict(hc2=np.ones(N1), span=3 * CAD), ValueError, ["four cadences"]),
    ],
)
def test_background_checks_its_bins(kwargs, error, fragments):
    args = {"span": SPAN, "cadence": CAD, **kwargs}
    with pytest.raises(error) as err:
        Background(**args)
    for fragment in fragments:
        assert fragment in str(err.value)


def test_lists_are_converted_and_sh_vp_is_derived():
    centres = (np.arange(N1) + 0.5) / SPAN
    hc2 = list(1e-30 * (centres * YR) ** (-4 / 3))
    bg = Background(SPAN, CAD, hc2)
    assert isinstance(bg.hc2, np.ndarray) and bg.hc2.dtype == float
    np.testing.assert_array_equal(bg.sh_vp, bg.bin_psd("bin_centre"))
    src = dict(zeta=3e-12, fk=3.3 / SPAN, e=0.4, inc=1.1, psi=0.4, l0=2.3, gamma=0.8, ra=4.0, dec=-0.5)
    pta = small_pta()
    with_bg = snr(src, pta, bg, background_psd="variance_preserving")
    assert with_bg == approx(snr(src, pta, bg), 1e-14)
    assert with_bg < 0.99 * snr(src, pta)  # the background counts in either mode


# ------------------------------------------------------------------------------------ from_spectrum


def circular_population(n_binaries=400_000, beta=8 / 3, x_lo=1.0, x_hi=11.0, zeta=1e-13, inc=0.7):
    """Circular binaries with dN/dln f_2 = K f_2^-beta on [x_lo, x_hi]/T, f_2 at stratified quantiles (so the
    binned sums are quadratures of the continuum), and their expected h_c^2(f) = K f^-beta h^2(f) with
    h^2 = 4 (A^2 + B^2)/2 zeta^2 (pi f)^(4/3) (docs/equations.md §5a at n = 2, g(2, 0) = 1)."""
    lo, hi = (x_lo / SPAN) ** -beta, (x_hi / SPAN) ** -beta
    u = (np.arange(n_binaries) + 0.5) / n_binaries
    f2 = (lo - u * (lo - hi)) ** (-1 / beta)
    k = n_binaries * beta / (lo - hi)
    c = np.cos(inc)
    orientation = ((1 + c**2) ** 2 + 4 * c**2) / 2

    def hc(f):
        f = np.asarray(f, dtype=float)
        inside = (f >= x_lo / SPAN) & (f <= x_hi / SPAN)
        return np.where(inside, np.sqrt(k * f**-beta * 4 * orientation * zeta**2 * (np.pi * f) ** (4 / 3)), 0.0)

    ones = np.ones(n_binaries)
    return Background.from_binaries(zeta * ones, f2 / 2, 0 * ones, inc * ones, SPAN, CAD), hc


def test_from_spectrum_equals_the_binned_population_within_the_binning_error():
    binned, hc = circular_population()
    spectrum = Background.from_spectrum(hc, SPAN, CAD)
    i = np.arange(1, 11)  # >= 1200 binaries per bin
    centres = (i + 0.5) / SPAN
    assert spectrum.hc2[i] == approx(hc(centres) ** 2, 1e-12)
    # the population's bin i is the bin average of h_c^2 (~ f^(-4/3)): T int f^(-4/3) df in closed form
    a = hc(centres) ** 2 * centres ** (4 / 3)
    average = a * SPAN * 3 * ((i / SPAN) ** (-1 / 3) - ((i + 1) / SPAN) ** (-1 / 3))
    assert binned.hc2[i] == approx(average, 2e-3)
    ratio = spectrum.hc2[i] / binned.hc2[i]
    assert ratio == approx(hc(centres) ** 2 / average, 2e-3)  # centre / average: -5.9% in bin 1, 0.1% by bin 10
    assert ratio[0] == approx(0.941, 1e-3) and abs(ratio[9] - 1) < 3e-3
    # the variance-preserving PSD is the bin average of the continuum PSD in both
    assert spectrum.sh_vp[i] == approx(binned.sh_vp[i], 2e-3)
    assert np.all(spectrum.hc2[12:] == 0) and np.all(binned.hc2[12:] == 0)


def test_from_spectrum_samples_are_interpolated_log_log_and_zero_outside():
    f = np.array([1.0, 4.0, 16.0]) / SPAN
    hc = 1e-15 * (f * SPAN) ** np.array([-2 / 3, -2 / 3, -1.0]) * np.array([1, 1, 4 ** (1 / 3)])
    bg = Background.from_spectrum((f, hc), SPAN, CAD)
    centres = (np.arange(N1) + 0.5) / SPAN
    power_law = 1e-15 * (centres * SPAN) ** (-2 / 3)
    assert bg.hc2[1:4] == approx(power_law[1:4] ** 2, 1e-12)
    assert bg.hc2[0] == 0 and np.all(bg.hc2[16:] == 0)
    with pytest.raises(ValueError, match="increasing"):
        Background.from_spectrum((f[::-1], hc), SPAN, CAD)
    with pytest.raises(ValueError, match="finite and >= 0"):
        Background.from_spectrum(lambda x: -np.ones_like(x), SPAN, CAD)


# ------------------------------------------------------------------------------------ no silent zeros

SUB_BAND = dict(zeta=3e-12, fk=0.08 / SPAN, e=0.1, inc=1.1, psi=0.4, l0=2.3, gamma=0.8, ra=4.0, dec=-0.5)


def test_snr_warns_when_no_harmonic_counts():
    pta = small_pta()
    with pytest.warns(NoHarmonicsWarning, match="no harmonic of the source counts"):
        assert snr(SUB_BAND, pta) == 0.0
    with pytest.warns(NoHarmonicsWarning, match="harmonics_below_band=False"):
        n, snr2 = snr2_per_harmonic(SUB_BAND, pta)
    assert n.size == 0 and snr2.size == 0
    with pytest.warns(NoHarmonicsWarning, match="Fisher matrix"):
        assert not fisher_matrix(SUB_BAND, pta)[0].any()
    above = {**SUB_BAND, "fk": 200.0 / SPAN, "e": 0.0}  # f_2 beyond the last bin
    with pytest.warns(NoHarmonicsWarning, match="timing_model='quadratic'"):
        assert snr(above, pta, timing_model="quadratic") == 0.0
    with warnings.catch_warnings():
        warnings.simplefilter("error", NoHarmonicsWarning)
        assert snr(SUB_BAND, pta, harmonics_below_band=True) > 0
        assert snr(SUB_BAND, pta, timing_model="quadratic") > 0


def test_resolve_loop_emits_no_warning_for_sub_band_candidates():
    rng = np.random.default_rng(1)
    m = 300
    sub = np.arange(m) >= m // 2  # half the candidates with every harmonic below 1/T
    fk = np.where(
        sub, 10 ** rng.uniform(-10.5, np.log10(0.9 / (8 * SPAN)), m), 10 ** rng.uniform(-9, np.log10(2e-8), m)
    )
    pop = pd.DataFrame(
        dict(
            zeta=10 ** rng.uniform(-12, -9.8, m), fk=fk, e=rng.uniform(0, 0.1, m),
            inc=np.arccos(rng.uniform(-1, 1, m)), psi=rng.uniform(0, np.pi, m), l0=rng.uniform(0, 2 * np.pi, m),
            gamma=rng.uniform(0, 2 * np.pi, m), ra=rng.uniform(0, 2 * np.pi, m), dec=np.arcsin(rng.uniform(-1, 1, m)),
        )
    )  # fmt: skip
    pop["h"] = threshold_amplitude(pop["zeta"], pop["fk"])
    pta = PTA(rng.uniform(0, 2 * np.pi, 20), np.arcsin(rng.uniform(-1, 1, 20)), SPAN, CAD, 1e-7)
    bg = Background.from_binaries(pop["zeta"], pop["fk"], pop["e"], pop["inc"], SPAN, CAD)
    with warnings.catch_warnings():
        warnings.simplefilter("error", NoHarmonicsWarning)
        res = resolve_sources(pop, bg, pta, snr_threshold=5.0, h_threshold=1e-16)
        reference = resolve_one_at_a_time(pop, bg, pta, snr_threshold=5.0, h_threshold=1e-16)
    assert sorted(res.index.tolist()) == reference and len(reference) >= 3
    assert not sub[reference].any()
