"""Checksummed storage: a stored file changed after it was written (rows swapped, values edited)
or truncated is refused when read, with the file named."""

import os

import h5py
import numpy as np
import pandas as pd
import pytest

from eccpta.checksums import CorruptFileError, create_dataset, read_dataset, verify_file
from eccpta.constants import DAY, YR
from eccpta.population.parameters import ArrayTiming
from eccpta.population.store import BINARY_DTYPE, DrawsFile, write_draws
from eccpta.resolve.catalogue import read_final_backgrounds, read_resolved, write_resolved
from eccpta.signal.background import Background, n_bins

SPAN, CADENCE = 30 * YR, 14 * DAY


def _draws_file(path, rng):
    rows = np.zeros(5, dtype=BINARY_DTYPE)
    for name in BINARY_DTYPE.names:
        rows[name] = rng.uniform(0.1, 1.0, 5)
    table = pd.DataFrame(
        {
            "model": [0, 1],
            "draw": [0, 0],
            "n_binaries": [3, 2],
            "h_cut": [6e-17, 6e-17],
            "start": [0, 3],
            "stop": [3, 5],
            "seed_entropy": ["11", "12"],
        }
    )
    size = n_bins(SPAN, CADENCE) + 1
    write_draws(
        path,
        e0=0.5,
        C=1.0,
        model_ids=[0, 1],
        table=table,
        binaries=[rows[:3], rows[3:]],
        e_hist=np.ones((2, 4)),
        e_hist_edges=np.linspace(0, 1, 5),
        backgrounds={"ska": (rng.random((2, size)), rng.random((2, size)))},
        arrays={"ska": ArrayTiming(SPAN, CADENCE)},
        provenance_record={"test": True},
    )
    return rows


def test_round_trip_and_every_dataset_checked(tmp_path, rng):
    path = tmp_path / "draws.h5"
    rows = _draws_file(path, rng)
    f = DrawsFile(path)
    np.testing.assert_array_equal(f.binaries(1)["fk"].to_numpy(), rows["fk"][3:])
    assert verify_file(path) == 7  # populations, binaries, e_hist(_edges), bg/ska/{f_centres, hc2, sh_vp}


def test_swapped_rows_are_refused_naming_the_file(tmp_path, rng):
    """Same size, valid values, only the order changed: the checksum catches it."""
    path = tmp_path / "draws.h5"
    _draws_file(path, rng)
    with h5py.File(path, "r+") as h5:
        rows = h5["binaries"][()]
        h5["binaries"][0], h5["binaries"][4] = rows[4], rows[0]
    with pytest.raises(CorruptFileError, match=rf"/binaries of {path} does not match.*--forcerun {path}"):
        DrawsFile(path)


def test_truncated_file_is_refused_naming_the_file(tmp_path, rng):
    path = tmp_path / "draws.h5"
    _draws_file(path, rng)
    os.truncate(path, os.path.getsize(path) // 2)
    with pytest.raises(CorruptFileError, match=rf"cannot read {path}.*truncated or corrupt"):
        DrawsFile(path)


def test_resolved_catalogue_is_checked(tmp_path):
    path = tmp_path / "resolved.h5"
    sources = pd.DataFrame({"model": [0, 1], "array": ["ska", "mpta"], "snr": [7.0, 4.0]})
    harmonics = {"n": np.array([2, 2, 3]), "snr2": np.array([40.0, 9.0, 7.0]), "offset": np.array([0, 1, 3])}
    write_resolved(path, [sources], [harmonics], {"test": True})
    table, split = read_resolved(path)
    assert list(table["array"]) == ["ska", "mpta"] and [len(n) for n, _ in split] == [1, 2]
    with h5py.File(path, "r+") as h5:
        h5["sources/snr"][0] = 8.0
    with pytest.raises(CorruptFileError, match=rf"/sources/snr of {path}"):
        read_resolved(path)
    final = [
        {
            "model": 0,
            "e0": 0.5,
            "C": 1.0,
            "draw": 0,
            "array": "ska",
            "background": Background(9.0, 1.0, np.ones(4), np.ones(4)),
        }
    ]
    write_resolved(path, [sources], [harmonics], {"test": True}, [final])
    back = read_final_backgrounds(path)[("ska", 0, 0.5, 1.0, 0)]
    assert (back.span, back.cadence) == (9.0, 1.0) and back.hc2.tolist() == [1.0] * 4
    with h5py.File(path, "r+") as h5:
        h5["final_backgrounds/ska/sh_vp"][0, 1] = 2.0
    with pytest.raises(CorruptFileError, match=rf"/final_backgrounds/ska/sh_vp of {path}"):
        read_final_backgrounds(path)


def test_dataset_without_checksum_is_refused(tmp_path):
    path = tmp_path / "plain.h5"
    with h5py.File(path, "w") as h5:
        h5.create_dataset("x", data=np.arange(3))
        create_dataset(h5, "y", np.arange(3))
    with h5py.File(path, "r") as h5:
        np.testing.assert_array_equal(read_dataset(h5, "y"), np.arange(3))
        with pytest.raises(CorruptFileError, match="has no checksum"):
            read_dataset(h5, "x")


def test_compressed_dataset_keeps_values_and_checksum_and_a_flipped_byte_is_refused(tmp_path, rng):
    """Compression is lossless (same values, same checksum as without it); a byte flipped inside a
    compressed chunk is refused, whether it breaks the gzip stream or only the values."""
    values = rng.normal(size=(40, 391))
    path = tmp_path / "c.h5"
    with h5py.File(path, "w") as h5:
        plain = create_dataset(h5, "plain", values)
        packed = create_dataset(h5, "packed", values, compress=True)
        create_dataset(h5, "scalar", 3.0, compress=True)  # no chunks for a scalar
        assert packed.compression == "gzip" and packed.shuffle and plain.compression is None
        assert packed.attrs["sha256"] == plain.attrs["sha256"]
        offset = packed.id.get_chunk_info(0).byte_offset
    with h5py.File(path, "r") as h5:
        np.testing.assert_array_equal(read_dataset(h5, "packed"), values)
        assert read_dataset(h5, "scalar") == 3.0
    with open(path, "r+b") as f:
        f.seek(offset + 100)
        byte = f.read(1)
        f.seek(offset + 100)
        f.write(bytes([byte[0] ^ 0xFF]))
    with h5py.File(path, "r") as h5, pytest.raises(CorruptFileError, match=rf"packed of {path}"):
        read_dataset(h5, "packed")


def test_resolved_catalogue_is_compressed(tmp_path):
    path = tmp_path / "resolved.h5"
    sources = pd.DataFrame({"model": [0, 1], "array": ["ska", "mpta"], "snr": [7.0, 4.0]})
    harmonics = {"n": np.array([2, 2, 3]), "snr2": np.array([40.0, 9.0, 7.0]), "offset": np.array([0, 1, 3])}
    write_resolved(path, [sources], [harmonics], {"test": True})
    with h5py.File(path, "r") as h5:
        assert {h5[f"sources/{c}"].compression for c in sources} == {"gzip"}
        assert h5["harmonics/snr2"].compression == "gzip"
