"""Distributions and Monte-Carlo populations: config defaults, the volume factor, the
g(n, e) table and the fast background against the exact one, power conservation over harmonics,
the h_c ~ f^(-2/3) slope of a circular GW-driven population, unbiased Poisson draws,
reproducibility and bit-identical rechunking (of the populations and of their resolution)."""

import dataclasses
from pathlib import Path

import h5py
import numpy as np
import pandas as pd
import pytest
import yaml
from helpers import SMALL, approx, small_study, synthetic_density
from scipy import stats

from eccpta.checksums import CorruptFileError
from eccpta.constants import DAY, MPC, MSUN, YR, G
from eccpta.constants import C as C_LIGHT
from eccpta.cosmology import make_cosmology
from eccpta.population import distribution as distribution_module
from eccpta.population.distribution import (
    Distribution,
    _volume_factor,
    cell_grid,
    luminosity_distance_mpc,
    model_tracks,
    population_backgrounds,
    population_seed,
)
from eccpta.population.draws import _cached_distribution, draw_chunk, draw_population
from eccpta.population.evolution import chirp_mass, evolve
from eccpta.population.store import COLUMNS, DrawsFile, read_population, save_densities, save_tracks
from eccpta.schema import schema_defaults
from eccpta.settings import (
    SEED,
    StudySettings,
    draw_settings,
    populations_settings,
)
from eccpta.signal.amplitude import hc2_harmonic
from eccpta.signal.background import Background, GTable, binned_backgrounds
from eccpta.signal.harmonics import F_e, g_ne, n_max

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def study():
    return small_study()


@pytest.fixture(scope="module")
def tracks05(study):
    return model_tracks(1.0, 0.5, study)


def test_defaults_match_schema_and_config():
    config = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    assert config["populations"] == schema_defaults("populations")
    assert populations_settings(config["populations"]) == populations_settings(schema_defaults("populations"))
    assert populations_settings(config["populations"]).e0_values == tuple(config["populations"]["e0_values"])
    assert config["seed"] == SEED


@pytest.mark.parametrize(
    "bad, key",
    [
        ({"fk_min": 1e-5}, "fk_min"),
        ({"n_draws": 0}, "n_draws"),
        ({"e0_values": [1.0]}, "e0_values"),
        ({"bogus": 1}, "bogus"),
        ({"log10_m_max": 7.0}, "log10_m_min"),
    ],
)
def test_bad_config_is_rejected(bad, key):
    with pytest.raises(ValueError, match=key):
        populations_settings(bad)


def test_frequency_range_covers_subband_and_nyquist():
    """The default f_k range starts below 1/T of both arrays and ends above 1/(2 dt)."""
    st = StudySettings.parse().draws
    g = cell_grid(st)
    f_lo, f_hi = np.exp(g.lnf_edges[[0, -1]])
    for a in st.arrays.values():
        assert f_lo < 1 / a.span / 10 and f_hi > 1 / (2 * a.cadence)


def test_volume_factor_is_dvc_dz_dz_dt(study):
    """(dz/dt_r)(dV_c/dz) = 4 pi c D_L^2/(1+z) (docs/equations.md §5b), against astropy."""
    cosmo = make_cosmology()
    z = np.array([0.05, 0.4, 1.2])
    dvdz = 4 * np.pi * cosmo.differential_comoving_volume(z).to_value("Mpc3 / sr")
    dzdt = cosmo.H(z).to_value("1/s") * (1 + z)
    np.testing.assert_allclose(_volume_factor(study, z), dvdz * dzdt, rtol=1e-5)


