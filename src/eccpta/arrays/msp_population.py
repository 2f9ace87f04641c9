"""Galactic millisecond-pulsar (MSP) population synthesis and an SKA pulsar survey.

A Python re-implementation in the spirit of PsrPopPy (Bates et al. 2014, MNRAS 439, 2893),
used to build the pool of SKA-detectable MSPs from which each SKA PTA draws its 200 pulsars
(paper Sect. 4.2). The paper states only the survey (SKA, gain 140 K/Jy, 35 min, S/N > 9),
not the population model, so every population choice below is explicit and cited
(docs/arrays.md, "SKA pulsar pool"):

=================  ===========================================================================
radial density     PsrPopPy ``lfl06``: rho(R) ~ (R/R0)^a exp(-b (R - R0)/R0), a = 3.51,
                   b = 7.89, R0 = R_sun = 8.5 kpc; azimuth uniform (no spiral arms)
height z           two-sided exponential, scale height 0.5 kpc (Cordes & Chernoff 1997,
                   ApJ 482, 971: 0.50 kpc; Levin et al. 2013, MNRAS 434, 1387: 500 pc)
spin period        PsrPopPy ``lorimer12`` MSP histogram (Lorimer 2013, IAU Symp. 291, 237):
                   log10(P/ms) in [0, 1.5], 9 equal bins, weights 1,3,5,16,9,5,5,3,2
luminosity L1400   log-normal, log10(L/mJy kpc^2) ~ N(-1.1, 0.9) (Faucher-Giguere & Kaspi 2006,
                   ApJ 643, 332; PsrPopPy's default)
spectral index     N(-1.4, 1.0) (Bates et al. 2014, fitted with PsrPopPy)
pulse width        PsrPopPy default: w = 0.06 P^0.9 (ms) with 0.3 dex log-normal scatter
DM                 NE2001p (mwprop) via the shipped lookup table, :mod:`eccpta.arrays.dm_grid`
scattering         Bhat et al. 2004 (ApJ 605, 759), log10 tau(ms) = -6.46 + 0.154 x
                   + 1.07 x^2 - 3.86 log10(nu/GHz), x = log10 DM, with 0.8 dex scatter
sky temperature    FALLBACK: the CMB only (2.7255 K): the Haslam 408-MHz map that PsrPopPy
                   scales by (nu/408 MHz)^-2.6 is not available here (docs/arrays.md)
=================  ===========================================================================

The survey S/N is PsrPopPy's radiometer equation (``survey.SNRcalc``) with a Gaussian beam and
the effective width W_eff^2 = w^2 + t_samp^2 + t_DM^2 + tau^2 (psrpoppy.md Sect. 3).
Coordinates follow PsrPopPy/NE2001: Galactocentric x towards l = 90 deg, y towards l = 180 deg,
the Sun at (0, 8.5, 0) kpc.
"""

from __future__ import annotations

import dataclasses
import json
import time
from functools import lru_cache
from importlib import resources

import numpy as np

#: Sun's Galactocentric radius used by PsrPopPy and NE2001 [kpc]
R_SUN_KPC = 8.5
#: CMB temperature [K] (Fixsen 2009; astropy's Planck18 Tcmb0)
T_CMB_K = 2.7255
#: SeedSequence key of the pool: SeedSequence([base_seed, POOL_SEED_KEY, chunk])
POOL_SEED_KEY = 314_001


