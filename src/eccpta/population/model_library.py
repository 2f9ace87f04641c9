"""The library of MBHB population models: candidates, their A_yr, and the 108 selected.

Candidates are all combinations of the paper's ingredients (Sect. 4.1):
5 GSMFs x 3 variants (best / upper / lower) x 4 pair fractions x 2 merger timescales x 3 MBH-bulge
relations = 360.  For each, A_yr is the characteristic strain of the GW background at f = 1/yr of a
circular, GW-driven population (Phinney 2001; e.g. Sesana et al. 2008 eq. 6)::

    h_c^2(f) = 4 G^(5/3) / (3 pi^(1/3) c^2) f^(-4/3) int dz dM dq  d3n/(dz dM dq)  Mc^(5/3) / (1+z)^(1/3)

with Mc^(5/3) = m1 m2 / (m1 + m2)^(1/3) (docs/equations.md §8: Mc = M q^(3/5)/(1+q)^(6/5)) and n the
comoving number density of mergers.  The mass integral is done in the MBH-pair space of
:mod:`eccpta.population.merger_rate`: ``E[Mc^(5/3) | M*, q*]`` is precomputed once per relation and galaxy
type on the same grids, so the 360 amplitudes are sums over (z, M*, q*) cells.

Selection: candidates with log10 A_yr in the configured range ([-15, -14.5]) qualify; n_models
(108) of them are chosen greedily nearest to n_models targets evenly spaced in log10 A_yr over the
range (ties: lower candidate id).  If fewer qualify, all are kept and -- if ``complete_if_short`` --
the set is completed with the candidates nearest to the range (distance in dex), flagged
``in_range = False``.
"""

from __future__ import annotations

import csv
import dataclasses
import io
import itertools

import numpy as np

from ..constants import F_YR, MPC, MSUN, C, G
from ..cosmology import dt_dz_gyr, make_cosmology
from .galaxies import (
    GALAXY_TYPES,
    VARIANTS,
    gsmf_library,
    merger_timescale_library,
    pair_fraction_library,
)
from .mbh_relations import mbh_relation_library
from .merger_rate import PopulationModel, make_grids, mass_kernels
from .parameters import PopulationModelsSettings

__all__ = [
    "HC2_PREFACTOR",
    "chirp_mass_53",
    "a_yr_from_moment",
    "gwb_amplitude_from_pair_density",
    "chirp_moment_kernel",
    "enumerate_candidates",
    "candidate_a_yr",
    "select_models",
    "build_library",
    "table_csv",
]

#: 4 G^(5/3) / (3 pi^(1/3) c^2) [SI: m^3 s^(-4/3) kg^(-5/3)]
HC2_PREFACTOR = 4.0 * G ** (5.0 / 3.0) / (3.0 * np.pi ** (1.0 / 3.0) * C**2)


def chirp_mass_53(log10_m1, log10_m2) -> np.ndarray:
    """Mc^(5/3) = m1 m2 / (m1 + m2)^(1/3) [Msun^(5/3)] for log10 masses [Msun] (broadcast)."""
    m1 = 10.0 ** np.asarray(log10_m1, dtype=float)
    m2 = 10.0 ** np.asarray(log10_m2, dtype=float)
    return m1 * m2 / np.cbrt(m1 + m2)


def a_yr_from_moment(moment, f_hz: float = F_YR) -> np.ndarray:
    """h_c at frequency f from the moment int dz dM dq n Mc^(5/3) (1+z)^(-1/3).

    Parameters
    ----------
    moment : array_like
        [Msun^(5/3) Mpc^-3], any shape, >= 0.
    f_hz : float
        GW frequency [Hz] (default 1/yr).

    Returns
    -------
    numpy.ndarray
        Characteristic strain (dimensionless), shape of ``moment``.
    """
    moment = np.asarray(moment, dtype=float)
    if np.any(moment < 0):
        raise ValueError("moment must be >= 0")
    if not f_hz > 0:
        raise ValueError(f"f_hz must be > 0, got {f_hz!r}")
    si = moment * MSUN ** (5.0 / 3.0) / MPC**3
    return np.sqrt(HC2_PREFACTOR * f_hz ** (-4.0 / 3.0) * si)


