"""Figures of the resolve step: Fig. 3 (N_res against the candidate threshold h_th) and Fig. 4
(N_res against e0 in the convention presets, and the eccentricity distributions)."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..arrays.pta import ARRAY_NAMES
from .style import array_label, pyplot

__all__ = ["plot_threshold_study", "plot_nres_vs_e0", "eccentricity_distributions"]

#: line style of each (preset, population set)
_PRESET_STYLE = {
    ("paper", "all"): ("tab:red", "o-"),
    ("paper", "subsample"): ("tab:red", "s--"),
    ("corrected", "all"): ("tab:blue", "o-"),
    ("corrected", "subsample"): ("tab:blue", "s--"),
    ("timing", "all"): ("tab:green", "o-"),
    ("timing", "subsample"): ("tab:green", "s--"),
}


def plot_threshold_study(summary, path_png, path_pdf, *, h_default, array):
    """Fig. 3: median N_res (16-84% band) against h_th for each e0, in ``array``."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6, 4))
    groups = list(summary.groupby("e0", sort=True))
    for k, (e0, grp) in enumerate(groups):
        # curves that coincide stay visible: each e0 its own marker and a small offset in h_th
        shift = 10 ** (0.02 * (k - (len(groups) - 1) / 2))
        line = ax.plot(
            grp["h_threshold"] * shift,
            grp["median"],
            ("o", "s", "^", "D", "v")[k % 5] + "-",
            ms=4,
            label=f"$e_0 = {e0:g}$ ({int(grp['n_catalogues'].iloc[0])} catalogues)",
        )
        ax.fill_between(grp["h_threshold"], grp["p16"], grp["p84"], color=line[0].get_color(), alpha=0.15)
    ax.axvline(h_default, color="k", ls="--", lw=1, label=f"$h^{{th}} = {h_default:.0e}$")
    ax.set_xscale("log")
    ax.set_xlabel("candidate threshold $h^{th}$")
    ax.set_ylabel(f"median $N_{{res}}$ ({array_label(array)})")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path_png, dpi=150, format="png")
    fig.savefig(path_pdf, format="pdf", metadata={"CreationDate": None})
    plt.close(fig)


def plot_nres_vs_e0(table, paper, decomposition=None, preset="paper"):
    """Fig. 4. Top: N_res against e0 in each array (the built-in ones, then the custom ones), median
    and 16-84% of every (preset, population set) of :func:`eccpta.resolve.study.preset_table`, the
    mean as a thin line, and the paper's medians and 68% intervals (``paper``:
    ``{(array, e0): (median, p16, p84)}``). Bottom (with ``decomposition``, the table of
    :func:`eccpta.resolve.decomposition.e0_decomposition`): the eccentricity distribution of the
    candidates (h > h_th) and of the sources resolved by the SKA and the MPTA in ``preset`` (all its
    populations, else its subsample), each e0 normalised to the same peak.

    Returns
    -------
    matplotlib.figure.Figure
    """
    plt = pyplot()
    present = list(dict.fromkeys(table["array"]))
    arrays = [a for a in ARRAY_NAMES if a in present] + [a for a in present if a not in ARRAY_NAMES]
    rows = 1 if decomposition is None else 2
    fig, axes = plt.subplots(rows, len(arrays), figsize=(4.2 * len(arrays), 3.6 * rows), squeeze=False)
    keys = list(dict.fromkeys(zip(table["conventions"], table["populations"])))
    for ax, array in zip(axes[0], arrays):
        for k, (name, pops) in enumerate(keys):
            grp = table[(table["array"] == array) & (table["conventions"] == name) & (table["populations"] == pops)]
            if grp.empty:
                continue
            colour, style = _PRESET_STYLE.get((name, pops), ("k", "o-"))
            x = grp["e0"].to_numpy() + 0.012 * (k - (len(keys) - 1) / 2)  # offset so every curve shows
            ax.errorbar(
                x,
                grp["median"],
                yerr=[grp["median"] - grp["p16"], grp["p84"] - grp["median"]],
                fmt=style,
                color=colour,
                ms=4,
                capsize=2,
                lw=1,
                label=f"{name}, {pops} ({int(grp['n_populations'].iloc[0])} per $e_0$)",
            )
            ax.plot(x, grp["mean"], ":", color=colour, lw=0.8)
        ref = [(e0, v) for (a, e0), v in paper.items() if a == array]
        if ref:
            e0s, vals = zip(*sorted(ref))
            vals = np.array(vals, dtype=float)
            ax.errorbar(
                e0s,
                vals[:, 0],
                yerr=[vals[:, 0] - vals[:, 1], vals[:, 2] - vals[:, 0]],
                fmt="k*",
                ms=9,
                capsize=3,
                label="paper",
            )
        ax.set_xlabel("$e_0$")
        ax.set_ylabel("$N_{res}$ (median, 16-84%)")
        ax.set_title(array_label(array))
        ax.set_ylim(bottom=0)
    axes[0][0].legend(fontsize=7)
    if decomposition is not None:
        _eccentricity_panels(axes[1], decomposition, preset)
    fig.tight_layout()
    return fig