@dataclasses.dataclass(frozen=True)
class Survey:
    """Radio pulsar-search survey (PsrPopPy survey file, psrpoppy.md Sect. 2).

    Attributes
    ----------
    beta : float
        Degradation factor.
    gain : float
        Antenna gain G [K/Jy].
    t_int : float
        Integration time per pointing [s].
    t_samp : float
        Sampling time [ms].
    t_sys : float
        System temperature [K].
    freq : float
        Centre frequency [MHz].
    bandwidth : float
        Bandwidth [MHz].
    chan_bw : float
        Channel bandwidth [MHz].
    n_pol : int
        Number of summed polarisations.
    fwhm : float
        Beam full width at half maximum [arcmin].
    snr_min : float
        Detection threshold: detected if S/N > snr_min.
    fft_efficiency : bool
        Multiply S/N by 1/(1 + 0.0473 delta^-0.627) (PsrPopPy3 only; off in PsrPopPy).
    """

    beta: float = 1.0
    gain: float = 140.0
    t_int: float = 2100.0
    t_samp: float = 0.05
    t_sys: float = 25.0
    freq: float = 1374.0
    bandwidth: float = 512.0
    chan_bw: float = 0.5
    n_pol: int = 2
    fwhm: float = 12.0
    snr_min: float = 9.0
    fft_efficiency: bool = False

    def __post_init__(self):
        for name in ("beta", "gain", "t_int", "t_samp", "t_sys", "freq", "bandwidth", "chan_bw", "fwhm"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0):
                raise ValueError(f"survey {name} must be finite and > 0, got {value!r}")
        if int(self.n_pol) not in (1, 2):
            raise ValueError(f"survey n_pol must be 1 or 2, got {self.n_pol!r}")
        if not (np.isfinite(self.snr_min) and self.snr_min >= 0):
            raise ValueError(f"survey snr_min must be >= 0, got {self.snr_min!r}")


#: PsrPopPy's ``surveys/SKA`` file (identical in PsrPopPy, PsrPopPy2 and PsrPopPy3); the sky
#: region is the whole sky with coverage 1, so no region cut is applied.
SKA_SURVEY = Survey()


@dataclasses.dataclass(frozen=True)
class MSPModel:
    """Galactic MSP population model (see the module docstring for the sources).

    Attributes
    ----------
    radial_a, radial_b : float
        Exponents of the radial density (R/R0)^a exp(-b (R-R0)/R0).
    r_max : float
        Largest Galactocentric radius drawn [kpc].
    z_scale : float
        Exponential scale height [kpc].
    period_bin_weights : tuple of float
        Weights of the equal-width bins in log10(P/ms) over [log10_p_min, log10_p_max].
    log10_p_min, log10_p_max : float
        Range of log10(P/ms).
    log10_l_mean, log10_l_sigma : float
        Log-normal luminosity at 1400 MHz, log10(L / mJy kpc^2).
    alpha_mean, alpha_sigma : float
        Gaussian spectral index (S ~ nu^alpha).
    duty_percent : float
        Width law w = (duty_percent/100) P^0.9 [ms, P in ms].
    width_scatter_dex : float
        Log-normal scatter of the width [dex].
    scatter_tau_dex : float
        Scatter of the Bhat et al. scattering time [dex].
    """

    radial_a: float = 3.51
    radial_b: float = 7.89
    r_max: float = 30.0
    z_scale: float = 0.5
    period_bin_weights: tuple = (1, 3, 5, 16, 9, 5, 5, 3, 2)
    log10_p_min: float = 0.0
    log10_p_max: float = 1.5
    log10_l_mean: float = -1.1
    log10_l_sigma: float = 0.9
    alpha_mean: float = -1.4
    alpha_sigma: float = 1.0
    duty_percent: float = 6.0
    width_scatter_dex: float = 0.3
    scatter_tau_dex: float = 0.8

    def __post_init__(self):
        for name in ("r_max", "z_scale", "log10_l_sigma", "alpha_sigma", "duty_percent"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0):
                raise ValueError(f"model {name} must be finite and > 0, got {value!r}")
        for name in ("width_scatter_dex", "scatter_tau_dex"):
            if not getattr(self, name) >= 0:
                raise ValueError(f"model {name} must be >= 0")
        w = np.asarray(self.period_bin_weights, dtype=float)
        if w.ndim != 1 or w.size == 0 or np.any(w < 0) or not w.sum() > 0:
            raise ValueError("model period_bin_weights must be non-negative with a positive sum")
        if not self.log10_p_max > self.log10_p_min:
            raise ValueError("model log10_p_max must exceed log10_p_min")


