"""The h_th study (Fig. 3) and the convention study on small draws files: seeded choice of deep
catalogues, N_res nested in h_th and equal to separate resolutions, conventions against the default."""

import numpy as np
import pandas as pd
import pytest
from helpers import SMALL, approx, small_study, synthetic_density

from eccpta.arrays.msp_population import build_pool
from eccpta.paper import NRES
from eccpta.population.distribution import model_tracks, population_seed
from eccpta.population.draws import draw_chunk
from eccpta.population.store import DrawsFile
from eccpta.pta import array_from_config
from eccpta.resolve.experiments import (
    CONVENTION_VARIANTS,
    choose_catalogues,
    convention_study,
    convention_summary,
    threshold_study,
    threshold_summary,
)
from eccpta.resolve.study import nres_summary, preset_table, resolve_in_array
from eccpta.settings import StudySettings

H_THRESHOLDS = [1e-16, 1.5e-17, 3e-17, 6e-17]


@pytest.fixture(scope="module")
def draws_files(tmp_path_factory):
    """Two draws chunk files (e0 = 0 and 0.5, C = 1) of three models, two draws each; draw 0 is
    the deep (threshold-study) draw, stored down to h = 1e-17."""
    study = small_study()
    path = tmp_path_factory.mktemp("draws")
    dens = np.stack([synthetic_density(study, 3e-5, seed=s) for s in (1, 2, 3)])
    files = []
    for e0 in (0.0, 0.5):
        f = path / f"chunk~0_C~1_e0~{e0:g}.h5"
        draw_chunk(f, [0, 1, 2], ["a", "b", "c"], dens, model_tracks(1.0, e0, study), e0, 1.0, study, {})
        files.append(str(f))
    return files


CONFIG = StudySettings.parse({"populations": dict(SMALL)})


@pytest.fixture(scope="module")
def pool():
    """A small SKA pool (2000 pulsars): the arrays draw their 200 pulsars from it."""
    return build_pool(2000, 7, chunk=20000)


def resolve_stored(draws_files, e0, model, draw, array, pool, config):
    """N_res and candidates of one stored population resolved on its own (the workflow path)."""
    f = DrawsFile(next(p for p in draws_files if DrawsFile(p).e0 == e0))
    k = f.row(model, draw)
    seed = population_seed(small_study(), model, e0, 1.0, draw).entropy
    pta = array_from_config(array, seed=seed, pool=pool)
    res = resolve_in_array(f.binaries(k), f.background("ska" if array == "ska_white" else array, k), array, pta, config)
    return res.index.size, res.n_candidates


def test_choose_catalogues_is_seeded_and_capped():
    table = pd.DataFrame({"e0": [0.0] * 5 + [0.5] * 2, "row": range(7)})
    a, b = choose_catalogues(table, 3, seed=1), choose_catalogues(table, 3, seed=1)
    assert a.equals(b)
    assert a.groupby("e0").size().to_dict() == {0.0: 3, 0.5: 2}
    assert not choose_catalogues(table, 3, seed=2).equals(a) or len(table) <= 3


def test_threshold_study_nests_and_equals_separate_resolutions(draws_files, pool):
    table = threshold_study(draws_files, CONFIG, h_thresholds=H_THRESHOLDS, n_per_e0=5, array="ska_white", pool=pool)
    # only the deep draw is stored below the lowest threshold; 3 models per e0
    assert set(table["draw"]) == {0} and table.groupby("e0")["model"].nunique().to_dict() == {0.0: 3, 0.5: 3}
    for _, grp in table.groupby(["e0", "model"]):
        grp = grp.sort_values("h_threshold")
        assert np.all(np.diff(grp["n_res"]) <= 0) and np.all(np.diff(grp["n_candidates"]) <= 0)
    assert table["n_res"].min() > 0
    assert (table.groupby(["e0", "model"])["n_res"].agg(lambda n: n.max() - n.min()) > 0).any()
    for row in table.itertuples(index=False):
        config = StudySettings.parse({"populations": dict(SMALL), "resolve": {"h_threshold": row.h_threshold}})
        got = resolve_stored(draws_files, row.e0, row.model, row.draw, "ska_white", pool, config)
        assert got == (row.n_res, row.n_candidates)
    summary = threshold_summary(table)
    assert len(summary) == 2 * len(H_THRESHOLDS) and set(summary["n_catalogues"]) == {3}
    assert np.all(summary["p16"] <= summary["median"]) and np.all(summary["median"] <= summary["p84"])


def test_convention_study_against_the_default(draws_files, pool):
    table = convention_study(draws_files, CONFIG, n_populations=6, arrays=("mpta", "ska"), pool=pool)
    assert set(table["convention"]) == set(CONVENTION_VARIANTS) and len(table) == 2 * 6 * len(CONVENTION_VARIANTS)
    for array, grp in table.groupby("array"):
        wide = grp.pivot_table(index=["model", "e0", "draw"], columns="convention", values="n_res")
        # counting the sub-1/T harmonics only adds SNR terms, so it can only resolve more
        assert np.all(wide["harmonics_below_band_only"] >= wide["corrected"])
        for (model, e0, draw), n in wide["corrected"].items():
            assert resolve_stored(draws_files, e0, model, draw, array, pool, CONFIG)[0] == n
    ska = table[table["array"] == "ska"].pivot_table(
        index=["model", "e0", "draw"], columns="convention", values="n_res"
    )
    assert ska["corrected"].min() > 0 and (ska["subtract_t0_only"] > ska["corrected"]).any()
    summary = convention_summary(table).set_index(["array", "convention"])
    assert summary.loc[("ska", "corrected"), "mean_change"] == 0.0
    assert summary.loc[("mpta", "harmonics_below_band_only"), "mean_change"] > 0.0
    assert summary.loc[("ska", "corrected"), "mean_n_res"] == approx(ska["corrected"].mean())


