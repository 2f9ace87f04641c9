"""Galaxy ingredients of the MBHB merger-rate models (paper Sect. 4.1).

* Galaxy stellar mass functions (GSMFs) ``phi(M*, z)`` = dn/dlog10 M* [Mpc^-3 dex^-1], each with a
  best-fit, an upper and a lower variant, split into early- and late-type galaxies.
* Differential pair fractions ``F(z, M*, q*) = -f0 (1+z)^gamma / (q* ln q_min)`` (paper footnote to
  eq. Galaxy_and_MBH_Merger_ratio), so that the integral over q* in [q_min, 1] is f0 (1+z)^gamma.
* Galaxy merger timescales ``tau(z, M*, q*)`` [Gyr].
* Bulge fractions ``M_bulge = f_b M*`` (early type: f_b = 1 above 1e11 Msun, 0.5 below; late type:
  f_b uniform in [0.1, 0.3]).

Every number comes from ``eccpta/data/population_literature.yaml`` (a copy of the team's literature
table with a status flag per value).  The paper names five GSMFs, four pair fractions and two
timescales; where the table marks a source ``not_found`` the flagged substitute named in its
``eccpta_model_choices`` block is used, and each object carries the list of substitutes it relies on
(``.substitutes``) so that every model can record them.

Upper / lower GSMF variants
---------------------------
For each parametrisation with quoted errors the upper (lower) variant is the pointwise maximum
(minimum) of phi over the corners of the error box of its fitted parameters and the best fit, each
evaluated with the stellar masses shifted by -s, 0 and +s dex (s = the paper's 0.1 dex
systematic).  Where no parameter errors are available only the mass shift enters.
"""

from __future__ import annotations

import abc
import functools
import itertools
from dataclasses import dataclass, field, replace
from importlib import resources

import numpy as np
import yaml
from scipy.special import roots_legendre

__all__ = [
    "LN10",
    "GALAXY_TYPES",
    "VARIANTS",
    "load_literature",
    "double_schechter",
    "GSMF",
    "LOCAL_GSMFS",
    "gsmf_library",
    "find_gsmf",
    "early_type_fraction",
    "PairFraction",
    "PAIR_FRACTION_SUBSTITUTES",
    "pair_fraction_library",
    "find_pair_fraction",
    "MergerTimescale",
    "merger_timescale_library",
    "bulge_fraction_nodes",
]

LN10 = float(np.log(10.0))
GALAXY_TYPES = ("early", "late")
VARIANTS = ("best", "upper", "lower")
_PARAMS = ("log_mstar", "log_phi1", "alpha1", "log_phi2", "alpha2")  # native order of binned fits


@functools.lru_cache(maxsize=1)
def load_literature() -> dict:
    """The literature table ``eccpta/data/population_literature.yaml`` as a dict (cached)."""
    text = resources.files("eccpta").joinpath("data/population_literature.yaml").read_text()
    return yaml.safe_load(text)


def _choices() -> dict:
    return load_literature()["eccpta_model_choices"]


def double_schechter(log_m, log_mstar, log_phi1, alpha1, log_phi2=-np.inf, alpha2=0.0):
    """Double Schechter function per dex (Tomczak et al. 2014 eq. 4).

    ``Phi = ln10 exp(-10^x) 10^x [phi1 10^(x alpha1) + phi2 10^(x alpha2)]``, x = log M - log M*.
    ``log_phi2 = -inf`` gives a single Schechter function.

    Parameters
    ----------
    log_m : array_like
        log10 stellar mass [Msun].
    log_mstar, log_phi1, alpha1, log_phi2, alpha2 : array_like
        Characteristic mass log10 M* [Msun], log10 phi_i [Mpc^-3 dex^-1] and slopes; all broadcast
        against ``log_m``.

    Returns
    -------
    numpy.ndarray
        Phi [Mpc^-3 dex^-1], broadcast shape of the inputs.
    """
    x = np.asarray(log_m, dtype=float) - np.asarray(log_mstar, dtype=float)
    with np.errstate(over="ignore", under="ignore"):
        body = LN10 * np.exp(-(10.0**x)) * 10.0**x
        return body * (10.0 ** (log_phi1 + x * alpha1) + 10.0 ** (log_phi2 + x * alpha2))


