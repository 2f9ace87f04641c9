"""Pulsar timing arrays: pulsar positions, time span, cadence and per-pulsar noise.

The noise model is docs/equations.md §7 (one-sided residual PSDs in s^2/Hz):
``S_p,k(f) = S_w,k + S_red,k(f) [+ S_DM,k(f)]`` with ``S_w = 2 dt sigma_w^2`` and
``S_red = A^2 / (12 pi^2) (f / f_yr)^-gamma yr^3``. The GW background S_h is not part of
the pulsar noise; it is added by :mod:`eccpta.signal.snr` from a :class:`eccpta.signal.background.Background`.
"""

from __future__ import annotations

import copy
import functools

import numpy as np

from ..constants import F_YR, YR
from ..schema import schema_defaults
from ..signal.geometry import unit_vector
from ..validation import require_finite, require_positive


def powerlaw_psd(f, log10_A, gamma):
    """Power-law residual PSD ``A^2/(12 pi^2) (f/f_yr)^-gamma yr^3`` [s^2/Hz].

    Parameters
    ----------
    f : array_like, shape (n_f,)
        Frequencies [Hz].
    log10_A, gamma : array_like, shape (n_psr,)
        Amplitude (at f = 1/yr, strain-like convention) and spectral index; NaN means
        "no such noise" and gives 0.

    Returns
    -------
    ndarray, shape (n_psr, n_f)
    """
    f = np.asarray(f, dtype=float)
    log10_A = np.atleast_1d(np.asarray(log10_A, dtype=float))
    gamma = np.atleast_1d(np.asarray(gamma, dtype=float))
    psd = np.zeros((log10_A.size, f.size))
    on = np.isfinite(log10_A) & np.isfinite(gamma)
    amp = 10.0 ** (2 * log10_A[on, None]) / (12 * np.pi**2) * YR**3
    psd[on] = amp * np.exp(-gamma[on, None] * np.log(f / F_YR)[None, :])
    return psd