def test_cell_counts_follow_comoving_merger_equation(study, tracks05):
    """Counts = n ΔlogM Δq Δlnf ∫4πcD_L²/(1+z)dz × f_r/(df_r/dt_r), at one cell, by hand."""
    dens = synthetic_density(study)
    dist = Distribution(dens, tracks05, study)
    g = dist.grid
    iz, im, iq, jf = 2, 1, 1, 20
    zs = np.linspace(g.z_edges[iz], g.z_edges[iz + 1], 2001)
    vol = np.trapezoid(_volume_factor(study, zs), zs)
    fr = np.exp(g.lnf[jf]) * (1 + g.z[iz])
    res = np.exp(np.interp(np.log(fr), tracks05.ln_f, np.log(tracks05.residence[:, im, iq])))
    expect = dens[iz, im, iq] * vol * res * np.diff(g.lm_edges)[im] * np.diff(g.q_edges)[iq] * np.diff(g.lnf_edges)[jf]
    assert dist.counts[iz, im, iq, jf] == approx(expect, rel=1e-3)  # 16-node trapezoid in z


def test_g_table_accuracy():
    """The g(n, e) table is within 1e-4 of the peak of the exact g(n, e), n <= n_max(e)."""
    table = GTable(e_max=0.9, du=0.005)
    rng = np.random.default_rng(1)
    for e in np.concatenate([[0.0, 1e-4, 0.9], rng.uniform(0, 0.9, 40)]):
        n = np.arange(1, n_max(e) + 1)
        exact = g_ne(n, e)
        assert np.max(np.abs(table(n, e) - exact)) <= 1e-4 * exact.max()
        assert table(n, e).sum() >= 0.998 * F_e(e)  # n_max keeps >= 99.8% of the power


def test_fast_background_matches_exact():
    """binned_backgrounds (g table + per-bin harmonic sums) equals Background.from_binaries:
    to 5e-3 in every bin holding >= 1e-3 of the peak bin, 1e-4 in total, for both spans; e above
    the table's e_max goes through the exact path; chunking does not change it."""
    rng = np.random.default_rng(7)
    m = 400
    zeta = 10 ** rng.uniform(-13, -11, m)
    fk = np.exp(rng.uniform(np.log(1e-10), np.log(5e-7), m))
    e = np.where(rng.random(m) < 0.2, 0.0, rng.uniform(0, 0.95, m))
    inc = np.arccos(rng.uniform(-1, 1, m))
    table = GTable(e_max=0.9, du=0.005)
    spans, cad = [10 * YR, 30 * YR], 14 * DAY
    fast = binned_backgrounds(zeta, fk, e, inc, spans, cad, g_table=table)
    for bg, part in zip(fast, binned_backgrounds(zeta, fk, e, inc, spans, cad, g_table=table, chunk=97)):
        np.testing.assert_allclose(part.hc2, bg.hc2, rtol=1e-12)  # the chunks add up
        np.testing.assert_allclose(part.sh_vp, bg.sh_vp, rtol=1e-12)
    for span, bg in zip(spans, fast):
        exact = Background.from_binaries(zeta, fk, e, inc, span, cad)
        big = exact.hc2 >= 1e-3 * exact.hc2.max()
        np.testing.assert_allclose(bg.hc2[big], exact.hc2[big], rtol=5e-3)
        np.testing.assert_allclose(bg.sh_vp[big], exact.sh_vp[big], rtol=5e-3)
        assert bg.hc2.sum() == approx(exact.hc2.sum(), rel=1e-4)
        assert np.all((bg.hc2 > 0) <= (exact.hc2 > 0))
    # a circular population is exact (only n = 2)
    circ = binned_backgrounds(zeta, fk, np.zeros(m), inc, spans[:1], cad, g_table=table)[0]
    np.testing.assert_allclose(
        circ.hc2, Background.from_binaries(zeta, fk, np.zeros(m), inc, spans[0], cad).hc2, rtol=1e-12
    )


