"""The resolved-source catalogue file of rule resolve_chunk (HDF5): the one module that knows its layout.

Layout: group ``sources`` (one dataset per column; ``array`` as bytes), group ``harmonics`` with
``n``, ``snr2`` and ``offset`` (source k's harmonics are entries offset[k]:offset[k+1]), root
attribute ``provenance`` (JSON). Written atomically; every dataset checksummed (:mod:`eccpta.checksums`).
"""

from __future__ import annotations

import json

import h5py
import numpy as np
import pandas as pd

from ..checksums import create_dataset, open_hdf5, read_dataset
from ..provenance import atomic_output

__all__ = ["write_resolved", "read_resolved"]


def write_resolved(path, sources, harmonics, provenance_record):
    """Write the resolved sources of several :func:`eccpta.resolve.resolve_chunk` calls to one file.

    Parameters
    ----------
    path : path
    sources : list of pandas.DataFrame
    harmonics : list of dict
        ``n``, ``snr2`` and ``offset`` of each call.
    provenance_record : dict
    """
    table = pd.concat(sources, ignore_index=True) if sources else pd.DataFrame()
    n = [h["n"] for h in harmonics]
    snr2 = [h["snr2"] for h in harmonics]
    lengths = np.concatenate([np.diff(h["offset"]) for h in harmonics]) if harmonics else np.zeros(0, np.int64)
    with atomic_output(path) as tmp:
        with h5py.File(tmp, "w") as h5:
            h5.attrs["provenance"] = json.dumps(provenance_record, sort_keys=True, default=str)
            grp = h5.create_group("sources")
            for col in table.columns:
                values = table[col].to_numpy()
                create_dataset(grp, col, values.astype("S16") if values.dtype == object else values)
            create_dataset(h5, "harmonics/n", np.concatenate(n) if n else np.zeros(0, np.int64))
            create_dataset(h5, "harmonics/snr2", np.concatenate(snr2) if snr2 else np.zeros(0))
            create_dataset(h5, "harmonics/offset", np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64))


def read_resolved(path):
    """The resolved sources (DataFrame) and their per-harmonic (n, snr2) lists from :func:`write_resolved`."""
    with open_hdf5(path) as h5:
        table = pd.DataFrame({c: read_dataset(h5["sources"], c) for c in h5["sources"]})
        n, snr2, offset = (read_dataset(h5, f"harmonics/{k}") for k in ("n", "snr2", "offset"))
    if "array" in table:
        table["array"] = table["array"].str.decode("ascii")
    split = [(n[a:b], snr2[a:b]) for a, b in zip(offset[:-1], offset[1:])]
    return table, split
