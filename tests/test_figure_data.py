"""Each figure draws the numbers of its CSV: the line, point and histogram data read back from the
matplotlib artists equal the table the workflow writes beside the figure (read back from the CSV
at the workflow's float format, so to its 6 significant digits); Fig. 1 the positions of the shipped
MPTA table."""

import numpy as np
import pandas as pd
import pytest
from matplotlib.patches import StepPatch

from eccpta.arrays.pta import mpta, read_mpta_table
from eccpta.constants import YR
from eccpta.figures.arrays import fig1_sky
from eccpta.figures import resolve as resolve_figures
from eccpta.figures.evolution import combine_counts, drift_counts, drift_distribution, drift_values, plot_drift
from eccpta.figures.fisher import E_EDGES, ERROR_PANELS, error_medians, plot_fisher_errors
from eccpta.figures.sources import (
    plot_snr_distribution,
    plot_source_properties,
    property_histograms,
    property_summary,
    snr_distribution,
    snr_edges,
)
from eccpta.figures.strain import harmonic_strain, plot_strain_examples
from eccpta.paper import NRES
from eccpta.provenance import write_csv

T_SKA, T_MPTA = 30 * YR, 10 * YR
RTOL = 1e-5  # the CSVs' "%.6g"


def via_csv(table, tmp_path, float_format="%.6g"):
    """``table`` as the workflow writes it and a reader gets it back."""
    path = tmp_path / "figure.csv"
    write_csv(path, table, float_format=float_format)
    return pd.read_csv(path)


def steps(ax):
    return [p.get_data() for p in ax.patches if isinstance(p, StepPatch)]


@pytest.fixture(scope="module")
def sources():
    rng = np.random.default_rng(5)
    rows = [(a, e0, 5 + rng.exponential(5), 10 ** rng.uniform(8.5, 10), rng.uniform(0, 1),
             10 ** rng.uniform(-9, -7.5), rng.uniform(0, 0.9), rng.uniform(0, np.pi))
            for a in ("ska", "mpta") for e0 in (0.0, 0.5, 0.9) for _ in range(40)]
    t = pd.DataFrame(rows, columns=["array", "e0", "snr", "mc", "z", "f2", "e", "inc"])
    t["fk"], t["q"] = t["f2"] / 2, 0.5
    return t


def test_fig05_cdf_and_ratio_are_those_of_its_csv(sources, tmp_path):
    table = snr_distribution(sources, [0.0, 0.5, 0.9], snr_edges(5.0, sources["snr"].max()))
    csv = via_csv(table, tmp_path)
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
    hist = via_csv(property_histograms(sources, e0s), tmp_path)
    summary = property_summary(sources, e0s, spans).set_index(["array", "e0"])
    fig = plot_source_properties(property_histograms(sources, e0s), spans)
    axes = np.array(fig.axes).reshape(2, -1)
    assert len(quantities := list(dict.fromkeys(hist["quantity"]))) == axes.shape[1]
    for row, array in zip(axes, ("ska", "mpta")):
        for ax, quantity in zip(row, quantities):
            groups = hist[(hist["array"] == array) & (hist["quantity"] == quantity)].groupby("e0")
            assert len(steps(ax)) == len(groups) == 3
            for (values, edges, _), (e0, g) in zip(steps(ax), groups):
                np.testing.assert_allclose(values, g["fraction"].fillna(0), rtol=RTOL, atol=0)
                np.testing.assert_allclose(edges, np.r_[g["lo"], g["hi"].iloc[-1]], rtol=RTOL)
        labels = row[2].get_legend_handles_labels()[1]
        totals = [int(s.split("= ")[-1].rstrip(")")) for s in labels if "N_{tot}" in s]
        assert totals == [summary.loc[(array, e0), "n_sources"] for e0 in e0s]


def test_fig07_harmonic_points_are_those_of_its_csv(tmp_path):
    harmonics = harmonic_strain([{"mc": 1e9, "fk": 1e-8, "z": 0.1, "inc": 1.0},
                                 {"mc": 3e9, "fk": 4e-9, "z": 0.3, "inc": 0.4}], [0.0, 0.5, 0.8], T_SKA)
    csv = via_csv(harmonics, tmp_path)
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


def test_fig08_median_lines_are_those_of_its_csv(tmp_path):
    rng = np.random.default_rng(2)
    m = 600
    table = pd.DataFrame({"array": "ska", "snr": 5 + rng.exponential(6, m), "e": rng.uniform(0, 0.95, m)})
    for col, _, _ in ERROR_PANELS:
        table[col] = 10 ** rng.normal(-1, 0.5, m)
    csv = via_csv(error_medians(table, "ska"), tmp_path, "%.4g")
    fig = plot_fisher_errors(error_medians(table, "ska"), "ska")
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
    csv = via_csv(part, tmp_path)
    fig = plot_drift(part, quantities, "tab:blue")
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
    summary = pd.DataFrame([{"e0": e0, "h_threshold": h, "median": m * (1 + e0), "p16": m * 0.7, "p84": m * 1.4,
                             "n_catalogues": 5} for e0 in (0.0, 0.5) for h, m in ((1e-17, 40.0), (6e-17, 31.0), (1e-16, 22.0))])
    csv = via_csv(summary, tmp_path)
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
    plt.close("all")


def test_fig04_nres_and_eccentricity_steps_are_those_of_its_csvs(tmp_path):
    """Top: median and mean N_res of every (preset, population set) of nres_presets.csv; bottom: each
    e0's eccentricity distribution of e0_decomposition.csv over its peak."""
    table = pd.DataFrame([{"conventions": c, "populations": p, "array": a, "e0": e0, "n_populations": 10,
                           "median": base * (1 + e0), "p16": base * (1 + e0) * 0.6, "p84": base * (1 + e0) * 1.6,
                           "mean": base * (1 + e0) * 1.1}
                          for c, p in (("paper", "all"), ("corrected", "subsample"))
                          for a, base in (("mpta", 4.0), ("ska", 30.0)) for e0 in (0.0, 0.5, 0.9)])
    rows = []
    for group in ("candidates", "ska", "mpta"):
        for e0 in (0.0, 0.9):
            for k, lo in enumerate(np.arange(0, 1, 0.1)):
                rows.append({"binning": "e", "conventions": "" if group == "candidates" else "paper",
                             "populations": "all", "array": group, "e0": e0, "bin": f"e {lo:.1f}..{lo + 0.1:.1f}",
                             "mean_per_population": (k + 1) * (2 + e0) if group != "mpta" else 10.0 - k})
    decomposition = pd.DataFrame(rows)
    csv, dec = via_csv(table, tmp_path), via_csv(decomposition, tmp_path / "..")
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
    np.testing.assert_allclose(fig.axes[0].collections[0].get_offsets(),
                               np.c_[lon, np.radians(table["decj_deg"].to_numpy())], rtol=0, atol=1e-12)