# ----------------------------------------------------------------------------- sampling


def sample_radius(rng, n, model=MSPModel()):
    """Galactocentric radii from the surface density R rho(R) (inverse CDF on a fine grid) [kpc].

    Parameters
    ----------
    rng : numpy.random.Generator
    n : int
    model : MSPModel

    Returns
    -------
    ndarray, shape (n,)
    """
    r = np.linspace(0.0, model.r_max, 30001)
    pdf = r * (r / R_SUN_KPC) ** model.radial_a * np.exp(-model.radial_b * (r - R_SUN_KPC) / R_SUN_KPC)
    cdf = np.concatenate([[0.0], np.cumsum(0.5 * (pdf[1:] + pdf[:-1]) * np.diff(r))])
    cdf /= cdf[-1]
    return np.interp(rng.random(n), cdf, r)


def sample_period_ms(rng, n, model=MSPModel()):
    """Spin periods from the binned log10(P/ms) distribution (uniform within each bin) [ms]."""
    w = np.asarray(model.period_bin_weights, dtype=float)
    edges = np.linspace(model.log10_p_min, model.log10_p_max, w.size + 1)
    k = rng.choice(w.size, size=n, p=w / w.sum())
    return 10.0 ** (edges[k] + rng.random(n) * (edges[k + 1] - edges[k]))


def galactocentric_to_sky(x, y, z):
    """Heliocentric Galactic (l, b, d) of Galactocentric positions (x, y, z) [kpc].

    Returns
    -------
    l_deg : ndarray
        In [0, 360).
    b_deg : ndarray
    d_kpc : ndarray
    """
    dx, dy = np.asarray(x, dtype=float), np.asarray(y, dtype=float) - R_SUN_KPC
    z = np.asarray(z, dtype=float)
    d_plane = np.hypot(dx, dy)
    l_deg = np.mod(np.degrees(np.arctan2(dx, -dy)), 360.0)
    b_deg = np.degrees(np.arctan2(z, d_plane))
    return l_deg, b_deg, np.hypot(d_plane, z)


def galactic_to_icrs(l_deg, b_deg):
    """ICRS (RA, Dec) [deg] of Galactic (l, b) [deg] (astropy)."""
    from astropy import units as u
    from astropy.coordinates import SkyCoord

    c = SkyCoord(l=np.asarray(l_deg) * u.deg, b=np.asarray(b_deg) * u.deg, frame="galactic").icrs
    return c.ra.deg, c.dec.deg


def simulate_msps(rng, n, model=MSPModel()):
    """Draw ``n`` Galactic MSPs (intrinsic properties and positions).

    Parameters
    ----------
    rng : numpy.random.Generator
    n : int
        Number of pulsars (>= 0).
    model : MSPModel

    Returns
    -------
    dict of ndarray, each shape (n,)
        ``x, y, z`` [kpc], ``l_deg, b_deg, d_kpc``, ``period_ms``, ``lum_mjy_kpc2`` (1400 MHz),
        ``s1400_mjy``, ``spindex``, ``width_ms`` (intrinsic).
    """
    n = int(n)
    if n < 0:
        raise ValueError(f"n must be >= 0, got {n}")
    r = sample_radius(rng, n, model)
    phi = rng.uniform(0.0, 2 * np.pi, n)
    z = model.z_scale * rng.exponential(1.0, n) * rng.choice([-1.0, 1.0], n)
    x, y = r * np.sin(phi), r * np.cos(phi)
    l_deg, b_deg, d_kpc = galactocentric_to_sky(x, y, z)
    period = sample_period_ms(rng, n, model)
    lum = 10.0 ** rng.normal(model.log10_l_mean, model.log10_l_sigma, n)
    spindex = rng.normal(model.alpha_mean, model.alpha_sigma, n)
    width = model.duty_percent / 100.0 * period**0.9 * 10.0 ** rng.normal(0.0, model.width_scatter_dex, n)
    return {
        "x": x,
        "y": y,
        "z": z,
        "l_deg": l_deg,
        "b_deg": b_deg,
        "d_kpc": d_kpc,
        "period_ms": period,
        "lum_mjy_kpc2": lum,
        "s1400_mjy": lum / d_kpc**2,
        "spindex": spindex,
        "width_ms": width,
    }


