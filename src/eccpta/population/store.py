"""The population step's HDF5 files: the one module that knows their layouts.

Every file is written atomically (:func:`eccpta.provenance.atomic_output`), carries its
provenance record as the root attribute ``provenance`` (JSON), and every dataset carries its
checksum, verified when it is read (:mod:`eccpta.checksums`).

* tracks (rule population_tracks): datasets ``ln_f``, ``e``, ``residence`` (:class:`Tracks`).
* densities (rule population_density): ``density`` (n_models, n_z, n_m, n_q), ``model``,
  ``model_key``.
* draws chunk (rule population_draws; :func:`write_draws`, read by :class:`DrawsFile`): root attrs
  ``e0``, ``C``, ``models``; ``populations`` (one record per population: model, draw, counts,
  h_cut, stored, start, stop, seed_entropy, binaries_sha256); ``binaries`` (:data:`BINARY_DTYPE`
  rows, population k holds rows start[k]:stop[k] if stored[k]); ``e_hist`` (n_populations,
  n_e_hist) with ``e_hist_edges``;
  ``bg/<background>/{hc2, sh_vp}`` (n_populations, N + 1) and ``bg/<background>/f_centres`` [Hz],
  attrs ``span`` and ``cadence`` [s]: one background per distinct span and cadence of the study's
  arrays, ``mpta`` and ``ska`` and e.g. ``T20yr_dt7d`` for a custom array's
  (:func:`eccpta.population.parameters.array_timing`). A population whose binaries are not stored
  (``populations.stored_draws``) is drawn again from its seed when it is read: root attrs
  ``draw_sections`` (the draws job's config sections, JSON), ``density_file`` and ``tracks_file``
  (paths relative to the draws file) name what the draws job drew it from, and the regenerated rows
  must match the record's ``binaries_sha256``.
* mean background (rule population_summary; :func:`write_mean_backgrounds`):
  ``<array>/f_centres`` and per group ``<array>/e0~<e0>[/C~<C>]`` the datasets ``mean_hc`` and
  ``rms_hc``, attr ``n_populations``.
"""

from __future__ import annotations

import json
import os

import h5py
import numpy as np
import pandas as pd

from ..checksums import CorruptFileError, create_dataset, digest, open_hdf5, read_dataset, rebuild_hint
from ..provenance import atomic_output
from ..signal.background import Background, n_bins
from .evolution import Tracks

__all__ = [
    "COLUMNS",
    "BINARY_DTYPE",
    "label",
    "save_arrays",
    "save_tracks",
    "load_tracks",
    "save_densities",
    "read_densities",
    "write_draws",
    "DrawsFile",
    "read_population",
    "write_mean_backgrounds",
    "read_mean_background",
]

#: columns of a population table
COLUMNS = ("mc", "q", "z", "fk", "e", "zeta", "inc", "psi", "l0", "gamma", "ra", "dec", "h")
#: root attributes of a draws file naming what its populations were drawn from
_SOURCE_ATTRS = ("draw_sections", "density_file", "tracks_file")
#: storage dtype of a binary: f_k in double precision, everything else single
BINARY_DTYPE = np.dtype([(c, "f8" if c == "fk" else "f4") for c in COLUMNS])


def label(value) -> str:
    """Path label of an e0 or C value: ``0``, ``0.1``, ``10`` (``%g`` of the float)."""
    return f"{float(value):g}"


def _provenance_attr(record) -> str:
    return json.dumps(record, sort_keys=True, default=str)


def save_arrays(path, attrs=None, **arrays):
    """Write named arrays (and JSON-able attrs) to an HDF5 file, atomically and byte-reproducibly."""
    with atomic_output(path) as tmp:
        with h5py.File(tmp, "w") as h5:
            for k, v in (attrs or {}).items():
                h5.attrs[k] = v
            for k, v in arrays.items():
                create_dataset(h5, k, v)


def save_tracks(path, tracks: Tracks, attrs=None):
    """Write tracks to an HDF5 file ``path`` (datasets ln_f, e, residence)."""
    save_arrays(path, attrs, ln_f=tracks.ln_f, e=tracks.e, residence=tracks.residence)