class PTA:
    """A pulsar timing array with white, red and DM noise per pulsar.

    Parameters
    ----------
    psr_ra, psr_dec : array_like, shape (n_psr,)
        Right ascension and declination of each pulsar [rad].
    span : float
        Observing time span T [s].
    cadence : float
        Time between observations of one pulsar, Delta t_cad [s].
    sigma_w : float or array_like, shape (n_psr,)
        White-noise rms per TOA [s].
    red_log10_A, red_gamma : array_like, shape (n_psr,), optional
        Achromatic red-noise power law per pulsar (NaN: none). Default: none.
    dm_log10_A, dm_gamma : array_like, shape (n_psr,), optional
        DM-noise power law per pulsar, evaluated at the reference frequency 1400 MHz
        (chromatic factor 1, docs/equations.md §7). Default: none.
    names : sequence of str, optional
        Pulsar names (J-names), for tables and plots.
    toas : sequence of eccpta.arrays.toas.PulsarTOAs, optional
        Each pulsar's real TOAs, uncertainties and design matrix (:meth:`from_toas`,
        :func:`eccpta.arrays.from_pint`), used by ``timing_model="from_data"``; None: none.
    """

    def __init__(
        self,
        psr_ra,
        psr_dec,
        span,
        cadence,
        sigma_w,
        *,
        red_log10_A=None,
        red_gamma=None,
        dm_log10_A=None,
        dm_gamma=None,
        names=None,
        toas=None,
    ):
        self.psr_ra = np.atleast_1d(np.asarray(psr_ra, dtype=float))
        self.psr_dec = np.atleast_1d(np.asarray(psr_dec, dtype=float))
        n = self.psr_ra.size
        if self.psr_dec.shape != (n,):
            raise ValueError(f"psr_dec has shape {self.psr_dec.shape}, psr_ra has ({n},)")
        require_finite(psr_ra=self.psr_ra, psr_dec=self.psr_dec)
        if np.any(np.abs(self.psr_dec) > np.pi / 2):
            raise ValueError("psr_dec must lie in [-pi/2, pi/2] rad")
        self.span = float(span)
        self.cadence = float(cadence)
        require_positive(span=self.span, cadence=self.cadence)
        if self.cadence >= self.span:
            raise ValueError(f"cadence ({self.cadence} s) must be shorter than span ({self.span} s)")
        self.sigma_w = self._per_pulsar("sigma_w", sigma_w, n)
        require_positive(sigma_w=self.sigma_w)
        self.red_log10_A = self._per_pulsar("red_log10_A", red_log10_A, n)
        self.red_gamma = self._per_pulsar("red_gamma", red_gamma, n)
        self.dm_log10_A = self._per_pulsar("dm_log10_A", dm_log10_A, n)
        self.dm_gamma = self._per_pulsar("dm_gamma", dm_gamma, n)
        for key in ("red", "dm"):
            a, g = getattr(self, f"{key}_log10_A"), getattr(self, f"{key}_gamma")
            if np.any(np.isnan(a) != np.isnan(g)):
                raise ValueError(f"{key}_log10_A and {key}_gamma must be NaN for the same pulsars")
        self.names = list(names) if names is not None else [f"PSR{i:03d}" for i in range(n)]
        if len(self.names) != n:
            raise ValueError(f"names has {len(self.names)} entries for {n} pulsars")
        #: pulsar unit vectors p_k, shape (n_psr, 3)
        self.unit_vectors = unit_vector(self.psr_ra, self.psr_dec)
        self.toas = None if toas is None else tuple(toas)
        if self.toas is not None and len(self.toas) != n:
            raise ValueError(f"toas has {len(self.toas)} entries for {n} pulsars")

    @classmethod
    def from_toas(cls, psr_ra, psr_dec, toas, *, cadence, span=None, names=None, **noise):
        """An array of pulsars with real timing data.

        Parameters
        ----------
        psr_ra, psr_dec : array_like, shape (n_psr,)
            Pulsar positions [rad].
        toas : sequence of eccpta.arrays.toas.PulsarTOAs
            One per pulsar; times since the array's start [s].
        cadence : float
            Typical time between epochs [s]: it sets the background bins N = floor(T / (2 dt)) - 1.
        span : float, optional
            T [s]; default the last TOA of any pulsar.
        names : sequence of str, optional
            Default: the names of ``toas``.
        **noise
            ``red_log10_A``, ``red_gamma``, ``dm_log10_A``, ``dm_gamma`` as for :class:`PTA`.

        Returns
        -------
        PTA
            With ``sigma_w`` the per-epoch white noise of the data
            (:func:`eccpta.arrays.toas.epoch_white_noise`), for the harmonic-sum SNR.
        """
        from .toas import epoch_white_noise

        toas = tuple(toas)
        span = max(float(p.t.max()) for p in toas) if span is None else float(span)
        names = [p.name for p in toas] if names is None else names
        sigma_w = epoch_white_noise(toas, float(cadence))
        return cls(psr_ra, psr_dec, span, cadence, sigma_w, names=names, toas=toas, **noise)

    @classmethod
    def from_table(cls, path, *, span, cadence, timing_model="astrometric"):
        """The array of a CSV table, one row per pulsar (:func:`eccpta.arrays.table.read_array_table`,
        docs/arrays.md): every row is checked before any array is built; pulsars with their own
        ``span_yr`` / ``start_mjd`` get TOAs and a ``timing_model`` design matrix for ``timing_model="from_data"``."""
        from .table import read_array_table

        return read_array_table(path, span=span, cadence=cadence, timing_model=timing_model)

    @staticmethod
    def _per_pulsar(name, value, n):
        if value is None:
            return np.full(n, np.nan)
        arr = np.asarray(value, dtype=float)
        if arr.ndim == 0:
            return np.full(n, float(arr))
        if arr.shape != (n,):
            raise ValueError(f"{name} has shape {arr.shape}; expected a scalar or ({n},)")
        return arr.copy()

    @property
    def n_psr(self) -> int:
        """Number of pulsars."""
        return self.psr_ra.size

    @property
    def f_nyquist(self) -> float:
        """Nyquist frequency 1/(2 Delta t_cad) [Hz]."""
        return 0.5 / self.cadence

    @property
    def n_bins(self) -> int:
        """Number of background bins N = floor(T / (2 dt)) - 1 (docs/equations.md §5c)."""
        return int(np.floor(self.span / (2 * self.cadence))) - 1

    @property
    def white_psd(self):
        """White-noise PSD S_w = 2 dt sigma_w^2 per pulsar [s^2/Hz], shape (n_psr,)."""
        return 2 * self.cadence * self.sigma_w**2

    @property
    def has_red_noise(self):
        """Boolean mask of pulsars with achromatic red noise, shape (n_psr,)."""
        return np.isfinite(self.red_log10_A)

    def noise_psd(self, f):
        """Per-pulsar noise PSD (background excluded) [s^2/Hz].

        Parameters
        ----------
        f : array_like, shape (n_f,)
            Frequencies [Hz], > 0.

        Returns
        -------
        ndarray, shape (n_psr, n_f)
        """
        return self.white_psd[:, None] + self.red_psd(f)

    def red_psd(self, f):
        """Per-pulsar red plus DM noise PSD [s^2/Hz] at frequencies f > 0 [Hz], shape (n_psr, n_f)."""
        f = np.atleast_1d(np.asarray(f, dtype=float))
        if np.any(~(f > 0)):
            raise ValueError("noise PSDs need frequencies f > 0")
        psd = np.zeros((self.n_psr, f.size))
        if np.any(self.has_red_noise):
            psd += powerlaw_psd(f, self.red_log10_A, self.red_gamma)
        if np.any(np.isfinite(self.dm_log10_A)):
            psd += powerlaw_psd(f, self.dm_log10_A, self.dm_gamma)
        return psd

    def noise_groups(self):
        """Pulsars with identical noise: the index of one member of each group, shape (n_groups,),
        and the group of every pulsar, shape (n_psr,)."""
        key = np.stack([self.sigma_w, self.red_log10_A, self.red_gamma, self.dm_log10_A, self.dm_gamma], axis=1)
        _, first, inverse = np.unique(np.nan_to_num(key, nan=-1e300), axis=0, return_index=True, return_inverse=True)
        return first, inverse.reshape(-1)

    def subset(self, index):
        """A new PTA of the pulsars selected by ``index`` (mask or integer array)."""
        idx = np.arange(self.n_psr)[index]
        return PTA(
            self.psr_ra[idx],
            self.psr_dec[idx],
            self.span,
            self.cadence,
            self.sigma_w[idx],
            red_log10_A=self.red_log10_A[idx],
            red_gamma=self.red_gamma[idx],
            dm_log10_A=self.dm_log10_A[idx],
            dm_gamma=self.dm_gamma[idx],
            names=[self.names[i] for i in idx],
            toas=None if self.toas is None else [self.toas[i] for i in idx],
        )

    def white_only(self):
        """The same pulsars with red and DM noise removed."""
        return PTA(self.psr_ra, self.psr_dec, self.span, self.cadence, self.sigma_w, names=self.names, toas=self.toas)

    def red_noise_scaled(self, factor):
        """The same pulsars with every red-noise amplitude x ``factor`` (> 0; the red PSD x factor^2,
        spectral indices and DM noise unchanged)."""
        if not factor > 0:
            raise ValueError(f"factor must be > 0, got {factor!r}")
        return PTA(
            self.psr_ra,
            self.psr_dec,
            self.span,
            self.cadence,
            self.sigma_w,
            red_log10_A=self.red_log10_A + np.log10(factor),
            red_gamma=self.red_gamma,
            dm_log10_A=self.dm_log10_A,
            dm_gamma=self.dm_gamma,
            names=self.names,
            toas=self.toas,
        )

    def __repr__(self):
        return (
            f"PTA(n_psr={self.n_psr}, span={self.span / YR:.3g} yr, cadence={self.cadence / 86400:.3g} d, "
            f"red-noise pulsars={int(self.has_red_noise.sum())})"
        )


