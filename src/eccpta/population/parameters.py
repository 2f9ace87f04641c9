"""Parameters of the population layer, typed and frozen (hashable: results are cached on them).

:class:`PopulationModelsSettings` is the ``population_models`` section (the model library's grids),
:class:`PopulationsSettings` the ``populations`` section (cells, tracks, draws, storage cuts) and
:class:`DrawSettings` everything drawing a population needs. ``parse`` fills in the defaults of the
schema (eccpta/schemas/<section>.schema.yaml, the one source of defaults; ``parse()`` = the paper's
config) and raises ValueError naming the first bad key.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from ..constants import DAY, YR
from ..cosmology import make_cosmology
from ..schema import check_section, schema_defaults
from ..validation import merge_defaults

__all__ = [
    "Cosmology",
    "MeasuredAmplitude",
    "PopulationModelsSettings",
    "PopulationsSettings",
    "ArrayTiming",
    "DrawSettings",
    "array_timing",
    "background_keys",
    "timing_key",
    "BUILTIN_BACKGROUNDS",
    "results_models_csv",
    "section_dict",
    "frozen",
]


def frozen(value):
    """Lists as tuples, recursively (hashable values for the frozen settings)."""
    if isinstance(value, (list, tuple)):
        return tuple(frozen(v) for v in value)
    return value


def section_dict(section, name) -> dict:
    """Section ``name`` with the schema's defaults filled in, checked against the schema (a new dict)."""
    out = merge_defaults(section, schema_defaults(name), name)
    check_section(out, name)
    return out


@dataclass(frozen=True)
class Cosmology:
    """Flat Lambda-CDM: H0 [km/s/Mpc], Omega_m, Omega_b."""

    H0: float
    Om0: float
    Ob0: float


@dataclass(frozen=True)
class MeasuredAmplitude:
    """A measured GWB amplitude at 1/yr: median and the ``credible`` interval [low, high]."""

    median: float
    low: float
    high: float
    credible: float


@dataclass(frozen=True)
class PopulationModelsSettings:
    """The ``population_models`` section (docs/population_models.md; masses log10 [Msun], dex)."""

    cosmology: Cosmology
    z_max: float
    n_z: int
    log10_mstar_min: float
    log10_mstar_max: float
    n_log10_mstar: int
    n_q_star: int
    log10_mbh_min: float
    log10_mbh_max: float
    d_log10_mbh: float
    n_bulge_fraction_nodes: int
    gsmf_systematic_dex: float
    log10_a_yr_range: tuple
    n_models: int
    complete_if_short: bool
    selection: str
    calibration: str
    calibration_by: str
    pair_fraction_substitutes: str
    local_gsmf: str
    measured_a_yr: MeasuredAmplitude

    @classmethod
    def parse(cls, section=None) -> PopulationModelsSettings:
        """From the ``population_models`` section (a dict or None = the defaults)."""
        cfg = section_dict(section, "population_models")
        for lo, hi in (("log10_mstar_min", "log10_mstar_max"), ("log10_mbh_min", "log10_mbh_max")):
            if not cfg[lo] < cfg[hi]:
                raise ValueError(f"population_models.{lo} must be < {hi}")
        lo, hi = cfg["log10_a_yr_range"]
        if not lo < hi:
            raise ValueError("population_models.log10_a_yr_range must be [low, high] with low < high")
        m = cfg["measured_a_yr"]
        if not 0 < m["low"] < m["median"] < m["high"]:
            raise ValueError(f"population_models.measured_a_yr needs 0 < low < median < high, got {m}")
        make_cosmology(**cfg["cosmology"])  # validates
        return cls(
            **{
                **{k: frozen(v) for k, v in cfg.items()},
                "cosmology": Cosmology(**cfg["cosmology"]),
                "measured_a_yr": MeasuredAmplitude(**m),
            }
        )


@dataclass(frozen=True)
class PopulationsSettings:
    """The ``populations`` section (docs/populations.md): e0 and C grids, draws, the cell grid
    (log10 M [Msun], f_k [Hz]), track step, storage cuts and the g(n, e) table."""

    e0_values: tuple
    C_values: tuple
    n_draws: int
    models: tuple | None
    n_model_chunks: int
    models_csv: str | None
    n_z: int
    n_z_sub: int
    log10_m_min: float
    log10_m_max: float
    d_log10_m: float
    q_min: float
    n_q: int
    fk_min: float
    fk_max: float
    d_ln_f: float
    track_step: float
    storage_h_min: float
    deep_h_min: float
    deep_draws: tuple
    deep_e0_values: tuple
    deep_C_values: tuple
    stored_draws: tuple | None
    n_e_hist: int
    g_table_e_max: float
    g_table_du: float
    a_yr_f_max: float

    @staticmethod
    def check(section=None) -> dict:
        """The ``populations`` section with defaults, checked (a new dict, as the workflow reads it)."""
        cfg = section_dict(section, "populations")
        if not cfg["log10_m_min"] < cfg["log10_m_max"]:
            raise ValueError("populations.log10_m_min must be < log10_m_max")
        if not cfg["fk_min"] < cfg["fk_max"]:
            raise ValueError("populations.fk_min must be < fk_max")
        return cfg

    @classmethod
    def parse(cls, section=None) -> PopulationsSettings:
        """From the ``populations`` section (a dict or None = the defaults)."""
        return cls(**{k: frozen(v) for k, v in cls.check(section).items()})


