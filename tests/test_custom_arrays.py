"""Your own arrays in the study (``arrays.custom``): the config checks that read every table before any
job, the settings and the backgrounds of custom arrays, and on small draws files the MPTA's own data as a
custom array resolving (and Fisher'd) exactly as the built-in MPTA, while a new span and cadence adds a
background and leaves the others bit for bit."""

import copy
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from helpers import SMALL, approx, mpta_table, small_study, synthetic_density

from eccpta.config_checks import cross_key_errors, unknown_keys
from eccpta.fisher.study import fisher_chunk
from eccpta.population.distribution import model_tracks
from eccpta.population.draws import draw_chunk
from eccpta.population.store import DrawsFile
from eccpta.pta import mpta
from eccpta.resolve.catalogue import write_resolved
from eccpta.resolve.statistics import fisher_snr_bins
from eccpta.resolve.study import resolve_chunk
from eccpta.settings import StudySettings, draw_settings

ROOT = Path(__file__).resolve().parents[1]
SCHEMAS = ROOT / "workflow" / "schemas"
#: the MPTA's span, cadence and threshold (the schema's defaults)
AS_MPTA = {"span_yr": 10.0, "cadence_days": 14.0, "snr_threshold": 3.0}


@pytest.fixture(scope="module")
def table(tmp_path_factory):
    """The shipped MPTA data as a user table."""
    return str(mpta_table(tmp_path_factory.mktemp("table") / "mine.csv"))


def with_custom(config, **custom):
    config = copy.deepcopy(config)
    config["arrays"]["custom"] = custom
    return config


def test_custom_arrays_pass_the_checks_and_an_empty_section_is_the_default(study_config, table):
    assert study_config["arrays"]["custom"] == {}
    config = with_custom(study_config, mine={"table": table, **AS_MPTA}, long={"table": table, **AS_MPTA})
    assert cross_key_errors(config) == []
    arrays_schema = yaml.safe_load((SCHEMAS / "arrays.schema.yaml").read_text())
    assert unknown_keys(config["arrays"], arrays_schema, "arrays") == []
    typo = {"mine": {"tabel": table, **AS_MPTA}}
    assert unknown_keys({"custom": typo}, arrays_schema, "arrays") == [
        "unknown config key 'arrays.custom.mine.tabel'; did you mean 'table'?"
    ]


HEADER = "name,ra,dec,sigma_w_ns"
#: (name, entry keys changed, table text (None: the MPTA table; "missing": no file), message fragments)
BAD_CUSTOM = {
    "missing file": ("mine", {}, "missing", ["arrays.custom.mine.table", "nowhere.csv", "is not a file"]),
    "name of a built-in array": ("ska", {}, None, ["arrays.custom.ska", "taken"]),
    "name of the candidates' rows": ("candidates", {}, None, ["arrays.custom.candidates", "taken"]),
    "missing column": (
        "mine", {}, "name,ra,sigma_w_ns\nJ0001,1.0,100\n", ["arrays.custom.mine.table", "missing column", "dec"],
    ),
    "declination out of range": (
        "mine", {}, f"{HEADER}\nJ0001,1.0,0.2,100\nJ0002,1.0,1.7,100\n",
        ["arrays.custom.mine.table", "row 2", "J0002", "'dec'"],
    ),
    "negative noise": (
        "mine", {}, f"{HEADER}\nJ0001,1.0,0.2,-5\n", ["arrays.custom.mine.table", "row 1", "J0001", "'sigma_w_ns'"],
    ),
    "duplicate names": (
        "mine", {}, f"{HEADER}\nJ0001,1.0,0.2,100\nJ0001,2.0,0.3,100\n",
        ["arrays.custom.mine.table", "row 2", "'name'", "duplicate"],
    ),
    "span shorter than four cadences": (
        "mine", {"span_yr": 0.1}, None, ["arrays.custom.mine.span_yr = 0.1", "four cadences", "cadence_days = 14"],
    ),
}  # fmt: skip


@pytest.mark.parametrize("case", BAD_CUSTOM)
def test_bad_custom_arrays_are_named_before_any_job(case, study_config, table, tmp_path):
    name, changes, text, fragments = BAD_CUSTOM[case]
    path = table
    if text == "missing":
        path = str(tmp_path / "nowhere.csv")
    elif text is not None:
        path = str(tmp_path / "bad.csv")
        Path(path).write_text(text)
        fragments = [*fragments, path]
    errors = cross_key_errors(with_custom(study_config, **{name: {"table": path, **AS_MPTA, **changes}}))
    assert len(errors) == 1, errors
    assert all(f in errors[0] for f in fragments), errors[0]