# ============================================================================ the two arrays
# MPTA (paper Sect. 4.2 i) and SKA (Sect. 4.2 ii). Choices and substitutes: docs/arrays.md.

#: Defaults of the two arrays and the SKA pool: those of the schema (eccpta/schemas/arrays.schema.yaml);
#: the pool's base seed is the config's top-level ``seed``.
MPTA_DEFAULTS = schema_defaults("arrays")["mpta"]
SKA_DEFAULTS = schema_defaults("arrays")["ska"]
SKA_POOL_DEFAULTS = {**schema_defaults("arrays")["ska_pool"], "base_seed": schema_defaults("config")["seed"]}
#: SeedSequence key of an SKA draw: SeedSequence([*seed, SKA_DRAW_SEED_KEY])
SKA_DRAW_SEED_KEY = 314_002
#: white-noise options of :func:`mpta`
MPTA_WHITE_NOISE = ("tres", "efac_equad", "efac_equad_ecorr")


def _data_path(name):
    from importlib import resources

    return resources.files("eccpta") / "data" / name


def read_mpta_table(path=None):
    """The MPTA DR1 pulsar table (shipped as ``eccpta/data/mpta_pulsars.csv`` with its provenance lines).

    Parameters
    ----------
    path : str or Path, optional
        Default: ``eccpta/data/mpta_pulsars.csv``.

    Returns
    -------
    pandas.DataFrame
        One row per pulsar (78); the provenance comment lines are skipped.
    """
    import pandas as pd

    if path is None:
        with _data_path("mpta_pulsars.csv").open() as fh:
            return pd.read_csv(fh, comment="#")
    return pd.read_csv(path, comment="#")