def gwb_amplitude_from_pair_density(z, z_weights, y_grid, n_ab, f_hz: float = F_YR) -> float:
    """A at f of a density of MBH pairs n_AB(z, log10 m_A, log10 m_B) [Mpc^-3 per dz dex^2].

    Parameters
    ----------
    z, z_weights : array_like
        Redshift nodes and quadrature weights, shape (Nz,).
    y_grid : array_like
        Regular log10 mass nodes [Msun], shape (Ny,) (weights dy each).
    n_ab : array_like
        Shape (Nz, Ny, Ny).

    Returns
    -------
    float
    """
    z = np.asarray(z, dtype=float)
    w = np.asarray(z_weights, dtype=float)
    y = np.asarray(y_grid, dtype=float)
    n_ab = np.asarray(n_ab, dtype=float)
    if n_ab.shape != (z.size, y.size, y.size) or w.shape != z.shape:
        raise ValueError("n_ab must have shape (Nz, Ny, Ny) matching z, z_weights and y_grid")
    dy = y[1] - y[0]
    mc53 = chirp_mass_53(y[:, None], y[None, :])
    per_z = np.einsum("zab,ab->z", n_ab, mc53) * dy * dy
    return float(a_yr_from_moment(np.sum(w * per_z * (1.0 + z) ** (-1.0 / 3.0)), f_hz))


def chirp_moment_kernel(
    relation_key: str, galaxy_type: str, cfg: PopulationModelsSettings, q_min: float, shift_dex: float = 0.0
):
    """E[Mc^(5/3) | M*, q*] [Msun^(5/3)] on the (x, q) grid, shape (Nx, Nq).

    The expectation is over both MBHs' bulge fractions and intrinsic scatter, with the same
    kernels as :class:`eccpta.population.merger_rate.MergerRateDensity` (so the A_yr of a model equals that of
    its pair density integrated on the grid); ``shift_dex`` raises the relation's normalisation [dex].
    """
    g = make_grids(cfg, q_min)
    ga, gb = mass_kernels(relation_key, galaxy_type, cfg, q_min, shift_dex)
    mc53 = chirp_mass_53(g.y[:, None], g.y[None, :])
    t = (gb.reshape(-1, g.y.size) @ mc53.T).reshape(gb.shape)  # sum_b gb[x, q, b] mc53[a, b]
    return np.einsum("xa,xqa->xq", ga, t) * g.dy * g.dy


def enumerate_candidates(pair_fraction_substitutes="mundy2017", local_gsmf="bell2003") -> list:
    """All candidate models in a fixed order (GSMF, variant, pair, timescale, relation), the pair
    fractions' substituted values filled by ``pair_fraction_substitutes``
    (:func:`eccpta.population.galaxies.pair_fraction_library`) and the GSMFs' z < 0.2 by
    ``local_gsmf`` (:func:`eccpta.population.galaxies.gsmf_library`)."""
    pairs = pair_fraction_library(pair_fraction_substitutes)
    gsmfs = gsmf_library(local_gsmf)
    return [
        PopulationModel(*c)
        for c in itertools.product(gsmfs, VARIANTS, pairs, merger_timescale_library(), mbh_relation_library())
    ]


def candidate_a_yr(candidates, config=None) -> np.ndarray:
    """A_yr of each candidate model (circular, GW-driven, f = 1/yr).

    Parameters
    ----------
    candidates : sequence of PopulationModel
    config : PopulationModelsSettings, optional
        The ``population_models`` settings (defaults otherwise).

    Returns
    -------
    numpy.ndarray
        Shape (len(candidates),).
    """
    cfg = config or PopulationModelsSettings.parse()
    cosmo = make_cosmology(cfg.cosmology.H0, cfg.cosmology.Om0, cfg.cosmology.Ob0)
    sys_dex = cfg.gsmf_systematic_dex
    phi_cache, g_cache, kern_cache = {}, {}, {}
    out = np.empty(len(candidates))
    for i, m in enumerate(candidates):
        gsmf, pair, tau, _ = m.ingredients
        grids = make_grids(cfg, pair.q_min)
        cz = dt_dz_gyr(grids.z, cosmo) * (1.0 + grids.z) ** (-1.0 / 3.0) * grids.dz
        moment = 0.0
        for t in GALAXY_TYPES:
            kp = (m.gsmf, m.gsmf_variant, t)
            if kp not in phi_cache:
                phi_cache[kp] = gsmf.phi(grids.x[None, :], grids.z[:, None], t, m.gsmf_variant, sys_dex)
            kk = (m.mbh_relation, t, pair.q_min, m.mbh_shift_dex)
            if kk not in kern_cache:
                kern_cache[kk] = chirp_moment_kernel(m.mbh_relation, t, cfg, pair.q_min, m.mbh_shift_dex)
            kg = (m.pair_fraction, m.merger_timescale, m.mbh_relation, m.mbh_shift_dex, t)
            if kg not in g_cache:
                F = pair.differential(grids.z[:, None], grids.q[None, :])
                tt = tau.tau_gyr(grids.z[:, None, None], grids.x[None, :, None], grids.q[None, None, :])
                g_cache[kg] = np.einsum("zq,zxq,xq,q->zx", F, 1.0 / tt, kern_cache[kk], grids.dq)
            moment += np.einsum("zx,zx,z,x->", phi_cache[kp], g_cache[kg], cz, grids.dx)
        out[i] = a_yr_from_moment(moment)
    return out