# ----------------------------------------------------------------------------- survey


def scattering_time_ms(dm, freq_mhz, scatter=None):
    """Bhat et al. (2004) pulse-broadening time [ms].

    Parameters
    ----------
    dm : array_like
        Dispersion measure [pc cm^-3], > 0.
    freq_mhz : float
        Observing frequency [MHz].
    scatter : array_like, optional
        Gaussian offsets of log10 tau [dex], same shape as ``dm``.
    """
    x = np.log10(np.maximum(np.asarray(dm, dtype=float), 1e-3))
    log_tau = -6.46 + 0.154 * x + 1.07 * x**2 - 3.86 * np.log10(freq_mhz / 1000.0)
    if scatter is not None:
        log_tau = log_tau + scatter
    return 10.0**log_tau


def sky_temperature_cmb(l_deg, b_deg, freq_mhz):
    """Sky temperature FALLBACK: the CMB only, T_CMB = 2.7255 K in every direction [K].

    The Galactic synchrotron part (PsrPopPy: Haslam 408-MHz map scaled by (nu/408)^-2.6) is
    omitted because no copy of the map is available (docs/arrays.md).
    """
    return np.full(np.broadcast(np.asarray(l_deg), np.asarray(b_deg)).shape, T_CMB_K)


def survey_snr(pop, dm, survey=SKA_SURVEY, *, rng, tsky=sky_temperature_cmb, model=MSPModel()):
    """Survey S/N of each pulsar (PsrPopPy ``SNRcalc``), -1 where the pulse is smeared out.

    Parameters
    ----------
    pop : dict
        Output of :func:`simulate_msps`.
    dm : ndarray, shape (n,)
        Dispersion measures [pc cm^-3].
    survey : Survey
    rng : numpy.random.Generator
        For the beam offsets and the scattering scatter.
    tsky : callable
        ``tsky(l_deg, b_deg, freq_mhz)`` -> sky temperature [K].
    model : MSPModel
        For the scattering scatter.

    Returns
    -------
    snr : ndarray, shape (n,)
    w_eff_ms : ndarray, shape (n,)
        Effective pulse width [ms].
    """
    n = pop["period_ms"].size
    offset = 0.5 * survey.fwhm * np.sqrt(rng.random(n))  # arcmin
    beam = np.exp(-2.7726 * offset**2 / survey.fwhm**2)
    tau = scattering_time_ms(dm, survey.freq, rng.normal(0.0, model.scatter_tau_dex, n))
    t_dm = 8.3e6 * dm * survey.chan_bw / survey.freq**3
    w_eff = np.sqrt(pop["width_ms"] ** 2 + survey.t_samp**2 + t_dm**2 + tau**2)
    delta = w_eff / pop["period_ms"]
    s_nu = pop["s1400_mjy"] * (survey.freq / 1400.0) ** pop["spindex"]
    t_tot = survey.t_sys + tsky(pop["l_deg"], pop["b_deg"], survey.freq)
    ok = delta < 1.0
    dd = np.where(ok, delta, 0.5)
    snr = (
        s_nu
        * survey.gain
        * np.sqrt(survey.n_pol * survey.t_int * survey.bandwidth)
        / (survey.beta * t_tot * np.sqrt(dd / (1.0 - dd)))
        * beam
    )
    if survey.fft_efficiency:
        snr = snr / (1.0 + 0.0473 * dd**-0.627)
    return np.where(ok, snr, -1.0), w_eff


# ----------------------------------------------------------------------------- pool


POOL_COLUMNS = (
    "ra_deg",
    "dec_deg",
    "l_deg",
    "b_deg",
    "d_kpc",
    "dm",
    "period_ms",
    "s1400_mjy",
    "spindex",
    "w_eff_ms",
    "snr",
)