def toas_per_epoch(table, cadence_days=MPTA_DEFAULTS["cadence_days"]):
    """Number of TOAs per epoch of each MPTA pulsar: its TOA rate ``ntoa_par / span_yr`` times
    the cadence (median 13.3 for 14 d; range 4.6-40).

    The one pulsar whose par file gives no NTOA (J1658-5324) takes the median of the others.

    Returns
    -------
    ndarray, shape (n_psr,)
    """
    per_epoch = table["ntoa_par"].to_numpy(dtype=float) / (table["span_yr"].to_numpy(dtype=float) * 365.25)
    per_epoch = per_epoch * float(cadence_days)
    return np.where(np.isfinite(per_epoch), per_epoch, np.nanmedian(per_epoch))


def mpta_white_noise(table, white_noise="tres", *, epoch_average=True, cadence_days=MPTA_DEFAULTS["cadence_days"]):
    """Per-pulsar white-noise rms sigma_w [s] of one MPTA epoch (one residual per cadence).

    Parameters
    ----------
    table : pandas.DataFrame
        :func:`read_mpta_table`.
    white_noise : {"tres", "efac_equad", "efac_equad_ecorr"}
        The per-TOA rms sigma_TOA: ``tres`` (default) the tempo2 post-fit weighted rms
        ``tres_us_par`` of the DR1-era par files; ``efac_equad``: sigma_TOA^2 = (EFAC tres)^2 +
        EQUAD^2 with the unofficial MPTAGW white-noise values (enterprise convention; per-TOA
        uncertainties are not available, the rms stands in for the typical TOA error);
        ``efac_equad_ecorr``: as ``efac_equad`` plus the epoch-correlated ECORR^2 (where a value
        exists), which does not average down within an epoch. Pulsars without MPTAGW values keep
        sigma_TOA = ``tres_us_par``.
    epoch_average : bool
        Average the :func:`toas_per_epoch` N TOAs of an epoch (default): sigma_w^2 = sigma_TOA^2 / N
        (+ ECORR^2), i.e. the white PSD 2 dt sigma_TOA^2 / N of the full data set. False: one TOA
        per epoch, sigma_w = sigma_TOA (+ ECORR in quadrature), which discards most of the data.
    cadence_days : float
        Cadence of the simulated array [d] (sets N).

    Returns
    -------
    ndarray, shape (n_psr,)
    """
    if white_noise not in MPTA_WHITE_NOISE:
        raise ValueError(f"white_noise must be one of {MPTA_WHITE_NOISE}, got {white_noise!r}")
    tres = table["tres_us_par"].to_numpy(dtype=float) * 1e-6
    var = tres**2
    if white_noise != "tres":
        efac = table["wn_efac_mptagw"].to_numpy(dtype=float)
        equad = 10.0 ** table["wn_log10_tnequad_mptagw"].to_numpy(dtype=float)
        var = np.where(np.isfinite(efac) & np.isfinite(equad), (efac * tres) ** 2 + equad**2, var)
    if epoch_average:
        var = var / toas_per_epoch(table, cadence_days)
    if white_noise == "efac_equad_ecorr":
        ecorr = 10.0 ** table["wn_log10_ecorr_mptagw"].to_numpy(dtype=float)
        var = var + np.where(np.isfinite(ecorr), ecorr**2, 0.0)
    return np.sqrt(var)