@dataclass(frozen=True)
class ArrayTiming:
    """Span and cadence [s] of an array: all a population's binned backgrounds need of it."""

    span: float
    cadence: float


#: the built-in arrays' backgrounds: the SKA with white noise only shares the SKA's
BUILTIN_BACKGROUNDS = {"mpta": "mpta", "ska": "ska", "ska_white": "ska"}


def timing_key(span_yr, cadence_days) -> str:
    """Name of the binned background of span ``span_yr`` [yr] and cadence ``cadence_days`` [d] that no
    built-in array has, e.g. ``T20yr_dt7d``."""
    return f"T{float(span_yr):g}yr_dt{float(cadence_days):g}d"


def background_keys(arrays) -> dict:
    """``{array: background}``: which binned background of a population each array uses, for
    ``mpta``, ``ska``, ``ska_white`` and every entry of ``custom`` of an ``arrays`` section dict
    (entries with ``span_yr`` and ``cadence_days``). A custom array with the span and cadence of the
    MPTA or the SKA uses theirs (the MPTA's where they agree), any other the :func:`timing_key` of its own."""
    own = {}
    for name in ("mpta", "ska"):
        own.setdefault((float(arrays[name]["span_yr"]), float(arrays[name]["cadence_days"])), name)
    keys = dict(BUILTIN_BACKGROUNDS)
    for name, a in (arrays.get("custom") or {}).items():
        t = (float(a["span_yr"]), float(a["cadence_days"]))
        keys[name] = own.get(t) or timing_key(*t)
    return keys


def array_timing(arrays) -> tuple:
    """``((background, ArrayTiming), ...)``: the binned backgrounds a population carries for the arrays of an
    ``arrays`` section dict (:func:`background_keys`): ``mpta``, ``ska``, then one per further (span,
    cadence) of its ``custom`` entries."""
    keys, out = background_keys(arrays), {}
    for name, a in [("mpta", arrays["mpta"]), ("ska", arrays["ska"]), *(arrays.get("custom") or {}).items()]:
        out.setdefault(keys[name], ArrayTiming(float(a["span_yr"]) * YR, float(a["cadence_days"]) * DAY))
    return tuple(out.items())


def results_models_csv(config=None) -> str:
    """The population-model table of a full config: ``populations.models_csv``, or when that is
    null the one rule population_models writes, ``<results_dir>/model_library/models.csv``."""
    config = config or {}
    path = (config.get("populations") or {}).get("models_csv")
    results = config.get("results_dir", schema_defaults("config")["results_dir"])
    return str(path) if path is not None else f"{results.rstrip('/')}/model_library/models.csv"


@dataclass(frozen=True)
class DrawSettings:
    """Everything drawing a population needs.

    Attributes
    ----------
    seed : int
        Base seed of every population's SeedSequence.
    populations : PopulationsSettings
        With ``models_csv`` the path of the model table.
    population_models : PopulationModelsSettings
    nmax_factor : float
        n_max = ceil(nmax_factor n_peak(e)) of the backgrounds.
    threshold_definition : str
        Threshold amplitude h of the storage cut (eccpta.signal.amplitude.THRESHOLD_DEFINITIONS).
    array_timing : tuple of (str, ArrayTiming)
        The binned backgrounds a population carries (``mpta``, ``ska``, and one per further span and
        cadence of the study's own arrays; :func:`array_timing`).
    """

    seed: int
    populations: PopulationsSettings
    population_models: PopulationModelsSettings
    nmax_factor: float
    threshold_definition: str
    array_timing: tuple

    @property
    def arrays(self) -> dict:
        """``{name: ArrayTiming}``."""
        return dict(self.array_timing)

    @classmethod
    def default(cls) -> DrawSettings:
        """The draw settings of the schemas' defaults (= config/config.yaml)."""
        signal = schema_defaults("signal")
        populations = PopulationsSettings.parse()
        return cls(
            schema_defaults("config")["seed"],
            replace(populations, models_csv=results_models_csv()),
            PopulationModelsSettings.parse(),
            signal["nmax_factor"],
            signal["threshold_definition"],
            array_timing(schema_defaults("arrays")),
        )
