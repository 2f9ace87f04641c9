"""The PTA container: arguments kept as attributes, noise PSD shape, validation."""

import numpy as np
import pytest
from helpers import approx

from eccpta.arrays.pta import PTA
from eccpta.constants import DAY, YR


def test_attributes_and_white_psd():
    pta = PTA([0.1, 2.0, 4.0], [0.0, 0.5, -1.0], 30 * YR, 14 * DAY, [1e-7, 2e-7, 5e-8])
    np.testing.assert_array_equal(pta.psr_ra, [0.1, 2.0, 4.0])
    np.testing.assert_array_equal(pta.psr_dec, [0.0, 0.5, -1.0])
    assert pta.span == 30 * YR and pta.cadence == 14 * DAY and pta.n_psr == 3
    np.testing.assert_allclose(pta.white_psd, 2 * 14 * DAY * np.array([1e-7, 2e-7, 5e-8]) ** 2)
    assert pta.n_bins == 390 and pta.f_nyquist == approx(4.1336e-7, rel=1e-4)
    assert np.all(np.isnan(pta.red_log10_A)) and not pta.has_red_noise.any()
    np.testing.assert_allclose(np.linalg.norm(pta.unit_vectors, axis=1), 1.0)


def test_noise_psd_adds_red_noise_only_where_present():
    pta = PTA([0.1, 2.0], [0.0, 0.5], 10 * YR, 14 * DAY, 1e-7, red_log10_A=[-14.0, np.nan], red_gamma=[4.0, np.nan])
    f = np.array([1e-9, 1e-8])
    psd = pta.noise_psd(f)
    assert psd.shape == (2, 2)
    np.testing.assert_allclose(psd[1], pta.white_psd[1])
    red = 1e-28 / (12 * np.pi**2) * (f * YR) ** -4.0 * YR**3
    np.testing.assert_allclose(psd[0], pta.white_psd[0] + red, rtol=1e-12)
    white = pta.white_only()
    np.testing.assert_allclose(white.noise_psd(f), pta.white_psd[:, None] * np.ones((1, 2)))
    sub = pta.subset([0])
    assert sub.n_psr == 1 and sub.red_log10_A[0] == -14.0


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(span=-1.0), "span must"),
        (dict(cadence=0.0), "cadence must"),
        (dict(sigma_w=[1e-7]), "sigma_w has shape"),
        (dict(sigma_w=-1e-7), "sigma_w must"),
        (dict(psr_dec=[0.0, 3.0]), "psr_dec must lie"),
        (dict(red_log10_A=[-14.0, -14.0], red_gamma=[4.0, np.nan]), "red_log10_A and red_gamma"),
        (dict(cadence=20 * YR), "cadence .* must be shorter"),
    ],
)
def test_bad_arguments_are_named(kwargs, match):
    args = dict(psr_ra=[0.1, 0.2], psr_dec=[0.0, 0.3], span=10 * YR, cadence=14 * DAY, sigma_w=1e-7)
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        PTA(**args)


def test_noise_psd_needs_positive_frequencies():
    pta = PTA([0.1], [0.0], 10 * YR, 14 * DAY, 1e-7)
    with pytest.raises(ValueError, match="f > 0"):
        pta.noise_psd([0.0, 1e-9])


def test_merge_defaults_names_unknown_keys():
    from eccpta.validation import merge_defaults

    defaults = {"a": 1, "b": {"x": 1, "y": 2}}
    assert merge_defaults({"b": {"y": 5}}, defaults, "sec") == {"a": 1, "b": {"x": 1, "y": 5}}
    assert merge_defaults(None, defaults, "sec") == defaults
    with pytest.raises(ValueError, match=r"unknown sec keys: \['c'\]"):
        merge_defaults({"c": 1}, defaults, "sec")
    with pytest.raises(ValueError, match=r"unknown sec.b keys: \['z'\]"):
        merge_defaults({"b": {"z": 1}}, defaults, "sec")