class MSPPool:
    """A pool of survey-detected simulated MSPs.

    Parameters
    ----------
    columns : dict of ndarray
        Arrays of equal length for every name in :data:`POOL_COLUMNS`.
    meta : dict
        Build settings and statistics (JSON-serialisable).
    """

    def __init__(self, columns, meta):
        missing = [c for c in POOL_COLUMNS if c not in columns]
        if missing:
            raise ValueError(f"pool columns missing: {missing}")
        self.columns = {c: np.asarray(columns[c], dtype=float) for c in POOL_COLUMNS}
        sizes = {v.size for v in self.columns.values()}
        if len(sizes) != 1:
            raise ValueError("pool columns must all have the same length")
        self.meta = dict(meta)

    def __len__(self):
        return self.columns["ra_deg"].size

    def __getitem__(self, name):
        return self.columns[name]

    def to_hdf5(self, path, provenance=None):
        """Write the pool (one dataset per column; meta and provenance as JSON attributes)."""
        import h5py

        from ..checksums import create_dataset

        with h5py.File(path, "w", track_order=True) as f:
            for c in POOL_COLUMNS:
                create_dataset(f, c, self.columns[c])
            f.attrs["meta"] = json.dumps(self.meta, sort_keys=True)
            if provenance is not None:
                f.attrs["provenance"] = json.dumps(provenance, sort_keys=True, default=str)

    @classmethod
    def from_hdf5(cls, path):
        """Read a pool written by :meth:`to_hdf5`."""
        from ..checksums import open_hdf5, read_dataset

        with open_hdf5(path) as f:
            cols = {c: read_dataset(f, c) for c in POOL_COLUMNS}
            meta = json.loads(f.attrs["meta"])
        return cls(cols, meta)


def build_pool(
    size,
    base_seed,
    *,
    chunk=200_000,
    model=MSPModel(),
    survey=SKA_SURVEY,
    dm_model=None,
    tsky=sky_temperature_cmb,
    max_chunks=1000,
):
    """Simulate MSPs in seeded chunks until ``size`` of them are detected by ``survey``.

    Chunk k uses ``default_rng(SeedSequence([base_seed, POOL_SEED_KEY, k]))``; the detected
    pulsars of the chunks are concatenated in order and cut at ``size``. The result depends
    only on (size, base_seed, chunk, model, survey, dm_model, tsky).

    Parameters
    ----------
    size : int
        Number of detected pulsars in the pool (> 0).
    base_seed : int
        The run's base seed (config ``seed``).
    chunk : int
        Pulsars simulated per chunk.
    model : MSPModel
    survey : Survey
    dm_model : callable, optional
        ``dm_model(l_deg, b_deg, d_kpc)`` -> DM; default: :class:`eccpta.arrays.dm_grid.DMGrid`.
    tsky : callable
        Sky temperature ``tsky(l_deg, b_deg, freq_mhz)`` [K].
    max_chunks : int
        Give up (ValueError) after this many chunks.

    Returns
    -------
    MSPPool
    """
    size, chunk = int(size), int(chunk)
    if size <= 0:
        raise ValueError(f"size must be > 0, got {size}")
    if chunk <= 0:
        raise ValueError(f"chunk must be > 0, got {chunk}")
    if dm_model is None:
        from .dm_grid import DMGrid

        dm_model = DMGrid()
    t0 = time.perf_counter()
    parts, n_sim, n_det, n_smeared, k = [], 0, 0, 0, 0
    while n_det < size:
        if k >= max_chunks:
            raise ValueError(f"only {n_det} of {size} pulsars detected after {k} chunks; raise max_chunks")
        rng = np.random.default_rng(np.random.SeedSequence([int(base_seed), POOL_SEED_KEY, k]))
        pop = simulate_msps(rng, chunk, model)
        dm = dm_model(pop["l_deg"], pop["b_deg"], pop["d_kpc"])
        snr, w_eff = survey_snr(pop, dm, survey, rng=rng, tsky=tsky, model=model)
        det = snr > survey.snr_min
        n_sim += chunk
        n_smeared += int(np.sum(snr < 0))
        n_det += int(det.sum())
        part = {c: pop[c][det] for c in ("l_deg", "b_deg", "d_kpc", "period_ms", "s1400_mjy", "spindex")}
        part.update(dm=dm[det], w_eff_ms=w_eff[det], snr=snr[det])
        parts.append(part)
        k += 1
    cols = {c: np.concatenate([p[c] for p in parts])[:size] for c in parts[0]}
    cols["ra_deg"], cols["dec_deg"] = galactic_to_icrs(cols["l_deg"], cols["b_deg"])
    meta = {
        "size": size,
        "base_seed": int(base_seed),
        "chunk": chunk,
        "n_chunks": k,
        "n_simulated": n_sim,
        "n_detected_in_chunks": n_det,
        "n_smeared_in_chunks": n_smeared,
        "detected_fraction": n_det / n_sim,
        "model": dataclasses.asdict(model),
        "survey": dataclasses.asdict(survey),
        "dm_model": getattr(dm_model, "model", repr(dm_model)),
        "tsky": getattr(tsky, "__name__", repr(tsky)),
        "build_seconds": time.perf_counter() - t0,
    }
    return MSPPool(cols, meta)


