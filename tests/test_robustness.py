"""The robustness study: one switch per variant, the red-noise scaling, the table's statistics
against direct computations, and its populations equal to the study's."""

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from helpers import approx

from eccpta.arrays.pta import PTA
from eccpta.constants import DAY, YR
from eccpta.population.diagnostics import frequency_drift
from eccpta.population.distribution import Distribution, model_density, model_tracks
from eccpta.population.model_library import build_library, table_csv
from eccpta.resolve import robustness as rb
from eccpta.resolve.study import resolve_population
from eccpta.schema import schema_defaults
from eccpta.settings import StudySettings, population_models_settings

ROOT = Path(__file__).resolve().parents[1]
ROB = {**schema_defaults("robustness"), "red_noise_factor": 3.0, "presets": ["paper"]}  # one preset: fast


def test_every_variant_differs_from_the_baseline_in_exactly_one_switch():
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    variants = rb.study_variants(config, ROB)
    base = variants["baseline"]
    assert list(variants)[0] == "baseline" and set(base) == set(rb.SWITCHES)
    assert rb.config_diff(base, base) == {}
    for name, sw in list(variants.items())[1:]:
        diff = rb.config_diff(base, sw)
        assert len(diff) == 1, (name, diff)
        ((key, (old, new)),) = diff.items()
        assert old == rb._plain(base[key]) and new != old
    # the variants: the mass calibration, no calibration, the band, the SKA noise, each C,
    # the library split by relation and by merger timescale
    assert {"calibration_by_mbh_mass", "calibration_none", "selection_band", "ska_white", "ska_red_x3"} <= set(variants)
    assert {"C_0.1", "C_1", "C_10", "mbh_relation_kormendy_ho_2013", "merger_timescale_lotz2010"} <= set(variants)
    assert {"gsmf_borch2006", "gsmf_tomczak2014", "pair_fraction_bundy2009", "pair_fraction_xu2012"} <= set(variants)
    assert variants["ska_red_x3"]["arrays.ska.red_noise_scale"] == 3.0
    # the pair-fraction substitutes swapped for the next-best shipped alternative (a library switch)
    assert variants["pair_fraction_substitutes_man2012"]["population_models.pair_fraction_substitutes"] == "man2012"
    assert "population_models.pair_fraction_substitutes" in rb.LIBRARY_SWITCHES
    assert variants["local_gsmf_chen2019"]["population_models.local_gsmf"] == "chen2019"
    assert "population_models.local_gsmf" in rb.LIBRARY_SWITCHES
    # a config whose baseline is the mass calibration gets the density one as its variant
    flipped = rb.study_variants({"population_models": {"calibration_by": "mbh_mass"}}, ROB)
    assert "calibration_by_density" in flipped
    chosen = rb.study_variants(config, {**ROB, "variants": ["ska_white"]})
    assert list(chosen) == ["baseline", "ska_white"]
    with pytest.raises(ValueError, match="robustness.variants"):
        rb.study_variants(config, {**ROB, "variants": ["no_such_variant"]})


def test_scaled_red_noise_multiplies_the_red_psd_by_the_factor_squared():
    pta = PTA(
        [0.1, 1.0, 2.0],
        [0.2, -0.3, 0.5],
        10 * YR,
        14 * DAY,
        1e-7,
        red_log10_A=[-14.5, np.nan, -14.0],
        red_gamma=[3.5, np.nan, 4.0],
    )
    f = np.geomspace(1e-9, 1e-7, 7)
    x3 = pta.red_noise_scaled(3.0)
    np.testing.assert_allclose(x3.red_psd(f), 9 * pta.red_psd(f), rtol=1e-12, atol=0)
    np.testing.assert_array_equal(x3.white_psd, pta.white_psd)
    np.testing.assert_allclose(pta.red_noise_scaled(1.0).noise_psd(f), pta.noise_psd(f), rtol=1e-15, atol=0)
    with pytest.raises(ValueError, match="factor"):
        pta.red_noise_scaled(0.0)


def _synthetic():
    """A library of 4 models, their populations at two e0 and two C, and resolved sources."""
    rng = np.random.default_rng(5)
    lib = [
        {
            "model_id": i,
            "A_yr": 1e-15 * (i + 1),
            "mbh_relation": r,
            "merger_timescale": t,
            "gsmf": "g",
            "pair_fraction": "p",
        }
        for i, (r, t) in enumerate([("a", "x"), ("b", "x"), ("a", "y"), ("b", "y")])
    ]
    pops, srcs = [], []
    for m in range(4):
        for C in (0.1, 1.0):
            for e0 in (0.0, 0.9):
                for array, scale in (("mpta", 1.0), ("ska", 1.0), ("ska", 0.0)):
                    n = int(rng.integers(1, 9))
                    ids = {"model": m, "e0": e0, "C": C, "draw": 0, "preset": "paper", "array": array}
                    pops.append(
                        {
                            **ids,
                            "red_noise_scale": scale,
                            "A_yr": 2e-15 + m * 1e-16,
                            "n_res": n,
                            "n_candidates": 100 + m,
                        }
                    )
                    srcs.append(
                        pd.DataFrame(
                            {
                                "mc": 10 ** rng.uniform(8.5, 9.8, n),
                                "q": rng.uniform(0.1, 1, n),
                                "z": rng.uniform(0.01, 1.2, n),
                                "fk": 10 ** rng.uniform(-8.8, -7.5, n),
                                "e": rng.uniform(0, 0.9, n),
                                "snr": rng.uniform(5, 30, n),
                            }
                        ).assign(f2=lambda d: 2 * d["fk"], **ids, red_noise_scale=scale)
                    )
    return lib, pd.DataFrame(pops), pd.concat(srcs, ignore_index=True)