def test_schema_names_a_missing_key_and_a_name_unfit_for_file_names(table):
    with pytest.raises(ValueError, match=r"arrays\.custom\.mine: 'snr_threshold' is a required property"):
        StudySettings.parse({"arrays": {"custom": {"mine": {"table": table, "span_yr": 10.0, "cadence_days": 14.0}}}})
    with pytest.raises(ValueError, match=r"arrays\.custom.*my array"):
        StudySettings.parse({"arrays": {"custom": {"my array": {"table": table, **AS_MPTA}}}})
    with pytest.raises(ValueError, match=r"arrays\.custom\.mpta"):
        StudySettings.parse({"arrays": {"custom": {"mpta": {"table": table, **AS_MPTA}}}})


def test_settings_of_custom_arrays(table):
    long = {"table": table, "span_yr": 20.0, "cadence_days": 7.0, "snr_threshold": 4.0}
    s = StudySettings.parse({"arrays": {"custom": {"mine": {"table": table, **AS_MPTA}, "long": long}}})
    assert s.array_names == ("mpta", "ska", "ska_white", "mine", "long")
    assert [s.resolve.threshold(a) for a in s.array_names] == [3.0, 5.0, 5.0, 3.0, 4.0]
    # the MPTA's span and cadence: its background; a new one: a background of its own
    assert [s.arrays.background(a) for a in s.array_names] == ["mpta", "ska", "ska", "mpta", "T20yr_dt7d"]
    assert [k for k, _ in s.arrays.timing] == ["mpta", "ska", "T20yr_dt7d"]
    assert dict(s.arrays.timing)["T20yr_dt7d"].span == approx(20 * 365.25 * 86400, rel=1e-15)
    mine, ref = s.arrays.array("mine"), mpta()
    assert mine.names == ref.names and mine.span == ref.span and mine.cadence == ref.cadence
    np.testing.assert_array_equal(mine.sigma_w, ref.sigma_w)
    assert StudySettings.parse().array_names == ("mpta", "ska", "ska_white")
    # what the draws rule passes: only the span and cadence of a new background
    assert draw_settings({"arrays": {"custom": {"T20yr_dt7d": {"span_yr": 20.0, "cadence_days": 7.0}}}}) == s.draws


# -------------------------------------------------------------------- on small draws files


def _study(**custom):
    return StudySettings.parse({"populations": dict(SMALL), "arrays": {"custom": custom}})


@pytest.fixture(scope="module")
def draws(tmp_path_factory, table):
    """One draws file (e0 = 0.5, C = 1, three models, two draws) of the built-in arrays, the same with a
    custom array of a new span and cadence (20 yr, 7 d), and with the MPTA given that span and cadence."""
    long = {"table": table, "span_yr": 20.0, "cadence_days": 7.0, "snr_threshold": 3.0}
    studies = {
        "builtin": small_study(),
        "long": _study(long=long).draws,
        "mpta_long": StudySettings.parse(
            {"populations": dict(SMALL), "arrays": {"mpta": {"span_yr": 20.0, "cadence_days": 7.0}}}
        ).draws,
    }
    path = tmp_path_factory.mktemp("draws")
    dens = np.stack([synthetic_density(studies["builtin"], 3e-5, seed=s) for s in (1, 2, 3)])
    out = {}
    for name, study in studies.items():
        out[name] = path / f"{name}.h5"
        draw_chunk(out[name], [0, 1, 2], ["a", "b", "c"], dens, model_tracks(1.0, 0.5, study), 0.5, 1.0, study, {})
    return {k: DrawsFile(v) for k, v in out.items()}


