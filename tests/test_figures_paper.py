"""Data preparation of the paper's Figs 5, 6, 7, 9 and 10 (eccpta.figures.sources, .strain,
.evolution) on small tables with answers computed by hand, and the figures: the line, point and
histogram data read back from the matplotlib artists of Figs 1 and 3-10 equal the table the
workflow writes beside the figure, read back from the CSV at the workflow's float format (so to
its 6 significant digits; Fig. 1: the shipped MPTA positions)."""

import numpy as np
import pandas as pd
import pytest
from astropy import units as u
from helpers import approx
from matplotlib.patches import StepPatch

from eccpta.arrays.pta import mpta, read_mpta_table
from eccpta.constants import MSUN, YR, G
from eccpta.constants import C as C_LIGHT
from eccpta.cosmology import make_cosmology
from eccpta.figures import resolve as resolve_figures
from eccpta.figures.arrays import fig1_sky
from eccpta.figures.evolution import (
    DRIFT_EDGES,
    combine_counts,
    drift_counts,
    drift_distribution,
    drift_values,
    plot_drift,
)
from eccpta.figures.fisher import E_EDGES, ERROR_PANELS, error_medians, plot_fisher_errors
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
from eccpta.paper import NRES
from eccpta.population.diagnostics import frequency_drift, precession_drift
from eccpta.provenance import write_csv
from eccpta.signal.amplitude import orientation_factor
from eccpta.signal.harmonics import F_e

T_SKA, T_MPTA = 30 * YR, 10 * YR
RTOL = 1e-5  # the CSVs' "%.6g"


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
    t = sources_table(
        [
            ("mpta", 0.9, 4.0, 1e9, 0.1, 0.5 / T_MPTA, 0.1, 1.0),
            ("mpta", 0.9, 4.0, 2e9, 0.2, 2.0 / T_MPTA, 0.7, 1.0),
            ("mpta", 0.9, 4.0, 3e9, 0.6, 3.0 / T_MPTA, 0.5, 1.0),
            ("ska", 0.9, 6.0, 4e9, 0.3, 0.5 / T_MPTA, 0.1, 1.0),  # f_2 < 1/T_MPTA but > 1/T_SKA
        ]
    )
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
    t = sources_table(
        [
            ("ska", 0.0, 6.0, 10**9.05, 0.1, 1e-8, 0.1, np.radians(15)),
            ("ska", 0.0, 6.0, 10**9.05, 0.3, 1e-8, 0.1, np.radians(25)),
            ("ska", 0.5, 6.0, 10**9.55, 0.2, 2e-8, 0.1, np.radians(95)),
            ("mpta", 0.0, 4.0, 10**9.95, 0.05, 4e-9, 0.1, np.radians(170)),
        ]
    )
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


@pytest.fixture(autouse=True)
def close_figures():
    """Each test's figures are closed after it (open figures slow every later test down)."""
    yield
    resolve_figures.pyplot().close("all")


def via_csv(table, path, float_format="%.6g"):
    """``table`` as the workflow writes it to ``path`` and a reader gets it back."""
    write_csv(path, table, float_format=float_format)
    return pd.read_csv(path)


def steps(ax):
    return [p.get_data() for p in ax.patches if isinstance(p, StepPatch)]


@pytest.fixture(scope="module")
def sources():
    rng = np.random.default_rng(5)
    return sources_table(
        [
            (
                a,
                e0,
                5 + rng.exponential(5),
                10 ** rng.uniform(8.5, 10),
                rng.uniform(0, 1),
                10 ** rng.uniform(-9, -7.5),
                rng.uniform(0, 0.9),
                rng.uniform(0, np.pi),
            )
            for a in ("ska", "mpta")
            for e0 in (0.0, 0.5, 0.9)
            for _ in range(40)
        ]
    )


