"""A pulsar timing array from a CSV table, one row per pulsar (docs/arrays.md, "Your own array").

Columns (``#`` lines are comments):

* ``name``: pulsar name, unique;
* position: ``ra``, ``dec`` [rad], or ``raj``, ``decj`` as sexagesimal strings (``"19:09:47.4"``,
  ``"-37:44:14.5"``; ICRS, read with astropy);
* white noise: ``sigma_w_ns``, the rms of one epoch [ns]; or ``toa_err_us`` [us] with ``toas_per_epoch``
  (N), averaged per epoch as the MPTA's (:func:`eccpta.arrays.pta.mpta_white_noise`):
  sigma_w^2 = toa_err^2 / N;
* optional ``red_log10_A``, ``red_gamma``, ``dm_log10_A``, ``dm_gamma`` (empty: no such noise; both of a
  pair or neither);
* optional ``span_yr``, ``start_mjd``: pulsars that join later. The harmonic-sum and regular-grid SNRs
  assume one span for the whole array, so a table whose pulsars differ in span or start raises
  NotImplementedError naming the column; real TOAs of any spans go through
  :func:`eccpta.arrays.from_pint` or :meth:`eccpta.arrays.pta.PTA.from_toas` and ``timing_model="from_data"``.

Every row is checked before the array is built; a problem raises ValueError naming the file, the row
(1-based, comment lines not counted), the pulsar and the column.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..constants import YR

__all__ = ["read_array_table", "NOISE_PAIRS"]

#: optional power-law noise columns, in pairs (log10 amplitude, spectral index)
NOISE_PAIRS = (("red_log10_A", "red_gamma"), ("dm_log10_A", "dm_gamma"))


class _Table:
    """The rows of a table with messages that name the file, row, pulsar and column."""

    def __init__(self, path):
        import pandas as pd

        self.path = Path(path)
        try:
            self.frame = pd.read_csv(self.path, comment="#", dtype={"name": str})
        except (OSError, UnicodeDecodeError, pd.errors.ParserError, pd.errors.EmptyDataError) as err:
            raise ValueError(f"{self.path}: cannot read the array table as CSV ({err})") from err
        self.frame.columns = [str(c).strip() for c in self.frame.columns]
        if self.frame.empty:
            raise ValueError(f"{self.path}: the array table has no pulsar rows")

    def has(self, *columns):
        return all(c in self.frame.columns for c in columns)

    def fail(self, row, column, problem):
        name = self.frame["name"].iloc[row] if "name" in self.frame.columns else "?"
        raise ValueError(f"{self.path}: row {row + 1} (pulsar {name}), column {column!r}: {problem}")

    def numbers(self, column, *, required=True):
        """The column as floats; empty cells NaN, and an error naming the cell if ``required``."""
        import pandas as pd

        values = pd.to_numeric(self.frame[column], errors="coerce").to_numpy(dtype=float)
        text = self.frame[column]
        for row in np.flatnonzero(np.isnan(values) & text.notna().to_numpy()):
            self.fail(row, column, f"{text.iloc[row]!r} is not a number")
        for row in np.flatnonzero(np.isinf(values)):
            self.fail(row, column, "must be finite")
        if required:
            for row in np.flatnonzero(np.isnan(values)):
                self.fail(row, column, "is empty")
        return values


def _require_columns(table):
    missing = [c for c in ("name",) if not table.has(c)]
    if not (table.has("ra", "dec") or table.has("raj", "decj")):
        missing.append("ra and dec [rad] (or raj and decj, sexagesimal)")
    if not (table.has("sigma_w_ns") or table.has("toa_err_us", "toas_per_epoch")):
        missing.append("sigma_w_ns (or toa_err_us and toas_per_epoch)")
    if missing:
        raise ValueError(f"{table.path}: missing column(s) {missing}; present: {list(table.frame.columns)}")


def _names(table):
    names = table.frame["name"]
    for row in np.flatnonzero(names.isna().to_numpy() | (names.astype(str).str.strip() == "").to_numpy()):
        table.fail(row, "name", "is empty")
    names = names.astype(str).str.strip().tolist()
    seen = {}
    for row, name in enumerate(names):
        if name in seen:
            table.fail(row, "name", f"duplicate of row {seen[name] + 1}")
        seen[name] = row
    return names


def _positions(table):
    if table.has("ra", "dec"):
        ra, dec = table.numbers("ra"), table.numbers("dec")
        for row in np.flatnonzero((ra < 0) | (ra > 2 * np.pi)):
            table.fail(row, "ra", f"{ra[row]!r} rad lies outside [0, 2 pi]")
        columns = ("ra", "dec")
    else:
        from astropy.coordinates import Angle

        ra, dec = np.empty(len(table.frame)), np.empty(len(table.frame))
        for column, unit, out in (("raj", "hourangle", ra), ("decj", "deg", dec)):
            for row, text in enumerate(table.frame[column]):
                try:
                    out[row] = Angle(str(text).strip(), unit=unit).rad
                except (ValueError, TypeError) as err:
                    table.fail(row, column, f"{text!r} is not a sexagesimal angle ({err})")
        columns = ("raj", "decj")
    for row in np.flatnonzero(np.abs(dec) > np.pi / 2):
        table.fail(row, columns[1], f"declination {dec[row]!r} rad lies outside [-pi/2, pi/2]")
    return ra, dec


def _white_noise(table):
    if table.has("sigma_w_ns"):
        sigma = table.numbers("sigma_w_ns")
        for row in np.flatnonzero(~(sigma > 0)):
            table.fail(row, "sigma_w_ns", f"white noise {sigma[row]!r} ns must be > 0")
        return sigma * 1e-9
    err, per_epoch = table.numbers("toa_err_us"), table.numbers("toas_per_epoch")
    for row in np.flatnonzero(~(err > 0)):
        table.fail(row, "toa_err_us", f"TOA uncertainty {err[row]!r} us must be > 0")
    for row in np.flatnonzero(~(per_epoch > 0)):
        table.fail(row, "toas_per_epoch", f"{per_epoch[row]!r} TOAs per epoch must be > 0")
    return np.sqrt((err * 1e-6) ** 2 / per_epoch)


def _red_noise(table):
    out = {}
    for amp, index in NOISE_PAIRS:
        a = table.numbers(amp, required=False) if table.has(amp) else np.full(len(table.frame), np.nan)
        g = table.numbers(index, required=False) if table.has(index) else np.full(len(table.frame), np.nan)
        for row in np.flatnonzero(np.isnan(a) != np.isnan(g)):
            table.fail(row, index if np.isnan(g[row]) else amp, f"{amp} and {index} must be given together")
        out[amp], out[index] = a, g
    return out


def _spans(table, span, cadence):
    """Check the optional per-pulsar span and start; NotImplementedError if they differ across the array."""
    if table.has("span_yr"):
        span_yr = table.numbers("span_yr")
        for row in np.flatnonzero(span_yr * YR < 4 * cadence):
            table.fail(
                row, "span_yr", f"span {span_yr[row]!r} yr is shorter than four cadences ({4 * cadence / YR:.4g} yr)"
            )
        if np.any(np.abs(span_yr * YR - span) > 1e-9 * span):
            raise NotImplementedError(
                f"{table.path}: column 'span_yr' gives pulsars spans other than the array's {span / YR:.6g} yr; "
                "per-pulsar spans are not supported for a table (the harmonic and regular-grid SNRs share one span): "
                "give each pulsar's TOAs (PTA.from_toas or eccpta.arrays.from_pint) and use timing_model='from_data'"
            )
    if table.has("start_mjd"):
        start = table.numbers("start_mjd")
        if np.ptp(start) > 0:
            raise NotImplementedError(
                f"{table.path}: column 'start_mjd' gives pulsars different starts; per-pulsar starts are not "
                "supported for a table: give each pulsar's TOAs (PTA.from_toas or eccpta.arrays.from_pint) and use "
                "timing_model='from_data'"
            )


def read_array_table(path, *, span, cadence):
    """Check a pulsar table (module docstring) and return its array.

    Parameters
    ----------
    path : str or Path
        CSV file.
    span, cadence : float
        T and dt [s] of the array (T >= 4 dt).

    Returns
    -------
    eccpta.arrays.pta.PTA

    Raises
    ------
    ValueError
        A malformed table (the message names the file, row, pulsar and column) or span < 4 cadences.
    NotImplementedError
        Pulsars of different ``span_yr`` or ``start_mjd``.
    """
    from .pta import PTA

    span, cadence = float(span), float(cadence)
    if not (np.isfinite(span) and np.isfinite(cadence) and cadence > 0 and span >= 4 * cadence):
        raise ValueError(f"{path}: span ({span} s) must be at least four cadences (cadence {cadence} s)")
    table = _Table(path)
    _require_columns(table)
    names = _names(table)
    ra, dec = _positions(table)
    sigma_w = _white_noise(table)
    noise = _red_noise(table)
    _spans(table, span, cadence)
    return PTA(ra, dec, span, cadence, sigma_w, names=names, **noise)
