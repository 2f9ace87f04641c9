"""Study settings: the convention presets, explicit switches overriding them, the low-level
functions keeping the physics, and bad values named."""

import dataclasses
from pathlib import Path

import numpy as np
import pytest
import yaml

from eccpta.schema import schema_defaults
from eccpta.settings import (
    CONVENTION_PRESETS,
    StudySettings,
    resolve_settings,
    signal_settings,
)
from eccpta.signal.snr import snr, snr2_per_harmonic
from eccpta.signal.waveform import residuals

ROOT = Path(__file__).resolve().parents[1]


def test_presets_bundle_the_switches():
    paper = signal_settings({"signal": {"conventions": "paper"}})
    corrected = signal_settings({"signal": {"conventions": "corrected"}})
    timing = signal_settings({"signal": {"conventions": "timing"}})
    assert paper.snr_conventions == {
        "subtract_t0": True,
        "harmonics_below_band": True,
        "harmonics_above_nyquist": False,
        "timing_model": None,
    }
    assert corrected.snr_conventions == {
        "subtract_t0": False,
        "harmonics_below_band": False,
        "harmonics_above_nyquist": False,
        "timing_model": None,
    }
    assert timing.snr_conventions == {
        "subtract_t0": False,
        "harmonics_below_band": True,
        "harmonics_above_nyquist": False,
        "timing_model": "astrometric",
    }
    assert signal_settings().conventions == "corrected" == schema_defaults("signal")["conventions"]
    # an explicit switch overrides the preset; the argument overrides the config's preset
    mixed = signal_settings({"signal": {"conventions": "paper", "harmonics_below_band": False}})
    assert (mixed.subtract_t0, mixed.harmonics_below_band) == (True, False)
    assert mixed.with_conventions("corrected").harmonics_below_band is False
    quadratic = signal_settings({"signal": {"conventions": "timing", "timing_model": "quadratic"}})
    assert quadratic.timing_model == "quadratic"
    assert signal_settings({"signal": {"conventions": "paper"}}, "corrected") == corrected
    assert signal_settings({"signal": {"conventions": "paper"}}).with_conventions("corrected") == corrected
    assert set(CONVENTION_PRESETS) == {"paper", "corrected", "timing"}


def test_study_config_uses_the_paper_preset_and_schema_defaults_agree():
    config = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    assert config["signal"]["conventions"] == "paper"
    assert signal_settings(config).subtract_t0 and signal_settings(config).harmonics_below_band
    assert resolve_settings(config).subsample.conventions == ("timing",)
    # the defaults are the schemas': the study config differs from them only where it says so
    study, defaults = StudySettings.parse(config), StudySettings.parse()
    assert study.with_conventions("corrected") == dataclasses.replace(defaults, resolve=study.resolve)
    assert hash(study) == hash(StudySettings.parse(config))


@pytest.mark.parametrize(
    "signal, key",
    [
        ({"conventions": "literal"}, "signal.conventions"),
        ({"subtract_t0": "yes"}, "signal.subtract_t0"),
        ({"timing_model": "cubic"}, "signal.timing_model"),
        ({"nmax_factor": 0}, "signal.nmax_factor"),
        ({"background_psd": "centre"}, "signal.background_psd"),
        ({"typo_key": 1}, "typo_key"),
    ],
)
def test_bad_signal_values_are_named(signal, key):
    with pytest.raises(ValueError, match=key):
        signal_settings({"signal": signal})


def test_bad_subsample_is_named():
    with pytest.raises(ValueError, match="subsample.conventions"):
        resolve_settings({"resolve": {"subsample": {"conventions": ["literal"]}}})
    with pytest.raises(ValueError, match="subsample.draws"):
        resolve_settings({"resolve": {"subsample": {"draws": [-1]}}})


def test_low_level_defaults_are_the_corrected_physics(source, white_pta):
    """residuals/snr/snr2_per_harmonic default to no offset and in-band harmonics only, whatever
    the study's preset; the paper's switches change the SNR of a source with f_2 < 1/T."""
    t = np.linspace(0.0, white_pta.span, 50)
    s = residuals(t, source, white_pta.psr_ra, white_pta.psr_dec)
    offset = residuals(t, source, white_pta.psr_ra, white_pta.psr_dec, subtract_t0=True)
    np.testing.assert_allclose(offset, s - s[:, :1], rtol=1e-12, atol=1e-22)
    assert np.abs(s[:, 0]).max() > 0  # the default keeps s(t0): no offset subtracted
    corrected = signal_settings({"signal": {"conventions": "corrected"}}).snr_conventions
    paper = signal_settings({"signal": {"conventions": "paper"}}).snr_conventions
    assert snr(source, white_pta) == snr(source, white_pta, **corrected)
    low = dict(source, fk=0.4 / white_pta.span, e=0.6)  # f_k T = 0.4: harmonics 1, 2 below 1/T
    n_default, _ = snr2_per_harmonic(low, white_pta)
    n_paper, _ = snr2_per_harmonic(low, white_pta, **paper)
    assert n_default.min() >= 3 and n_paper.min() == 1
    assert snr(low, white_pta, **paper) > snr(low, white_pta)


def test_schemas_ship_with_the_package_and_agree_with_themselves():
    """The workflow validates against the package's schemas; an object's own default (what
    Snakemake fills in for a missing section) equals the defaults of its properties."""
    from eccpta.schema import load_schema

    assert (ROOT / "workflow/schemas").resolve() == (ROOT / "src/eccpta/schemas").resolve()

    def walk(prop, path):
        if prop.get("type") == "object" and "properties" in prop:
            inner = {k: v.get("default") for k, v in prop["properties"].items()}
            assert prop.get("default", inner) in (inner, {}), path
            for k, v in prop["properties"].items():
                walk(v, f"{path}.{k}")

    for name in ("signal", "arrays", "population_models", "populations", "resolve"):
        walk(load_schema(name), name)
    assert load_schema("config")["properties"]["seed"]["default"] == schema_defaults("config")["seed"]
