"""Iterative resolve-and-subtract: order independence (fast form = one-at-a-time), self-exclusion,
monotonicity, empty and single-loud-binary populations."""

import numpy as np
import pandas as pd
import pytest
from helpers import approx, random_population

from eccpta.arrays.pta import PTA
from eccpta.constants import DAY, YR
from eccpta.resolve.iterate import (
    _floor_background,
    _own_contributions,
    _own_from_terms,
    _pair_levels,
    floor_snr2,
    rank_strain,
    resolve_one_at_a_time,
    resolve_sources,
    resolve_sweep,
    resolved_table,
)
from eccpta.signal.background import Background
from eccpta.signal.snr import HarmonicTerms, SourceBatch, snr, snr2_per_harmonic

SPAN, CAD = 10 * YR, 14 * DAY


def array(rng, n=20):
    return PTA(rng.uniform(0, 2 * np.pi, n), np.arcsin(rng.uniform(-1, 1, n)), SPAN, CAD, 1e-7)


def background_of(pop):
    return Background.from_binaries(pop["zeta"], pop["fk"], pop["e"], pop["inc"], SPAN, CAD)


PAPER_ALIASED = {"subtract_t0": True, "harmonics_below_band": True, "harmonics_above_nyquist": True}


@pytest.mark.parametrize("seed", [1, 3, 7])
@pytest.mark.parametrize("psd", ["bin_centre", "variance_preserving"])
def test_fast_form_equals_one_at_a_time(seed, psd):
    """The fast form resolves the set of the paper's procedure (Background.without and snr per source)."""
    rng = np.random.default_rng(seed)
    pop, pta = random_population(rng, 150), array(rng)
    bg = background_of(pop)
    res = resolve_sources(pop, bg, pta, snr_threshold=5.0, h_threshold=1e-16, background_psd=psd)
    reference = resolve_one_at_a_time(pop, bg, pta, snr_threshold=5.0, h_threshold=1e-16, background_psd=psd)
    assert len(reference) >= 3  # the subtraction matters in these populations
    assert sorted(res.index.tolist()) == reference
    assert np.all(res.snr > 5.0)


def test_fast_form_equals_one_at_a_time_with_every_switch_on():
    """The same with the offset, the harmonics below 1/T and those above the last bin counted, and
    harmonics to ceil(3 n_peak) instead of ceil(4 n_peak)."""
    rng = np.random.default_rng(3)
    pop, pta = random_population(rng, 150), array(rng)
    bg = Background.from_binaries(pop["zeta"], pop["fk"], pop["e"], pop["inc"], SPAN, CAD, nmax_factor=3.0)
    batch = SourceBatch(pop, pta, **PAPER_ALIASED)
    assert np.any(batch.bins > bg.n_bins) and np.any(batch.bins == 0)
    res = resolve_sources(pop, bg, pta, snr_threshold=5.0, h_threshold=1e-16, nmax_factor=3.0, **PAPER_ALIASED)
    reference = resolve_one_at_a_time(
        pop, bg, pta, snr_threshold=5.0, h_threshold=1e-16, nmax_factor=3.0, **PAPER_ALIASED
    )
    assert len(reference) >= 3 and sorted(res.index.tolist()) == reference


@pytest.mark.parametrize("psd", ["bin_centre", "variance_preserving"])
def test_final_snr_is_against_the_background_without_every_resolved_source(psd):
    """Each reported SNR is snr() against the full background minus all resolved sources (itself
    included once), and the returned background is that background."""
    rng = np.random.default_rng(1)
    pop, pta = random_population(rng, 150), array(rng)
    bg = background_of(pop)
    res = resolve_sources(pop, bg, pta, snr_threshold=5.0, h_threshold=1e-16, background_psd=psd)
    done = pop.iloc[res.index]
    final = bg.without(done["zeta"], done["fk"], done["e"], done["inc"])
    assert res.index.size >= 3 and np.all(res.background.hc2 >= 0) and np.all(res.background.sh_vp >= 0)
    np.testing.assert_allclose(res.background.bin_psd(psd), final.bin_psd(psd), rtol=1e-9, atol=0)
    expect = [snr(row.to_dict(), pta, final, background_psd=psd) for _, row in done.iterrows()]
    np.testing.assert_allclose(res.snr, expect, rtol=1e-9)