def select_models(log10_a, log10_range, n_models: int, complete_if_short: bool = True):
    """Deterministic selection of ``n_models`` candidates spread over a log10 A_yr range.

    Parameters
    ----------
    log10_a : array_like
        log10 A_yr of the candidates, shape (N,).
    log10_range : (float, float)
        Inclusive range [low, high].
    n_models : int
    complete_if_short : bool
        If fewer than n_models qualify, complete with the nearest candidates outside.

    Returns
    -------
    selected : ndarray of int
        Candidate indices, ordered by log10 A_yr (then index).
    info : dict
        ``n_in_range``, ``n_selected``, ``n_completed`` (selected from outside the range).
    """
    la = np.asarray(log10_a, dtype=float)
    lo, hi = (float(v) for v in log10_range)
    if not lo < hi:
        raise ValueError("log10_range must be (low, high) with low < high")
    if int(n_models) != n_models or n_models < 1:
        raise ValueError(f"n_models must be a positive integer, got {n_models!r}")
    if n_models > la.size:
        raise ValueError(f"n_models={n_models} exceeds the number of candidates ({la.size})")
    inside = np.nonzero((la >= lo) & (la <= hi))[0]
    if inside.size >= n_models:
        avail = list(inside)
        chosen = []
        for t in np.linspace(lo, hi, int(n_models)):
            d = np.abs(la[avail] - t)
            k = int(np.flatnonzero(d == d.min())[0])  # avail is index-ordered: lowest id wins
            chosen.append(avail.pop(k))
        extra = []
    else:
        chosen = list(inside)
        extra = []
        if complete_if_short:
            outside = np.setdiff1d(np.arange(la.size), inside)
            dist = np.where(la[outside] < lo, lo - la[outside], la[outside] - hi)
            order = np.lexsort((outside, dist))
            extra = list(outside[order[: int(n_models) - inside.size]])
    sel = np.array(chosen + extra, dtype=int)
    sel = sel[np.lexsort((sel, la[sel]))]
    return sel, {"n_in_range": int(inside.size), "n_selected": int(sel.size), "n_completed": len(extra)}


def measured_log10_quantiles(measured, q):
    """Quantiles ``q`` of log10 A_yr under the measured amplitude: a split normal in log10 A with
    median log10(median) and the widths that put [low, high] at the central ``credible`` interval.

    Parameters
    ----------
    measured : dict
        ``median``, ``low``, ``high``, ``credible`` (config ``population_models.measured_a_yr``).
    q : array_like
        Probabilities in (0, 1).
    """
    from scipy.special import ndtri

    mu, s_lo, s_hi = _measured_split_normal(measured)
    z = ndtri(np.asarray(q, dtype=float))
    return mu + z * np.where(z < 0, s_lo, s_hi)


def _measured_split_normal(measured):
    """(mu, sigma_low, sigma_high) in log10 A of the split normal of :func:`measured_log10_quantiles`."""
    from scipy.special import ndtri

    z = ndtri(0.5 + float(measured["credible"]) / 2)
    mu = np.log10(float(measured["median"]))
    return mu, (mu - np.log10(float(measured["low"]))) / z, (np.log10(float(measured["high"])) - mu) / z


def select_most_likely(log10_a, measured, n_models: int):
    """The ``n_models`` candidates most likely under the measured amplitude (smallest distance
    from its median in units of the split-normal width on their side; ties to the lower index).

    Returns
    -------
    selected : ndarray of int
        Candidate indices, ordered by log10 A_yr (then index).
    info : dict
        As :func:`select_models` (``n_in_range``: candidates within the credible interval).
    """
    la = np.asarray(log10_a, dtype=float)
    if int(n_models) != n_models or not 1 <= n_models <= la.size:
        raise ValueError(f"n_models must be an integer in [1, {la.size}], got {n_models!r}")
    mu, s_lo, s_hi = _measured_split_normal(measured)
    dist = np.where(la < mu, (mu - la) / s_lo, (la - mu) / s_hi)
    sel = np.lexsort((np.arange(la.size), dist))[: int(n_models)]
    sel = sel[np.lexsort((sel, la[sel]))]
    inside = int(((la >= np.log10(measured["low"])) & (la <= np.log10(measured["high"]))).sum())
    return sel, {"n_in_range": inside, "n_selected": int(sel.size), "n_completed": 0}


