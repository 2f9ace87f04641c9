"""Where N_res changes with e0: candidates and resolved sources per population in bins of the
Keplerian frequency f_k, of the chirp mass and of the eccentricity, per convention preset, array
and e0 (the eccentricity binning is the lower panel of Fig. 4).

The paper's N_res (SKA) rises from e0 = 0 to 0.9 through eccentric binaries at f_k < 1e-9 Hz whose
higher harmonics reach the band, against a loss of lighter binaries at mid-band frequencies. This
table shows the size of each: the mean number per population of candidates (h > h_th, counted by
the resolve jobs, :func:`candidate_counts`) and of resolved sources (from the resolved catalogues)
in each bin, and the median eccentricity of the resolved ones.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..arrays.pta import ARRAY_NAMES

__all__ = ["FK_EDGES", "MC_EDGES", "E_EDGES", "BINNINGS", "candidate_counts", "e0_decomposition"]

#: f_k bin edges [Hz]: below 1e-9, 1e-9 to 10^-8.5, 10^-8.5 to 1e-8, above 1e-8
FK_EDGES = (0.0, 1e-9, 10**-8.5, 1e-8, np.inf)
#: chirp-mass bin edges [Msun] (rest frame)
MC_EDGES = (0.0, 10**8.5, 1e9, 10**9.5, 1e10, np.inf)
#: eccentricity bin edges: 20 bins of 0.05 on [0, 1)
E_EDGES = tuple(np.round(np.linspace(0.0, 1.0, 21), 2))
#: the binnings of the table: column of the binaries and bin edges
BINNINGS = {"fk": FK_EDGES, "mc": MC_EDGES, "e": E_EDGES}


def _labels(edges, unit):
    if unit == "e":
        return [f"e {lo:.2f}..{hi:.2f}" for lo, hi in zip(edges[:-1], edges[1:])]
    out = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        lo_s = f"{np.log10(lo):.1f}" if lo > 0 else "-inf"
        hi_s = f"{np.log10(hi):.1f}" if np.isfinite(hi) else "inf"
        out.append(f"log10 {unit} {lo_s}..{hi_s}")
    return out


def _bin_index(values, edges):
    """Bin of each value in the right-open bins ``edges`` (the first from 0, the last to inf)."""
    return np.digitize(np.asarray(values, dtype=float), np.asarray(edges[1:-1], dtype=float))


def _binned(values, edges):
    """Counts of ``values`` per bin of ``edges`` (:func:`_bin_index`)."""
    return np.bincount(_bin_index(values, edges), minlength=len(edges) - 1)


def candidate_counts(binaries, h_threshold) -> dict:
    """Counts of the candidates (h > ``h_threshold``) of one population per bin of each of
    :data:`BINNINGS`: ``{"<binning>_<bin>": count}`` (e.g. ``fk_0`` .. ``fk_3``)."""
    cand = binaries[binaries["h"].to_numpy(float) > h_threshold]
    return {
        f"{name}_{b}": int(n)
        for name, edges in BINNINGS.items()
        for b, n in enumerate(_binned(cand[name].to_numpy(), edges))
    }


def e0_decomposition(candidates, resolved, *, subsample_draws, arrays=ARRAY_NAMES):
    """Mean candidates and resolved sources per population, per bin of f_k and of Mc.

    Parameters
    ----------
    candidates : pandas.DataFrame
        One row per population: ``e0``, ``draw`` and the :func:`candidate_counts` columns (the
        resolve jobs' candidates tables).
    resolved : dict
        ``{preset: DataFrame}``: the resolved sources of each preset (columns model, e0, C, draw,
        array, fk, mc, e; :func:`eccpta.resolve.catalogue.read_resolved`). A preset whose sources
        all come from subsample draws is taken to have resolved the subsample only.
    subsample_draws : sequence of int
    arrays : sequence of str
        The arrays, each with its rows whether or not it resolved any source (default the built-in
        ones; the workflow's: the study's, ``StudySettings.array_names``).

    Returns
    -------
    pandas.DataFrame
        Long table: conventions, populations ("all"/"subsample"), array (or "candidates"), e0,
        binning ("fk"/"mc"/"e"), bin, mean_per_population, n_populations, median_e (resolved only).
    """
    sub = {int(d) for d in subsample_draws}
    units = {"fk": "f_k/Hz", "mc": "Mc/Msun", "e": "e"}
    binnings = {b: (edges, _labels(edges, units[b])) for b, edges in BINNINGS.items()}
    cand = [
        {
            "e0": float(row["e0"]),
            "draw": int(row["draw"]),
            **{b: np.array([row[f"{b}_{i}"] for i in range(len(edges) - 1)]) for b, edges in BINNINGS.items()},
        }
        for _, row in candidates.iterrows()
    ]
    rows = []
    sets = {"all": cand, "subsample": [c for c in cand if c["draw"] in sub]}
    for name, group in sets.items():
        for e0 in sorted({c["e0"] for c in group}):
            g = [c for c in group if c["e0"] == e0]
            for binning, (_, labels) in binnings.items():
                mean = np.mean([c[binning] for c in g], axis=0)
                rows += [
                    {
                        "conventions": "",
                        "populations": name,
                        "array": "candidates",
                        "e0": e0,
                        "binning": binning,
                        "bin": lab,
                        "mean_per_population": m,
                        "n_populations": len(g),
                        "median_e": np.nan,
                    }
                    for lab, m in zip(labels, mean)
                ]
    for preset, table in resolved.items():
        only_sub = set(table["draw"].unique()) <= sub
        for name in ("subsample",) if only_sub else ("all", "subsample"):
            n_pop = {e0: sum(c["e0"] == e0 for c in sets[name]) for e0 in {c["e0"] for c in sets[name]}}
            t = table if name == "all" else table[table["draw"].isin(sub)]
            for array in arrays:
                for e0, n in sorted(n_pop.items()):
                    g = t[(t["array"] == array) & (t["e0"] == e0)]
                    for binning, (edges, labels) in binnings.items():
                        idx = _bin_index(g[binning], edges)
                        e = g["e"].to_numpy(float)
                        rows += [
                            {
                                "conventions": preset,
                                "populations": name,
                                "array": array,
                                "e0": e0,
                                "binning": binning,
                                "bin": lab,
                                "mean_per_population": (idx == b).sum() / n,
                                "n_populations": n,
                                "median_e": float(np.median(e[idx == b])) if (idx == b).any() else np.nan,
                            }
                            for b, lab in enumerate(labels)
                        ]
    return pd.DataFrame(rows)
