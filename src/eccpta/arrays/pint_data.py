"""A pulsar timing array from par and tim files, read with PINT (optional extra ``pint``).

Each pulsar keeps its real TOAs (TDB, seconds since the array's first TOA, where the source's l0 is
defined), their uncertainties (the tim file's, with the par file's EFAC/EQUAD applied by PINT's
``scaled_toa_uncertainty``; ECORR is not modelled) and PINT's design matrix of its free timing
parameters (``designmatrix``, the phase offset included). A ``PLRedNoise`` (TNREDAMP, TNREDGAM) or
``PLDMNoise`` (TNDMAMP, TNDMGAM) component of the par file becomes the pulsar's red or DM power law.
``timing_model="from_data"`` of :func:`eccpta.snr.snr` and :func:`eccpta.fisher.fisher_matrix` uses them.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..constants import DAY
from .toas import PulsarTOAs

__all__ = ["from_pint"]

#: PINT noise component -> (amplitude, index) parameters and the PTA keywords they fill
NOISE_COMPONENTS = {
    "PLRedNoise": (("TNREDAMP", "TNREDGAM"), ("red_log10_A", "red_gamma")),
    "PLDMNoise": (("TNDMAMP", "TNDMGAM"), ("dm_log10_A", "dm_gamma")),
}


def _read(par, tim, toa_options):
    """PINT model and TOAs of one pulsar; ValueError naming the file that fails."""
    import pint.models
    import pint.toa

    for path, kind in ((par, "par"), (tim, "tim")):
        if not Path(path).is_file():
            raise ValueError(f"{path}: {kind} file not found")
    try:
        model = pint.models.get_model(str(par))
    except Exception as err:  # PINT raises many types for a malformed par file
        raise ValueError(f"{par}: unreadable par file ({type(err).__name__}: {err})") from err
    try:
        toas = pint.toa.get_TOAs(str(tim), model=model, **toa_options)
    except Exception as err:
        raise ValueError(f"{tim}: unreadable tim file for {par} ({type(err).__name__}: {err})") from err
    if toas.ntoas < 2:
        raise ValueError(f"{tim}: pulsar {model.PSR.value} has {toas.ntoas} TOA(s); at least 2 are needed")
    return model, toas


def _noise(model, par):
    out = {}
    for component, (params, keys) in NOISE_COMPONENTS.items():
        if component in model.components:
            values = [getattr(model, p).value for p in params]
            if any(v is None or not np.isfinite(float(v)) for v in values):
                raise ValueError(f"{par}: {component} needs finite {params[0]} and {params[1]}, got {values}")
            out.update(zip(keys, (float(v) for v in values)))
    return out


def _epoch_cadence(mjd):
    """Median time between observing days [s] of one pulsar (TOAs on one MJD day are one epoch)."""
    days = np.unique(np.floor(mjd))
    return float(np.median(np.diff(days))) * DAY if days.size > 1 else np.nan


def from_pint(par_files, tim_files, *, cadence=None, span=None, **toa_options):
    """The array of the pulsars of ``par_files`` observed at the TOAs of ``tim_files``.

    Parameters
    ----------
    par_files, tim_files : sequence of str or Path
        One par and one tim file per pulsar, in the same order.
    cadence : float, optional
        dt [s] for the background bins N = floor(T / (2 dt)) - 1 and the per-epoch white noise;
        default the median over pulsars of the median interval between observing days.
    span : float, optional
        T [s]; default from the array's first to its last TOA.
    **toa_options
        Passed to ``pint.toa.get_TOAs`` (e.g. ``include_bipm=False``, ``ephem``, ``planets``).

    Returns
    -------
    eccpta.arrays.pta.PTA
        With ``toas`` (:class:`eccpta.arrays.toas.PulsarTOAs`: TOAs, uncertainties, design matrix),
        ICRS positions from the par files, red/DM noise from their noise components, and ``sigma_w``
        the per-epoch white noise (:func:`eccpta.arrays.toas.epoch_white_noise`).

    Raises
    ------
    ImportError
        Without PINT (``pip install 'eccpta[pint]'``).
    ValueError
        Before any computation, naming the file and pulsar: unequal numbers of par and tim files, a
        missing or unreadable file, a duplicate pulsar, a pulsar whose TOAs span less than four cadences.
    """
    from .pta import PTA

    par_files, tim_files = list(par_files), list(tim_files)
    if len(par_files) != len(tim_files) or not par_files:
        raise ValueError(f"need one tim file per par file, got {len(par_files)} par and {len(tim_files)} tim files")
    pulsars, seen = [], {}
    for par, tim in zip(par_files, tim_files):
        model, toas = _read(par, tim, toa_options)
        name = str(model.PSR.value)
        if name in seen:
            raise ValueError(f"{par}: pulsar {name} is also in {seen[name]}")
        seen[name] = par
        mjd = np.asarray(toas.table["tdbld"], dtype=np.longdouble)
        design = np.asarray(model.designmatrix(toas)[0], dtype=float)
        sigma = np.asarray(model.scaled_toa_uncertainty(toas).to_value("s"), dtype=float)
        coords = model.get_psr_coords().icrs
        pulsars.append((par, tim, name, mjd, sigma, design, coords.ra.rad, coords.dec.rad, _noise(model, par)))
    start = min(p[3].min() for p in pulsars)
    if cadence is None:
        cadence = float(np.nanmedian([_epoch_cadence(np.asarray(p[3], dtype=float)) for p in pulsars]))
        if not np.isfinite(cadence):
            raise ValueError(f"{tim_files[0]}: no pulsar has TOAs on two different days; give cadence")
    cadence = float(cadence)
    toa_sets, noise = [], {k: np.full(len(pulsars), np.nan) for _, keys in NOISE_COMPONENTS.values() for k in keys}
    for k, (_, tim, name, mjd, sigma, design, _, _, psr_noise) in enumerate(pulsars):
        t = np.asarray((mjd - start) * DAY, dtype=float)
        if np.ptp(t) < 4 * cadence:
            raise ValueError(
                f"{tim}: pulsar {name}'s TOAs span {np.ptp(t) / DAY:.4g} d, shorter than four cadences "
                f"({4 * cadence / DAY:.4g} d)"
            )
        toa_sets.append(PulsarTOAs(t, sigma, design, name))
        for key, value in psr_noise.items():
            noise[key][k] = value
    ra = np.array([p[6] for p in pulsars])
    dec = np.array([p[7] for p in pulsars])
    return PTA.from_toas(ra, dec, toa_sets, cadence=cadence, span=span, **noise)
