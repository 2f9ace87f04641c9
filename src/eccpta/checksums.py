"""Checksummed HDF5 datasets: every dataset the study stores carries the SHA-256 of its values
(attribute ``sha256``), recorded when it is written and verified when it is read. A file changed
after it was written (rows swapped, bytes flipped) or cut short stops the job that reads it with
an error naming the file and how to rebuild it, instead of flowing into the results.
"""

from __future__ import annotations

import hashlib
from contextlib import contextmanager

import h5py
import numpy as np

__all__ = ["CorruptFileError", "digest", "rebuild_hint", "create_dataset", "open_hdf5", "read_dataset", "verify_file"]

#: attribute holding a dataset's checksum
ATTR = "sha256"


class CorruptFileError(RuntimeError):
    """A stored file is unreadable or a dataset does not match its recorded checksum."""


def rebuild_hint(path) -> str:
    """How to rebuild the result file ``path``."""
    return f"rebuild it with `snakemake --cores 2 --forcerun {path}` (or delete it and rerun)"


def digest(values) -> str:
    """SHA-256 (hex) of an array's dtype, shape and bytes in C order."""
    arr = np.ascontiguousarray(values)
    h = hashlib.sha256(f"{arr.dtype.str}{arr.dtype.descr}{arr.shape}".encode())
    h.update(arr.tobytes())
    return h.hexdigest()


#: HDF5 filters of a compressed dataset: byte shuffle, then gzip at level 1 (standard HDF5, so any
#: HDF5 reader opens it; higher levels shrink the resolve catalogues by ~1% more at twice the time)
COMPRESSION = {"shuffle": True, "compression": "gzip", "compression_opts": 1}


def create_dataset(group, name, data, *, compress=False):
    """``group.create_dataset(name, data=data)`` with the checksum of the stored values recorded;
    ``compress``: through the lossless filters :data:`COMPRESSION` (same values, same checksum)."""
    data = np.asarray(data)
    filters = COMPRESSION if compress and data.ndim and data.size else {}
    dset = group.create_dataset(name, data=data, **filters)
    dset.attrs[ATTR] = digest(dset[()])
    return dset


@contextmanager
def open_hdf5(path):
    """Open a stored HDF5 file for reading; an unreadable (e.g. truncated) file raises
    :class:`CorruptFileError` naming it."""
    try:
        h5 = h5py.File(path, "r")
    except OSError as err:
        raise CorruptFileError(
            f"cannot read {path} ({err}): the file is truncated or corrupt; {rebuild_hint(path)}"
        ) from None
    try:
        yield h5
    finally:
        h5.close()


def read_dataset(h5, name):
    """The values of dataset ``name`` of the open file (or group) ``h5``, verified against their
    recorded checksum (:class:`CorruptFileError` naming the file on a mismatch or a missing one)."""
    path = h5.file.filename
    try:
        dset = h5[name]
        values = dset[()]
    except (OSError, KeyError) as err:
        raise CorruptFileError(
            f"cannot read dataset {_full_name(h5, name)} of {path} ({err}); {rebuild_hint(path)}"
        ) from None
    recorded = dset.attrs.get(ATTR)
    if recorded is None:
        raise CorruptFileError(
            f"dataset {dset.name} of {path} has no checksum (written by another tool or an "
            f"older eccpta); {rebuild_hint(path)}"
        )
    if digest(values) != (recorded.decode() if isinstance(recorded, bytes) else recorded):
        raise CorruptFileError(
            f"dataset {dset.name} of {path} does not match the checksum recorded when it was "
            f"written: the file was changed or damaged; {rebuild_hint(path)}"
        )
    return values


def _full_name(h5, name) -> str:
    """Full HDF5 path of ``name`` below ``h5``."""
    return f"{h5.name.rstrip('/')}/{name}"


def verify_file(path):
    """Verify every dataset of a stored file; returns the number of datasets checked."""
    names = []
    with open_hdf5(path) as h5:
        h5.visititems(lambda name, obj: names.append(name) if isinstance(obj, h5py.Dataset) else None)
        for name in names:
            read_dataset(h5, name)
    return len(names)