def test_subtraction_resolves_more_than_a_single_pass(rng):
    """Somewhere in these populations lowering the background lets a further source through."""
    gained = 0
    for seed in (1, 3, 7):
        r = np.random.default_rng(seed)
        pop, pta = random_population(r, 150), array(r)
        res = resolve_sources(pop, background_of(pop), pta, snr_threshold=5.0, h_threshold=1e-16)
        gained += res.n_iterations > 2
    assert gained >= 1


def test_self_exclusion(rng):
    """A lone loud source is not masked by its own background."""
    pop = random_population(rng, 1, log_zeta=(-9.5, -9.5))
    pta = array(rng)
    res = resolve_sources(pop, background_of(pop), pta, snr_threshold=5.0, h_threshold=1e-17)
    assert res.index.tolist() == [0]
    assert res.snr[0] == approx(snr(pop.iloc[0].to_dict(), pta), rel=1e-10)


def test_floor_background_is_the_background_of_the_others(rng):
    """_floor_background (the background without every candidate) equals the background of the
    remaining binaries in every bin where a candidate's harmonic counts."""
    pop = random_population(rng, 120)
    bg = background_of(pop)
    loud = np.arange(len(pop)) < 30
    terms = HarmonicTerms(pop[loud], SPAN, CAD)
    hc2, sh = _floor_background(terms, bg)
    rest = background_of(pop[~loud])
    b = np.unique(terms.bins)
    np.testing.assert_allclose(hc2[b], rest.hc2[b], rtol=1e-9, atol=1e-12 * bg.hc2.max())
    np.testing.assert_allclose(sh[b], rest.sh_vp[b], rtol=1e-9, atol=1e-12 * bg.sh_vp.max())


def test_own_contributions_are_each_binarys_background(rng):
    """Row j of _own_contributions is the background of binary j alone, at the given nmax_factor."""
    pop = random_population(rng, 5)
    bg = background_of(pop)
    own_hc2, own_sh = _own_contributions(pop, bg, 3.0)
    for j, row in pop.iterrows():
        alone = Background.from_binaries([row.zeta], [row.fk], [row.e], [row.inc], SPAN, CAD, nmax_factor=3.0)
        np.testing.assert_allclose(own_hc2[j], alone.hc2, rtol=1e-12, atol=0)
        np.testing.assert_allclose(own_sh[j], alone.sh_vp, rtol=1e-12, atol=0)


@pytest.mark.parametrize("above_nyquist", [False, True])
def test_own_contributions_from_the_pairs_are_bit_for_bit_those_drawn_again(rng, above_nyquist):
    """With the sub-band harmonics among the pairs, _own_from_terms gives exactly _own_contributions;
    without them (or for another span) it declines."""
    pop = random_population(rng, 60)
    bg = background_of(pop)
    terms = HarmonicTerms(pop, SPAN, CAD, harmonics_below_band=True, harmonics_above_nyquist=above_nyquist)
    keep = rng.uniform(size=len(pop)) < 0.5
    for a, b in zip(_own_from_terms(terms.subset(keep), bg), _own_contributions(pop[keep], bg, 4.0)):
        np.testing.assert_array_equal(a, b)
    assert _own_from_terms(HarmonicTerms(pop, SPAN, CAD), bg) is None
    assert _own_from_terms(terms, Background(SPAN * (1 + 1e-15), CAD, bg.hc2, bg.sh_vp)) is None


@pytest.mark.parametrize("psd", ["bin_centre", "variance_preserving"])
def test_pair_levels_are_the_background_psd_at_each_harmonic(rng, psd):
    """Without own contributions, _pair_levels is Background.psd at each pair's frequency (0 above
    the last bin), the last bin included."""
    pop = random_population(rng, 40)
    last = pop.iloc[:1].assign(fk=129.5 / SPAN / 2, e=0.0)  # its n = 2 lies in bin N = 129
    pop = pd.concat([last, pop], ignore_index=True)
    bg = background_of(pop)
    batch = SourceBatch(pop, array(rng), harmonics_above_nyquist=True)
    assert np.any(batch.bins == bg.n_bins) and np.any(batch.bins > bg.n_bins)
    np.testing.assert_allclose(_pair_levels(batch, bg.hc2, bg.sh_vp, psd), bg.psd(batch.f, psd), rtol=1e-12, atol=0)


def test_resolved_sources_are_listed_in_rank_order(rng):
    """Resolution.index lists the resolved binaries by decreasing rank_strain (the paper's order)."""
    pop, pta = random_population(np.random.default_rng(1), 150), array(rng)
    res = resolve_sources(pop, background_of(pop), pta, snr_threshold=5.0, h_threshold=1e-16)
    assert res.index.size >= 3
    assert np.all(np.diff(rank_strain(pop.iloc[res.index])) <= 0)