def test_harmonics_conserve_emitted_power():
    """Energy flux of harmonic n ~ f_n^2 h_n^2 ~ n h_c,n^2, so sum_n (n/2) h_c,n^2(e) =
    F(e) h_c,2^2(e=0) (Peters & Mathews: sum_n g = F); n_max keeps >= 99.8% of it, and the binned
    background of in-band binaries holds sum_n h_c,n^2 exactly (nothing lost or double counted)."""
    zeta, fk, inc, span = 1e-12, 3e-9, 0.7, 30 * YR
    circ = hc2_harmonic(zeta, fk, 0.0, inc, 2, span)
    for e in (0.1, 0.5, 0.8):
        n = np.arange(1, 3000)
        power = np.sum(n / 2 * hc2_harmonic(zeta, fk, e, inc, n, span))
        assert power == approx(F_e(e) * circ, rel=1e-9)
        nk = np.arange(1, n_max(e) + 1)
        kept = np.sum(nk / 2 * hc2_harmonic(zeta, fk, e, inc, nk, span))
        assert 0.998 * power <= kept <= power
    # binned background: every harmonic of binaries whose n_max harmonic is below Nyquist
    rng = np.random.default_rng(2)
    e = rng.uniform(0, 0.8, 50)
    fk = rng.uniform(1.2e-9, 3e-9, 50)
    z = np.full(50, zeta)
    i = np.arccos(rng.uniform(-1, 1, 50))
    bg = binned_backgrounds(z, fk, e, i, [span], 14 * DAY, g_table=GTable(e_max=0.9, du=0.005))[0]
    total = sum(np.sum(hc2_harmonic(z[k], fk[k], e[k], i[k], np.arange(1, n_max(e[k]) + 1), span)) for k in range(50))
    assert bg.hc2.sum() == approx(total, rel=1e-4)


def test_circular_gw_driven_population_has_hc_slope_minus_two_thirds():
    """A circular, GW-driven population (no stellar hardening: C = 0): its expected spectrum
    sum_cells (dN/dln f) <h^2> at f = 2 f_k goes exactly as f^(-4/3), and a drawn population's
    binned background has h_c^2 ~ f^(-4/3), i.e. h_c ~ f^(-2/3). (Redshifts below 0.33 are left
    empty in the draw: the nearest sources make the per-bin sums heavy-tailed, which steepens the
    typical spectrum where bins hold few binaries.)"""
    st = small_study(n_z=4, d_ln_f=0.1, fk_min=2e-9, log10_m_min=8.5, log10_m_max=9.0, d_log10_m=0.5)
    g = cell_grid(st)
    tracks = evolve(10.0 ** g.lm[:, None], g.q[None, :], 0.0, 0.0, f_min=1e-14, f_max=5e-6, step=0.02)
    dens = np.full(g.shape[:3], 3e-2)
    dens[0] = 0.0
    dist = Distribution(dens, tracks, st)
    # expectation: <h^2> = 32/5 zeta^2 (2 pi f_k)^(4/3) at the cell centres
    mc = chirp_mass(10.0 ** g.lm[:, None], g.q[None, :]) * MSUN
    dl = luminosity_distance_mpc(st, g.z) * MPC
    zeta = (G * mc[None] * (1 + g.z)[:, None, None]) ** (5 / 3) / (C_LIGHT**4 * dl[:, None, None])
    fk = np.exp(g.lnf)
    spec = np.einsum("zmqf,zmq,f->f", dist.counts, zeta**2, 32 / 5 * (2 * np.pi * fk) ** (4 / 3))
    slope = np.polyfit(np.log(2 * fk), np.log(spec), 1)[0]
    assert slope == approx(-4 / 3, abs=2e-3)
    pop = dist.sample(5)
    assert np.all(pop["e"] == 0) and len(pop) > 5e5
    bg = population_backgrounds(pop, st)["ska"]
    f = bg.bin_centres
    sel = (np.arange(f.size) >= 6) & (f < 1.5e-8)
    slope = np.polyfit(np.log(f[sel]), np.log(bg.hc2[sel]), 1)[0]
    assert slope == approx(-4 / 3, abs=0.1)


