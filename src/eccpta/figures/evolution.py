"""Figs 9 and 10: how far binaries evolve during the observation, the frequency drift D_f and the
pericentre-precession drift D_gamma (:mod:`eccpta.population.diagnostics`), for the binaries above
the candidate threshold and for the resolved sources.

The distributions are kept as counts in fixed log10 bins (:data:`DRIFT_EDGES`), so the counts of
many populations add up (:func:`combine_counts`) without holding every binary in memory.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .. import paper
from ..population.diagnostics import frequency_drift, precession_drift
from .style import pyplot

__all__ = [
    "DRIFT_EDGES",
    "DRIFT_LABELS",
    "SAMPLE_LABELS",
    "drift_values",
    "drift_counts",
    "combine_counts",
    "drift_distribution",
    "plot_drift",
]

#: log10 D bin edges (0.1 dex; 0 is an edge, so the counts give the fraction with D > 1 exactly);
#: values outside are counted in the first or last bin
DRIFT_EDGES = np.round(np.linspace(-16.0, 6.0, 221), 10)
#: the quantities of :func:`drift_values` and their axis labels
DRIFT_LABELS = {
    "D_f": r"$\mathcal{D}_f = \dot f_k T^2$",
    "D_gamma": r"$\mathcal{D}_\gamma = \ddot\gamma T^2$ (full $\ddot\gamma$)",
    "D_gamma_paper": r"$\mathcal{D}_\gamma$ with the paper's printed $\ddot\gamma$",
}
#: the samples of the two panels
SAMPLE_LABELS = {"h_above_threshold": "binaries with $h > h^{th}$", "ska_resolved": "resolved by the SKA"}


def drift_values(binaries, span):
    """D_f, D_gamma (full gamma'') and D_gamma_paper (the paper's gamma'') of each binary.

    Parameters
    ----------
    binaries : pandas.DataFrame
        Columns mc [Msun], q, z, fk [Hz], e (a population or resolved-source table).
    span : float
        T [s].

    Returns
    -------
    pandas.DataFrame
        Columns of :data:`DRIFT_LABELS`, one row per binary.
    """
    mc, q, z, fk, e = (binaries[c].to_numpy(float) for c in ("mc", "q", "z", "fk", "e"))
    return pd.DataFrame(
        {
            "D_f": frequency_drift(mc, z, fk, e, span),
            "D_gamma": precession_drift(mc, q, z, fk, e, span, form="full"),
            "D_gamma_paper": precession_drift(mc, q, z, fk, e, span, form="paper"),
        }
    )


def drift_counts(drifts, sample, edges=DRIFT_EDGES):
    """Counts of each column of ``drifts`` (:func:`drift_values`) in the log10 bins ``edges``.

    Returns
    -------
    pandas.DataFrame
        One row per (quantity, bin): sample, quantity, log10_lo, log10_hi, n_bin.
    """
    edges = np.asarray(edges, dtype=float)
    rows = []
    for quantity in drifts.columns:
        x = np.clip(np.log10(drifts[quantity].to_numpy(float)), edges[0], edges[-1])
        rows.append(
            pd.DataFrame(
                {
                    "sample": sample,
                    "quantity": quantity,
                    "log10_lo": edges[:-1],
                    "log10_hi": edges[1:],
                    "n_bin": np.histogram(x, edges)[0],
                }
            )
        )
    return pd.concat(rows, ignore_index=True)


def combine_counts(parts):
    """The sum of several :func:`drift_counts` tables with the same bins (in the order of the first;
    edges compared to 1e-6 dex, so counts read back from a CSV add up)."""
    keys = ["sample", "quantity", "log10_lo", "log10_hi"]
    table = pd.concat(parts, ignore_index=True)
    table[["log10_lo", "log10_hi"]] = table[["log10_lo", "log10_hi"]].round(6)
    return table.groupby(keys, sort=False, as_index=False)["n_bin"].sum()


def drift_distribution(counts):
    """PDF, CDF and fraction above 1 of each (sample, quantity) of :func:`drift_counts` rows.

    Returns
    -------
    pandas.DataFrame
        The rows of ``counts`` plus n_total, pdf (fraction per dex), cdf (fraction below log10_hi),
        frac_above_1 (fraction with D > 1) and paper_frac_above_1 (:data:`eccpta.paper.FRAC_DRIFT_ABOVE_1`; NaN
        where the paper quotes none).
    """
    if not np.any(np.isclose(counts["log10_lo"], 0.0)):
        raise ValueError("the bins need an edge at log10 D = 0")
    parts = []
    for (sample, quantity), g in counts.groupby(["sample", "quantity"], sort=False):
        g = g.sort_values("log10_lo").copy()
        n = g["n_bin"].to_numpy(float)
        total = n.sum()
        with np.errstate(invalid="ignore", divide="ignore"):
            g["n_total"] = int(total)
            g["pdf"] = n / (total * (g["log10_hi"] - g["log10_lo"]).to_numpy())
            g["cdf"] = np.cumsum(n) / total
            g["frac_above_1"] = n[g["log10_lo"].to_numpy() >= -1e-12].sum() / total
        g["paper_frac_above_1"] = paper.FRAC_DRIFT_ABOVE_1.get((sample, quantity), np.nan)
        parts.append(g)
    return pd.concat(parts, ignore_index=True)


def plot_drift(distribution, quantities, cdf_colour, title=""):
    """Fig. 9 or 10 from :func:`drift_distribution`: one panel per sample, the PDF (steps, left axis)
    and CDF (right axis) of each quantity; the first solid, the others dashed (Fig. 10: the full
    gamma'' and the paper's form); dotted: D = 1.

    Parameters
    ----------
    distribution : pandas.DataFrame
    quantities : sequence of str
        Columns of :data:`DRIFT_LABELS` to draw.
    cdf_colour : str
        The CDF's colour (the paper: green in Fig. 9, blue in Fig. 10).
    """
    plt = pyplot()
    samples = list(dict.fromkeys(distribution["sample"]))
    fig, axes = plt.subplots(len(samples), 1, figsize=(6.4, 3.4 * len(samples)), squeeze=False)
    d = distribution[distribution["quantity"].isin(quantities)]
    filled = d[d["n_bin"] > 0]
    x_lo, x_hi = filled["log10_lo"].min() - 0.5, filled["log10_hi"].max() + 0.5
    for ax, sample in zip(axes[:, 0], samples):
        cdf_ax = ax.twinx()
        for k, quantity in enumerate(quantities):
            g = d[(d["sample"] == sample) & (d["quantity"] == quantity)]
            if g.empty:
                continue
            ls = "-" if k == 0 else "--"
            frac = g["frac_above_1"].iloc[0]
            edges = np.concatenate([g["log10_lo"], g["log10_hi"].iloc[-1:]])
            ax.stairs(
                g["pdf"].fillna(0).to_numpy(),
                edges,
                color="k",
                ls=ls,
                lw=1.1,
                label=f"{DRIFT_LABELS[quantity]}: {100 * frac:.2g}% above 1",
            )
            cdf_ax.plot(g["log10_hi"], g["cdf"], color=cdf_colour, ls=ls, lw=1.4)
        ax.axvline(0.0, color="k", ls=":", lw=0.9)
        ax.set_xlim(x_lo, x_hi)
        ax.set_xlabel(r"$\log_{10}\mathcal{D}$")
        ax.set_ylabel("PDF [per dex]")
        cdf_ax.set_ylabel("CDF", color=cdf_colour)
        cdf_ax.set_ylim(0, 1.02)
        n = int(d.loc[d["sample"] == sample, "n_total"].iloc[0]) if (d["sample"] == sample).any() else 0
        ax.set_title(f"{SAMPLE_LABELS.get(sample, sample)} ({n} binaries)", fontsize=9)
        ax.legend(fontsize=7, loc="center right")
        ax.grid(True, lw=0.3, alpha=0.5)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig
