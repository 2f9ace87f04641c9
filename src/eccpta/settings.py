"""Study settings: one function per config section, each filling in the defaults and checking values.

The defaults mirror ``workflow/schemas/<section>.schema.yaml`` (tests check that they agree), so the
library behaves as ``config/config.yaml`` when it is called without a config. Every function takes
either its section or a full config containing it, returns a new dict and raises ValueError naming
the first bad key. The ``arrays`` section is read by :func:`eccpta.arrays.pta.array_from_config`.
"""

from __future__ import annotations

import numpy as np

from .arrays.pta import MPTA_DEFAULTS, SKA_DEFAULTS
from .constants import DAY, YR
from .cosmology import make_cosmology
from .signal.amplitude import THRESHOLD_DEFINITIONS
from .signal.background import PSD_MODES
from .signal.timing import TIMING_MODELS
from .validation import merge_defaults, require_positive

__all__ = [
    "SEED",
    "CONVENTION_PRESETS",
    "SIGNAL_DEFAULTS",
    "SNR_CONVENTIONS",
    "STUDY_CONVENTIONS",
    "POPULATION_MODELS_DEFAULTS",
    "POPULATIONS_DEFAULTS",
    "RESOLVE_DEFAULTS",
    "signal_settings",
    "snr_conventions",
    "array_timing",
    "population_models_settings",
    "populations_settings",
    "resolve_settings",
    "draw_settings",
]

#: base seed of config/config.yaml
SEED = 20240917
#: default directory of every output of a run (config key ``results_dir``)
RESULTS_DIR = "results"

#: the convention presets: the switches that separate the paper's printed procedure from the
#: physics of docs/equations.md (§2b, §6, §10). ``paper``: the residual minus s(t0), harmonics below 1/T
#: counted (noise from background bin 0) -- the procedure that reproduces the paper's numbers;
#: ``corrected``: no offset, only the harmonics in a background bin (the low-level defaults);
#: ``timing``: what a timing analysis measures, the exact SNR over the span on the TOAs with each
#: pulsar's timing model marginalised (every harmonic below the last bin counts; s(t0) drops out).
CONVENTION_PRESETS = {
    "paper": {"subtract_t0": True, "harmonics_below_band": True, "timing_model": None},
    "corrected": {"subtract_t0": False, "harmonics_below_band": False, "timing_model": None},
    "timing": {"subtract_t0": False, "harmonics_below_band": True, "timing_model": "astrometric"},
}
#: defaults of the ``signal`` section (``None``: the value of the preset ``conventions``)
SIGNAL_DEFAULTS = {
    "conventions": "corrected",
    "subtract_t0": None,
    "harmonics_below_band": None,
    "timing_model": None,
    "harmonics_above_nyquist": False,
    "nmax_factor": 4,
    "threshold_definition": "zeta_pi_fk",
    "background_psd": "bin_centre",
}
#: the ``signal`` keys that :func:`eccpta.snr.snr` takes as convention keywords
SNR_CONVENTIONS = ("subtract_t0", "harmonics_below_band", "harmonics_above_nyquist")
#: the convention keywords of a study's SNRs and Fisher errors: :data:`SNR_CONVENTIONS` and the timing model
STUDY_CONVENTIONS = (*SNR_CONVENTIONS, "timing_model")

#: defaults of the ``population_models`` section
POPULATION_MODELS_DEFAULTS = {
    "cosmology": {"H0": 67.3, "Om0": 0.315, "Ob0": 0.045},
    "z_max": 1.3,
    "n_z": 130,
    "log10_mstar_min": 10.0,
    "log10_mstar_max": 12.5,
    "n_log10_mstar": 100,
    "n_q_star": 32,
    "log10_mbh_min": 2.0,
    "log10_mbh_max": 11.5,
    "d_log10_mbh": 0.025,
    "n_bulge_fraction_nodes": 8,
    "gsmf_systematic_dex": 0.1,
    "log10_a_yr_range": [-15.0, -14.5],
    "n_models": 108,
    "complete_if_short": True,
    "selection": "measured",
    "calibration": "measured",
    "measured_a_yr": {"median": 2.4e-15, "low": 1.8e-15, "high": 3.1e-15, "credible": 0.9},
}
#: model selections and calibrations of the library (eccpta.population.model_library)
LIBRARY_SELECTIONS = ("band", "measured")
LIBRARY_CALIBRATIONS = ("none", "measured")