def test_poisson_draws_are_unbiased(study, tracks05):
    """Mean count over draws matches the expected total; the z cells are populated in proportion
    to their expected counts (chi^2)."""
    dens = synthetic_density(study, level=5e-6)
    dist = Distribution(dens, tracks05, study)
    assert 50 < dist.total < 2000
    n_rep = 300
    totals, per_z = [], np.zeros(dist.grid.z.size)
    for k in range(n_rep):
        pop = dist.sample([11, k])
        totals.append(len(pop))
        per_z += np.histogram(pop["z"], bins=dist.grid.z_edges)[0]
    mean = np.mean(totals)
    assert abs(mean - dist.total) < 4 * np.sqrt(dist.total / n_rep)
    assert np.var(totals, ddof=1) == approx(dist.total, rel=0.25)  # Poisson: var = mean
    expected = dist.counts.sum(axis=(1, 2, 3)) * n_rep
    chi2 = np.sum((per_z - expected) ** 2 / expected)
    assert stats.chi2.sf(chi2, per_z.size - 1) > 1e-4


def test_population_columns_and_ranges(study, tracks05):
    dist = Distribution(synthetic_density(study, 2e-5), tracks05, study)
    pop = dist.sample(1)
    assert tuple(pop.columns) == COLUMNS and len(pop) > 1000
    g = dist.grid
    assert pop["z"].between(0, g.z_edges[-1]).all()
    assert pop["fk"].between(*np.exp(g.lnf_edges[[0, -1]])).all()
    assert pop["e"].between(0, 1, inclusive="left").all()
    assert pop["inc"].between(0, np.pi).all() and pop["dec"].between(-np.pi / 2, np.pi / 2).all()
    assert abs(np.cos(pop["inc"]).mean()) < 0.05 and abs(np.sin(pop["dec"]).mean()) < 0.05
    dl = luminosity_distance_mpc(study, pop["z"].to_numpy()) * MPC
    mcz = pop["mc"] * (1 + pop["z"]) * MSUN
    np.testing.assert_allclose(pop["zeta"], (G * mcz) ** (5 / 3) / (C_LIGHT**4 * dl), rtol=1e-12)
    np.testing.assert_allclose(pop["h"], 2 * pop["zeta"] * (np.pi * pop["fk"]) ** (2 / 3), rtol=1e-12)


def test_seeds_and_reproducibility(study, tracks05):
    dist = Distribution(synthetic_density(study, 2e-5), tracks05, study)
    s1 = population_seed(study, 3, 0.5, 1.0, 1)
    assert s1.entropy == [study.seed, 3, 1, 0, 1]
    a = dist.sample(s1)
    b = dist.sample(population_seed(study, 3, 0.5, 1.0, 1))
    c = dist.sample(population_seed(study, 3, 0.5, 1.0, 0))
    assert a.equals(b) and not a.equals(c)
    with pytest.raises(ValueError, match="e0"):
        population_seed(study, 3, 0.3, 1.0, 0)


