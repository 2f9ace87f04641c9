"""Study settings: a config parsed once, at the script boundary, into frozen typed objects.

:meth:`StudySettings.parse` fills in the defaults of the schemas (eccpta/schemas/<section>.schema.yaml,
the one source of defaults: ``StudySettings.parse()`` is the paper's config/config.yaml), checks
every section against its schema and the constraints the schemas cannot express, and raises
ValueError naming the first bad key. The study-level functions (eccpta.resolve.study,
eccpta.resolve.experiments, eccpta.fisher.study) take the result; the physics below them takes explicit
arguments or the population layer's own objects (eccpta.population.parameters).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from .arrays.pta import ARRAY_NAMES, PTA, mpta, red_noise_relation, ska
from .constants import DAY, YR
from .population.parameters import (
    DrawSettings,
    PopulationModelsSettings,
    PopulationsSettings,
    array_timing,
    background_keys,
    frozen,
    results_models_csv,
    section_dict,
)
from .schema import check_section, schema_defaults
from .signal.snr import STUDY_CONVENTIONS

__all__ = [
    "SEED",
    "CONVENTION_PRESETS",
    "SignalSettings",
    "CustomArraySettings",
    "RESERVED_ARRAY_NAMES",
    "ArraysSettings",
    "ResolveSettings",
    "StudySettings",
    "signal_settings",
    "population_models_settings",
    "populations_settings",
    "resolve_settings",
    "draw_settings",
    "results_models_csv",
]

#: base seed of config/config.yaml (the schema's default)
SEED = schema_defaults("config")["seed"]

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


def _full(config, name):
    """The section ``name`` of a full config (None if absent)."""
    return (config or {}).get(name)


@dataclass(frozen=True)
class SignalSettings:
    """The ``signal`` section: conventions of the residual, strain and SNR, the preset's switches
    resolved (``explicit``: the switches the config set, which override any preset)."""

    conventions: str
    subtract_t0: bool
    harmonics_below_band: bool
    timing_model: str | None
    harmonics_above_nyquist: bool
    nmax_factor: float
    threshold_definition: str
    background_psd: str
    explicit: tuple = ()

    @classmethod
    def parse(cls, section=None, conventions=None) -> SignalSettings:
        """From the ``signal`` section (None = the defaults); ``conventions``: a preset instead of
        ``signal.conventions``."""
        sig = section_dict(section, "signal")
        if conventions is not None:
            sig["conventions"] = conventions
            check_section(sig, "signal")
        explicit = tuple((k, sig[k]) for k in CONVENTION_PRESETS["paper"] if sig[k] is not None)
        for key, value in CONVENTION_PRESETS[sig["conventions"]].items():
            if sig[key] is None:
                sig[key] = value
        return cls(**sig, explicit=explicit)

    def with_conventions(self, conventions) -> SignalSettings:
        """The same settings with preset ``conventions`` (the explicit switches kept)."""
        return self.variant(conventions=conventions, **dict(self.explicit))

    def variant(self, **changes) -> SignalSettings:
        """Settings of ``signal`` section keys ``changes`` on top of these, switches not in
        ``changes`` from the preset."""
        keep = {
            k: getattr(self, k)
            for k in ("conventions", "harmonics_above_nyquist", "nmax_factor", "threshold_definition", "background_psd")
        }
        return self.parse({**keep, **changes})

    @property
    def snr_conventions(self) -> dict:
        """The convention keywords (:data:`eccpta.signal.snr.STUDY_CONVENTIONS`) of the SNR, the
        resolve and the Fisher errors."""
        return {k: getattr(self, k) for k in STUDY_CONVENTIONS}

    @property
    def snr_options(self) -> dict:
        """Every keyword of the study's SNRs and Fisher errors: the background PSD mode,
        ``nmax_factor`` and :attr:`snr_conventions`."""
        return {"background_psd": self.background_psd, "nmax_factor": float(self.nmax_factor), **self.snr_conventions}


@dataclass(frozen=True)
class MPTASettings:
    """``arrays.mpta``: span [yr], cadence [d], white-noise model (keywords of :func:`eccpta.pta.mpta`)."""

    span_yr: float
    cadence_days: float
    white_noise: str
    epoch_average: bool


@dataclass(frozen=True)
class SKASettings:
    """``arrays.ska``: one SKA draw (span [yr], cadence [d], white noise [ns], red-noise draw) and
    the population id of the draw shown in Fig. 2."""

    n_psr: int
    span_yr: float
    cadence_days: float
    sigma_w_ns: float
    red_fraction: float
    red_log10_A_min: float
    red_log10_A_max: float
    red_fit_gamma_min: float
    curve_draw: int


#: names a custom array cannot have: the built-in arrays and the candidates' rows of the tables
RESERVED_ARRAY_NAMES = (*ARRAY_NAMES, "candidates")


@dataclass(frozen=True)
class CustomArraySettings:
    """``arrays.custom.<name>``: your own array from a pulsar table (:meth:`eccpta.pta.PTA.from_table`;
    a relative ``table`` path is relative to the working directory), its span [yr], cadence [d] and
    SNR threshold."""

    name: str
    table: str
    span_yr: float
    cadence_days: float
    snr_threshold: float

    def array(self) -> PTA:
        """The array of the table (ValueError naming the file, row, pulsar and column of a bad table)."""
        return PTA.from_table(self.table, span=float(self.span_yr) * YR, cadence=float(self.cadence_days) * DAY)


@dataclass(frozen=True)
class ArraysSettings:
    """The arrays of the ``arrays`` section the study resolves in: the MPTA, the SKA and your own
    (``custom``; the pool, catalogue comparison and curves are read by their own scripts)."""

    mpta: MPTASettings
    ska: SKASettings
    custom: tuple = ()

    @classmethod
    def parse(cls, section=None) -> ArraysSettings:
        """From the ``arrays`` section (None = the defaults)."""
        cfg = section_dict(section, "arrays")
        clash = sorted(set(cfg["custom"]) & set(RESERVED_ARRAY_NAMES))
        if clash:
            raise ValueError(f"arrays.custom.{clash[0]}: the names {RESERVED_ARRAY_NAMES} are taken")
        custom = tuple(CustomArraySettings(name, **c) for name, c in cfg["custom"].items())
        return cls(MPTASettings(**cfg["mpta"]), SKASettings(**cfg["ska"]), custom)

    @property
    def names(self) -> tuple:
        """The study's arrays: :data:`eccpta.pta.ARRAY_NAMES`, then the ``custom`` ones in config order."""
        return ARRAY_NAMES + tuple(c.name for c in self.custom)

    @property
    def custom_names(self) -> tuple:
        """The names of the ``custom`` arrays."""
        return tuple(c.name for c in self.custom)

    def _section(self) -> dict:
        return {
            "mpta": dataclasses.asdict(self.mpta),
            "ska": dataclasses.asdict(self.ska),
            "custom": {c.name: dataclasses.asdict(c) for c in self.custom},
        }

    def background(self, name) -> str:
        """The binned background of a population (``eccpta.population.store.DrawsFile``) that array
        ``name`` uses (:func:`eccpta.population.parameters.background_keys`)."""
        keys = background_keys(self._section())
        if name not in keys:
            raise ValueError(f"array must be one of {tuple(keys)}, got {name!r}")
        return keys[name]

    def array(self, name, *, seed=None, pool=None):
        """The PTA ``name`` (one of :attr:`names`) with these settings.

        ``seed``: the SKA draw's seed (e.g. a population's SeedSequence entropy; unused for the MPTA
        and the custom arrays); ``pool``: the SKA pool (MSPPool or path; default
        :func:`eccpta.arrays.pta.default_ska_pool`)."""
        if name == "mpta":
            m = self.mpta
            return mpta(
                span_yr=m.span_yr, cadence_days=m.cadence_days, white_noise=m.white_noise, epoch_average=m.epoch_average
            )
        custom = {c.name: c for c in self.custom}
        if name in custom:
            return custom[name].array()
        if name not in ARRAY_NAMES:
            raise ValueError(f"array must be one of {self.names}, got {name!r}")
        if seed is None:
            raise ValueError("an SKA array needs a seed (e.g. the population's seed entropy)")
        s = self.ska
        return ska(
            seed,
            red_noise=name == "ska",
            pool=pool,
            n_psr=s.n_psr,
            span_yr=s.span_yr,
            cadence_days=s.cadence_days,
            sigma_w_ns=s.sigma_w_ns,
            red_fraction=s.red_fraction,
            red_log10_A_range=(s.red_log10_A_min, s.red_log10_A_max),
            relation=red_noise_relation(gamma_min=s.red_fit_gamma_min),
        )

    @property
    def timing(self) -> tuple:
        """``((background, ArrayTiming), ...)`` of the binned backgrounds the arrays use (span, cadence in s;
        :func:`eccpta.population.parameters.array_timing`)."""
        return array_timing(self._section())