#: defaults of the ``populations`` section
POPULATIONS_DEFAULTS = {
    "e0_values": [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9],
    "C_values": [0.1, 1.0, 10.0],
    "n_draws": 10,
    "models": None,
    "n_model_chunks": 9,
    "models_csv": None,
    "n_z": 26,
    "n_z_sub": 16,
    "log10_m_min": 9.0,
    "log10_m_max": 11.5,
    "d_log10_m": 0.1,
    "q_min": 0.01,
    "n_q": 16,
    "fk_min": 1e-10,
    "fk_max": 5e-7,
    "d_ln_f": 0.05,
    "track_step": 0.01,
    "storage_h_min": 6e-17,
    "deep_h_min": 1e-17,
    "deep_draws": [0],
    "deep_e0_values": [0.0, 0.5, 0.9],
    "deep_C_values": [1.0],
    "n_e_hist": 50,
    "g_table_e_max": 0.97,
    "g_table_du": 0.005,
    "a_yr_f_max": 3e-8,
}

#: defaults of the ``resolve`` section
RESOLVE_DEFAULTS = {
    "h_threshold": 6e-17,
    "snr_threshold": {"mpta": 3.0, "ska": 5.0, "ska_white": 5.0},
    "threshold_study": {
        "n_per_e0": 96,
        "array": "ska_white",
        "h_thresholds": [1e-17, 1.5e-17, 2e-17, 3e-17, 4e-17, 6e-17, 1e-16, 2e-16, 4e-16, 1e-15],
    },
    "convention_study": {"n_populations": 200, "arrays": ["mpta", "ska"]},
    "subsample": {"draws": [0], "conventions": ["corrected"]},
    "draws": None,
}


def _section(config, name):
    """The section ``name`` of a full config, or ``config`` itself if it is the section."""
    if not config:
        return None
    return config.get(name, config) if isinstance(config, dict) else config


def signal_settings(config=None, conventions=None) -> dict:
    """The ``signal`` section (conventions of the residual, strain and SNR) with defaults.

    Parameters
    ----------
    config : dict, optional
        A full config.
    conventions : {"paper", "corrected", "timing"}, optional
        Preset to use instead of ``signal.conventions``. The preset sets ``subtract_t0``,
        ``harmonics_below_band`` and ``timing_model``; a value given explicitly (not null) in the
        config overrides it.

    Returns
    -------
    dict
        Every key of :data:`SIGNAL_DEFAULTS`, the switches resolved to booleans.
    """
    sig = merge_defaults((config or {}).get("signal"), SIGNAL_DEFAULTS, "signal")
    if conventions is not None:
        sig["conventions"] = conventions
    if sig["conventions"] not in CONVENTION_PRESETS:
        raise ValueError(f"signal.conventions must be one of {sorted(CONVENTION_PRESETS)}, got {sig['conventions']!r}")
    for key, value in CONVENTION_PRESETS[sig["conventions"]].items():
        if sig[key] is None:
            sig[key] = value
    for key in SNR_CONVENTIONS:
        if not isinstance(sig[key], bool):
            raise ValueError(f"signal.{key} must be true, false or null (= the preset), got {sig[key]!r}")
    if sig["timing_model"] is not None and sig["timing_model"] not in TIMING_MODELS:
        raise ValueError(f"signal.timing_model must be null (= the preset) or one of {list(TIMING_MODELS)}, "
                         f"got {sig['timing_model']!r}")
    if sig["threshold_definition"] not in THRESHOLD_DEFINITIONS:
        raise ValueError(f"signal.threshold_definition must be one of {sorted(THRESHOLD_DEFINITIONS)}, "
                         f"got {sig['threshold_definition']!r}")
    if not sig["nmax_factor"] > 0:
        raise ValueError(f"signal.nmax_factor must be > 0, got {sig['nmax_factor']!r}")
    if sig["background_psd"] not in PSD_MODES:
        raise ValueError(f"signal.background_psd must be one of {PSD_MODES}, got {sig['background_psd']!r}")
    return sig