def test_rechunking_gives_bit_identical_populations(tmp_path, study, tracks05):
    """Populations written by one job holding models [4, 9] equal those of two one-model jobs."""
    d4, d9 = synthetic_density(study, 2e-5, seed=4), synthetic_density(study, 2e-5, seed=9)
    rec = {"test": True}
    draw_chunk(tmp_path / "ab.h5", [4, 9], ["a", "b"], np.stack([d4, d9]), tracks05, 0.5, 1.0, study, rec)
    draw_chunk(tmp_path / "a.h5", [4], ["a"], d4[None], tracks05, 0.5, 1.0, study, rec)
    draw_chunk(tmp_path / "b.h5", [9], ["b"], d9[None], tracks05, 0.5, 1.0, study, rec)
    for model, single in ((4, "a.h5"), (9, "b.h5")):
        for draw in range(study.populations.n_draws):
            p1, r1 = read_population(tmp_path / "ab.h5", model, draw)
            p2, r2 = read_population(tmp_path / single, model, draw)
            assert p1.equals(p2) and r1["n_binaries"] == r2["n_binaries"]
    with h5py.File(tmp_path / "ab.h5") as ab, h5py.File(tmp_path / "b.h5") as b:
        np.testing.assert_array_equal(ab["bg/ska/hc2"][2:], b["bg/ska/hc2"][()])
        np.testing.assert_array_equal(ab["e_hist"][2:], b["e_hist"][()])
    # the stored binaries are those of the population above the cut, and the file is reproducible
    dist = Distribution(d9, tracks05, study)
    full = dist.sample(population_seed(study, 9, 0.5, 1.0, 1))
    stored, _ = read_population(tmp_path / "b.h5", 9, 1)
    kept = full[full["h"] >= study.populations.storage_h_min].reset_index(drop=True)
    assert len(full) > 1000 and 10 < len(kept) < len(full)
    np.testing.assert_array_equal(stored["fk"], kept["fk"])
    np.testing.assert_allclose(stored["mc"], kept["mc"], rtol=1e-7)
    draw_chunk(tmp_path / "b2.h5", [9], ["b"], d9[None], tracks05, 0.5, 1.0, study, rec)
    assert (tmp_path / "b.h5").read_bytes() == (tmp_path / "b2.h5").read_bytes()


def test_unstored_populations_are_drawn_again_bit_for_bit(tmp_path, study, tracks05):
    """A draws file that stores only draw 0 (populations.stored_draws) gives every other population's
    binaries drawn again from the density and tracks files, equal bit for bit to a file storing all;
    a changed density file or a missing one stops the reader with an error naming it."""
    d4, d9 = synthetic_density(study, 2e-5, seed=4), synthetic_density(study, 2e-5, seed=9)
    save_densities(tmp_path / "density.h5", [4, 9], ["a", "b"], np.stack([d4, d9]))
    save_tracks(tmp_path / "tracks.h5", tracks05)
    sections = {"populations": dict(SMALL, stored_draws=[0])}
    lean = draw_settings(sections)
    sources = {"density": tmp_path / "density.h5", "tracks": tmp_path / "tracks.h5", "sections": sections}
    args = ([4, 9], ["a", "b"], np.stack([d4, d9]), tracks05, 0.5, 1.0, lean, {})
    draw_chunk(tmp_path / "all.h5", *args)
    (tmp_path / "draws").mkdir()
    draw_chunk(tmp_path / "draws" / "lean.h5", *args, sources=sources)
    full, part = DrawsFile(tmp_path / "all.h5"), DrawsFile(tmp_path / "draws" / "lean.h5")
    assert list(part.records["stored"]) == [1, 0, 1, 0] and list(full.records["stored"]) == [1] * 4
    assert part._binaries.size == full.records["n_stored"][[0, 2]].sum() < full._binaries.size
    for row in range(4):
        assert len(full.binaries(row)) > 10 and part.binaries(row).equals(full.binaries(row))
    np.testing.assert_array_equal(part.backgrounds("ska")[0], full.backgrounds("ska")[0])
    save_densities(tmp_path / "density.h5", [4, 9], ["a", "b"], np.stack([d4, 1.1 * d9]))
    with pytest.raises(CorruptFileError, match="model=9, draw=1"):
        DrawsFile(tmp_path / "draws" / "lean.h5").binaries(3)
    assert DrawsFile(tmp_path / "draws" / "lean.h5").binaries(2).equals(full.binaries(2))  # stored
    (tmp_path / "tracks.h5").unlink()
    with pytest.raises(CorruptFileError, match="tracks file .*tracks.h5, which is missing"):
        DrawsFile(tmp_path / "draws" / "lean.h5").binaries(1)