def load_tracks(path) -> Tracks:
    """Tracks saved by :func:`save_tracks`."""
    with open_hdf5(path) as h5:
        return Tracks(ln_f=read_dataset(h5, "ln_f"), e=read_dataset(h5, "e"), residence=read_dataset(h5, "residence"))


def save_densities(path, model_ids, model_keys, densities, attrs=None):
    """Write the merger-rate densities (n_models, n_z, n_m, n_q) [Mpc^-3] of a model chunk."""
    save_arrays(
        path,
        attrs,
        density=densities,
        model=np.asarray(model_ids, dtype=np.int64),
        model_key=np.asarray(model_keys, dtype="S"),
    )


def read_densities(path):
    """Model ids, model keys and densities (n_models, n_z, n_m, n_q) [Mpc^-3] of a density file."""
    with open_hdf5(path) as h5:
        return (
            [int(i) for i in read_dataset(h5, "model")],
            [k.decode() for k in read_dataset(h5, "model_key")],
            read_dataset(h5, "density"),
        )


def write_draws(
    path,
    *,
    e0,
    C,
    model_ids,
    table,
    binaries,
    e_hist,
    e_hist_edges,
    backgrounds,
    arrays,
    provenance_record,
    sources=None,
):
    """Write a draws chunk file (layout: module docstring).

    Parameters
    ----------
    path : path
    e0, C : float
    model_ids : sequence of int
    table : pandas.DataFrame
        One row per population (integer, float and the ``seed_entropy`` string columns;
        ``start``/``stop``: its rows in ``binaries``; ``stored``, 1 where the population's binaries
        are stored, default all).
    binaries : list of ndarray
        :data:`BINARY_DTYPE` rows of each population, in table order; only those of the stored
        populations are written, the checksums of all are.
    e_hist : array_like, shape (n_populations, n_e_hist)
    e_hist_edges : ndarray, shape (n_e_hist + 1,)
    backgrounds : dict
        ``{array: (hc2 rows, sh_vp rows)}``, one row of N + 1 bins per population.
    arrays : dict
        ``{array: ArrayTiming}`` (span, cadence [s]).
    provenance_record : dict
    sources : dict, optional
        Where the populations that are not stored are drawn again from: ``density`` and ``tracks``
        (the draws job's input files) and ``sections`` (its config sections); required when a
        population is not stored.
    """
    if "stored" not in table:
        table = table.assign(stored=1)
    stored = table["stored"].to_numpy().astype(bool)
    if not stored.all() and sources is None:
        raise ValueError("write_draws needs sources (density, tracks, sections) when a population is not stored")
    table = table.assign(binaries_sha256=[digest(rows) for rows in binaries])
    text = ("seed_entropy", "binaries_sha256")
    rec_dtype = [(c, "S64" if c in text else ("f8" if table[c].dtype.kind == "f" else "i8")) for c in table.columns]
    records = np.empty(len(table), dtype=rec_dtype)
    for c, _ in rec_dtype:
        records[c] = table[c].to_numpy().astype("S64") if c in text else table[c].to_numpy()
    edges = e_hist_edges
    kept = [rows for rows, keep in zip(binaries, stored) if keep]
    with atomic_output(path) as tmp:
        with h5py.File(tmp, "w") as h5:
            h5.attrs["provenance"] = _provenance_attr(provenance_record)
            h5.attrs["e0"] = float(e0)
            h5.attrs["C"] = float(C)
            h5.attrs["models"] = np.asarray(model_ids, dtype=np.int64)
            if sources is not None:
                here = os.path.dirname(os.path.abspath(path))
                h5.attrs["draw_sections"] = _provenance_attr(sources["sections"])
                for key in ("density", "tracks"):
                    h5.attrs[f"{key}_file"] = os.path.relpath(os.path.abspath(sources[key]), here)
            create_dataset(h5, "populations", records)
            create_dataset(h5, "binaries", np.concatenate(kept) if kept else np.empty(0, BINARY_DTYPE))
            create_dataset(h5, "e_hist_edges", edges)
            create_dataset(h5, "e_hist", np.asarray(e_hist, dtype=float).reshape(-1, edges.size - 1))
            for name, a in arrays.items():
                grp = h5.create_group(f"bg/{name}")
                grp.attrs["span"] = a.span
                grp.attrs["cadence"] = a.cadence
                size = n_bins(a.span, a.cadence) + 1
                create_dataset(grp, "f_centres", (np.arange(size) + 0.5) / a.span)
                create_dataset(grp, "hc2", np.asarray(backgrounds[name][0]).reshape(-1, size))
                create_dataset(grp, "sh_vp", np.asarray(backgrounds[name][1]).reshape(-1, size))