def test_fig05_cdf_and_ratio_are_those_of_its_csv(sources, tmp_path):
    table = snr_distribution(sources, [0.0, 0.5, 0.9], snr_edges(5.0, sources["snr"].max()))
    csv = via_csv(table, tmp_path / "fig.csv")
    top, bottom = plot_snr_distribution(table).axes
    drawn = [ln for ln in top.get_lines() if ln.get_label().startswith("$e_0")]
    ratios = steps(bottom)
    groups = list(csv.groupby("e0", sort=False))
    assert len(drawn) == 3 and len(ratios) == 2
    for k, (_, g) in enumerate(groups):
        edges = np.r_[g["snr_lo"].iloc[0], g["snr_hi"]]
        np.testing.assert_allclose(drawn[k].get_xdata(), edges, rtol=RTOL)
        np.testing.assert_allclose(drawn[k].get_ydata(), np.r_[0.0, g["cdf"]], rtol=RTOL, atol=0)
        if k:
            values, step_edges, _ = ratios[k - 1]
            np.testing.assert_allclose(values, g["ratio"], rtol=RTOL)
            np.testing.assert_allclose(step_edges, edges, rtol=RTOL)


def test_fig06_histograms_and_totals_are_those_of_the_tables(sources, tmp_path):
    """The stairs are property_histograms' fractions; the N_tot of each legend is the CSV's n_sources."""
    e0s, spans = [0.0, 0.5, 0.9], {"ska": T_SKA, "mpta": T_MPTA}
    hist = via_csv(property_histograms(sources, e0s), tmp_path / "fig.csv")
    summary = property_summary(sources, e0s, spans).set_index(["array", "e0"])
    fig = plot_source_properties(property_histograms(sources, e0s), spans)
    axes = np.array(fig.axes).reshape(2, -1)
    assert len(quantities := list(dict.fromkeys(hist["quantity"]))) == axes.shape[1]
    for row, array in zip(axes, ("ska", "mpta")):
        for ax, quantity in zip(row, quantities):
            groups = hist[(hist["array"] == array) & (hist["quantity"] == quantity)].groupby("e0")
            assert len(steps(ax)) == len(groups) == 3
            for (values, edges, _), (_e0, g) in zip(steps(ax), groups):
                np.testing.assert_allclose(values, g["fraction"].fillna(0), rtol=RTOL, atol=0)
                np.testing.assert_allclose(edges, np.r_[g["lo"], g["hi"].iloc[-1]], rtol=RTOL)
        labels = row[2].get_legend_handles_labels()[1]
        totals = [int(s.split("= ")[-1].rstrip(")")) for s in labels if "N_{tot}" in s]
        assert totals == [summary.loc[(array, e0), "n_sources"] for e0 in e0s]


def test_fig07_harmonic_points_are_those_of_its_csv(tmp_path):
    harmonics = harmonic_strain(
        [{"mc": 1e9, "fk": 1e-8, "z": 0.1, "inc": 1.0}, {"mc": 3e9, "fk": 4e-9, "z": 0.3, "inc": 0.4}],
        [0.0, 0.5, 0.8],
        T_SKA,
    )
    csv = via_csv(harmonics, tmp_path / "fig.csv")
    bg = {"freqs": np.arange(1, 391) / T_SKA, "e0": np.array([0.0]), "hc_mean": np.full((1, 390), 1e-15)}
    curve = {"freqs": np.geomspace(1e-10, 4e-7, 40), "hc": np.geomspace(1e-16, 1e-13, 40), "label": "curve"}
    fig = plot_strain_examples(harmonics, bg, curve)
    assert len(fig.axes) == 2
    for ax, (_, h) in zip(fig.axes, csv.groupby("binary", sort=True)):
        points = [ln for ln in ax.get_lines() if ln.get_marker() == "o"]
        assert len(points) == 3
        for ln, (_, g) in zip(points, h.groupby("e", sort=True)):
            np.testing.assert_allclose(ln.get_xdata(), g["f"], rtol=RTOL)
            np.testing.assert_allclose(ln.get_ydata(), g["hc"], rtol=RTOL)