def mpta(
    *,
    span_yr=MPTA_DEFAULTS["span_yr"],
    cadence_days=MPTA_DEFAULTS["cadence_days"],
    white_noise=MPTA_DEFAULTS["white_noise"],
    epoch_average=MPTA_DEFAULTS["epoch_average"],
):
    """The MeerKAT PTA: the 78 MPTA DR1 pulsars (Miles et al. 2023), 10 yr, 14-d cadence.

    Positions are the ICRS ``raj_deg``/``decj_deg`` of the shipped table. No red or DM noise:
    the Miles et al. (2023) Table A1 values were not found, so none is invented
    (docs/arrays.md; the paper finds the MPTA curves almost identical with and without it).

    Parameters
    ----------
    span_yr : float
        Time span [yr].
    cadence_days : float
        Cadence [d].
    white_noise : str
        See :func:`mpta_white_noise`.
    epoch_average : bool
        Average the TOAs of an epoch (default; :func:`mpta_white_noise`).

    Returns
    -------
    PTA
    """
    from ..constants import DAY

    table = read_mpta_table()
    return PTA(
        np.deg2rad(table["raj_deg"].to_numpy(dtype=float)),
        np.deg2rad(table["decj_deg"].to_numpy(dtype=float)),
        float(span_yr) * YR,
        float(cadence_days) * DAY,
        mpta_white_noise(table, white_noise, epoch_average=epoch_average, cadence_days=cadence_days),
        names=table["psr"].tolist(),
    )


def read_red_noise_table(path=None):
    """The shipped red-noise table (EPTA DR2 names, values NOT FOUND; PPTA DR3 substitute rows)."""
    import pandas as pd

    if path is None:
        with _data_path("red_noise_epta_names_ppta_dr3_values.csv").open() as fh:
            return pd.read_csv(fh, comment="#")
    return pd.read_csv(path, comment="#")


def red_noise_relation(gamma_min=SKA_DEFAULTS["red_fit_gamma_min"], table=None):
    """Least-squares line gamma = slope log10 A + intercept through pulsars with gamma > gamma_min.

    The paper fits EPTA DR2full red noise (Antoniadis et al. 2023, Table 4); those values were
    not found, so the fit uses the table's PPTA DR3 single-pulsar maximum-likelihood values
    (Reardon et al. 2023), flagged ``PPTA_DR3_substitute``. Rows without values are skipped.

    Parameters
    ----------
    gamma_min : float
        Only pulsars with red_gamma > gamma_min enter the fit.
    table : pandas.DataFrame, optional
        Default: :func:`read_red_noise_table`.

    Returns
    -------
    dict
        ``slope``, ``intercept``, ``n`` (pulsars fitted), ``rms`` (residual rms of gamma),
        ``pulsars`` (names), ``source`` (the pta label of the rows used).
    """
    if table is None:  # the shipped table's fit, computed once (every SKA draw uses it)
        return copy.deepcopy(_shipped_red_noise_relation(float(gamma_min)))
    return _fit_red_noise_relation(table, gamma_min)


@functools.lru_cache(maxsize=8)
def _shipped_red_noise_relation(gamma_min):
    return _fit_red_noise_relation(read_red_noise_table(), gamma_min)


def _fit_red_noise_relation(t, gamma_min):
    """:func:`red_noise_relation` of the table ``t``."""
    a = t["red_log10_A"].to_numpy(dtype=float)
    g = t["red_gamma"].to_numpy(dtype=float)
    sel = np.isfinite(a) & np.isfinite(g) & (g > gamma_min)
    if sel.sum() < 2:
        raise ValueError(f"fewer than 2 pulsars with red_gamma > {gamma_min} (gamma_min)")
    slope, intercept = np.polyfit(a[sel], g[sel], 1)
    resid = g[sel] - (slope * a[sel] + intercept)
    return {
        "slope": float(slope),
        "intercept": float(intercept),
        "n": int(sel.sum()),
        "rms": float(np.sqrt(np.mean(resid**2))),
        "pulsars": t["psr"][sel].tolist(),
        "source": sorted(set(t["pta"][sel])),
    }


def default_ska_pool():
    """The SKA pool of :data:`SKA_POOL_DEFAULTS`, built on first use and cached in memory.

    It is deterministic (seeded chunks, shipped DM table), so a library user needs no
    Snakemake run; the rule ``arrays_ska_pool`` writes the same pool for the configured
    settings to ``results/arrays/ska_pool.h5``.
    """
    from .msp_population import _cached_default_pool

    d = SKA_POOL_DEFAULTS
    return _cached_default_pool(d["size"], d["base_seed"], d["chunk"])