class DrawsFile:
    """A draws chunk file (:func:`write_draws`), read and verified against its checksums at once.

    Attributes
    ----------
    path : str
    e0, C : float
    records : numpy structured array
        The ``populations`` table (one record per population, in file order).

    The binaries of a population that is not stored are drawn again from its seed, its density and
    tracks (:func:`eccpta.population.draws.regenerate_binaries`) when :meth:`binaries` is called, and
    checked against the checksum recorded when it was first drawn.
    """

    def __init__(self, path):
        self.path = str(path)
        self._sources, self._dist = None, None
        with open_hdf5(self.path) as h5:
            self.e0, self.C = float(h5.attrs["e0"]), float(h5.attrs["C"])
            self._source_attrs = {k: h5.attrs[k] for k in _SOURCE_ATTRS if k in h5.attrs}
            self.records = read_dataset(h5, "populations")
            self._binaries = read_dataset(h5, "binaries")
            self._bg = {
                name: (
                    read_dataset(grp, "hc2"),
                    read_dataset(grp, "sh_vp"),
                    read_dataset(grp, "f_centres"),
                    float(grp.attrs["span"]),
                    float(grp.attrs["cadence"]),
                )
                for name, grp in h5["bg"].items()
            }
        stops = self.records["stop"]
        if stops.size and int(stops.max()) > self._binaries.size:
            raise CorruptFileError(
                f"{self.path}: the populations table ends at row {int(stops.max())} but the file "
                f"holds {self._binaries.size} binaries"
            )

    def arrays(self):
        """Names of the arrays whose binned backgrounds the file holds."""
        return sorted(self._bg)

    def _stored(self, array):
        if array not in self._bg:
            raise ValueError(
                f"{self.path} holds no background {array!r} (only {', '.join(self.arrays())}): it was drawn "
                "for other array spans or cadences; rerun the rule population_draws"
            )
        return self._bg[array]

    def backgrounds(self, array):
        """Every population's background in ``array``'s bins: (hc2, sh_vp) of shape
        (n_populations, N + 1), span [s], cadence [s]."""
        hc2, sh, _, span, cadence = self._stored(array)
        return hc2, sh, span, cadence

    def background(self, array, row) -> Background:
        """The :class:`Background` of population ``row`` (file order) in ``array``'s bins."""
        hc2, sh, _, span, cadence = self._stored(array)
        return Background(span, cadence, hc2[row], sh[row])

    def f_centres(self, array):
        """Bin centres (i + 1/2)/T [Hz] of ``array``'s bins, i = 0..N."""
        return self._stored(array)[2]

    def binaries(self, row) -> pd.DataFrame:
        """Binaries with h >= h_cut of population ``row`` (file order), columns :data:`COLUMNS`:
        read, or drawn again if the file does not store them."""
        rec = self.records[row]
        if "stored" not in rec.dtype.names or rec["stored"]:  # files before populations.stored_draws store all
            rows = self._binaries[int(rec["start"]) : int(rec["stop"])]
        else:
            rows = self._regenerated(rec)
        return pd.DataFrame({c: rows[c].astype(float) for c in COLUMNS})

    def _regenerated(self, rec):
        from .draws import regenerate_binaries  # draws.py writes these files (imports this module)

        if self._sources is None:
            self._sources = self._read_sources()
        study, densities, tracks = self._sources
        model, cut = int(rec["model"]), float(rec["h_cut"])
        if self._dist is None or self._dist[0] != (model, cut):
            from .distribution import Distribution

            self._dist = ((model, cut), Distribution(densities[model], tracks, study, h_individual=cut))
        rows = regenerate_binaries(self._dist[1], rec["seed_entropy"].decode(), cut)
        if digest(rows) != rec["binaries_sha256"].decode():
            raise CorruptFileError(
                f"{self.path}: population (model={model}, draw={int(rec['draw'])}) drawn again from its seed "
                "differs from the one drawn by the draws job (the code, the density or the tracks changed "
                f"since); {rebuild_hint(self.path)}"
            )
        return rows

    def _read_sources(self):
        from ..settings import draw_settings  # the settings import the population layer

        missing = [k for k in _SOURCE_ATTRS if k not in self._source_attrs]
        if missing:
            raise CorruptFileError(f"{self.path} stores neither a population's binaries nor {missing}")
        here = os.path.dirname(os.path.abspath(self.path))
        files = {k: os.path.join(here, str(self._source_attrs[f"{k}_file"])) for k in ("density", "tracks")}
        for key, file in files.items():
            if not os.path.exists(file):
                raise CorruptFileError(
                    f"{self.path} draws the binaries it does not store (populations.stored_draws) from the "
                    f"{key} file {file}, which is missing; rebuild it with `snakemake --cores 2 {file}`"
                )
        ids, _, densities = read_densities(files["density"])
        study = draw_settings(json.loads(self._source_attrs["draw_sections"]))
        return study, dict(zip(ids, densities)), load_tracks(files["tracks"])

    def row(self, model, draw) -> int:
        """File row of population (model, draw); ValueError if it is not in the file."""
        k = np.nonzero((self.records["model"] == model) & (self.records["draw"] == draw))[0]
        if k.size != 1:
            raise ValueError(f"population (model={model}, draw={draw}) is not in {self.path}")
        return int(k[0])