@pytest.mark.parametrize("array", ["ska", "mpta"])  # Figs 8 and A1
def test_fig08_a1_median_lines_are_those_of_its_csv(tmp_path, array):
    rng = np.random.default_rng(2)
    m = 600
    table = pd.DataFrame({"array": array, "snr": 5 + rng.exponential(6, m), "e": rng.uniform(0, 0.95, m)})
    for col, _, _ in ERROR_PANELS:
        table[col] = 10 ** rng.normal(-1, 0.5, m)
    csv = via_csv(error_medians(table, array), tmp_path / "fig.csv", "%.4g")
    fig = plot_fisher_errors(error_medians(table, array), array)
    for ax, (col, _, _) in zip(fig.axes, ERROR_PANELS):
        drawn = ax.get_lines()
        groups = [g[g["n_sources"] >= 5] for _, g in csv.groupby("snr_bin", sort=False)]
        groups = [g for g in groups if len(g)]
        assert len(drawn) == len(groups) == 3
        for ln, g in zip(drawn, groups):
            np.testing.assert_allclose(ln.get_xdata(), 0.5 * (g["e_lo"] + g["e_hi"]), rtol=1e-12)
            np.testing.assert_allclose(ln.get_ydata(), g[f"{col}_median"], rtol=1e-3)
    assert set(csv["e_lo"]) == set(E_EDGES[:-1])


@pytest.mark.parametrize("quantities", [["D_f"], ["D_gamma", "D_gamma_paper"]])
def test_fig09_fig10_pdf_and_cdf_are_those_of_its_csv(sources, tmp_path, quantities):
    drifts = drift_values(sources, T_SKA)
    dist = drift_distribution(combine_counts([drift_counts(drifts, s) for s in ("h_above_threshold", "ska_resolved")]))
    part = dist[dist["quantity"].isin(quantities)]
    csv = via_csv(part, tmp_path / "fig.csv")
    fig = plot_drift(part, quantities, "tab:blue")
    assert len(fig.axes) == 4  # two panels, each with its CDF axis
    pdf_axes, cdf_axes = fig.axes[:2], fig.axes[2:]
    for ax, cdf_ax, sample in zip(pdf_axes, cdf_axes, dict.fromkeys(csv["sample"])):
        assert len(steps(ax)) == len(cdf_ax.get_lines()) == len(quantities)
        for (values, edges, _), cdf, quantity in zip(steps(ax), cdf_ax.get_lines(), quantities):
            g = csv[(csv["sample"] == sample) & (csv["quantity"] == quantity)]
            np.testing.assert_allclose(values, g["pdf"].fillna(0), rtol=RTOL, atol=0)
            np.testing.assert_allclose(edges, np.r_[g["log10_lo"], g["log10_hi"].iloc[-1]], rtol=RTOL, atol=1e-12)
            np.testing.assert_allclose(cdf.get_xdata(), g["log10_hi"], rtol=RTOL, atol=1e-12)
            np.testing.assert_allclose(cdf.get_ydata(), g["cdf"], rtol=RTOL, atol=0)


def test_fig03_median_lines_are_those_of_its_csv(tmp_path, monkeypatch):
    """plot_threshold_study saves and closes its figure: the figure is kept open to read it."""
    summary = pd.DataFrame(
        [
            {"e0": e0, "h_threshold": h, "median": m * (1 + e0), "p16": m * 0.7, "p84": m * 1.4, "n_catalogues": 5}
            for e0 in (0.0, 0.5)
            for h, m in ((1e-17, 40.0), (6e-17, 31.0), (1e-16, 22.0))
        ]
    )
    csv = via_csv(summary, tmp_path / "fig.csv")
    plt = resolve_figures.pyplot()
    monkeypatch.setattr(plt, "close", lambda fig: None)
    resolve_figures.plot_threshold_study(summary, tmp_path / "f.png", tmp_path / "f.pdf", h_default=6e-17, array="ska")
    ax = plt.gcf().axes[0]
    drawn = [ln for ln in ax.get_lines() if ln.get_label().startswith("$e_0")]
    for k, (ln, (_, g)) in enumerate(zip(drawn, csv.groupby("e0", sort=True))):
        shift = 10 ** (0.02 * (k - 0.5))  # the documented offset between coinciding curves
        np.testing.assert_allclose(ln.get_xdata(), g["h_threshold"] * shift, rtol=RTOL)
        np.testing.assert_allclose(ln.get_ydata(), g["median"], rtol=RTOL)
    assert len(drawn) == 2


