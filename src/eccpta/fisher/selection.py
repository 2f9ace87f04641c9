"""The validation sample of the posterior check: resolved sources drawn per SNR bin and eccentricity
class from the Fisher tables of a preset (docs/fisher.md, "Posterior check").

The selection is deterministic: the candidates of each (SNR bin, e class) are ordered by the table's
own columns and drawn with default_rng(SeedSequence([seed, SELECTION_SEED_KEY, array, bin, class])).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

__all__ = ["SELECTION_SEED_KEY", "E_CLASSES", "e_class_label", "select_sources"]

#: key of the draws in SeedSequence([seed, key, ...])
SELECTION_SEED_KEY = 2121
#: the eccentricity classes: name -> (lower, upper) bounds on e (lower inclusive)
E_CLASSES = {"low_e": (0.0, 0.2), "high_e": (0.5, 1.0)}
_ORDER = ["model", "e0", "C", "draw", "fk", "zeta"]
_ARRAY_ID = {"ska": 0, "mpta": 1}


def e_class_label(name, e_classes=E_CLASSES):
    """The e range of class ``name`` of ``e_classes`` in words: 'e < 0.2' (from 0), 'e ≥ 0.5' (to 1)
    or '0.2 ≤ e < 0.5'."""
    lo, hi = e_classes[name]
    if lo == 0.0:
        return f"e < {hi:g}"
    return f"e ≥ {lo:g}" if hi >= 1.0 else f"{lo:g} ≤ e < {hi:g}"


def select_sources(table, array, snr_edges, per_bin, seed, *, e_classes=E_CLASSES):
    """Up to ``per_bin`` sources of ``array`` in every SNR bin and eccentricity class.

    Parameters
    ----------
    table : pandas.DataFrame
        Fisher-error rows (:func:`eccpta.fisher.study.fisher_chunk`): columns ``array``, ``snr``,
        ``e`` and :data:`_ORDER`.
    array : str
        ``ska`` or ``mpta``.
    snr_edges : sequence of float, increasing
        Bin edges; the last bin is open (SNR >= the last edge).
    per_bin : int
    seed : int
    e_classes : mapping
        Name -> (lower, upper) bounds on e.

    Returns
    -------
    pandas.DataFrame
        The selected rows with ``snr_bin`` (e.g. "5-10", ">15") and ``e_class``, in bin and class order.
    """
    if array not in _ARRAY_ID:
        raise ValueError(f"array must be one of {list(_ARRAY_ID)}, got {array!r}")
    edges = np.asarray(snr_edges, dtype=float)
    if edges.ndim != 1 or edges.size < 1 or np.any(np.diff(edges) <= 0):
        raise ValueError(f"snr_edges must be increasing, got {list(snr_edges)}")
    if int(per_bin) < 0:
        raise ValueError(f"per_bin must be non-negative, got {per_bin}")
    rows = table[table["array"] == array].sort_values(_ORDER, kind="stable").reset_index(drop=True)
    picked = []
    uppers = list(edges[1:]) + [np.inf]
    for b, (lo, hi) in enumerate(zip(edges, uppers)):
        name = f">{lo:g}" if np.isinf(hi) else f"{lo:g}-{hi:g}"
        for c, (cls, (e_lo, e_hi)) in enumerate(e_classes.items()):
            pool = rows[(rows["snr"] >= lo) & (rows["snr"] < hi) & (rows["e"] >= e_lo) & (rows["e"] < e_hi)]
            rng = np.random.default_rng(np.random.SeedSequence([int(seed), SELECTION_SEED_KEY, _ARRAY_ID[array], b, c]))
            take = np.sort(rng.choice(len(pool), size=min(int(per_bin), len(pool)), replace=False))
            picked.append(pool.iloc[take].assign(snr_bin=name, e_class=cls))
    return pd.concat(picked, ignore_index=True) if picked else rows.iloc[:0]