@dataclass(frozen=True)
class ThresholdStudy:
    """``resolve.threshold_study``: catalogues per e0, the array and the thresholds swept."""

    n_per_e0: int
    array: str
    h_thresholds: tuple


@dataclass(frozen=True)
class ConventionStudy:
    """``resolve.convention_study``: populations in the sample and its arrays."""

    n_populations: int
    arrays: tuple


@dataclass(frozen=True)
class Subsample:
    """``resolve.subsample``: its draws and the presets resolved on it besides ``signal.conventions``."""

    draws: tuple
    conventions: tuple


@dataclass(frozen=True)
class ResolveSettings:
    """The ``resolve`` section: candidate cut, SNR thresholds per array, the studies, the draws."""

    h_threshold: float
    snr_threshold: tuple
    threshold_study: ThresholdStudy
    convention_study: ConventionStudy
    subsample: Subsample
    draws: tuple | None

    @classmethod
    def parse(cls, section=None) -> ResolveSettings:
        """From the ``resolve`` section (None = the defaults)."""
        cfg = section_dict(section, "resolve")
        return cls(
            float(cfg["h_threshold"]),
            tuple(cfg["snr_threshold"].items()),
            ThresholdStudy(**{k: frozen(v) for k, v in cfg["threshold_study"].items()}),
            ConventionStudy(**{k: frozen(v) for k, v in cfg["convention_study"].items()}),
            Subsample(**{k: frozen(v) for k, v in cfg["subsample"].items()}),
            frozen(cfg["draws"]),
        )

    def threshold(self, array) -> float:
        """The SNR threshold of ``array``."""
        return float(dict(self.snr_threshold)[array])