def test_fig04_nres_and_eccentricity_steps_are_those_of_its_csvs(tmp_path):
    """Top: median and mean N_res of every (preset, population set) of nres_presets.csv; bottom: each
    e0's eccentricity distribution of e0_decomposition.csv over its peak."""
    table = pd.DataFrame(
        [
            {
                "conventions": c,
                "populations": p,
                "array": a,
                "e0": e0,
                "n_populations": 10,
                "median": base * (1 + e0),
                "p16": base * (1 + e0) * 0.6,
                "p84": base * (1 + e0) * 1.6,
                "mean": base * (1 + e0) * 1.1,
            }
            for c, p in (("paper", "all"), ("corrected", "subsample"))
            for a, base in (("mpta", 4.0), ("ska", 30.0))
            for e0 in (0.0, 0.5, 0.9)
        ]
    )
    rows = []
    for group in ("candidates", "ska", "mpta"):
        for e0 in (0.0, 0.9):
            for k, lo in enumerate(np.arange(0, 1, 0.1)):
                rows.append(
                    {
                        "binning": "e",
                        "conventions": "" if group == "candidates" else "paper",
                        "populations": "all",
                        "array": group,
                        "e0": e0,
                        "bin": f"e {lo:.1f}..{lo + 0.1:.1f}",
                        "mean_per_population": (k + 1) * (2 + e0) if group != "mpta" else 10.0 - k,
                    }
                )
    decomposition = pd.DataFrame(rows)
    csv, dec = via_csv(table, tmp_path / "fig.csv"), via_csv(decomposition, tmp_path / "decomposition.csv")
    fig = resolve_figures.plot_nres_vs_e0(table, NRES, decomposition, "paper")
    top, bottom = fig.axes[:2], fig.axes[2:]
    for ax, array in zip(top, ("mpta", "ska")):
        medians = [c.lines[0] for c in ax.containers if ", " in c.get_label()]  # not the paper's marks
        means = [ln for ln in ax.get_lines() if ln.get_linestyle() == ":"]
        groups = list(csv[csv["array"] == array].groupby(["conventions", "populations"], sort=False))
        assert len(medians) == len(means) == len(groups) == 2
        for k, (med, mean, (_, g)) in enumerate(zip(medians, means, groups)):
            x = g["e0"] + 0.012 * (k - 0.5)  # the documented offset between presets
            for line, column in ((med, "median"), (mean, "mean")):
                np.testing.assert_allclose(np.asarray(line.get_xdata(), float), x, rtol=1e-12)
                np.testing.assert_allclose(np.asarray(line.get_ydata(), float), g[column], rtol=RTOL)
    for ax, group in zip(bottom, ("candidates", "ska", "mpta")):
        assert len(ax.get_lines()) == 2
        for ln, (_, g) in zip(ax.get_lines(), dec[dec["array"] == group].groupby("e0", sort=True)):
            relative = g["mean_per_population"] / g["mean_per_population"].max()
            np.testing.assert_allclose(ln.get_ydata(), np.r_[relative, relative.iloc[-1]], rtol=RTOL)
            np.testing.assert_allclose(ln.get_xdata(), np.r_[np.arange(0, 1, 0.1), 1.0], rtol=RTOL, atol=1e-12)


def test_fig01_mpta_points_are_the_shipped_positions():
    """Mollweide x = -(RA wrapped to [-180, 180) deg), y = DEC, of each row of the MPTA table."""
    table = read_mpta_table()
    m = mpta()
    fig = fig1_sky(m.psr_ra, m.psr_dec, np.array([0.1, 2.0]), np.array([0.3, -0.4]))
    lon = -np.radians((table["raj_deg"].to_numpy() + 180) % 360 - 180)
    np.testing.assert_allclose(
        fig.axes[0].collections[0].get_offsets(),
        np.c_[lon, np.radians(table["decj_deg"].to_numpy())],
        rtol=0,
        atol=1e-12,
    )