# ------------------------------------------------------------------------------------------------
# GSMF components: a parametrisation with native parameters p (shape (..., P)) and errors
# ------------------------------------------------------------------------------------------------
class _Component(abc.ABC):
    """One fitted GSMF parametrisation: ``evaluate(log_m, z, p)`` with parameter errors."""

    n_params: int

    @abc.abstractmethod
    def params(self, z):
        """Native parameters, upper and lower errors at each z; each of shape (N, P)."""

    @abc.abstractmethod
    def evaluate(self, log_m, z, p):
        """Phi [Mpc^-3 dex^-1] at points (log_m, z) (shape (N,)) for parameters p (N, P)."""

    def zrange(self):
        return (0.0, np.inf)


class _BinnedSchechter(_Component):
    """Double/single Schechter fits in redshift bins [zlo, zhi); params in ``_PARAMS`` order."""

    n_params = 5

    def __init__(self, zlo, zhi, params, err_plus=None, err_minus=None):
        self.zlo = np.asarray(zlo, dtype=float)
        self.zhi = np.asarray(zhi, dtype=float)
        self.p = np.asarray(params, dtype=float)
        nb = len(self.zlo)
        nan = np.full((nb, 5), np.nan)
        self.ep = nan if err_plus is None else np.asarray(err_plus, dtype=float)
        self.em = nan if err_minus is None else np.asarray(err_minus, dtype=float)
        if not (self.p.shape == self.ep.shape == self.em.shape == (nb, 5)):
            raise ValueError("params/errors of a binned Schechter fit must have shape (n_bins, 5)")

    def zrange(self):
        return (float(self.zlo.min()), float(self.zhi.max()))

    def bin_index(self, z):
        z = np.asarray(z, dtype=float)
        idx = np.searchsorted(self.zlo, z, side="right") - 1
        ok = (idx >= 0) & (z < self.zhi[np.clip(idx, 0, None)])
        if not np.all(ok):
            raise ValueError(f"z outside the binned GSMF range [{self.zlo[0]}, {self.zhi[-1]})")
        return idx

    def params(self, z):
        i = self.bin_index(z)
        return self.p[i], self.ep[i], self.em[i]

    def evaluate(self, log_m, z, p):
        return double_schechter(log_m, p[..., 0], p[..., 1], p[..., 2], p[..., 3], p[..., 4])


class _ChenSchechter(_Component):
    """Chen, Sesana & Conselice 2019 eqs. 8-11: single Schechter with z-linear log phi and alpha.

    Native parameters (Phi0, PhiI, log10 M0, alpha0, alphaI).
    """

    n_params = 5

    def __init__(self, entry, errors=True):
        names = ("Phi0", "PhiI", "log10M0", "alpha0", "alphaI")
        self.p = np.array([entry[k]["median"] for k in names], dtype=float)
        self.ep = np.array([entry[k]["hi90"] if errors else 0.0 for k in names], dtype=float)
        self.em = np.array([-entry[k]["lo90"] if errors else 0.0 for k in names], dtype=float)

    def params(self, z):
        n = np.size(z)
        return (np.broadcast_to(self.p, (n, 5)), np.broadcast_to(self.ep, (n, 5)), np.broadcast_to(self.em, (n, 5)))

    def evaluate(self, log_m, z, p):
        log_phi = p[..., 0] + p[..., 1] * z
        alpha = p[..., 3] + p[..., 4] * z
        return double_schechter(log_m, p[..., 2], log_phi, alpha)


class _QuadraticDoubleSchechter(_Component):
    """Double Schechter with log phi1, log phi2, log M* quadratic in z (Leja et al. 2020 form).

    Native parameters: 3 coefficients each of log phi1, log phi2, log M* (a0 + a1 z + a2 z^2).
    """

    n_params = 9

    def __init__(self, entry):
        self.p = np.array(entry["log10_phi1"] + entry["log10_phi2"] + entry["log10_mstar"], float)
        self.alpha1 = float(entry["alpha1"])
        self.alpha2 = float(entry["alpha2"])

    def params(self, z):
        n = np.size(z)
        nan = np.full((n, 9), np.nan)
        return np.broadcast_to(self.p, (n, 9)), nan, nan

    def evaluate(self, log_m, z, p):
        def quad(c):
            return c[..., 0] + c[..., 1] * z + c[..., 2] * z * z

        return double_schechter(
            log_m, quad(p[..., 6:9]), quad(p[..., 0:3]), self.alpha1, quad(p[..., 3:6]), self.alpha2
        )