def snr_conventions(signal: dict) -> dict:
    """The convention keywords of :func:`eccpta.snr.snr` (and of the resolve and the Fisher errors)
    in a :func:`signal_settings` dict: :data:`STUDY_CONVENTIONS`."""
    return {k: signal[k] for k in STUDY_CONVENTIONS}


def array_timing(config=None) -> dict:
    """Span and cadence of the ``mpta`` and ``ska`` arrays: ``{name: {"span": s, "cadence": s}}``
    (the only array settings the populations' binned backgrounds use)."""
    out = {}
    for name, defaults in (("mpta", MPTA_DEFAULTS), ("ska", SKA_DEFAULTS)):
        sec = dict(defaults)
        sec.update((config or {}).get("arrays", {}).get(name, {}))
        out[name] = {"span": float(sec["span_yr"]) * YR, "cadence": float(sec["cadence_days"]) * DAY}
    return out


def population_models_settings(config=None) -> dict:
    """The ``population_models`` section (the model library) with defaults; ``config`` is the
    section or a full config."""
    cfg = merge_defaults(_section(config, "population_models"), POPULATION_MODELS_DEFAULTS, "population_models")
    for key in ("z_max", "d_log10_mbh"):
        if not (np.isfinite(cfg[key]) and cfg[key] > 0):
            raise ValueError(f"population_models.{key} must be > 0, got {cfg[key]!r}")
    for key in ("n_z", "n_log10_mstar", "n_q_star", "n_bulge_fraction_nodes", "n_models"):
        if int(cfg[key]) != cfg[key] or cfg[key] < 1:
            raise ValueError(f"population_models.{key} must be a positive integer, got {cfg[key]!r}")
    if not cfg["log10_mstar_min"] < cfg["log10_mstar_max"]:
        raise ValueError("population_models.log10_mstar_min must be < log10_mstar_max")
    if not cfg["log10_mbh_min"] < cfg["log10_mbh_max"]:
        raise ValueError("population_models.log10_mbh_min must be < log10_mbh_max")
    if cfg["gsmf_systematic_dex"] < 0:
        raise ValueError("population_models.gsmf_systematic_dex must be >= 0")
    lo, hi = cfg["log10_a_yr_range"]
    if not lo < hi:
        raise ValueError("population_models.log10_a_yr_range must be [low, high] with low < high")
    if cfg["selection"] not in LIBRARY_SELECTIONS:
        raise ValueError(f"population_models.selection must be one of {LIBRARY_SELECTIONS}, got {cfg['selection']!r}")
    if cfg["calibration"] not in LIBRARY_CALIBRATIONS:
        raise ValueError(f"population_models.calibration must be one of {LIBRARY_CALIBRATIONS}, "
                         f"got {cfg['calibration']!r}")
    m = cfg["measured_a_yr"]
    if not 0 < m["low"] < m["median"] < m["high"] or not 0 < m["credible"] < 1:
        raise ValueError(f"population_models.measured_a_yr needs 0 < low < median < high and 0 < credible < 1, got {m}")
    make_cosmology(**cfg["cosmology"])  # validates
    return cfg


def results_models_csv(config=None) -> str:
    """The population-model table of a full config: ``populations.models_csv``, or when that is
    null the one rule population_models writes, ``<results_dir>/model_library/models.csv``."""
    config = config or {}
    path = (config.get("populations") or {}).get("models_csv")
    return str(path) if path is not None else f"{config.get('results_dir', RESULTS_DIR).rstrip('/')}/model_library/models.csv"


