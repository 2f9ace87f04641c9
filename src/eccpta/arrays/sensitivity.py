"""PTA sensitivity curves with hasasia (Hazboun, Romano & Smith 2019, PRD 100, 104028).

Each pulsar of an :class:`eccpta.arrays.pta.PTA` becomes a ``hasasia.sensitivity.Pulsar`` with
evenly spaced TOAs (one per cadence over the span), TOA errors sigma_w, and a noise covariance
N = diag(sigma_w^2) + C_red + C_DM, where the red (and DM, at 1400 MHz) power laws are turned
into covariances by ``hasasia.sensitivity.corr_from_psd`` with hasasia's ``red_noise_powerlaw``,
A^2 (f/f_yr)^-gamma yr^3 / (12 pi^2): the same S_red as :func:`eccpta.arrays.pta.powerlaw_psd`
(docs/equations.md §7). The timing model is hasasia's default design matrix (quadratic
spin-down, sky position, proper motion, parallax). From the per-pulsar ``Spectrum`` objects
we form the stochastic-background curve (``GWBSensitivityCurve``, Hellings-Downs) and the
deterministic-source curve (``DeterSensitivityCurve``); both give h_c = sqrt(f S_eff).
"""

from __future__ import annotations

import json
import time

import numpy as np

from ..constants import YR


def frequencies(pta, n_freq=400, f_min_factor=0.2, f_max=None):
    """Log-spaced frequency grid for a curve [Hz].

    Parameters
    ----------
    pta : PTA
    n_freq : int
        Number of frequencies (>= 2).
    f_min_factor : float
        f_min = f_min_factor / T (hasasia's default 1/(5T)).
    f_max : float, optional
        Default: the Nyquist frequency 1/(2 dt).

    Returns
    -------
    ndarray, shape (n_freq,)
    """
    n_freq = int(n_freq)
    if n_freq < 2:
        raise ValueError(f"n_freq must be >= 2, got {n_freq}")
    if not f_min_factor > 0:
        raise ValueError(f"f_min_factor must be > 0, got {f_min_factor!r}")
    f_lo = f_min_factor / pta.span
    f_hi = pta.f_nyquist if f_max is None else float(f_max)
    if not f_hi > f_lo:
        raise ValueError(f"f_max ({f_hi}) must exceed f_min ({f_lo})")
    return np.geomspace(f_lo, f_hi, n_freq)


def hasasia_pulsars(pta, freqs):
    """hasasia ``Pulsar`` objects for the pulsars of ``pta`` (see the module docstring)."""
    import hasasia.sensitivity as hsen

    n_toa = int(np.floor(pta.span / pta.cadence))
    toas = np.linspace(0.0, pta.span, n_toa)
    psrs = []
    for k in range(pta.n_psr):
        sigma = pta.sigma_w[k]
        cov = np.diag(np.full(n_toa, sigma**2))
        for a, g in ((pta.red_log10_A[k], pta.red_gamma[k]), (pta.dm_log10_A[k], pta.dm_gamma[k])):
            if np.isfinite(a):
                psd = hsen.red_noise_powerlaw(A=10.0**a, gamma=g, freqs=freqs)
                cov = cov + hsen.corr_from_psd(freqs=freqs, psd=psd, toas=toas)
        psrs.append(
            hsen.Pulsar(
                toas,
                np.full(n_toa, sigma),
                phi=float(pta.psr_ra[k]),
                theta=float(np.pi / 2 - pta.psr_dec[k]),
                N=cov,
            )
        )
    return psrs


def sensitivity_curves(pta, freqs):
    """Stochastic (HD) and deterministic hasasia sensitivity of ``pta``.

    Parameters
    ----------
    pta : PTA
    freqs : ndarray, shape (n_f,)
        [Hz].

    Returns
    -------
    dict
        ``freqs``; ``hc_gwb``, ``seff_gwb`` (GWBSensitivityCurve); ``hc_det``, ``seff_det``
        (DeterSensitivityCurve, pulsar term included); ``seconds`` (wall time).
    """
    import hasasia.sensitivity as hsen

    freqs = np.asarray(freqs, dtype=float)
    if freqs.ndim != 1 or np.any(~(freqs > 0)):
        raise ValueError("freqs must be a 1-d array of positive frequencies")
    t0 = time.perf_counter()
    spectra = [hsen.Spectrum(p, freqs=freqs) for p in hasasia_pulsars(pta, freqs)]
    gwb = hsen.GWBSensitivityCurve(spectra)
    det = hsen.DeterSensitivityCurve(spectra)
    return {
        "freqs": freqs,
        "hc_gwb": np.asarray(gwb.h_c, dtype=float),
        "seff_gwb": np.asarray(gwb.S_eff, dtype=float),
        "hc_det": np.asarray(det.h_c, dtype=float),
        "seff_det": np.asarray(det.S_eff, dtype=float),
        "seconds": time.perf_counter() - t0,
    }


def array_curves(pta, n_freq=400, f_min_factor=0.2):
    """Curves of ``pta`` with white noise only and with white + red (+ DM) noise.

    If ``pta`` has no red or DM noise, the white + red curves are the white ones (computed
    once) and ``red_noise_available`` is False.

    Returns
    -------
    dict
        ``freqs``, ``white`` and ``red`` (outputs of :func:`sensitivity_curves`), ``span_s``,
        ``n_psr``, ``red_noise_available``, ``n_red``.
    """
    freqs = frequencies(pta, n_freq, f_min_factor)
    white = sensitivity_curves(pta.white_only(), freqs)
    has_red = bool(np.any(np.isfinite(pta.red_log10_A)) or np.any(np.isfinite(pta.dm_log10_A)))
    red = sensitivity_curves(pta, freqs) if has_red else white
    return {
        "freqs": freqs,
        "white": white,
        "red": red,
        "span_s": pta.span,
        "n_psr": pta.n_psr,
        "red_noise_available": has_red,
        "n_red": int(np.sum(np.isfinite(pta.red_log10_A))),
    }


def write_curves(path, curves, provenance=None, **attrs):
    """Write :func:`array_curves` output to HDF5 (datasets freqs, {white,red}/{hc,seff}_{gwb,det})."""
    import h5py

    from ..checksums import create_dataset

    with h5py.File(path, "w", track_order=True) as f:
        create_dataset(f, "freqs", curves["freqs"])
        for kind in ("white", "red"):
            g = f.create_group(kind)
            for key in ("hc_gwb", "seff_gwb", "hc_det", "seff_det"):
                create_dataset(g, key, curves[kind][key])
        f.attrs["span_s"] = curves["span_s"]
        f.attrs["span_yr"] = curves["span_s"] / YR
        f.attrs["n_psr"] = curves["n_psr"]
        f.attrs["n_red"] = curves["n_red"]
        f.attrs["red_noise_available"] = curves["red_noise_available"]
        for k, v in attrs.items():
            f.attrs[k] = v
        if provenance is not None:
            f.attrs["provenance"] = json.dumps(provenance, sort_keys=True, default=str)


def read_curves(path):
    """Read a curve file written by :func:`write_curves` into nested dicts."""
    from ..checksums import open_hdf5, read_dataset

    with open_hdf5(path) as f:
        out = {"freqs": read_dataset(f, "freqs"), "attrs": {k: f.attrs[k] for k in f.attrs}}
        for kind in ("white", "red"):
            out[kind] = {k: read_dataset(f[kind], k) for k in f[kind]}
    return out