def calibration_scales(log10_a_selected, measured):
    """Density scale of each selected model (ordered by A_yr) that moves its A_yr to the quantile
    (i + 1/2)/n of the measured amplitude: (A_target / A_built)^2, since A_yr^2 is linear in the
    merger-rate density."""
    la = np.asarray(log10_a_selected, dtype=float)
    if np.any(np.diff(la) < 0):
        raise ValueError("the selected models must be ordered by A_yr")
    target = measured_log10_quantiles(measured, (np.arange(la.size) + 0.5) / la.size)
    return 10.0 ** (2 * (target - la))


def mass_calibration_shifts(models, a_target, config=None, *, tol_dex=1e-5, max_iter=30, map=map):
    """Shift of each model's MBH-bulge normalisation [dex, rounded to 1e-6] that brings its A_yr
    to ``a_target`` with its merger-rate density unchanged.

    A uniform shift s raises every M_BH by s dex, so Mc^(5/3) by 5s/3 and A_yr by 5s/6 dex, except
    for the mass the shift moves across the ends of the log10 M_BH grid; the shift is therefore
    root-found (secant in log10 A_yr, started at 6/5 log10(A_target/A_yr)) on the library's own
    A_yr (:func:`candidate_a_yr`).

    Parameters
    ----------
    models : sequence of PopulationModel
        Unshifted models, shape (n,).
    a_target : array_like
        Target A_yr of each model, shape (n,).
    config : PopulationModelsSettings, optional
    tol_dex : float
        Convergence: |log10 A_yr - log10 a_target| below this.
    map : callable
        ``map(function, iterable)`` over the models' root-finds (e.g. a process pool's; the result
        does not depend on it).

    Returns
    -------
    shifts : ndarray (n,)
        [dex].
    a_yr : ndarray (n,)
        A_yr of the models with the rounded shifts.
    """
    cfg = config or PopulationModelsSettings.parse()
    target = np.log10(np.asarray(a_target, dtype=float))
    for m in models:
        if m.mbh_shift_dex:
            raise ValueError(f"model {m.key} is already shifted")
    found = list(map(_mass_shift, [(m, t, cfg, tol_dex, max_iter) for m, t in zip(models, target)]))
    return np.array([f[0] for f in found]), np.array([f[1] for f in found])


def _mass_shift(args):
    """(shift [dex], A_yr reached) of one model: the secant of :func:`mass_calibration_shifts`."""
    m, t, cfg, tol_dex, max_iter = args

    def log_a(s):
        return float(np.log10(candidate_a_yr([dataclasses.replace(m, mbh_shift_dex=float(s))], cfg)[0]))

    s0, f0 = 0.0, log_a(0.0) - t
    s1 = round(1.2 * -f0, 6)
    f1 = log_a(s1) - t
    for _ in range(max_iter):
        if abs(f1) < tol_dex or f1 == f0:
            break
        s0, s1, f0 = s1, round(s1 - f1 * (s1 - s0) / (f1 - f0), 6), f1
        f1 = log_a(s1) - t
    if abs(f1) >= max(tol_dex, 1e-6):
        raise RuntimeError(f"mass calibration of {m.key} did not converge (log10 A_yr off by {f1:.2g} dex)")
    return s1, 10.0 ** (f1 + t)


def _describe(m: PopulationModel) -> dict:
    gsmf, pair, tau, rel = m.ingredients
    return {
        "model_key": m.key,
        "gsmf": m.gsmf,
        "gsmf_used": gsmf.used,
        "gsmf_status": gsmf.status,
        "gsmf_variant": m.gsmf_variant,
        "gsmf_variant_errors": gsmf.errors if m.gsmf_variant != "best" else "",
        "pair_fraction": m.pair_fraction,
        "pair_f0": f"{pair.f0:.6g}",
        "pair_gamma": f"{pair.gamma:.6g}",
        "pair_q_min": f"{pair.q_min:.6g}",
        "merger_timescale": m.merger_timescale,
        "tau0_gyr": f"{tau.tau0_gyr:.6g}",
        "tau_mass_slope": f"{tau.alpha:.6g}",
        "tau_z_slope": f"{tau.beta:.6g}",
        "mbh_relation": m.mbh_relation,
        "mbh_form": rel.form,
        "mbh_alpha": f"{rel.alpha:.6g}",
        "mbh_beta": f"{rel.beta:.6g}",
        "mbh_scatter_dex": f"{rel.scatter_dex:.6g}",
        "mbh_relation_status": rel.status,
        "substitutes": ";".join(m.substitutes),
    }


