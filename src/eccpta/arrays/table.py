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
* optional ``span_yr``, ``start_mjd``: pulsars that join later. The array starts at the earliest
  ``start_mjd``; pulsar k observes from its own start for its ``span_yr`` (default: to the array's end)
  on a regular grid of the array's cadence, and must end within the array's span. When any pulsar's
  span or start differs from the array's, every pulsar gets these TOAs (uncertainty its ``sigma_w``,
  design matrix the ``timing_model`` on its own span, :func:`eccpta.signal.timing.design_matrix`), for
  the exact ``timing_model="from_data"`` SNR and Fisher matrix; the harmonic-sum SNR still assumes
  the array's span for every pulsar.

Every row is checked before the array is built; a problem raises ValueError naming the file, the row
(1-based, comment lines not counted), the pulsar and the column.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..constants import DAY, YR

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


def _pulsar_toas(table, names, sigma_w, span, cadence, timing_model):
    """Each pulsar's regular TOAs (:class:`eccpta.arrays.toas.PulsarTOAs`) from the optional ``span_yr``
    and ``start_mjd`` (module docstring); None when every pulsar observes the array's whole span."""
    from ..signal.timing import design_matrix, toa_times
    from .toas import PulsarTOAs

    has_span, has_start = table.has("span_yr"), table.has("start_mjd")
    if not (has_span or has_start):
        return None
    start = table.numbers("start_mjd") if has_start else np.zeros(len(names))
    offset = (start - start.min()) * DAY
    length = table.numbers("span_yr") * YR if has_span else span - offset
    column = "span_yr" if has_span else "start_mjd"
    for row in np.flatnonzero(length < 4 * cadence):
        table.fail(
            row, column, f"span {length[row] / YR!r} yr is shorter than four cadences ({4 * cadence / YR:.4g} yr)"
        )
    for row in np.flatnonzero(offset + length > span * (1 + 1e-9)):
        table.fail(
            row,
            column,
            f"observes until {(offset[row] + length[row]) / YR:.6g} yr, after the array's span {span / YR:.6g} yr",
        )
    if np.all(offset == 0) and np.all(np.abs(length - span) <= 1e-9 * span):
        return None
    toas = []
    for k, name in enumerate(names):
        t = offset[k] + toa_times(length[k], cadence)
        toas.append(PulsarTOAs(t, np.full(t.size, sigma_w[k]), design_matrix(t, length[k], timing_model), name))
    return toas


def read_array_table(path, *, span, cadence, timing_model="astrometric"):
    """Check a pulsar table (module docstring) and return its array.

    Parameters
    ----------
    path : str or Path
        CSV file.
    span, cadence : float
        T and dt [s] of the array (T >= 4 dt).
    timing_model : str
        The design matrix (a key of :data:`eccpta.signal.timing.TIMING_MODELS`) of pulsars given their
        own ``span_yr`` / ``start_mjd``; unused otherwise.

    Returns
    -------
    eccpta.arrays.pta.PTA

    Raises
    ------
    ValueError
        A malformed table (the message names the file, row, pulsar and column) or span < 4 cadences.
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
    toas = _pulsar_toas(table, names, sigma_w, span, cadence, timing_model)
    return PTA(ra, dec, span, cadence, sigma_w, names=names, toas=toas, **noise)