# ----------------------------------------------------------------------------- catalogue


def read_galmsps(path=None):
    """PsrPopPy's list of known Galactic MSPs (``models/galmsps.txt``), shipped in eccpta/data.

    Parameters
    ----------
    path : str or Path, optional
        Default: the shipped copy.

    Returns
    -------
    dict of ndarray
        ``name`` (str), ``period_ms``, ``dm``, ``l_deg``, ``b_deg``, ``year``, ``survey`` (str).
    """
    if path is None:
        with resources.as_file(resources.files("eccpta") / "data" / "psrpoppy_galmsps.txt") as p:
            lines = p.read_text().splitlines()
    else:
        from pathlib import Path

        lines = Path(path).read_text().splitlines()
    rows = [ln.split() for ln in lines if ln.strip() and not ln.lstrip().startswith("#")]
    if any(len(r) != 9 for r in rows):
        raise ValueError("galmsps file: every row must have 9 columns")
    return {
        "name": np.array([r[0] for r in rows]),
        "period_ms": np.array([float(r[1]) for r in rows]),
        "dm": np.array([float(r[2]) for r in rows]),
        "l_deg": np.array([float(r[3]) for r in rows]),
        "b_deg": np.array([float(r[4]) for r in rows]),
        "year": np.array([int(r[7]) for r in rows]),
        "survey": np.array([r[8] for r in rows]),
    }


def ks_distance(a, b):
    """Two-sample Kolmogorov-Smirnov distance sup |F_a - F_b| (and scipy's p-value)."""
    from scipy.stats import ks_2samp

    res = ks_2samp(np.asarray(a, dtype=float), np.asarray(b, dtype=float))
    return float(res.statistic), float(res.pvalue)


def compare_with_catalogue(pool_b_deg, pool_dm, catalogue=None):
    """KS distances between the simulated pool and the known-MSP catalogue.

    Compares |b| and log10 DM (the quantities the issue names).

    Parameters
    ----------
    pool_b_deg, pool_dm : array_like, shape (n,)
    catalogue : dict, optional
        Output of :func:`read_galmsps` (default: the shipped catalogue).

    Returns
    -------
    dict
        ``abs_b`` and ``log10_dm``: {"ks": D, "p": p}; and the medians of both samples.
    """
    cat = read_galmsps() if catalogue is None else catalogue
    out = {}
    for key, sim, obs in (
        ("abs_b", np.abs(pool_b_deg), np.abs(cat["b_deg"])),
        ("log10_dm", np.log10(pool_dm), np.log10(cat["dm"])),
    ):
        d, p = ks_distance(sim, obs)
        out[key] = {"ks": d, "p": p, "median_pool": float(np.median(sim)), "median_catalogue": float(np.median(obs))}
    out["n_pool"] = int(np.size(pool_b_deg))
    out["n_catalogue"] = int(cat["dm"].size)
    return out