def test_lower_background_never_lowers_snr(rng):
    pop, pta = random_population(rng, 20), array(rng)
    batch = SourceBatch(pop, pta)
    sh = 10 ** rng.uniform(-16, -12, batch.n.size)
    assert np.all(batch.snr2(sh) <= batch.snr2(0.5 * sh))
    assert np.all(batch.snr2(0.5 * sh) <= batch.snr2())
    assert np.all(batch.snr2(sh) < batch.snr2())


@pytest.mark.parametrize("psd", ["bin_centre", "variance_preserving"])
def test_floor_snr_bounds_every_reachable_state(psd):
    """floor_snr2 >= the SNR of a member against the background minus itself and any subset of the
    other members, and it drops candidates here, none of which the reference would resolve."""
    rng = np.random.default_rng(4)
    pop, pta = random_population(rng, 150), array(rng)
    bg = background_of(pop)
    batch = SourceBatch(pop, pta)
    own = _own_contributions(pop, bg, 4.0)
    members = rng.uniform(size=len(pop)) < 0.7
    floor = floor_snr2(batch, own, members, bg, psd)
    for _ in range(20):
        subset = members & (rng.uniform(size=len(pop)) < rng.uniform())
        levels = [np.clip(level - part[subset].sum(axis=0), 0.0, None) for level, part in zip((bg.hc2, bg.sh_vp), own)]
        reachable = batch.snr2(_pair_levels(batch, *levels, psd, own=own))
        others = members & ~subset  # a resolved source is not re-examined
        assert np.all(reachable[others] <= floor[others] * (1 + 1e-12))
    everyone = np.ones(len(pop), bool)
    dropped = floor_snr2(batch, own, everyone, bg, psd) <= 25.0
    reference = resolve_one_at_a_time(pop, bg, pta, snr_threshold=5.0, h_threshold=1e-16, background_psd=psd)
    assert dropped.sum() > 0.5 * len(pop) and len(reference) >= 3
    assert not dropped[reference].any()


def test_empty_and_quiet_populations(rng):
    pta = array(rng)
    empty = random_population(rng, 0)
    res = resolve_sources(empty, Background.empty(SPAN, CAD), pta, snr_threshold=3.0, h_threshold=6e-17)
    assert res.index.size == 0 and res.n_candidates == 0
    quiet = random_population(rng, 200, log_zeta=(-13, -12.5))
    res = resolve_sources(quiet, background_of(quiet), pta, snr_threshold=3.0, h_threshold=1e-20)
    assert res.index.size == 0 and res.n_candidates == 200


def test_one_loud_binary_is_exactly_what_resolves(rng):
    pop, pta = random_population(rng, 300, log_zeta=(-13, -11.5)), array(rng)
    loud = random_population(rng, 1, log_zeta=(-9, -9))
    both = pd.concat([pop, loud], ignore_index=True)
    res = resolve_sources(both, background_of(both), pta, snr_threshold=3.0, h_threshold=1e-17)
    assert res.index.tolist() == [300]
    table = resolved_table(both, res)
    assert len(table) == 1 and table["f2"].iloc[0] == 2 * both["fk"].iloc[300]
    others = background_of(pop)  # the final background: every binary but the resolved one
    expect = snr2_per_harmonic(both.iloc[300].to_dict(), pta, others)
    np.testing.assert_array_equal(res.harmonics[0], expect[0])
    np.testing.assert_allclose(res.snr2[0], expect[1], rtol=1e-9)
    assert table["snr"].iloc[0] == approx(np.sqrt(expect[1].sum()), rel=1e-9)


def test_threshold_cut_and_validation(rng):
    pop, pta = random_population(rng, 50), array(rng)
    bg = background_of(pop)
    res = resolve_sources(pop, bg, pta, snr_threshold=5.0, h_threshold=1.0)
    assert res.n_candidates == 0
    with pytest.raises(ValueError, match="snr_threshold"):
        resolve_sources(pop, bg, pta, snr_threshold=0.0, h_threshold=1e-17)
    with pytest.raises(ValueError, match="background_psd must be one of"):
        resolve_sources(pop, bg, pta, snr_threshold=5.0, h_threshold=1e-17, background_psd="mean")
    with pytest.raises(ValueError, match="unknown SNR conventions"):
        resolve_sources(pop, bg, pta, snr_threshold=5.0, h_threshold=1e-17, harmonics="all")
    with pytest.raises(ValueError, match="lacks columns"):
        resolve_sources(pop.drop(columns="h"), bg, pta, snr_threshold=5.0, h_threshold=1e-17)