def test_variant_rows_match_direct_statistics():
    lib, pops, srcs = _synthetic()
    rob = {**ROB, "e0_values": [0.0, 0.9], "C_values": [0.1, 1.0]}
    base = rb.baseline_switches({}, rob)
    spans = {"mpta": 10 * YR, "ska": 30 * YR}
    for switches, models, cs, scale in (
        (base, {0, 1, 2, 3}, {0.1, 1.0}, 1.0),
        ({**base, "library.mbh_relation": "a"}, {0, 2}, {0.1, 1.0}, 1.0),
        ({**base, "library.merger_timescale": "y"}, {2, 3}, {0.1, 1.0}, 1.0),
        ({**base, "C_values": (1.0,)}, {0, 1, 2, 3}, {1.0}, 1.0),
        ({**base, "arrays.ska.red_noise_scale": 0.0}, {0, 1, 2, 3}, {0.1, 1.0}, 0.0),
    ):
        (row,) = rb.variant_rows("v", switches, base, lib, pops, srcs, rob, spans)
        assert len(json.loads(row["config_diff"])) == (0 if switches is base else 1)
        p = pops[pops["model"].isin(models) & pops["C"].isin(cs)]
        s = srcs[srcs["model"].isin(models) & srcs["C"].isin(cs)]
        assert row["n_populations"] == len(models) * len(cs) * 2 and row["n_models"] == len(models)
        ska = p[(p["array"] == "ska") & (p["red_noise_scale"] == scale)]
        lo, hi = ska[ska["e0"] == 0.0]["n_res"].to_numpy(float), ska[ska["e0"] == 0.9]["n_res"].to_numpy(float)
        assert row["nres_median_ska_e0_0"] == approx(np.median(lo)) and row["nres_mean_ska_e0_0.9"] == approx(hi.mean())
        r = hi.mean() / lo.mean()
        se = r * np.sqrt(hi.var(ddof=1) / hi.size / hi.mean() ** 2 + lo.var(ddof=1) / lo.size / lo.mean() ** 2)
        assert row["e0_ratio_ska"] == approx(r) and row["e0_ratio_se_ska"] == approx(se)
        ss = s[(s["array"] == "ska") & (s["red_noise_scale"] == scale)]
        assert row["n_sources_ska"] == len(ss)
        assert row["median_log10_f2_ska"] == approx(np.median(np.log10(ss["f2"])))
        assert row["median_z_ska"] == approx(np.median(ss["z"]))
        assert row["frac_e_below_0.6_ska"] == approx(np.mean(ss["e"] < 0.6))
        d_f = frequency_drift(ss["mc"], ss["z"], ss["fk"], ss["e"], spans["ska"])
        assert row["frac_D_f_above_1_ska"] == approx(np.mean(d_f > 1))
        assert row["A_yr_library_median"] == approx(np.median([lib[m]["A_yr"] for m in models]))
        sm = s[s["array"] == "mpta"]
        assert row["median_log10_mc_mpta"] == approx(np.median(np.log10(sm["mc"])))
        assert not any(np.isnan(v) for v in row.values() if isinstance(v, float))


def _merge(base, over):
    """``over`` on top of ``base``, recursively (Snakemake's --configfile layering)."""
    out = dict(base)
    for k, v in over.items():
        out[k] = _merge(base.get(k, {}), v) if isinstance(v, dict) else v
    return out


@pytest.fixture(scope="module")
def quick_config(tmp_path_factory):
    """config.yaml + quick.yaml + tiny.yaml, with its library written to a scratch models.csv."""
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    for name in ("quick.yaml", "tiny.yaml"):
        config = _merge(config, yaml.safe_load((ROOT / "config" / name).read_text()))
    path = tmp_path_factory.mktemp("lib") / "models.csv"
    path.write_text(table_csv(build_library(population_models_settings(config["population_models"]))[1]))
    config["populations"]["models_csv"] = str(path)
    return config


