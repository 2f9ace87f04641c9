"""The resolved-source catalogue file of rule resolve_chunk (HDF5): the one module that knows its layout.

Layout: group ``sources`` (one dataset per column; ``array`` as bytes), group ``harmonics`` with
``n``, ``snr2`` and ``offset`` (source k's harmonics are entries offset[k]:offset[k+1]), group
``final_backgrounds/<array>`` with ``model``, ``e0``, ``C``, ``draw`` (one entry per population)
and ``hc2``, ``sh_vp`` (shape (n_populations, N + 1); attributes ``span``, ``cadence`` [s]): the
background each population ends with in that array, every resolved source subtracted (the noise
of its sources' Fisher errors), root attribute ``provenance`` (JSON). Written atomically; every
dataset checksummed and gzip-compressed (:mod:`eccpta.checksums`).
"""

from __future__ import annotations

import functools
import json

import h5py
import numpy as np
import pandas as pd

from ..checksums import create_dataset, open_hdf5, read_dataset
from ..provenance import atomic_output
from ..signal.background import Background

__all__ = ["write_resolved", "read_resolved", "read_final_backgrounds"]

#: the identifiers of a population in ``final_backgrounds``
POPULATION_KEYS = ("model", "e0", "C", "draw")


def write_resolved(path, sources, harmonics, provenance_record, final_backgrounds=()):
    """Write the resolved sources of several :func:`eccpta.resolve.resolve_chunk` calls to one file.

    Parameters
    ----------
    path : path
    sources : list of pandas.DataFrame
    harmonics : list of dict
        ``n``, ``snr2`` and ``offset`` of each call.
    provenance_record : dict
    final_backgrounds : list of list of dict, optional
        The ``final_backgrounds`` of each call: rows with the :data:`POPULATION_KEYS`, ``array``
        and ``background`` (:class:`~eccpta.signal.background.Background`).
    """
    rows = [row for part in final_backgrounds for row in part]
    table = pd.concat(sources, ignore_index=True) if sources else pd.DataFrame()
    n = [h["n"] for h in harmonics]
    snr2 = [h["snr2"] for h in harmonics]
    lengths = np.concatenate([np.diff(h["offset"]) for h in harmonics]) if harmonics else np.zeros(0, np.int64)
    store = functools.partial(create_dataset, compress=True)
    with atomic_output(path) as tmp:
        with h5py.File(tmp, "w") as h5:
            h5.attrs["provenance"] = json.dumps(provenance_record, sort_keys=True, default=str)
            grp = h5.create_group("sources")
            for col in table.columns:
                values = table[col].to_numpy()
                store(grp, col, values.astype("S16") if values.dtype == object else values)
            store(h5, "harmonics/n", np.concatenate(n) if n else np.zeros(0, np.int64))
            store(h5, "harmonics/snr2", np.concatenate(snr2) if snr2 else np.zeros(0))
            store(h5, "harmonics/offset", np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64))
            for array in dict.fromkeys(row["array"] for row in rows):
                mine = [row for row in rows if row["array"] == array]
                grp = h5.create_group(f"final_backgrounds/{array}")
                grp.attrs["span"], grp.attrs["cadence"] = mine[0]["background"].span, mine[0]["background"].cadence
                for key in POPULATION_KEYS:
                    store(grp, key, np.array([row[key] for row in mine]))
                store(grp, "hc2", np.stack([row["background"].hc2 for row in mine]))
                store(grp, "sh_vp", np.stack([row["background"].sh_vp for row in mine]))


def read_resolved(path):
    """The resolved sources (DataFrame) and their per-harmonic (n, snr2) lists from :func:`write_resolved`."""
    with open_hdf5(path) as h5:
        table = pd.DataFrame({c: read_dataset(h5["sources"], c) for c in h5["sources"]})
        n, snr2, offset = (read_dataset(h5, f"harmonics/{k}") for k in ("n", "snr2", "offset"))
    if "array" in table:
        table["array"] = table["array"].str.decode("ascii")
    split = [(n[a:b], snr2[a:b]) for a, b in zip(offset[:-1], offset[1:])]
    return table, split


def read_final_backgrounds(path):
    """The final backgrounds of :func:`write_resolved`: ``{(array, model, e0, C, draw): Background}``."""
    out = {}
    with open_hdf5(path) as h5:
        for array, grp in h5.get("final_backgrounds", {}).items():
            keys = zip(*(read_dataset(grp, k).tolist() for k in POPULATION_KEYS))
            hc2, sh = read_dataset(grp, "hc2"), read_dataset(grp, "sh_vp")
            span, cadence = float(grp.attrs["span"]), float(grp.attrs["cadence"])
            for k, key in enumerate(keys):
                out[(array, *key)] = Background(span, cadence, hc2[k], sh[k])
    return out