def test_resolve_settings_and_schema_defaults():
    """Library defaults equal the schema defaults; bad values are named."""
    from pathlib import Path

    import yaml

    from eccpta.settings import resolve_settings

    config = yaml.safe_load((Path(__file__).resolve().parents[1] / "config/config.yaml").read_text())
    assert resolve_settings(config).threshold_study == resolve_settings().threshold_study
    partial = resolve_settings({"resolve": {"snr_threshold": {"mpta": 4.0}}})
    assert [partial.threshold(a) for a in ("mpta", "ska", "ska_white")] == [4.0, 5.0, 5.0]
    with pytest.raises(ValueError, match="unknown resolve keys"):
        resolve_settings({"resolve": {"h_th": 1e-17}})
    with pytest.raises(ValueError, match="snr_threshold.ska"):
        resolve_settings({"resolve": {"snr_threshold": {"ska": -1.0}}})


def test_resolved_sources_round_trip(tmp_path, rng):
    from eccpta.resolve.catalogue import read_resolved, write_resolved

    pop, pta = random_population(rng, 150), array(rng)
    res = resolve_sources(pop, background_of(pop), pta, snr_threshold=5.0, h_threshold=1e-16)
    table = resolved_table(pop, res)
    table.insert(0, "array", "ska")
    offset = np.concatenate([[0], np.cumsum([len(a) for a in res.harmonics])])
    harmonics = {"n": np.concatenate(res.harmonics), "snr2": np.concatenate(res.snr2), "offset": offset}
    write_resolved(tmp_path / "r.h5", [table, table], [harmonics, harmonics], {"test": True})
    back, split = read_resolved(tmp_path / "r.h5")
    assert len(back) == 2 * len(table) and list(back["array"].unique()) == ["ska"]
    np.testing.assert_allclose(back["snr"].to_numpy()[: len(table)], table["snr"])
    for (n, s2), n0, _s0, snr_value in zip(split, res.harmonics * 2, res.snr2 * 2, np.tile(res.snr, 2)):
        np.testing.assert_array_equal(n, n0)
        assert np.sqrt(s2.sum()) == approx(snr_value)


def test_nres_never_grows_with_the_candidate_threshold():
    """A larger candidate set can only resolve more (least fixed points nest): N_res(h_th) is
    non-increasing in h_th, and the resolved sets nest."""
    rng = np.random.default_rng(11)
    pop, pta = random_population(rng, 200, log_zeta=(-12.5, -9.8)), array(rng)
    bg = background_of(pop)
    previous = None
    for h_th in (3e-15, 1e-15, 3e-16, 1e-16, 3e-17, 1e-17):
        current = set(resolve_sources(pop, bg, pta, snr_threshold=5.0, h_threshold=h_th).index.tolist())
        if previous is not None:
            assert previous <= current
        previous = current
    assert len(previous) >= 3


def test_threshold_sweep_equals_separate_resolutions():
    """resolve_sweep (one SNR batch for all thresholds) gives what separate resolve_sources
    calls give, threshold by threshold: the same sources, SNRs, candidate counts and passes."""
    rng = np.random.default_rng(12)
    pop, pta = random_population(rng, 200, log_zeta=(-12.5, -9.8)), array(rng)
    bg = background_of(pop)
    thresholds = [1e-16, 1e-17, 3e-15, 1e-15, 3e-17]
    sweep = resolve_sweep(pop, bg, pta, snr_threshold=5.0, h_thresholds=thresholds)
    assert len({r.index.size for r in sweep}) > 1
    for h_th, res in zip(thresholds, sweep):
        ref = resolve_sources(pop, bg, pta, snr_threshold=5.0, h_threshold=h_th)
        np.testing.assert_array_equal(res.index, ref.index)
        np.testing.assert_allclose(res.snr, ref.snr, rtol=1e-12)
        assert (res.n_candidates, res.n_iterations) == (ref.n_candidates, ref.n_iterations)
        assert ref.n_candidates == int((pop["h"] > h_th).sum())
        np.testing.assert_allclose(res.background.hc2, ref.background.hc2, rtol=1e-12)
