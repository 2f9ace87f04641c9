# Config validation (before any rule reads config) and helpers shared by all rule files.
from pathlib import Path

from snakemake.exceptions import WorkflowError

from eccpta.config_checks import ConfigError, check_config
from eccpta.figures.sources import nearest_values
from eccpta.figures.style import array_label
from eccpta.population.draws import chunk_models
from eccpta.population.parameters import background_keys
from eccpta.population.store import label
from eccpta.settings import StudySettings, populations_settings, results_models_csv

# A bad key or value stops the run here, before any job starts, with the key named
# (eccpta.config_checks.check_config: unknown keys with the nearest valid one, then the schemas,
# workflow/schemas/<section>.schema.yaml, which also fill in the defaults, then the constraints
# across keys).
try:
    check_config(config)
except ConfigError as _err:
    raise WorkflowError(str(_err)) from None

# Every output lies under results_dir; the model table defaults to the one built there.
RESULTS = config["results_dir"].rstrip("/")
config["populations"]["models_csv"] = results_models_csv(config)

# Values derived from the config that several rule files use.
POP = populations_settings(config["populations"])
#: model chunks: the population-model ids of each draws job
POP_CHUNKS = chunk_models(POP, config["population_models"]["n_models"])
CHUNKS = range(len(POP_CHUNKS))
#: wildcard label -> value of the e0 and C grids
E0 = {label(v): float(v) for v in POP.e0_values}
CN = {label(v): float(v) for v in POP.C_values}
#: the convention presets resolved: the headline preset (signal.conventions) on every population, each
#: preset of resolve.subsample.conventions on the subsample (resolve.subsample.draws of every distribution)
HEADLINE = config["signal"]["conventions"]
PRESETS = [HEADLINE] + [c for c in config["resolve"]["subsample"]["conventions"] if c != HEADLINE]
#: the study's arrays (mpta, ska, ska_white, then arrays.custom) and the custom ones
CUSTOM = config["arrays"]["custom"]
ARRAYS = list(StudySettings.parse(config).array_names)
#: the span of the MPTA, the SKA and each custom array [yr]
SPAN_YR = {a: config["arrays"][a]["span_yr"] for a in ("mpta", "ska")} | {a: c["span_yr"] for a, c in CUSTOM.items()}
#: the tables of the custom arrays (inputs of the jobs that build them)
CUSTOM_TABLES = [c["table"] for c in CUSTOM.values()]
#: the configured e0 nearest to the paper's 0, 0.5 and 0.9 (Figs 5 and 6)
FIG_E0 = nearest_values(POP.e0_values)


def results(path):
    """``path`` under the run's results_dir (wildcards in braces pass through)."""
    return f"{RESULTS}/{path}"


# One path helper per output kind that several rules read.
def draws_file(pchunk, C, e0, ext="h5"):
    """The draws file of model chunk pchunk at (C, e0) (wildcard labels)."""
    return f"{RESULTS}/populations/draws/chunk~{pchunk}_C~{C}_e0~{e0}.{ext}"


def all_draws_files(ext="h5"):
    """Every draws file of the run: each model chunk, C and e0."""
    return [draws_file(k, c, e, ext) for k in CHUNKS for c in CN for e in E0]


def chunk_draws_files(wc):
    """The draws files of wildcards (pchunk, C), every e0: the input of one resolve or Fisher job."""
    return [draws_file(wc.pchunk, wc.C, e) for e in E0]


def tracks_files(C):
    """The tracks files of C label ``C``, one per e0 (in the order of E0)."""
    return [results(f"populations/tracks/C~{C}_e0~{e}.h5") for e in E0]


def robustness_tracks_files():
    """The study's tracks files of the robustness subsample, C-major (its C and e0 lie in the grids)."""
    rob = config["robustness"]
    return [
        results(f"populations/tracks/C~{label(c)}_e0~{label(e)}.h5") for c in rob["C_values"] for e in rob["e0_values"]
    ]


def draw_sources(pchunks=None, Cs=None):
    """The density and tracks files the draws files of model chunks ``pchunks`` at C labels ``Cs``
    (default all) were drawn from: the jobs reading the draws files draw the populations those do not
    store (populations.stored_draws) again from them."""
    return [results(f"populations/density/chunk~{k}.h5") for k in (CHUNKS if pchunks is None else pchunks)] + [
        f for c in (CN if Cs is None else Cs) for f in tracks_files(c)
    ]


def chunk_draw_sources(wc):
    """:func:`draw_sources` of the draws files of one resolve or Fisher job (wildcards pchunk, C)."""
    return draw_sources([wc.pchunk], [wc.C])


def resolved_files(preset):
    """The resolved-source catalogues of a convention preset, every model chunk and C."""
    return [f"{RESULTS}/resolve/{preset}/chunk~{k}_C~{c}.h5" for k in CHUNKS for c in CN]


def fisher_files(preset):
    """The Fisher-error tables of a convention preset, every model chunk and C."""
    return [f"{RESULTS}/fisher/{preset}/fisher_chunk~{k}_C~{c}.csv" for k in CHUNKS for c in CN]


def per_preset(kind, files):
    """Named inputs {kind_<preset>: files(preset)} of every resolved preset (see `unpack`)."""
    return {f"{kind}_{p}": files(p) for p in PRESETS}