def populations_settings(config=None) -> dict:
    """The ``populations`` section (orbital evolution and Monte-Carlo draws) with defaults;
    ``config`` is the section or a full config."""
    cfg = merge_defaults(_section(config, "populations"), POPULATIONS_DEFAULTS, "populations")
    for key in ("e0_values", "C_values"):
        vals = cfg[key]
        if not isinstance(vals, (list, tuple)) or len(vals) == 0 or len(set(vals)) != len(vals):
            raise ValueError(f"populations.{key} must be a non-empty list of distinct numbers")
    if any(not (0 <= v < 1) for v in cfg["e0_values"]):
        raise ValueError("populations.e0_values must lie in [0, 1)")
    if any(not (v > 0 and np.isfinite(v)) for v in cfg["C_values"]):
        raise ValueError("populations.C_values must be > 0")
    for key in ("n_draws", "n_model_chunks", "n_z", "n_z_sub", "n_q", "n_e_hist"):
        if int(cfg[key]) != cfg[key] or cfg[key] < 1:
            raise ValueError(f"populations.{key} must be a positive integer, got {cfg[key]!r}")
    for key in ("deep_draws", "deep_e0_values", "deep_C_values"):
        if not isinstance(cfg[key], (list, tuple)):
            raise ValueError(f"populations.{key} must be a list")
    for key in ("d_log10_m", "q_min", "fk_min", "fk_max", "d_ln_f", "track_step", "storage_h_min", "deep_h_min",
                "g_table_du", "a_yr_f_max"):
        if not (np.isfinite(cfg[key]) and cfg[key] > 0):
            raise ValueError(f"populations.{key} must be > 0, got {cfg[key]!r}")
    if not cfg["log10_m_min"] < cfg["log10_m_max"]:
        raise ValueError("populations.log10_m_min must be < log10_m_max")
    if not cfg["fk_min"] < cfg["fk_max"]:
        raise ValueError("populations.fk_min must be < fk_max")
    if not cfg["q_min"] < 1:
        raise ValueError("populations.q_min must be < 1")
    if not 0 < cfg["g_table_e_max"] < 1:
        raise ValueError("populations.g_table_e_max must lie in (0, 1)")
    if cfg["models"] is not None:
        m = cfg["models"]
        if not isinstance(m, (list, tuple)) or not m or any(int(i) != i or i < 0 for i in m):
            raise ValueError("populations.models must be null or a non-empty list of model ids >= 0")
    return cfg


def resolve_settings(config=None) -> dict:
    """The ``resolve`` section (candidates, SNR thresholds, the h_th and convention studies) with
    defaults; ``config`` is a full config."""
    section = merge_defaults((config or {}).get("resolve"), RESOLVE_DEFAULTS, "resolve")
    require_positive(h_threshold=section["h_threshold"],
                     **{f"snr_threshold.{k}": v for k, v in section["snr_threshold"].items()})
    bad = [c for c in section["subsample"]["conventions"] if c not in CONVENTION_PRESETS]
    if bad:
        raise ValueError(f"resolve.subsample.conventions: {bad} are not presets {sorted(CONVENTION_PRESETS)}")
    if section["draws"] is not None and any(int(d) != d or d < 0 for d in section["draws"]):
        raise ValueError(f"resolve.draws must be null or draw numbers >= 0, got {section['draws']!r}")
    if any(int(d) != d or d < 0 for d in section["subsample"]["draws"]):
        raise ValueError(f"resolve.subsample.draws must be draw numbers >= 0, got {section['subsample']['draws']!r}")
    return section


def draw_settings(config=None) -> dict:
    """Everything drawing a population needs from a full config, defaults filled in.

    Returns
    -------
    dict
        Keys ``seed``, ``populations`` and ``population_models`` (the section settings),
        ``signal`` (``nmax_factor``, ``threshold_definition``) and ``arrays``
        (:func:`array_timing`).
    """
    config = config or {}
    signal = signal_settings(config)
    seed = int(config.get("seed", SEED))
    if seed < 0:
        raise ValueError("seed must be >= 0")
    return {
        "seed": seed,
        "populations": {**populations_settings(config.get("populations")), "models_csv": results_models_csv(config)},
        "population_models": population_models_settings(config.get("population_models")),
        "signal": {k: signal[k] for k in ("nmax_factor", "threshold_definition")},
        "arrays": array_timing(config),
    }