def test_draw_population_api(tmp_path, study, tracks05, monkeypatch):
    """draw_population(model, e0, C, draw) reads models.csv, seeds by the population's ids and
    returns the same binaries as the workflow path (Distribution.sample with that seed)."""
    csv = tmp_path / "models.csv"
    csv.write_text("model_id,model_key\n0,tomczak2014.best+xu2012+lotz2010+kormendy_ho_2013\n")
    monkeypatch.setattr(distribution_module, "model_density", lambda key, st: synthetic_density(st, 1e-5))
    monkeypatch.setattr(distribution_module, "model_tracks", lambda C, e0, st: tracks05)
    _cached_distribution.cache_clear()
    st = StudySettings.parse({"populations": dict(SMALL, models_csv=str(csv))}).draws
    a = draw_population(0, 0.5, 1.0, 1, study=st)
    b = draw_population(0, 0.5, 1.0, 1, study=st)
    ref = Distribution(synthetic_density(st, 1e-5), tracks05, st).sample(population_seed(st, 0, 0.5, 1.0, 1))
    assert a.equals(b) and a.equals(ref) and len(a) > 100
    with pytest.raises(ValueError, match="model"):
        draw_population(1, 0.5, 1.0, 1, study=st)
    _cached_distribution.cache_clear()


def test_resolving_is_identical_across_chunkings_and_equals_the_api(tmp_path, study, tracks05, monkeypatch):
    """resolve_chunk on a two-model file gives, row for row, what it gives on the one-model files,
    and resolve_population (the API) resolves the same sources with the same SNRs."""
    from eccpta.resolve import resolve_chunk, resolve_population

    d4, d9 = synthetic_density(study, 2e-5, seed=4), synthetic_density(study, 2e-5, seed=9)
    config = StudySettings.parse({"populations": dict(SMALL)})
    draw_chunk(tmp_path / "ab.h5", [4, 9], ["a", "b"], np.stack([d4, d9]), tracks05, 0.5, 1.0, study, {})
    draw_chunk(tmp_path / "a.h5", [4], ["a"], d4[None], tracks05, 0.5, 1.0, study, {})
    draw_chunk(tmp_path / "b.h5", [9], ["b"], d9[None], tracks05, 0.5, 1.0, study, {})
    nres, sources, harm, _, _ = resolve_chunk(tmp_path / "ab.h5", config)
    parts = [resolve_chunk(tmp_path / f, config) for f in ("a.h5", "b.h5")]
    assert nres.equals(pd.concat([p.nres for p in parts], ignore_index=True))
    assert sources.equals(pd.concat([p.sources for p in parts], ignore_index=True))
    np.testing.assert_array_equal(harm["snr2"], np.concatenate([p.harmonics["snr2"] for p in parts]))
    assert nres["n_res"].sum() > 10 and (nres.groupby("array")["n_res"].sum() > 0).sum() >= 2
    assert list(sources.columns[:5]) == ["model", "e0", "C", "draw", "array"] and list(sources.columns[-2:]) == [
        "snr",
        "f2",
    ]
    assert [str(t) for t in sources.dtypes[:4]] == ["int64", "float64", "float64", "int64"]
    assert sources["array"].dtype == pd.Series(["mpta"]).dtype  # pandas' string dtype
    np.testing.assert_array_equal(sources["f2"], 2 * sources["fk"])

    csv = tmp_path / "models.csv"
    csv.write_text("model_id,model_key\n" + "".join(f"{i},m{i}\n" for i in range(10)))  # every density is d9
    monkeypatch.setattr(distribution_module, "model_density", lambda key, st: d9)
    monkeypatch.setattr(distribution_module, "model_tracks", lambda C, e0, st: tracks05)
    _cached_distribution.cache_clear()
    api_config = StudySettings.parse({"populations": dict(SMALL, models_csv=str(csv))})
    for array in ("mpta", "ska", "ska_white"):
        workflow = sources[(sources["model"] == 9) & (sources["draw"] == 1) & (sources["array"] == array)]
        api = resolve_population(9, 0.5, 1.0, 1, array, settings=api_config)
        np.testing.assert_array_equal(api["fk"], workflow["fk"])
        np.testing.assert_allclose(api["snr"], workflow["snr"], rtol=1e-6)  # files store f4 (but f_k)
    _cached_distribution.cache_clear()


