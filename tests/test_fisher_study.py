"""The subsample's Fisher step: one row per resolved source, the SNR of the resolve step, both
presets, and the medians of Figs 8 and A1."""

import numpy as np
import pandas as pd
import pytest
from helpers import SMALL, approx, small_study, synthetic_density

from eccpta.arrays.msp_population import build_pool
from eccpta.figures.fisher import (
    ERROR_PANELS,
    error_medians,
    plot_fisher_errors,
    snr_bins,
)
from eccpta.fisher.errors import fisher_errors
from eccpta.fisher.study import ERROR_COLUMNS, fisher_chunk
from eccpta.population.distribution import model_tracks, population_seed
from eccpta.population.draws import draw_chunk
from eccpta.population.store import DrawsFile
from eccpta.resolve.catalogue import write_resolved
from eccpta.resolve.study import resolve_chunk, resolve_in_array
from eccpta.settings import StudySettings


@pytest.fixture(scope="module")
def chunk(tmp_path_factory):
    study = small_study()
    path = tmp_path_factory.mktemp("fisher") / "chunk.h5"
    dens = np.stack([synthetic_density(study, 3e-5, seed=s) for s in (1, 2)])
    draw_chunk(path, [0, 1], ["a", "b"], dens, model_tracks(1.0, 0.5, study), 0.5, 1.0, study, {})
    return path


@pytest.fixture(scope="module")
def pool():
    return build_pool(2000, 7, chunk=20000)


def resolved_file(chunk, settings, pool, path, **kwargs):
    """The resolve step's catalogue of ``chunk`` (as rule resolve_chunk writes it) at ``path``."""
    part = resolve_chunk(chunk, settings, pool=pool, **kwargs)
    write_resolved(path, [part.sources], [part.harmonics], {"test": True}, [part.final_backgrounds])
    return path, part


@pytest.mark.parametrize("conventions", ["corrected", "paper"])
def test_every_resolved_source_of_the_subsample_gets_errors(chunk, pool, conventions, tmp_path):
    settings = StudySettings.parse({"populations": dict(SMALL)}, conventions=conventions)
    path, part = resolved_file(chunk, settings, pool, tmp_path / "resolved.h5")
    table = fisher_chunk(path, settings, pool=pool)
    sources = part.sources[part.sources["draw"] == 0]
    ref = sources[sources["array"].isin(["ska", "mpta"])]
    assert set(table["draw"]) == {0} and len(table) == len(ref) > 5
    assert set(table["e0"]) == {0.5} and set(table["C"]) == {1.0}  # the chunk's (draw_chunk above)
    key = ["model", "array", "fk"]
    merged = table.merge(ref[key + ["snr"]], on=key, suffixes=("", "_resolve"))
    assert len(merged) == len(table)
    np.testing.assert_allclose(merged["snr"], merged["snr_resolve"], rtol=1e-12)
    np.testing.assert_allclose(table["snr_fisher"], table["snr"], rtol=1e-9)  # Gamma_zz zeta^2 = SNR^2
    assert set(ERROR_COLUMNS) <= set(table.columns)
    ok = table["flags"] == ""
    for col in ("d_zeta_rel", "d_fk_rel", "d_e", "d_inc", "d_l0", "sky_area_deg2"):
        assert np.all(np.isfinite(table.loc[ok, col]) & (table.loc[ok, col] > 0))


def test_the_stored_final_background_gives_the_errors_of_a_fresh_resolution(chunk, pool, tmp_path):
    """The Fisher step reads each population's final background from the resolve step's file; the
    errors are bit for bit those against the background of resolving the population again."""
    settings = StudySettings.parse({"populations": dict(SMALL)}, conventions="paper")
    path, _ = resolved_file(chunk, settings, pool, tmp_path / "resolved.h5", draws=[0, 1], final_draws=[1])
    table = fisher_chunk(path, settings, draws=[1], pool=pool)
    f = DrawsFile(chunk)
    k = f.row(1, 1)
    pop = f.binaries(k)
    seed = population_seed(settings.draws, 1, 0.5, 1.0, 1).entropy
    pta = settings.arrays.array("ska", seed=seed, pool=pool)
    res = resolve_in_array(pop, f.background("ska", k), "ska", pta, settings)
    mine = table[(table["model"] == 1) & (table["array"] == "ska")]
    assert len(mine) == len(res.index) > 2
    for (_, row), j in zip(mine.iterrows(), res.index):
        err = fisher_errors(pop.iloc[j].to_dict(), pta, res.background, **settings.signal.snr_options)
        assert row["fk"] == pop["fk"].iloc[j]
        for col in ("d_zeta_rel", "d_fk_rel", "d_e", "d_l0", "sky_area_deg2"):
            assert row[col] == err[col], col
    with pytest.raises(
        ValueError, match=r"holds no final background of population \(model=0, e0=0.5, C=1, draw=0\) in ska"
    ):
        fisher_chunk(path, settings, draws=[0], pool=pool)


def test_medians_and_figure(chunk, pool, tmp_path):
    settings = StudySettings.parse({"populations": dict(SMALL)}, conventions="paper")
    table = fisher_chunk(resolved_file(chunk, settings, pool, tmp_path / "resolved.h5")[0], settings, pool=pool)
    med = error_medians(table, "ska")
    assert list(med["snr_bin"].unique()) == ["SNR 5-10", "SNR 10-15", "SNR > 15"]
    assert (
        med["n_sources"].sum()
        == (table["array"] == "ska").sum() - (table.loc[table["array"] == "ska", "snr"] < 5).sum()
    )
    row = med[med["n_sources"] > 0].iloc[0]
    sel = table[(table["array"] == "ska") & (table["e"] >= row["e_lo"]) & (table["e"] < row["e_hi"])]
    lo, hi = {"SNR 5-10": (5, 10), "SNR 10-15": (10, 15), "SNR > 15": (15, np.inf)}[row["snr_bin"]]
    sel = sel[(sel["snr"] >= lo) & (sel["snr"] < hi)]
    assert row["d_inc_median"] == approx(np.median(np.degrees(sel["d_inc"])))
    assert snr_bins("mpta")[0] == 3.0 and len(ERROR_PANELS) == 6
    fig = plot_fisher_errors(med, "ska")
    assert len(fig.axes) == 6
    empty = error_medians(pd.DataFrame(columns=table.columns), "mpta")
    assert (empty["n_sources"] == 0).all()