@dataclass(frozen=True)
class StudySettings:
    """A full config, parsed (``populations.models_csv`` resolved by :func:`results_models_csv`)."""

    seed: int
    signal: SignalSettings
    arrays: ArraysSettings
    population_models: PopulationModelsSettings
    populations: PopulationsSettings
    resolve: ResolveSettings

    @classmethod
    def parse(cls, config=None, conventions=None) -> StudySettings:
        """From a full config (None or missing sections = the defaults); ``conventions``: a preset
        instead of ``signal.conventions``."""
        config = config or {}
        seed = int(config.get("seed", SEED))
        if seed < 0:
            raise ValueError("seed must be >= 0")
        populations = PopulationsSettings.parse(_full(config, "populations"))
        arrays, resolve = ArraysSettings.parse(_full(config, "arrays")), resolve_settings(config)
        # a custom array's threshold comes with it (arrays.custom.<name>.snr_threshold)
        custom = tuple((c.name, float(c.snr_threshold)) for c in arrays.custom)
        return cls(
            seed,
            signal_settings(config, conventions),
            arrays,
            population_models_settings(_full(config, "population_models")),
            dataclasses.replace(populations, models_csv=results_models_csv(config)),
            dataclasses.replace(resolve, snr_threshold=resolve.snr_threshold + custom),
        )

    @property
    def array_names(self) -> tuple:
        """The study's arrays: ``mpta``, ``ska``, ``ska_white`` and the custom ones (:attr:`ArraysSettings.names`)."""
        return self.arrays.names

    def with_conventions(self, conventions) -> StudySettings:
        """The same settings with signal preset ``conventions``."""
        return dataclasses.replace(self, signal=self.signal.with_conventions(conventions))

    @property
    def draws(self) -> DrawSettings:
        """What drawing a population needs (eccpta.population)."""
        return DrawSettings(
            self.seed,
            self.populations,
            self.population_models,
            self.signal.nmax_factor,
            self.signal.threshold_definition,
            self.arrays.timing,
        )


def draw_settings(config=None) -> DrawSettings:
    """:attr:`StudySettings.draws` of a full config or of the draws rule's sections, whose
    ``arrays.custom`` entries need only ``span_yr`` and ``cadence_days`` (all a binned background needs)."""
    config = dict(config or {})
    arrays = dict(config.get("arrays") or {})
    custom = arrays.pop("custom", None) or {}
    study = StudySettings.parse({**config, "arrays": arrays})
    section = {"mpta": dataclasses.asdict(study.arrays.mpta), "ska": dataclasses.asdict(study.arrays.ska)}
    return dataclasses.replace(study.draws, array_timing=array_timing({**section, "custom": custom}))


def signal_settings(config=None, conventions=None) -> SignalSettings:
    """The ``signal`` section of a full config (:meth:`SignalSettings.parse`)."""
    return SignalSettings.parse(_full(config, "signal"), conventions)


def population_models_settings(config=None) -> PopulationModelsSettings:
    """The ``population_models`` section; ``config`` is the section or a full config."""
    if config and "population_models" in config:
        config = config["population_models"]
    return PopulationModelsSettings.parse(config)


def populations_settings(section=None) -> PopulationsSettings:
    """The ``populations`` section with defaults, checked (:meth:`PopulationsSettings.parse`)."""
    return PopulationsSettings.parse(section)


def resolve_settings(config=None) -> ResolveSettings:
    """The ``resolve`` section of a full config (:meth:`ResolveSettings.parse`)."""
    return ResolveSettings.parse(_full(config, "resolve"))