def _seed_entropy(seed, name="seed"):
    vals = np.atleast_1d(np.asarray(seed))
    if vals.ndim != 1 or vals.size == 0 or not np.issubdtype(vals.dtype, np.integer) or np.any(vals < 0):
        raise ValueError(f"{name} must be a non-negative int or a non-empty sequence of them, got {seed!r}")
    return [int(v) for v in vals]


def ska(
    seed,
    *,
    red_noise=True,
    pool=None,
    n_psr=SKA_DEFAULTS["n_psr"],
    span_yr=SKA_DEFAULTS["span_yr"],
    cadence_days=SKA_DEFAULTS["cadence_days"],
    sigma_w_ns=SKA_DEFAULTS["sigma_w_ns"],
    red_fraction=SKA_DEFAULTS["red_fraction"],
    red_log10_A_range=(SKA_DEFAULTS["red_log10_A_min"], SKA_DEFAULTS["red_log10_A_max"]),
    relation=None,
):
    """One 30-yr SKA PTA: ``n_psr`` pulsars drawn from the pool of SKA-detectable MSPs.

    The draw uses ``default_rng(SeedSequence([*seed, SKA_DRAW_SEED_KEY]))``: first the pulsars
    (without replacement), then the red-noise pulsars (``round(red_fraction n_psr)`` of them),
    then their log10 A ~ U(red_log10_A_range); gamma = slope log10 A + intercept
    (:func:`red_noise_relation`). ``red_noise=False`` gives the same pulsars with white noise
    only (the paper's "SKA white only").

    Parameters
    ----------
    seed : int or sequence of int
        E.g. ``[config seed, population id]``.
    red_noise : bool
    pool : MSPPool or str or Path, optional
        The pool (or an HDF5 file written by the pool rule); default: :func:`default_ska_pool`.
    n_psr : int
    span_yr, cadence_days : float
        [yr], [d].
    sigma_w_ns : float
        White-noise rms [ns].
    red_fraction : float
        Fraction of pulsars with red noise, in [0, 1].
    red_log10_A_range : (float, float)
        Uniform range of log10 A_red.
    relation : dict, optional
        ``{"slope", "intercept"}``; default: :func:`red_noise_relation`.

    Returns
    -------
    PTA
    """
    from ..constants import DAY
    from .msp_population import MSPPool

    entropy = _seed_entropy(seed)
    if pool is None:
        pool = default_ska_pool()
    elif not isinstance(pool, MSPPool):
        pool = MSPPool.from_hdf5(pool)
    n_psr = int(n_psr)
    if not 0 < n_psr <= len(pool):
        raise ValueError(f"n_psr must be in [1, pool size {len(pool)}], got {n_psr}")
    if not 0.0 <= red_fraction <= 1.0:
        raise ValueError(f"red_fraction must lie in [0, 1], got {red_fraction!r}")
    lo, hi = (float(v) for v in red_log10_A_range)
    if not (np.isfinite(lo) and np.isfinite(hi) and lo <= hi):
        raise ValueError(f"red_log10_A_range must be finite with min <= max, got {red_log10_A_range!r}")
    rel = red_noise_relation() if relation is None else relation
    rng = np.random.default_rng(np.random.SeedSequence([*entropy, SKA_DRAW_SEED_KEY]))
    idx = rng.choice(len(pool), size=n_psr, replace=False)
    n_red = int(round(red_fraction * n_psr))
    red_idx = rng.choice(n_psr, size=n_red, replace=False)
    log10_a = rng.uniform(lo, hi, size=n_red)
    red_a = np.full(n_psr, np.nan)
    red_g = np.full(n_psr, np.nan)
    red_a[red_idx] = log10_a
    red_g[red_idx] = rel["slope"] * log10_a + rel["intercept"]
    pta = PTA(
        np.deg2rad(pool["ra_deg"][idx]),
        np.deg2rad(pool["dec_deg"][idx]),
        float(span_yr) * YR,
        float(cadence_days) * DAY,
        float(sigma_w_ns) * 1e-9,
        red_log10_A=red_a if red_noise else None,
        red_gamma=red_g if red_noise else None,
        names=[f"SKA{int(i):06d}" for i in idx],
    )
    pta.pool_index = idx
    return pta


#: the built-in arrays of the study: the MPTA, one SKA draw, and the same SKA draw with white noise
#: only (a config's own arrays, ``arrays.custom``, follow them: ``eccpta.settings.StudySettings.array_names``)
ARRAY_NAMES = ("mpta", "ska", "ska_white")