def _variant_phi(comp: _Component, log_m, z, variant: str, sys_dex: float):
    """Best / upper / lower Phi of one component at points (log_m, z), both shape (N,)."""
    p, ep, em = comp.params(z)
    if variant == "best":
        return comp.evaluate(log_m, z, p)
    ep = np.nan_to_num(ep, nan=0.0)
    em = np.nan_to_num(em, nan=0.0)
    npar = p.shape[-1]
    # Only parameters that have an error somewhere span corners (keeps the count small).
    free = [j for j in range(npar) if np.any(ep[:, j] != 0) or np.any(em[:, j] != 0)]
    signs = [np.zeros(npar)]
    for combo in itertools.product((-1.0, 1.0), repeat=len(free)):
        s = np.zeros(npar)
        s[free] = combo
        signs.append(s)
    shifts = (-sys_dex, 0.0, sys_dex) if sys_dex > 0 else (0.0,)
    reduce = np.maximum if variant == "upper" else np.minimum
    out = None
    for s in signs:
        pk = p + np.where(s > 0, ep, 0.0) - np.where(s < 0, em, 0.0)
        for dm in shifts:
            val = comp.evaluate(log_m - dm, z, pk)
            out = val if out is None else reduce(out, val)
    return out


# ------------------------------------------------------------------------------------------------
# Literature parametrisations
# ------------------------------------------------------------------------------------------------
def _tomczak_component(kind: str) -> _BinnedSchechter:
    """Tomczak 2014 Table 2 double Schechter fit: kind in {'total', 'starforming', 'quiescent'}."""
    t = load_literature()["gsmf"]["tomczak2014"]
    cols = t["columns_double"]
    rows = np.array(t[f"double_{kind}"], dtype=float)
    errs = np.array(t[f"double_{kind}_errors"], dtype=float)  # [logM*, a1, logphi1, a2, logphi2]
    order = [cols.index(c) for c in ("logMstar", "logphi1", "alpha1", "logphi2", "alpha2")]
    err_order = [0, 2, 1, 4, 3]
    return _BinnedSchechter(rows[:, 0], rows[:, 1], rows[:, order], errs[:, err_order], errs[:, err_order])


def _linear_phi_rows(rows, cols):
    """Binned rows with linear phi* (Muzzin 2013 layout) -> native parameter array (n, 5)."""
    rows = [[np.nan if v is None else v for v in r] for r in rows]
    r = np.array(rows, dtype=float)
    c = {k: cols.index(k) for k in cols}
    with np.errstate(divide="ignore"):
        log_phi2 = np.where(r[:, c["phi2"]] > 0, np.log10(np.where(r[:, c["phi2"]] > 0, r[:, c["phi2"]], 1.0)), -np.inf)
    alpha2 = np.nan_to_num(r[:, c["alpha2"]], nan=0.0)
    p = np.column_stack([r[:, c["logMstar"]], np.log10(r[:, c["phi1"]]), r[:, c["alpha1"]], log_phi2, alpha2])
    return r[:, c["zlo"]], r[:, c["zhi"]], p


def _muzzin_components():
    m = load_literature()["gsmf"]["muzzin2013"]
    cols = m["columns"]
    zlo, zhi, psf = _linear_phi_rows(m["starforming"], cols)
    e = np.array(_choices()["muzzin2013_starforming_errors"]["rows"], dtype=float)
    phi1 = 10.0 ** psf[:, 1]
    ep = np.full_like(psf, np.nan)
    em = np.full_like(psf, np.nan)
    ep[:, 0], em[:, 0] = e[:, 0], e[:, 1]
    ep[:, 1] = np.log10(phi1 + e[:, 2]) - np.log10(phi1)
    em[:, 1] = np.log10(phi1) - np.log10(phi1 - e[:, 3])
    ep[:, 2], em[:, 2] = e[:, 4], e[:, 5]
    late = _BinnedSchechter(zlo, zhi, psf, ep, em)
    zlo_q, zhi_q, pq = _linear_phi_rows(m["quiescent"], cols)
    early = _BinnedSchechter(zlo_q, zhi_q, pq)
    zlo_t, zhi_t, pt = _linear_phi_rows(m["total_alpha_free"], cols)
    hi = zlo_t >= zhi.max()  # total-only bins beyond the SF/Q coverage (1.0 < z < 1.5)
    total_hi = _BinnedSchechter(zlo_t[hi], zhi_t[hi], pt[hi])
    return early, late, total_hi