def test_e0_decomposition_counts_candidates_and_resolved_per_bin(draws_files, pool):
    from eccpta.population.store import DrawsFile
    from eccpta.resolve.decomposition import E_EDGES, FK_EDGES, e0_decomposition
    from eccpta.resolve.study import resolve_chunk

    resolved, candidates = {}, None
    for preset, draws in (("paper", None), ("corrected", [0])):
        parts = [resolve_chunk(p, CONFIG.with_conventions(preset), draws=draws, pool=pool) for p in draws_files]
        resolved[preset] = pd.concat([p.sources for p in parts], ignore_index=True)
        candidates = pd.concat([p.candidates for p in parts], ignore_index=True) if draws is None else candidates
    table = e0_decomposition(candidates, resolved, subsample_draws=[0])
    fk = table[table["binning"] == "fk"]
    # candidates: mean per population of h > h_th in each f_k bin, summing to the mean candidates
    for e0, path in ((0.0, draws_files[0]), (0.5, draws_files[1])):
        f = DrawsFile(path)
        n = [int((f.binaries(k)["h"] > 6e-17).sum()) for k in range(len(f.records))]
        cand = fk[(fk["array"] == "candidates") & (fk["populations"] == "all") & (fk["e0"] == e0)]
        assert len(cand) == len(FK_EDGES) - 1
        assert cand["mean_per_population"].sum() == approx(np.mean(n))
        ecc = table[
            (table["binning"] == "e")
            & (table["array"] == "candidates")
            & (table["populations"] == "all")
            & (table["e0"] == e0)
        ]
        assert len(ecc) == len(E_EDGES) - 1 and ecc["mean_per_population"].sum() == approx(np.mean(n))
    # resolved: the bins add up to the mean N_res of each preset, array and e0
    for preset, sets in (("paper", ("all", "subsample")), ("corrected", ("subsample",))):
        got = fk[fk["conventions"] == preset]
        assert set(got["populations"]) == set(sets)
        for (array, e0), grp in resolved[preset].groupby(["array", "e0"]):
            row = got[(got["populations"] == sets[0]) & (got["array"] == array) & (got["e0"] == e0)]
            n_pop = row["n_populations"].iloc[0]
            assert row["mean_per_population"].sum() == approx(len(grp) / n_pop)


def _nres(draws, values):
    """nres.csv rows: the same N_res values in each (array, e0), one per draw."""
    return pd.DataFrame(
        [
            {"array": a, "e0": e0, "draw": d, "n_res": v}
            for a in ("mpta", "ska")
            for e0 in (0.0, 0.9)
            for d, v in zip(draws, values)
        ]
    )


def test_nres_summary_gives_quantiles_and_the_papers_values():
    """Median, 16/84 percentiles (linear interpolation: position 0.16 (n - 1) of the sorted values)
    and mean per (array, e0), beside eccpta.paper.NRES; NaN where the paper gives none."""
    values = [1.0, 2.0, 3.0, 4.0, 10.0]
    nres = pd.concat([_nres(range(5), values), pd.DataFrame([{"array": "ska", "e0": 0.5, "draw": 0, "n_res": 7}])])
    summary = nres_summary(nres).set_index(["array", "e0"])
    row = summary.loc[("ska", 0.9)]
    assert (row["n_populations"], row["median"], row["mean"]) == (5, 3.0, 4.0)
    assert row["p16"] == approx(1 + 0.64 * (2 - 1), rel=1e-12) and row["p84"] == approx(4 + 0.36 * (10 - 4), rel=1e-12)
    assert tuple(row[["paper_median", "paper_p16", "paper_p84"]]) == NRES[("ska", 0.9)]
    assert np.isnan(summary.loc[("ska", 0.5), "paper_median"]) and summary.loc[("ska", 0.5), "median"] == 7
    assert list(summary.index) == [("mpta", 0.0), ("mpta", 0.9), ("ska", 0.0), ("ska", 0.5), ("ska", 0.9)]


def test_preset_table_compares_the_presets_on_the_subsample():
    """A preset resolved on all draws gets rows for all and for the subsample; one resolved on the
    subsample only, subsample rows; sem = std (ddof 1) / sqrt(n)."""
    table = preset_table(
        {"paper": _nres(range(4), [2.0, 4.0, 6.0, 9.0]), "corrected": _nres([0, 1], [1.0, 3.0])}, subsample_draws=[0, 1]
    )
    keys = table[["conventions", "populations"]].drop_duplicates().apply(tuple, axis=1).tolist()
    assert keys == [("paper", "all"), ("paper", "subsample"), ("corrected", "subsample")]
    rows = table.set_index(["conventions", "populations", "array", "e0"])
    assert rows.loc[("paper", "all", "ska", 0.0), "mean"] == 5.25
    assert rows.loc[("paper", "all", "ska", 0.0), "sem"] == approx(np.std([2, 4, 6, 9], ddof=1) / 2, rel=1e-12)
    assert rows.loc[("paper", "subsample", "mpta", 0.9), "median"] == 3.0
    assert rows.loc[("corrected", "subsample", "ska", 0.9), "sem"] == approx(
        np.std([1, 3], ddof=1) / np.sqrt(2), rel=1e-12
    )
