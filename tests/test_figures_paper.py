"""Data preparation of the paper's Figs 5, 6, 7, 9 and 10 (eccpta.figures.sources, .strain,
.evolution) on small tables with answers computed by hand, and the figures drawn from them."""

import numpy as np
import pandas as pd
import pytest
from astropy import units as u
from helpers import approx

from eccpta.constants import MSUN, YR, G
from eccpta.constants import C as C_LIGHT
from eccpta.cosmology import make_cosmology
from eccpta.figures.evolution import (
    DRIFT_EDGES,
    combine_counts,
    drift_counts,
    drift_distribution,
    drift_values,
    plot_drift,
)
from eccpta.figures.sources import (
    nearest_values,
    plot_snr_distribution,
    plot_source_properties,
    property_histograms,
    property_summary,
    snr_distribution,
    snr_edges,
)
from eccpta.figures.strain import AVERAGE_INCLINATION, harmonic_strain, plot_strain_examples
from eccpta.population.diagnostics import frequency_drift, precession_drift
from eccpta.signal.amplitude import orientation_factor
from eccpta.signal.harmonics import F_e

T_SKA, T_MPTA = 30 * YR, 10 * YR


def sources_table(rows):
    """A resolved-source table from (array, e0, snr, mc, z, f2, e, inc) tuples (fk = f2 / 2, q = 0.5)."""
    t = pd.DataFrame(rows, columns=["array", "e0", "snr", "mc", "z", "f2", "e", "inc"])
    t["fk"], t["q"] = t["f2"] / 2, 0.5
    return t


def test_nearest_values():
    """The configured values nearest 0, 0.5, 0.9, each once, in target order."""
    assert nearest_values([0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]) == [0.0, 0.5, 0.9]
    assert nearest_values([0.8, 0.1, 0.4]) == [0.1, 0.4, 0.8]
    assert nearest_values([0.2, 0.7]) == [0.2, 0.7]
    with pytest.raises(ValueError):
        nearest_values([])


def test_snr_edges():
    """0.1 dex from the threshold up to the first edge at or above the largest SNR."""
    edges = snr_edges(5.0, 50.0)
    np.testing.assert_allclose(edges, 5.0 * 10 ** (np.arange(11) / 10))
    assert snr_edges(5.0, 51.0)[-1] > 51.0 > snr_edges(5.0, 51.0)[-2]


def test_snr_distribution_by_hand():
    """Counts, CDF at the bin edges, ratio to e0 = 0 and the fraction below SNR 15, by hand."""
    t = sources_table(
        [("ska", 0.0, s, 1e9, 0.1, 1e-8, 0.1, 1.0) for s in (5.5, 6.0, 12.0, 20.0)]
        + [("ska", 0.5, s, 1e9, 0.1, 1e-8, 0.1, 1.0) for s in (5.2, 13.0, 14.0)]
        + [("mpta", 0.5, 100.0, 1e9, 0.1, 1e-8, 0.1, 1.0)]  # another array: ignored
    )
    table = snr_distribution(t, [0.0, 0.5], [5.0, 10.0, 15.0, 30.0])
    a, b = table[table["e0"] == 0.0], table[table["e0"] == 0.5]
    assert a["n_bin"].tolist() == [2, 1, 1] and b["n_bin"].tolist() == [1, 2, 0]
    np.testing.assert_allclose(a["cdf"], [0.5, 0.75, 1.0])
    np.testing.assert_allclose(b["cdf"], [1 / 3, 1.0, 1.0])
    np.testing.assert_allclose(b["ratio"], [0.5, 2.0, 0.0])
    np.testing.assert_allclose(a["ratio"], [1.0, 1.0, 1.0])
    assert a["frac_snr_below_15"].iloc[0] == 0.75 and b["frac_snr_below_15"].iloc[0] == 1.0
    assert set(table["paper_frac_snr_below_15"]) == {0.9}
    assert a["n_sources"].iloc[0] == 4
    with pytest.raises(ValueError, match="outside the bin edges"):
        snr_distribution(t, [0.0], [5.0, 10.0, 15.0])