def _ilbert2013_component() -> _BinnedSchechter:
    sub = load_literature()["gsmf"]["ilbert2010"]["closest_available"]
    cols = sub["columns"]
    r = np.array(sub["rows"], dtype=float)
    zc = r[:, cols.index("z_centre")]
    # Bin edges midway between the transcribed bin centres; outer edges mirror the inner ones.
    mid = 0.5 * (zc[1:] + zc[:-1])
    zlo = np.concatenate([[zc[0] - (mid[0] - zc[0])], mid])
    zhi = np.concatenate([mid, [zc[-1] + (zc[-1] - mid[-1])]])
    p = np.column_stack(
        [
            r[:, cols.index("logMstar")],
            np.log10(r[:, cols.index("phi1")]),
            r[:, cols.index("alpha1")],
            np.log10(r[:, cols.index("phi2")]),
            r[:, cols.index("alpha2")],
        ]
    )
    return _BinnedSchechter(zlo, zhi, p)


def _bell2003_component() -> _BinnedSchechter:
    """Bell et al. 2003 local all-galaxy GSMF, converted to h = 0.7 and a Chabrier IMF."""
    b = load_literature()["gsmf"]["bell2003_local"]["all_galaxies_K_band"]
    conv = _choices()["bell2003_conversion"]
    h = float(conv["h_target"])
    log_mstar = b["logMstar_h2"] - 2.0 * np.log10(h) + conv["imf_offset_dex"]
    log_phi = np.log10(b["phi_star_h3"] * h**3)
    p = np.array([[log_mstar, log_phi, b["alpha"], -np.inf, 0.0]])
    return _BinnedSchechter([0.0], [np.inf], p)


@functools.lru_cache(maxsize=1)
def _tomczak_best_split():
    return _tomczak_component("quiescent"), _tomczak_component("starforming")


def early_type_fraction(log_m, z):
    """Early-type (quiescent) fraction of galaxies from the Tomczak 2014 best fits.

    ``phi_Q / (phi_Q + phi_SF)`` of Table 2, with z clipped to the tabulated range (the z < 0.2
    value is that of the first bin).  Used to split GSMFs that have no early/late split.

    Parameters
    ----------
    log_m, z : array_like
        log10 M* [Msun] and redshift, broadcast together; flattened shape (N,) internally.

    Returns
    -------
    numpy.ndarray
        Fraction in [0, 1], broadcast shape.
    """
    log_m, z = np.broadcast_arrays(np.asarray(log_m, float), np.asarray(z, float))
    q, sf = _tomczak_best_split()
    lo, hi = q.zrange()
    zc = np.clip(z.ravel(), lo, np.nextafter(hi, -np.inf))
    x = log_m.ravel()
    pq = q.evaluate(x, zc, q.params(zc)[0])
    psf = sf.evaluate(x, zc, sf.params(zc)[0])
    return (pq / (pq + psf)).reshape(log_m.shape)


@dataclass(frozen=True)
class _Piece:
    """Part of a GSMF valid on zlo <= z < zhi: split (early/late components) or total only."""

    zlo: float
    zhi: float
    early: _Component | None = None
    late: _Component | None = None
    total: _Component | None = None