def eccentricity_distributions(decomposition, preset):
    """The e-binned rows of an e0 decomposition for Fig. 4's lower panels: candidates and the
    sources resolved by the SKA and the MPTA in ``preset`` ("all" populations where the preset
    resolved them all, else its subsample), each (group, e0) scaled to peak 1.

    Returns
    -------
    pandas.DataFrame
        Columns group ("candidates", "ska", "mpta"), e0, e_lo, e_hi, mean_per_population, relative.
    """
    ecc = decomposition[decomposition["binning"] == "e"]
    resolved = ecc[ecc["conventions"] == preset]
    pops = "all" if (resolved["populations"] == "all").any() else "subsample"
    parts = [ecc[(ecc["array"] == "candidates") & (ecc["populations"] == pops)].assign(group="candidates")]
    parts += [
        resolved[(resolved["array"] == a) & (resolved["populations"] == pops)].assign(group=a) for a in ("ska", "mpta")
    ]
    out = pd.concat(parts, ignore_index=True)
    bounds = out["bin"].str.removeprefix("e ").str.split("..", n=1, expand=True, regex=False).astype(float)
    out["e_lo"], out["e_hi"] = bounds[0], bounds[1]
    peak = out.groupby(["group", "e0"])["mean_per_population"].transform("max")
    out["relative"] = np.where(peak > 0, out["mean_per_population"] / peak.where(peak > 0, 1.0), 0.0)
    return out[["group", "e0", "e_lo", "e_hi", "mean_per_population", "relative"]]


def _eccentricity_panels(axes, decomposition, preset):
    plt = pyplot()
    dist = eccentricity_distributions(decomposition, preset)
    e0s = sorted(dist["e0"].unique())
    cmap = plt.get_cmap("viridis")
    titles = {
        "candidates": r"binaries with $h > h_{th}$",
        "ska": f"resolved, SKA ({preset})",
        "mpta": f"resolved, MPTA ({preset})",
    }
    for ax, group in zip(axes, ("candidates", "ska", "mpta")):
        for i, e0 in enumerate(e0s):
            g = dist[(dist["group"] == group) & (dist["e0"] == e0)].sort_values("e_lo")
            if g.empty:
                continue
            ax.step(
                np.append(g["e_lo"], g["e_hi"].iloc[-1]),
                np.append(g["relative"], g["relative"].iloc[-1]),
                where="post",
                color=cmap(0.85 * i / max(len(e0s) - 1, 1)),
                lw=1,
                label=f"$e_0$ = {e0:g}",
            )
        ax.set_xlabel("eccentricity $e$ of the binary")
        ax.set_ylabel("relative number (peak 1)")
        ax.set_title(titles[group], fontsize=9)
        ax.set_xlim(0, 1)
    axes[0].legend(fontsize=6, ncol=2)