@lru_cache(maxsize=4)
def _cached_default_pool(size, base_seed, chunk):
    return build_pool(size, base_seed, chunk=chunk)


#: SeedSequence key of the catalogue-comparison population: [base_seed, COMPARISON_SEED_KEY]
COMPARISON_SEED_KEY = 314_003


def catalogue_like_survey(
    base_seed,
    n_sim,
    gains,
    *,
    model=MSPModel(),
    survey=SKA_SURVEY,
    dm_model=None,
    tsky=sky_temperature_cmb,
    catalogue=None,
):
    """Fit the effective depth of a survey whose detections resemble the known-MSP catalogue.

    The catalogue (PsrPopPy's ``galmsps.txt``) collects MSPs found by many shallower surveys,
    so the SKA pool (gain 140 K/Jy) is expected to reach much deeper into the Galactic plane.
    To test the population model itself, the same simulated population is observed with the
    SKA survey settings but an effective gain G; since S/N is proportional to G, a pulsar is
    detected at G if S/N(G = 1) G > snr_min. G is chosen on a grid to minimise the KS distance
    of |b| to the catalogue; the log10 DM distribution is then an independent check.

    Parameters
    ----------
    base_seed : int
    n_sim : int
        Simulated MSPs, drawn with ``SeedSequence([base_seed, COMPARISON_SEED_KEY])``.
    gains : array_like, shape (n_gain,)
        Effective gains tried [K/Jy].
    model, survey, dm_model, tsky
        As in :func:`build_pool`.
    catalogue : dict, optional
        :func:`read_galmsps` output.

    Returns
    -------
    dict
        ``gains``, ``ks_abs_b`` and ``ks_log10_dm`` per gain, ``n_detected`` per gain,
        ``best_gain``, ``best`` (:func:`compare_with_catalogue` at the best gain), and the
        detected ``b_deg``/``dm`` arrays at the best gain.
    """
    gains = np.asarray(gains, dtype=float)
    if gains.ndim != 1 or gains.size == 0 or np.any(~(gains > 0)):
        raise ValueError("gains must be a non-empty 1-d array of positive values")
    if dm_model is None:
        from .dm_grid import DMGrid

        dm_model = DMGrid()
    cat = read_galmsps() if catalogue is None else catalogue
    rng = np.random.default_rng(np.random.SeedSequence([int(base_seed), COMPARISON_SEED_KEY]))
    pop = simulate_msps(rng, int(n_sim), model)
    dm = dm_model(pop["l_deg"], pop["b_deg"], pop["d_kpc"])
    snr1, _ = survey_snr(pop, dm, dataclasses.replace(survey, gain=1.0), rng=rng, tsky=tsky, model=model)
    ks_b, ks_dm, n_det = [], [], []
    for g in gains:
        det = snr1 * g > survey.snr_min
        n_det.append(int(det.sum()))
        if det.sum() < 2:
            ks_b.append(np.nan)
            ks_dm.append(np.nan)
            continue
        c = compare_with_catalogue(pop["b_deg"][det], dm[det], cat)
        ks_b.append(c["abs_b"]["ks"])
        ks_dm.append(c["log10_dm"]["ks"])
    ks_b = np.asarray(ks_b)
    if np.all(np.isnan(ks_b)):
        raise ValueError("no gain in gains detects at least 2 pulsars; raise the gains or n_sim")
    k = int(np.nanargmin(ks_b))
    det = snr1 * gains[k] > survey.snr_min
    return {
        "gains": gains,
        "ks_abs_b": ks_b,
        "ks_log10_dm": np.asarray(ks_dm),
        "n_detected": np.asarray(n_det),
        "best_gain": float(gains[k]),
        "best": compare_with_catalogue(pop["b_deg"][det], dm[det], cat),
        "b_deg": pop["b_deg"][det],
        "dm": dm[det],
        "n_sim": int(n_sim),
    }