def test_the_study_on_real_populations_is_the_studys_own(quick_config):
    """The baseline resolves exactly the study's populations (same seeds, tiers and library), the
    white-noise variant shares its draws, and no population column is NaN."""
    rob = {**ROB, "models": [0], "e0_values": [0.0, 0.9], "C_values": [1.0], "variants": ["ska_white"], "workers": 1}
    table, sources = rb.robustness_study(quick_config, rob)
    assert list(table["variant"]) == ["baseline", "ska_white"]
    settings = StudySettings.parse(quick_config)
    for e0 in (0.0, 0.9):
        for array, col in (("mpta", "mpta"), ("ska", "ska"), ("ska_white", "ska")):
            ours = resolve_population(0, e0, 1.0, 0, array, settings=settings)
            row = table.iloc[int(array == "ska_white")]
            assert row[f"nres_median_{col}_e0_{e0:g}"] == len(ours)
    for col in table.columns:
        if col.startswith(("nres_", "n_", "A_yr", "candidates")):
            assert table[col].notna().all(), col
    for array in ("mpta", "ska"):
        has = table[f"n_sources_{array}"] > 0
        assert table.loc[has, [f"median_log10_f2_{array}", f"median_z_{array}"]].notna().all().all()


def test_the_study_gives_the_same_table_with_the_stored_tracks_and_two_workers(quick_config):
    """Two workers holding the given tracks, a model key shared by two libraries (its density
    computed once) and the mass calibration's root-finds on the pool give the table and sources of
    one process computing everything itself."""
    variants = ["calibration_none", "calibration_by_mbh_mass"]
    rob = {**ROB, "models": [0], "e0_values": [0.0], "C_values": [1.0], "variants": variants}
    settings = StudySettings.parse(quick_config)
    libraries = [
        (build_library(population_models_settings({**quick_config["population_models"], "calibration": c}))[1], [1.0])
        for c in ("measured", "none")
    ]
    tasks, owners = rb._model_tasks(settings, libraries, rob, None)
    assert len(tasks) == 1 and owners[0] == [(0, 0), (1, 0)]  # one model key, in both libraries
    alone = rb.robustness_study(quick_config, rob, workers=1)
    tracks = {(1.0, 0.0): model_tracks(1.0, 0.0, settings.draws)}
    shared = rb.robustness_study(quick_config, rob, tracks=tracks, workers=2)
    for ours, theirs in zip(alone, shared, strict=True):
        pd.testing.assert_frame_equal(ours, theirs, check_exact=True)
    assert list(alone[0]["variant"]) == ["baseline", *variants]


def _blas_threads():
    from threadpoolctl import threadpool_info

    return [p["num_threads"] for p in threadpool_info() if p["user_api"] == "blas"]


def _worker_state():
    return _blas_threads(), dict(rb._TRACKS)


def test_the_study_workers_run_one_blas_thread_and_their_initializer():
    """Whatever BLAS thread count the job's environment sets (Snakemake: the job's threads), each of
    the study's worker processes runs one BLAS thread, and the initializer it is given."""
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=2, user_api="blas"):  # as OPENBLAS_NUM_THREADS=2 would
        if not _blas_threads() or max(_blas_threads()) < 2:
            pytest.skip("this BLAS runs one thread here")
        with rb._executor(2, initializer=rb._share_tracks, initargs=({"key": "tracks"},)) as ex:
            states = [ex.submit(_worker_state).result() for _ in range(4)]
    assert all(threads == [1] * len(threads) and threads for threads, _ in states)
    assert all(tracks.get("key") == "tracks" for _, tracks in states)


def test_a_model_keys_faint_backgrounds_are_scaled_between_its_libraries(quick_config):
    """The faint cells' expected backgrounds are linear in the density: the ones a key's second
    library gets, scaled from the first library's, equal those of its own density within rounding,
    and the first library's are its own, bit for bit."""
    settings = StudySettings.parse(quick_config)
    study = settings.draws
    key = build_library(population_models_settings(quick_config["population_models"]))[1][0]["model_key"]
    dens, tracks = model_density(key, study), model_tracks(1.0, 0.9, study)
    first, second = (Distribution(dens * s, tracks, study) for s in (2.7, 1.0))
    shared = {}
    assert rb._faint_backgrounds(first, 2.7, (1.0, 0.9), shared) is first.faint_backgrounds
    scaled = rb._faint_backgrounds(second, 1.0, (1.0, 0.9), shared)
    for name, own in second.faint_backgrounds.items():
        assert own.hc2.max() > 0
        np.testing.assert_allclose(scaled[name].hc2, own.hc2, rtol=1e-12, atol=0)
        np.testing.assert_allclose(scaled[name].sh_vp, own.sh_vp, rtol=1e-12, atol=0)


def test_a_model_task_gives_each_library_what_it_gives_it_alone(quick_config):
    """A task of one model key at two density scales (faint backgrounds shared) resolves each scale
    as a task of that scale alone: the same counts, A_yr within rounding."""
    settings = StudySettings.parse(quick_config)
    key = build_library(population_models_settings(quick_config["population_models"]))[1][0]["model_key"]
    common = ((0.0, 0.9), (1.0,), (0,), None)
    instances = [(0, 2.7, (1.0,)), (0, 1.0, (1.0,))]
    both = rb._model_task((settings, ("paper",), key, instances, *common))
    for inst, (pops, _) in zip(instances, both, strict=True):
        ((alone, _),) = rb._model_task((settings, ("paper",), key, [inst], *common))
        assert [p["n_res"] for p in pops] == [p["n_res"] for p in alone]
        assert [p["A_yr"] for p in pops] == approx([p["A_yr"] for p in alone], rel=1e-12)