@dataclass
class GSMF:
    """A galaxy stellar mass function with early/late split and best/upper/lower variants.

    Attributes
    ----------
    key : str
        The paper's source slot (e.g. ``'tomczak2014'``).
    used : str
        The parametrisation actually used (a key path in the literature table).
    status : str
        Status flag of ``used`` (verified / transcribed / substitute).
    substitutes : tuple of str
        Substitutes this GSMF relies on (empty if none).
    errors : str
        Which quoted parameter errors enter the upper/lower variants (besides the systematic).
    """

    key: str
    used: str
    status: str
    pieces: tuple
    substitutes: tuple = field(default_factory=tuple)
    errors: str = "none (systematic only)"

    def phi(self, log_m, z, galaxy_type: str = "total", variant: str = "best", sys_dex: float = 0.1) -> np.ndarray:
        """dn/dlog10 M* [Mpc^-3 dex^-1].

        Parameters
        ----------
        log_m, z : array_like
            log10 M* [Msun] and redshift (>= 0), broadcast together.
        galaxy_type : {'early', 'late', 'total'}
        variant : {'best', 'upper', 'lower'}
        sys_dex : float
            Stellar-mass systematic [dex] used by the upper/lower variants (>= 0).

        Returns
        -------
        numpy.ndarray
            Phi, broadcast shape of ``log_m`` and ``z``.
        """
        if galaxy_type not in GALAXY_TYPES + ("total",):
            raise ValueError(f"galaxy_type must be one of early/late/total, got {galaxy_type!r}")
        if variant not in VARIANTS:
            raise ValueError(f"variant must be one of {VARIANTS}, got {variant!r}")
        if not np.isfinite(sys_dex) or sys_dex < 0:
            raise ValueError(f"sys_dex must be >= 0, got {sys_dex!r}")
        log_m, z = np.broadcast_arrays(np.asarray(log_m, float), np.asarray(z, float))
        shape = log_m.shape
        x, zz = log_m.ravel(), z.ravel()
        if np.any(~np.isfinite(zz)) or np.any(zz < 0):
            raise ValueError("z must be finite and >= 0")
        out = np.full(x.shape, np.nan)
        for piece in self.pieces:
            m = (zz >= piece.zlo) & (zz < piece.zhi)
            if not np.any(m):
                continue
            xm, zm = x[m], zz[m]
            if piece.total is not None:
                tot = _variant_phi(piece.total, xm, zm, variant, sys_dex)
                if galaxy_type == "total":
                    out[m] = tot
                else:
                    fe = early_type_fraction(xm, zm)
                    out[m] = tot * (fe if galaxy_type == "early" else 1.0 - fe)
            else:
                val = 0.0
                if galaxy_type in ("early", "total"):
                    val = val + _variant_phi(piece.early, xm, zm, variant, sys_dex)
                if galaxy_type in ("late", "total"):
                    val = val + _variant_phi(piece.late, xm, zm, variant, sys_dex)
                out[m] = val
        if np.any(np.isnan(out)):
            raise ValueError(f"z outside the range covered by GSMF {self.key!r}")
        return out.reshape(shape)


#: which shipped GSMF fills the local universe below the binned surveys' first bin (z < 0.2;
#: ``population_models.local_gsmf``): Bell et al. 2003 (as built) or Chen et al. 2019's redshift
#: Schechter at its median parameters
LOCAL_GSMFS = ("bell2003", "chen2019")


def gsmf_library(local="bell2003") -> dict:
    """The five GSMFs of the paper, keyed by the paper's source (insertion order is fixed).

    Parameters
    ----------
    local : str
        One of :data:`LOCAL_GSMFS`: the GSMF that matches the binned surveys (Tomczak 2014,
        Muzzin 2013, Ilbert 2013) below their first bin, z < 0.2. ``bell2003``: Bell et al. 2003,
        converted to h = 0.7 and a Chabrier IMF; ``chen2019``: Chen et al. 2019 at its median
        parameters, with no parameter errors, like Bell's (only the systematic enters the
        upper/lower variants). A slot so changed is keyed ``<slot>~local_chen2019``.

    Returns
    -------
    dict of str -> GSMF
        borch2006, drory2009, ilbert2010, muzzin2013, tomczak2014 (keys as above).
    """
    if local not in LOCAL_GSMFS:
        raise ValueError(f"local GSMF must be one of {LOCAL_GSMFS}, got {local!r}")
    return _gsmf_library(local)