def build_library(config=None, *, map=map):
    """Enumerate candidates, compute their A_yr, select the models (``config``: the
    PopulationModelsSettings, defaults otherwise; ``map``: runs the mass calibration's root-finds,
    e.g. a process pool's, :func:`mass_calibration_shifts`).

    Returns
    -------
    candidates : list of dict
        One row per candidate (``candidate_id``, ingredients, ``A_yr``, ``in_range``,
        ``selected``).
    models : list of dict
        One row per selected model (``model_id`` 0..n-1 by increasing A_yr): the candidate's
        columns with ``A_yr`` the amplitude the populations are drawn with, ``A_yr_built`` the
        candidate's own and ``density_scale`` = (A_yr / A_yr_built)^2 (1 without calibration).
    summary : dict
        Counts and A_yr percentiles of candidates and selected models.
    """
    cfg = config or PopulationModelsSettings.parse()
    cands = enumerate_candidates(cfg.pair_fraction_substitutes, cfg.local_gsmf)
    a = candidate_a_yr(cands, cfg)
    la = np.log10(a)
    lo, hi = cfg.log10_a_yr_range
    measured = dataclasses.asdict(cfg.measured_a_yr)
    if cfg.selection == "band":
        sel, info = select_models(la, (lo, hi), cfg.n_models, cfg.complete_if_short)
    else:
        sel, info = select_most_likely(la, measured, cfg.n_models)
    selected = set(sel.tolist())
    rows = []
    for i, (m, ai) in enumerate(zip(cands, a)):
        row = {
            "candidate_id": i,
            **_describe(m),
            "A_yr": f"{ai:.6e}",
            "log10_A_yr": f"{la[i]:.5f}",
            "in_range": bool(lo <= la[i] <= hi),
            "selected": i in selected,
        }
        rows.append(row)
    scales = calibration_scales(la[sel], measured) if cfg.calibration == "measured" else np.ones(sel.size)
    by_mass = cfg.calibration == "measured" and cfg.calibration_by == "mbh_mass"
    a_drawn, la_drawn = a[sel] * np.sqrt(scales), la[sel] + 0.5 * np.log10(scales)
    shifts = np.zeros(sel.size)
    if by_mass:  # the same targets, reached by the masses: densities unchanged
        shifts, a_drawn = mass_calibration_shifts([cands[i] for i in sel], a_drawn, cfg, map=map)
        scales, la_drawn = np.ones(sel.size), np.log10(a_drawn)
    models = []
    for j, (i, k, s, ad, lad) in enumerate(zip(sel, scales, shifts, a_drawn, la_drawn)):
        r = dict(rows[i])
        r.pop("selected")
        if s:
            r.update(_describe(dataclasses.replace(cands[i], mbh_shift_dex=float(s))))
        # A_yr: the amplitude the populations are drawn with (density x density_scale, masses
        # x 10^mbh_shift_dex: the model key's shift)
        r.update(
            {
                "A_yr": f"{ad:.6e}",
                "log10_A_yr": f"{lad:.5f}",
                "A_yr_built": f"{a[i]:.6e}",
                "density_scale": f"{k:.9g}",
            }
        )
        models.append({"model_id": j, **r})
    a_drawn = np.array([float(r["A_yr"]) for r in models])
    pct = [5, 16, 50, 84, 95]

    def stats(v):
        v = np.asarray(v)
        return {
            "n": int(v.size),
            "min": float(v.min()),
            "max": float(v.max()),
            **{f"p{p}": float(np.percentile(v, p)) for p in pct},
        }

    summary = {
        "n_candidates": len(cands),
        **info,
        "selection": cfg.selection,
        "calibration": cfg.calibration,
        "log10_a_yr_range": [lo, hi],
        "candidates_A_yr": stats(a),
        "selected_A_yr_built": stats(a[sel]),
        "selected_A_yr": stats(a_drawn),
        "density_scale": stats(scales),
        **({"calibration_by": cfg.calibration_by, "mbh_shift_dex": stats(shifts)} if by_mass else {}),
    }
    return rows, models, summary


def table_csv(rows) -> str:
    """Rows (list of dict with equal keys) as CSV text (fixed column order, '\\n' line ends)."""
    if not rows:
        raise ValueError("rows must not be empty")
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(rows[0]), lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow(r)
    return buf.getvalue()