def test_distribution_rejects_bad_inputs(study, tracks05):
    g = cell_grid(study)
    with pytest.raises(ValueError, match="density"):
        Distribution(np.zeros(g.shape[:2]), tracks05, study)
    with pytest.raises(ValueError, match="density"):
        Distribution(-synthetic_density(study), tracks05, study)
    with pytest.raises(ValueError, match="tracks"):
        Distribution(synthetic_density(study), model_tracks(1.0, 0.5, small_study(n_q=2)), study)


def split_in_half(dens, tracks, study):
    """A distribution whose tier boundary puts about half of the binaries in faint cells."""
    d = Distribution(dens, tracks, study)
    h_max, counts = d.max_threshold_amplitude().ravel(), d.counts.ravel()
    order = np.argsort(h_max)
    cut = h_max[order[np.searchsorted(np.cumsum(counts[order]), 0.5 * counts.sum())]]
    return Distribution(dens, tracks, study, h_individual=cut)


@pytest.fixture(scope="module")
def tiered(study, tracks05):
    return split_in_half(synthetic_density(study, 2e-5), tracks05, study)


@pytest.fixture(scope="module")
def tiered_fine():
    """As ``tiered`` with the paper's cell widths (z, log10 M, q, ln f) on a reduced domain."""
    st = StudySettings.parse(
        {
            "populations": {
                "log10_m_min": 9.0,
                "log10_m_max": 9.5,
                "fk_min": 3e-10,
                "fk_max": 2e-8,
                "e0_values": [0.5],
                "C_values": [1.0],
            }
        }
    ).draws
    tracks = model_tracks(1.0, 0.5, st)
    return split_in_half(synthetic_density(st, 2e-6), tracks, st)


def test_tiers_split_the_cells_and_bound_h(tiered):
    """Every faint binary has h below the tier boundary; the individual binaries do not depend on
    whether the faint ones are drawn; faint_counts draws the same number as the faint sample."""
    d = tiered
    assert 0.2 < d.total_faint / d.total < 0.8
    seed = np.random.SeedSequence([1, 2, 3])
    ind, faint, full = d.sample(seed, "individual"), d.sample(seed, "faint"), d.sample(seed)
    assert len(faint) > 100 and faint["h"].max() < d.h_individual
    assert (ind["h"] >= d.h_individual).any()
    assert full.iloc[: len(ind)].reset_index(drop=True).equals(ind) and len(full) == len(ind) + len(faint)
    assert d.faint_counts(seed)["n"] == len(faint)
    with pytest.raises(ValueError, match="part"):
        d.sample(seed, "bright")


def test_no_faint_cells_below_zero_boundary(study, tracks05):
    d = Distribution(synthetic_density(study, 2e-5), tracks05, study, h_individual=0.0)
    assert d.total_faint == 0 and d.individual.all()
    seed = np.random.SeedSequence(4)
    assert d.sample(seed).equals(d.sample(seed, "individual")) and len(d.sample(seed, "faint")) == 0
    assert all(np.all(b.hc2 == 0) for b in d.faint_backgrounds.values())