@functools.cache
def _gsmf_library(local):
    lit = load_literature()["gsmf"]
    slots = _choices()["gsmf_slots"]
    split = "early_late_split{}:tomczak2014_quiescent_fraction"
    if local == "bell2003":
        low, low_sub = _bell2003_component(), "local_gsmf(z<0.2):bell2003_h0.7_chabrier(-0.1dex)"
    else:
        low = _ChenSchechter(lit["substitutes"]["chen2019_redshift_schechter"], errors=False)
        low_sub = "local_gsmf(z<0.2):chen2019_median"
    lib = {}

    q, sf = _tomczak_component("quiescent"), _tomczak_component("starforming")
    z0 = float(q.zlo[0])
    lib["tomczak2014"] = GSMF(
        "tomczak2014",
        "gsmf.tomczak2014 (Table 2 double Schechter, SF/Q)",
        slots["tomczak2014"]["status"],
        (_Piece(0.0, z0, total=low), _Piece(z0, float(q.zhi[-1]), early=q, late=sf)),
        substitutes=(low_sub, split.format(f"(z<{z0:g})")),
        errors="all fit parameters (z>=0.2)",
    )

    early, late, tot_hi = _muzzin_components()
    z0, z1 = float(late.zlo[0]), float(late.zhi[-1])
    lib["muzzin2013"] = GSMF(
        "muzzin2013",
        "gsmf.muzzin2013 (SF/Q; total alpha-free above z=1)",
        slots["muzzin2013"]["status"],
        (
            _Piece(0.0, z0, total=low),
            _Piece(z0, z1, early=early, late=late),
            _Piece(z1, float(tot_hi.zhi[-1]), total=tot_hi),
        ),
        substitutes=(low_sub, split.format(f"(z<{z0:g},z>={z1:g})")),
        errors=f"star-forming fit only ({z0:g}<=z<{z1:g})",
    )

    il = _ilbert2013_component()
    lib["ilbert2010"] = GSMF(
        "ilbert2010",
        "gsmf.ilbert2010.closest_available (Ilbert et al. 2013)",
        slots["ilbert2010"]["status"],
        (_Piece(0.0, float(il.zlo[0]), total=low), _Piece(float(il.zlo[0]), float(il.zhi[-1]), total=il)),
        substitutes=("gsmf:ilbert2013_for_ilbert2010", low_sub, split.format("")),
    )

    chen = _ChenSchechter(lit["substitutes"]["chen2019_redshift_schechter"])
    lib["borch2006"] = GSMF(
        "borch2006",
        "gsmf.substitutes.chen2019_redshift_schechter (Chen et al. 2019)",
        slots["borch2006"]["status"],
        (_Piece(0.0, np.inf, total=chen),),
        substitutes=("gsmf:chen2019_for_borch2006", split.format("")),
        errors="all fit parameters (90% intervals)",
    )

    leja = _QuadraticDoubleSchechter(lit["substitutes"]["holodeck_double_schechter_leja2020"])
    lib["drory2009"] = GSMF(
        "drory2009",
        "gsmf.substitutes.holodeck_double_schechter_leja2020 (Leja et al. 2020)",
        slots["drory2009"]["status"],
        (_Piece(0.0, np.inf, total=leja),),
        substitutes=("gsmf:leja2020_for_drory2009", split.format("")),
    )
    tag = "" if local == "bell2003" else f"~local_{local}"
    out = {}
    for k in ("borch2006", "drory2009", "ilbert2010", "muzzin2013", "tomczak2014"):
        name = k + tag if low_sub in lib[k].substitutes else k
        out[name] = replace(lib[k], key=name)
    return out


def find_gsmf(key) -> GSMF:
    """The GSMF of a library key, with any of :data:`LOCAL_GSMFS` (e.g. ``tomczak2014`` or
    ``tomczak2014~local_chen2019``)."""
    return _find(key, "gsmf", gsmf_library, LOCAL_GSMFS)


def _find(key, what, library, options):
    """The entry ``key`` of ``library(option)`` for the first of ``options`` that holds it."""
    for option in options:
        lib = library(option)
        if key in lib:
            return lib[key]
    known = sorted({k for option in options for k in library(option)})
    raise ValueError(f"{what} must be one of {known}, got {key!r}")


# ------------------------------------------------------------------------------------------------
# Pair fractions
# ------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class PairFraction:
    """Galaxy pair fraction f(z) = f0 (1+z)^gamma for companions with q_min <= q* <= 1.

    Attributes
    ----------
    key : str
    f0 : float
        Pair fraction at z = 0 (> 0).
    gamma : float
        Redshift slope.
    q_min : float
        Minimum stellar mass ratio of the pair counts, in (0, 1).
    substitutes : tuple of str
    """

    key: str
    f0: float
    gamma: float
    q_min: float
    substitutes: tuple = ()
    sources: str = ""

    def __post_init__(self):
        if not (self.f0 > 0):
            raise ValueError(f"f0 must be > 0, got {self.f0!r}")
        if not (0 < self.q_min < 1):
            raise ValueError(f"q_min must lie in (0, 1), got {self.q_min!r}")

    def fraction(self, z) -> np.ndarray:
        """Integrated pair fraction f0 (1+z)^gamma (dimensionless), shape of ``z``."""
        z = np.asarray(z, dtype=float)
        if np.any(z < 0):
            raise ValueError("z must be >= 0")
        return self.f0 * (1.0 + z) ** self.gamma

    def differential(self, z, q_star) -> np.ndarray:
        """F(z, q*) = -f0 (1+z)^gamma / (q* ln q_min) per unit q* (0 outside [q_min, 1]).

        Parameters
        ----------
        z, q_star : array_like
            Redshift (>= 0) and stellar mass ratio (> 0), broadcast together.

        Returns
        -------
        numpy.ndarray
            F [per unit q*], broadcast shape.
        """
        q = np.asarray(q_star, dtype=float)
        if np.any(q <= 0):
            raise ValueError("q_star must be > 0")
        inside = (q >= self.q_min) & (q <= 1.0)
        return np.where(inside, -self.fraction(z) / (q * np.log(self.q_min)), 0.0)