def read_population(path, model, draw):
    """Stored binaries (DataFrame, columns :data:`COLUMNS`) and record of one population of a
    draws chunk file."""
    f = DrawsFile(path)
    k = f.row(model, draw)
    return f.binaries(k), f.records[k]


def write_mean_backgrounds(path, freqs, stats, attrs=None):
    """Write the mean backgrounds of :func:`eccpta.population.summaries.mean_backgrounds`.

    Parameters
    ----------
    freqs : dict
        ``{array: f_centres}`` [Hz].
    stats : dict
        ``{(array, e0, C): (n_populations, mean_hc, rms_hc)}``, C < 0 for all C together.
    """
    with atomic_output(path) as tmp:
        with h5py.File(tmp, "w") as h5:
            for k, v in (attrs or {}).items():
                h5.attrs[k] = v
            for name, f in sorted(freqs.items()):
                create_dataset(h5, f"{name}/f_centres", f)
            for (name, e0, C), (n, mean_hc, rms_hc) in sorted(stats.items()):
                grp = h5.require_group(f"{name}/e0~{label(e0)}" + ("" if C < 0 else f"/C~{label(C)}"))
                grp.attrs["n_populations"] = n
                create_dataset(grp, "mean_hc", mean_hc)
                create_dataset(grp, "rms_hc", rms_hc)


def read_mean_background(path, array="ska", stat="rms_hc"):
    """The per-e0 mean background of :func:`write_mean_backgrounds` for plotting (Fig. 2).

    Parameters
    ----------
    path : path
        ``results/populations/summary/mean_background.h5``.
    array : {"mpta", "ska"}
        Whose bins.
    stat : {"rms_hc", "mean_hc"}
        sqrt of the mean h_c^2 over populations (the paper's "square mean") or the mean h_c.

    Returns
    -------
    dict
        ``freqs`` (n_f,) [Hz], ``e0`` (n_e0,), ``hc_mean`` (n_e0, n_f): bins 1..N (bin 0, below 1/T, left out).
    """
    if stat not in ("rms_hc", "mean_hc"):
        raise ValueError(f"stat must be 'rms_hc' or 'mean_hc', got {stat!r}")
    with open_hdf5(path) as h5:
        grp = h5[array]
        keys = sorted((k for k in grp if k.startswith("e0~")), key=lambda k: float(k[3:]))
        return {
            "freqs": read_dataset(grp, "f_centres")[1:],
            "e0": np.array([float(k[3:]) for k in keys]),
            "hc_mean": np.array([read_dataset(grp[k], stat)[1:] for k in keys]),
        }