def test_property_summary_by_hand():
    """Medians and percentiles, fraction with e < 0.6 and with f_2 < 1/T of the row's array."""
    t = sources_table([
        ("mpta", 0.9, 4.0, 1e9, 0.1, 0.5 / T_MPTA, 0.1, 1.0),
        ("mpta", 0.9, 4.0, 2e9, 0.2, 2.0 / T_MPTA, 0.7, 1.0),
        ("mpta", 0.9, 4.0, 3e9, 0.6, 3.0 / T_MPTA, 0.5, 1.0),
        ("ska", 0.9, 6.0, 4e9, 0.3, 0.5 / T_MPTA, 0.1, 1.0),  # f_2 < 1/T_MPTA but > 1/T_SKA
    ])
    s = property_summary(t, [0.0, 0.9], {"ska": T_SKA, "mpta": T_MPTA}).set_index(["array", "e0"])
    m = s.loc[("mpta", 0.9)]
    assert m["n_sources"] == 3 and m["mc_median"] == approx(2e9) and m["z_median"] == approx(0.2)
    assert m["mc_p16"] == approx(np.percentile([1e9, 2e9, 3e9], 16))
    assert m["frac_e_below_0.6"] == approx(2 / 3) and m["frac_f2_below_1_over_T"] == approx(1 / 3)
    assert m["paper_frac_f2_below_1_over_T"] == 0.5 and m["paper_mc_median"] == approx(10**9.5)
    assert s.loc[("ska", 0.9), "frac_f2_below_1_over_T"] == 0.0
    assert np.isnan(s.loc[("ska", 0.9), "paper_frac_f2_below_1_over_T"])
    assert s.loc[("ska", 0.0), "n_sources"] == 0 and np.isnan(s.loc[("ska", 0.0), "mc_median"])


def test_property_histograms_share_bins_and_normalise():
    """One bin set per quantity for every (array, e0); fractions sum to 1; a count by hand."""
    t = sources_table([
        ("ska", 0.0, 6.0, 10**9.05, 0.1, 1e-8, 0.1, np.radians(15)),
        ("ska", 0.0, 6.0, 10**9.05, 0.3, 1e-8, 0.1, np.radians(25)),
        ("ska", 0.5, 6.0, 10**9.55, 0.2, 2e-8, 0.1, np.radians(95)),
        ("mpta", 0.0, 4.0, 10**9.95, 0.05, 4e-9, 0.1, np.radians(170)),
    ])
    h = property_histograms(t, [0.0, 0.5])
    for _, g in h.groupby("quantity"):
        assert g.groupby(["array", "e0"])["lo"].apply(tuple).nunique() == 1
    sums = h[h["n_total"] > 0].groupby(["array", "e0", "quantity"])["fraction"].sum()
    np.testing.assert_allclose(sums, 1.0)
    mc = h[(h["array"] == "ska") & (h["e0"] == 0.0) & (h["quantity"] == "log10_mc")]
    assert mc.loc[np.isclose(mc["lo"], 9.0, atol=0), "n_bin"].item() == 2
    assert h.loc[(h["array"] == "mpta") & (h["e0"] == 0.5), "n_total"].eq(0).all()


def test_harmonic_strain_circular_and_power_sum():
    """e = 0: only n = 2, h_c^2 = 32/5 zeta^2 (2 pi f_k)^(4/3) 2 f_k T at the average inclination;
    e > 0: sum_n h_c,n^2 (n/2)^2 / (n f_k T) = 32/5 zeta^2 (2 pi f_k)^(4/3) F(e) (>= 99.8% kept)."""
    assert orientation_factor(AVERAGE_INCLINATION) == approx(8 / 5, rel=1e-12)
    b = {"mc": 1e9, "fk": 1e-8, "z": 0.2, "inc": AVERAGE_INCLINATION}
    h = harmonic_strain([b], [0.0, 0.6], T_SKA)
    dl = make_cosmology().luminosity_distance(0.2).to_value(u.m)
    zeta = (G * 1e9 * MSUN * 1.2) ** (5 / 3) / (C_LIGHT**4 * dl)
    unit = 32 / 5 * zeta**2 * (2 * np.pi * 1e-8) ** (4 / 3)
    circ = h[h["e"] == 0.0]
    assert circ["n"].tolist() == [2] and circ["f"].item() == approx(2e-8)
    assert circ["hc"].item() ** 2 == approx(unit * 2e-8 * T_SKA, rel=1e-10)
    ecc = h[h["e"] == 0.6]
    power = np.sum(ecc["hc"] ** 2 * (ecc["n"] / 2) ** 2 / (ecc["n"] * 1e-8 * T_SKA)) / unit
    assert 0.998 * F_e(0.6) < power <= F_e(0.6) * (1 + 1e-9)