#: which shipped literature values fill the substituted pair-fraction values
#: (``population_models.pair_fraction_substitutes``): Mundy et al. 2017 (the slots as built) or
#: Man et al. 2012's f0 and gamma
PAIR_FRACTION_SUBSTITUTES = ("mundy2017", "man2012")


@functools.cache
def pair_fraction_library(substitutes="mundy2017") -> dict:
    """The paper's four pair fractions (Bundy 2009, de Ravel 2009, Lopez-Sanjuan 2012, Xu 2012).

    f0, gamma and q_min follow ``eccpta_model_choices.pair_fraction_slots``; de Ravel's f0 is the
    geometric mean of f_i / (1+z_i)^gamma over the two fractions quoted in its abstract.
    ``substitutes`` (one of :data:`PAIR_FRACTION_SUBSTITUTES`) names the values that fill the
    substituted f0 and gamma: ``mundy2017`` (Mundy et al. 2017, the slots as built) or ``man2012``
    (Man et al. 2012's f0 = 0.07 and gamma = 0.6, ``pair_fraction_alternatives``); a slot with a value
    so replaced is keyed ``<slot>~man2012``.
    """
    if substitutes not in PAIR_FRACTION_SUBSTITUTES:
        raise ValueError(f"pair-fraction substitutes must be one of {PAIR_FRACTION_SUBSTITUTES}, got {substitutes!r}")
    ch = _choices()["pair_fraction_slots"]
    alt = _choices()["pair_fraction_alternatives"].get(substitutes, {})
    qmin = float(ch["q_min"]["value"])
    q_sub = f"pair_q_min:{qmin:g}(not_found)"
    out = {}
    for key in ("bundy2009", "deravel2009", "lopezsanjuan2012", "xu2012"):
        c = ch[key]
        replaced = [k for k in ("f0", "gamma") if k in c and c[k]["status"] == "substitute" and k in alt]
        c = {**c, **{k: {**alt[k], "status": "substitute"} for k in replaced}}
        gamma = float(c["gamma"]["value"])
        subs = [q_sub]
        if "f0" in c:
            f0 = float(c["f0"]["value"])
            if c["f0"]["status"] == "substitute":
                subs.append(f"pair_f0:{f0:g}({substitutes})")
        else:
            pts = np.array(c["f0_fit_points"]["value"], dtype=float)
            f0 = float(np.exp(np.mean(np.log(pts[:, 1]) - gamma * np.log1p(pts[:, 0]))))
            subs.append(f"pair_f0:{f0:.4g}(fit_to_abstract_fractions)")
        if c["gamma"]["status"] == "substitute":
            subs.append(f"pair_gamma:{gamma:g}({substitutes})")
        srcs = "; ".join(f"{k}: {c[k]['from']}" for k in ("f0", "gamma", "f0_fit_points") if k in c)
        name = f"{key}~{substitutes}" if replaced else key
        out[name] = PairFraction(name, f0, gamma, qmin, tuple(subs), srcs)
    return out


def find_pair_fraction(key) -> PairFraction:
    """The pair fraction of a library key, with any of :data:`PAIR_FRACTION_SUBSTITUTES`
    (e.g. ``xu2012`` or ``xu2012~man2012``)."""
    return _find(key, "pair_fraction", pair_fraction_library, PAIR_FRACTION_SUBSTITUTES)


