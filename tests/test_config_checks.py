"""Config checks the schemas cannot express (eccpta.config_checks): unknown keys with the nearest
valid one, and every constraint across keys, on the study config with the schemas' defaults."""

import copy
from pathlib import Path

import pytest
import yaml

from eccpta.config_checks import check_config, cross_key_errors, unknown_keys

ROOT = Path(__file__).resolve().parents[1]
SCHEMAS = ROOT / "workflow" / "schemas"
SECTIONS = ("signal", "arrays", "population_models", "populations", "resolve")


def schema(section):
    return yaml.safe_load((SCHEMAS / f"{section}.schema.yaml").read_text())


def test_the_study_config_passes(study_config):
    assert cross_key_errors(study_config) == []
    assert [m for s in SECTIONS for m in unknown_keys(study_config[s], schema(s), s)] == []


def test_the_workflow_check_passes_the_paper_config_and_fills_its_defaults():
    """:func:`check_config` (what the workflow runs on loading) accepts config/config.yaml as it is and
    adds the defaults of the keys left out (here resolve.h_threshold and the whole robustness section)."""
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    config["resolve"].pop("h_threshold")
    config.pop("robustness")
    check_config(config)
    assert config["resolve"]["h_threshold"] == schema("resolve")["properties"]["h_threshold"]["default"]
    assert (
        config["robustness"]["variants"]
        == yaml.safe_load((SCHEMAS / "robustness.schema.yaml").read_text())["properties"]["variants"]["default"]
    )


def test_unknown_keys_name_the_nearest_valid_key():
    messages = unknown_keys(
        {"snr_treshold": {"mpta": 3.0}, "subsample": {"drawz": [0]}, "zzz": 1}, schema("resolve"), "resolve"
    )
    assert messages[0] == "unknown config key 'resolve.snr_treshold'; did you mean 'snr_threshold'?"
    assert messages[1] == "unknown config key 'resolve.subsample.drawz'; did you mean 'draws'?"
    assert messages[2].startswith("unknown config key 'resolve.zzz'; valid keys: ") and "h_threshold" in messages[2]
    assert len(messages) == 3


def errors_with(config, **changes):
    """cross_key_errors of a copy of ``config`` with ``changes`` ("section.key.key" -> value)."""
    config = copy.deepcopy(config)
    for path, value in changes.items():
        *parents, key = path.split(".")
        node = config
        for p in parents:
            node = node[p]
        node[key] = value
    return cross_key_errors(config)


@pytest.mark.parametrize(
    "changes, message",
    [
        ({"populations.deep_e0_values": [0.45]}, "populations.deep_e0_values [0.45] are not in populations.e0_values"),
        ({"populations.deep_C_values": [7.0]}, "populations.deep_C_values [7.0] are not in populations.C_values"),
        ({"populations.deep_draws": [10]}, "populations.deep_draws [10] must lie in 0..populations.n_draws-1 = 9"),
        ({"resolve.subsample.draws": [-1]}, "resolve.subsample.draws [-1] must lie in 0..populations.n_draws-1 = 9"),
        ({"resolve.draws": [3, 12]}, "resolve.draws [12] must lie in 0..populations.n_draws-1 = 9"),
        (
            {"resolve.threshold_study.h_thresholds": [1e-19]},
            "resolve.threshold_study.h_thresholds minimum 1e-19 lies below",
        ),
        ({"resolve.h_threshold": 1e-30}, "resolve.h_threshold = 1e-30 lies below populations.storage_h_min"),
        (
            {"populations.models": [0, 500], "populations.n_model_chunks": 1},
            "populations.models [500] lie beyond the library",
        ),
        (
            {"populations.models": [0], "populations.n_model_chunks": 2},
            "populations.n_model_chunks = 2 exceeds the 1 models",
        ),
        ({"arrays.ska.n_psr": 10**6}, "arrays.ska.n_psr = 1000000 exceeds the pool"),
        ({"arrays.ska.red_log10_A_max": -20.0}, "arrays.ska.red_log10_A_min = "),
        ({"arrays.ska.span_yr": 0.1}, "arrays.ska.span_yr = 0.1 is shorter than four cadences"),
        ({"arrays.mpta.span_yr": 0.1}, "arrays.mpta.span_yr = 0.1 is shorter than four cadences"),
        ({"resolve.posterior.preset": "corrected"}, "resolve.posterior.preset 'corrected' is not resolved"),
    ],
)
def test_each_cross_key_constraint_names_its_keys(study_config, changes, message):
    errors = errors_with(study_config, **changes)
    assert len(errors) == 1 and errors[0].startswith(message)


def test_limits_of_the_constraints_pass(study_config):
    """The last draw and a span of exactly four cadences (365.25 d / 4 = 91.3125 d) are allowed."""
    assert (
        errors_with(
            study_config, **{"resolve.draws": [0, 9], "arrays.ska.span_yr": 1.0, "arrays.ska.cadence_days": 91.3125}
        )
        == []
    )