def test_a_new_span_and_cadence_adds_a_background_and_changes_nothing_else(draws):
    ref, long = draws["builtin"], draws["long"]
    assert ref.arrays() == ["mpta", "ska"] and long.arrays() == ["T20yr_dt7d", "mpta", "ska"]
    for key in ("mpta", "ska"):
        for a, b in zip(ref.backgrounds(key), long.backgrounds(key)):
            np.testing.assert_array_equal(a, b)
    for column in ref.records.dtype.names:
        np.testing.assert_array_equal(ref.records[column], long.records[column])
    pd.testing.assert_frame_equal(ref.binaries(3), long.binaries(3))
    # the new background: that of the MPTA drawn with this span and cadence, bit for bit
    for a, b in zip(long.backgrounds("T20yr_dt7d"), draws["mpta_long"].backgrounds("mpta")):
        np.testing.assert_array_equal(a, b)
    assert long.f_centres("T20yr_dt7d")[1] == approx(1.5 / (20 * 365.25 * 86400), rel=1e-12)
    with pytest.raises(ValueError, match=r"holds no background 'T20yr_dt7d' \(only mpta, ska\).*population_draws"):
        ref.background("T20yr_dt7d", 0)


def test_the_mpta_table_as_a_custom_array_resolves_as_the_mpta(draws, table, tmp_path):
    settings = _study(mine={"table": table, **AS_MPTA}).with_conventions("paper")
    part = resolve_chunk(draws["builtin"].path, settings, final_draws=[0, 1])
    nres, sources = part.nres, part.sources
    assert set(nres["array"]) == {"mpta", "ska", "ska_white", "mine"}
    ids = ["model", "e0", "C", "draw"]
    cols = [c for c in nres.columns if c != "array"]
    mine, ref = (nres[nres["array"] == a][cols].reset_index(drop=True) for a in ("mine", "mpta"))
    pd.testing.assert_frame_equal(mine, ref)
    assert ref["n_res"].sum() > 0
    cols = [c for c in sources.columns if c != "array"]
    mine, ref = (sources[sources["array"] == a][cols].reset_index(drop=True) for a in ("mine", "mpta"))
    pd.testing.assert_frame_equal(mine, ref)
    assert len(ref) == nres.loc[nres["array"] == "mpta", "n_res"].sum() and set(ids) <= set(cols)
    path = tmp_path / "resolved.h5"
    write_resolved(path, [part.sources], [part.harmonics], {"test": True}, [part.final_backgrounds])
    fisher = fisher_chunk(path, settings, draws=[0, 1])
    cols = [c for c in fisher.columns if c != "array"]
    mine, ref = (fisher[fisher["array"] == a][cols].reset_index(drop=True) for a in ("mine", "mpta"))
    assert len(ref) > 0
    pd.testing.assert_frame_equal(mine, ref)


def test_a_custom_array_of_its_own_span_resolves_against_its_own_background(draws, tmp_path):
    # the MPTA at 20 yr and 7 d as a table, against the built-in MPTA given that span and cadence
    mpta_long = StudySettings.parse(
        {"populations": dict(SMALL), "arrays": {"mpta": {"span_yr": 20.0, "cadence_days": 7.0}}}
    ).with_conventions("paper")
    ref_array = mpta_long.arrays.array("mpta")
    path = tmp_path / "long.csv"
    pd.DataFrame(
        {
            "name": ref_array.names,
            "ra": ref_array.psr_ra,
            "dec": ref_array.psr_dec,
            "sigma_w_ns": ref_array.sigma_w * 1e9,
        }
    ).to_csv(path, index=False)
    long = {"table": str(path), "span_yr": 20.0, "cadence_days": 7.0, "snr_threshold": 3.0}
    settings = _study(long=long).with_conventions("paper")
    nres = resolve_chunk(draws["long"].path, settings).nres
    ref = resolve_chunk(draws["mpta_long"].path, mpta_long).nres
    got, want = (t[t["array"] == a]["n_res"].to_numpy() for t, a in ((nres, "long"), (ref, "mpta")))
    assert want.sum() > 0
    np.testing.assert_array_equal(got, want)
    with pytest.raises(ValueError, match="holds no background 'T20yr_dt7d'"):
        resolve_chunk(draws["builtin"].path, settings)


def test_fisher_snr_bins_start_at_the_threshold():
    inf = float("inf")
    assert fisher_snr_bins("mpta") == (3.0, 10.0, 15.0, inf) and fisher_snr_bins("ska_white") == (5.0, 10.0, 15.0, inf)
    assert fisher_snr_bins("mine", 4) == (4.0, 10.0, 15.0, inf) and fisher_snr_bins("mine", 12.0) == (12.0, 15.0, inf)