def test_faint_expectation_matches_drawn_faint_binaries(tiered_fine):
    """The expected faint background (and e histogram) equals the mean over many draws of the
    faint binaries' exact backgrounds, bin by bin where the bins are well populated (the Monte-Carlo
    error is estimated from the draws), at the paper's cell widths."""
    d = tiered_fine
    st = d.study
    n_rep = 100
    hc2 = {k: [] for k in st.arrays}
    edges = np.linspace(0, 1, 11)
    hist, mean_e, n_good = [], [], 0
    for k in range(n_rep):
        pop = d.sample([21, k], "faint")
        for name, bg in population_backgrounds(pop, st).items():
            hc2[name].append(bg.hc2)
        hist.append(np.histogram(pop["e"], bins=edges)[0])
        mean_e.append(pop["e"].mean())
    for name, rows in hc2.items():
        rows = np.asarray(rows)
        mean, err = rows.mean(axis=0), rows.std(axis=0, ddof=1) / np.sqrt(n_rep)
        exp = d.faint_backgrounds[name].hc2
        good = (mean > 0) & (err < 0.03 * mean)
        n_good += good.sum()
        # within 4 sigma plus 3 % (cell-centre eccentricities, 4 sub-frequencies per cell)
        assert np.all(np.abs(exp[good] - mean[good]) < 4 * err[good] + 0.03 * mean[good])
        total = rows.sum(axis=1)  # the same rule for the total (its Monte-Carlo error ~2 % here)
        assert abs(exp.sum() - total.mean()) < 4 * total.std(ddof=1) / np.sqrt(n_rep) + 0.03 * total.mean()
    assert n_good >= 6
    np.testing.assert_allclose(d.faint_e_hist(edges), np.mean(hist, axis=0), rtol=0.03, atol=3)
    assert d.faint_mean_e() == approx(np.mean(mean_e), rel=0.01)


def test_workflow_background_is_individual_plus_faint_expectation(tiered):
    st = tiered.study
    seed = np.random.SeedSequence(9)
    ind = tiered.sample(seed, "individual")
    hyb = population_backgrounds(ind, st, faint=tiered.faint_backgrounds)
    alone = population_backgrounds(ind, st)
    for k in hyb:
        np.testing.assert_allclose(hyb[k].hc2, alone[k].hc2 + tiered.faint_backgrounds[k].hc2, rtol=1e-12)
        np.testing.assert_allclose(hyb[k].sh_vp, alone[k].sh_vp + tiered.faint_backgrounds[k].sh_vp, rtol=1e-12)


def test_orientation_override_matches_inclinations():
    """binned_backgrounds(orientation=(A^2+B^2)/2 of inc) = binned_backgrounds(inc), in the table
    path and the exact path (e > e_max)."""
    from eccpta.signal.amplitude import orientation_factor

    rng = np.random.default_rng(8)
    n = 300
    zeta, fk = rng.uniform(1e-10, 2e-10, n), np.exp(rng.uniform(np.log(1e-9), np.log(1e-7), n))
    e, inc = np.r_[rng.uniform(0, 0.8, n - 20), rng.uniform(0.92, 0.95, 20)], rng.uniform(0, np.pi, n)
    tab = GTable(e_max=0.9, du=0.01)
    kw = dict(spans=[10 * YR], cadence=14 * DAY, g_table=tab)
    a = binned_backgrounds(zeta, fk, e, inc, **kw)[0]
    b = binned_backgrounds(zeta, fk, e, None, orientation=orientation_factor(inc), **kw)[0]
    np.testing.assert_allclose(b.hc2, a.hc2, rtol=1e-12)
    np.testing.assert_allclose(b.sh_vp, a.sh_vp, rtol=1e-12)


def test_track_tables_are_kept_for_several_tracks_and_read_only(study, tracks05):
    """The tables of several tracks stay memoised (a robustness task goes through every (C, e0) for each
    model): building them for other tracks and coming back gives the same read-only arrays, equal to a
    fresh computation."""
    first = distribution_module._track_tables(tracks05, study)
    other = dataclasses.replace(tracks05)  # equal values, another object: its own entry
    distribution_module._track_tables(other, study)
    again = distribution_module._track_tables(tracks05, study)
    assert all(a is b for a, b in zip(again, first))
    assert not any(t.flags.writeable for t in again)
    distribution_module._TRACK_MEMO.clear()
    fresh = distribution_module._track_tables(tracks05, study)
    assert all(np.array_equal(a, b) for a, b in zip(fresh, first))