def test_drift_counts_distribution_and_fraction_above_one():
    """Counts in 0.1 dex bins (out-of-range values in the end bins), PDF per dex integrating to 1,
    CDF, the fraction above 1, and counts of two halves adding up to those of the whole."""
    drifts = pd.DataFrame({"D_f": [1e-3, 1.05e-3, 10.0, 0.5, 1e-30], "D_gamma": [1e-6, 2.0, 3.0, 1e-2, 1e9]})
    counts = drift_counts(drifts, "test")
    assert counts.groupby("quantity")["n_bin"].sum().tolist() == [5, 5]
    d_f = counts[counts["quantity"] == "D_f"]
    assert d_f["n_bin"].iloc[0] == 1  # 1e-30 clipped into the first bin
    assert d_f.loc[np.isclose(d_f["log10_lo"], -3.0, atol=0), "n_bin"].item() == 2
    halves = combine_counts([drift_counts(drifts.iloc[:2], "test"), drift_counts(drifts.iloc[2:], "test")])
    np.testing.assert_array_equal(halves["n_bin"], counts["n_bin"])
    dist = drift_distribution(counts)
    for quantity, frac in (("D_f", 0.2), ("D_gamma", 0.6)):
        g = dist[dist["quantity"] == quantity]
        assert g["frac_above_1"].iloc[0] == approx(frac) and g["n_total"].iloc[0] == 5
        assert np.sum(g["pdf"] * (g["log10_hi"] - g["log10_lo"])) == approx(1.0)
        assert g["cdf"].iloc[-1] == approx(1.0)
    d_f = dist[dist["quantity"] == "D_f"]
    assert d_f.loc[np.isclose(d_f["log10_hi"], -2.9, atol=0), "cdf"].item() == approx(3 / 5)
    with pytest.raises(ValueError, match="edge at log10 D = 0"):
        drift_distribution(drift_counts(drifts, "test", edges=np.linspace(-3.05, 2.05, 5)))


def test_drift_values_of_a_table():
    """The three columns are the diagnostics' D_f and D_gamma (full, paper) of each row; the forms
    agree for circular binaries only."""
    t = pd.DataFrame({"mc": [1e9, 2e9], "q": [0.5, 0.3], "z": [0.1, 0.4], "fk": [1e-8, 3e-9], "e": [0.0, 0.6]})
    d = drift_values(t, T_SKA)
    np.testing.assert_allclose(d["D_f"], frequency_drift(t["mc"], t["z"], t["fk"], t["e"], T_SKA))
    np.testing.assert_allclose(d["D_gamma"], precession_drift(t["mc"], t["q"], t["z"], t["fk"], t["e"], T_SKA))
    assert d["D_gamma"].iloc[0] == approx(d["D_gamma_paper"].iloc[0], rel=1e-12)
    assert d["D_gamma"].iloc[1] / d["D_gamma_paper"].iloc[1] == approx(7.74, rel=1e-3)
    assert DRIFT_EDGES[0] < np.log10(d.to_numpy()).min() and np.any(np.isclose(DRIFT_EDGES, 0.0, rtol=0, atol=1e-12))


def test_figures_draw_from_the_tables():
    """Every plotting function draws from its data-preparation table (panels as in the paper)."""
    rng = np.random.default_rng(1)
    rows = [(a, e0, 5 + rng.exponential(5), 10 ** rng.uniform(8.5, 10), rng.uniform(0, 1),
             10 ** rng.uniform(-9, -7.5), rng.uniform(0, 0.9), rng.uniform(0, np.pi))
            for a in ("ska", "mpta") for e0 in (0.0, 0.5, 0.9) for _ in range(30)]
    t = sources_table(rows)
    fig5 = plot_snr_distribution(snr_distribution(t, [0.0, 0.5, 0.9], snr_edges(5.0, t["snr"].max())))
    fig6 = plot_source_properties(property_histograms(t, [0.0, 0.5, 0.9]), {"ska": T_SKA, "mpta": T_MPTA})
    bg = {"freqs": np.arange(1, 391) / T_SKA, "e0": np.array([0.0, 0.9]), "hc_mean": np.full((2, 390), 1e-15)}
    curve = {"freqs": np.geomspace(1e-10, 4e-7, 40), "hc": np.geomspace(1e-16, 1e-13, 40), "label": "curve"}
    fig7 = plot_strain_examples(harmonic_strain([{"mc": 1e9, "fk": 1e-8, "z": 0.1, "inc": 1.0}] * 2, [0.0, 0.5], T_SKA),
                                bg, curve)
    drifts = drift_values(t, T_SKA)
    dist = drift_distribution(combine_counts([drift_counts(drifts, s) for s in ("h_above_threshold", "ska_resolved")]))
    fig10 = plot_drift(dist, ["D_gamma", "D_gamma_paper"], "tab:blue")
    assert [len(f.axes) for f in (fig5, fig6, fig7)] == [2, 8, 2]
    assert len(fig10.axes) == 4  # two panels, each with its CDF axis