# ------------------------------------------------------------------------------------------------
# Merger timescales
# ------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class MergerTimescale:
    """tau = tau0 (M*/m_ref)^alpha (1+z)^beta q*^gamma_q [Gyr] (covers both timescales used).

    Kitzbichler & White 2008: tau0 = T0 r25, m_ref = 3e10 Msun / h, alpha = -0.3, beta = gamma_q = 0.
    Lotz 2010 slot (substitute): holodeck GMT_Power_Law defaults, tau0 = 0.55 Gyr, beta = -0.5.
    M* is the primary's stellar mass.
    """

    key: str
    tau0_gyr: float
    m_ref: float
    alpha: float
    beta: float
    gamma_q: float
    substitutes: tuple = ()
    sources: str = ""

    def __post_init__(self):
        if not (self.tau0_gyr > 0):
            raise ValueError(f"tau0_gyr must be > 0, got {self.tau0_gyr!r}")
        if not (self.m_ref > 0):
            raise ValueError(f"m_ref must be > 0, got {self.m_ref!r}")

    def tau_gyr(self, z, log_mstar, q_star) -> np.ndarray:
        """Merger timescale [Gyr] at (z, log10 M* [Msun], q*), broadcast together."""
        z = np.asarray(z, dtype=float)
        lm = np.asarray(log_mstar, dtype=float)
        q = np.asarray(q_star, dtype=float)
        if np.any(q <= 0):
            raise ValueError("q_star must be > 0")
        return (
            self.tau0_gyr
            * 10.0 ** (self.alpha * (lm - np.log10(self.m_ref)))
            * (1.0 + z) ** self.beta
            * q**self.gamma_q
        )


@functools.lru_cache(maxsize=1)
def merger_timescale_library() -> dict:
    """The paper's two merger timescales (Kitzbichler & White 2008; Lotz 2010 slot)."""
    lit = load_literature()
    ch = _choices()["merger_timescale_slots"]
    kw = ch["kitzbichler_white_2008"]
    h = float(kw["h"]["value"])
    r25 = float(kw["r25"]["value"])
    out = {
        "kitzbichler_white_2008": MergerTimescale(
            "kitzbichler_white_2008",
            float(kw["T0_Gyr"]["value"]) * r25,
            float(kw["mass_pivot_h_inv_msun"]["value"]) / h,
            float(kw["mass_slope"]["value"]),
            0.0,
            0.0,
            (f"kw08_r25:{r25:g}",),
            "merger_timescale.kitzbichler_white_2008 (abstract form, T0 for dv<300 km/s)",
        ),
    }
    hd = lit["merger_timescale"]["substitutes"]["holodeck_GMT_Power_Law_defaults"]
    h_an = float(lit["cosmology"]["h"])
    out["lotz2010"] = MergerTimescale(
        "lotz2010",
        float(hd["time_norm_Gyr"]),
        1e11 * 0.4 / h_an,
        float(hd["malpha"]),
        float(hd["zbeta"]),
        float(hd["qgamma"]),
        ("timescale:holodeck_GMT_for_lotz2010",),
        "merger_timescale.substitutes.holodeck_GMT_Power_Law_defaults",
    )
    return out


# ------------------------------------------------------------------------------------------------
# Bulge fractions
# ------------------------------------------------------------------------------------------------
def bulge_fraction_nodes(log_mstar, galaxy_type: str, n_nodes: int = 8):
    """Bulge fractions f_b = M_bulge/M* as quadrature nodes and weights.

    Early type: f_b = 1 for M* > 1e11 Msun, 0.5 below (one node, weight 1).  Late type: f_b uniform
    in [0.1, 0.3], as ``n_nodes`` Gauss-Legendre nodes (weights sum to 1).

    Parameters
    ----------
    log_mstar : array_like
        log10 M* [Msun], shape S.
    galaxy_type : {'early', 'late'}
    n_nodes : int
        Number of nodes for the late-type uniform distribution (>= 1).

    Returns
    -------
    f_b : numpy.ndarray
        Shape S + (K,) with K = 1 (early) or n_nodes (late).
    weights : numpy.ndarray
        Shape (K,), summing to 1.
    """
    lm = np.asarray(log_mstar, dtype=float)
    bf = _choices()["bulge_fraction"]
    src = load_literature()["bulge_fraction"]["paper_commented_text"]
    if galaxy_type == "early":
        thr = np.log10(float(bf["early_threshold_msun"]))
        fb = np.where(lm > thr, src["early_type_Mstar_gt_1e11"], src["early_type_Mstar_lt_1e11"])
        return fb[..., None].astype(float), np.ones(1)
    if galaxy_type == "late":
        if int(n_nodes) != n_nodes or n_nodes < 1:
            raise ValueError(f"n_nodes must be a positive integer, got {n_nodes!r}")
        lo, hi = (float(v) for v in bf["late_type_range"])
        x, w = roots_legendre(int(n_nodes))
        nodes = 0.5 * (hi - lo) * x + 0.5 * (hi + lo)
        return np.broadcast_to(nodes, lm.shape + (int(n_nodes),)).copy(), 0.5 * w
    raise ValueError(f"galaxy_type must be 'early' or 'late', got {galaxy_type!r}")
