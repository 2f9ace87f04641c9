"""1-sigma errors from the Fisher matrix: diagonal normalisation, condition number, the known
degeneracies and the sky area (docs/equations.md §3, §9).

The matrix is normalised by its diagonal, Gamma~ = D^(-1/2) Gamma D^(-1/2), before inversion, and
cond(Gamma~) is recorded. Two degeneracies are exact and are treated by reparametrisation:

* e -> 0: only l0 + gamma enters, so d_gamma s = d_l0 s. With (l0, gamma) -> (Phi = l0 + gamma,
  gamma) the derivative along gamma at fixed Phi vanishes; gamma is fixed (its row and column
  dropped) and ``d_l0`` is the error on Phi. Flag ``e_degenerate``.
* face-on (sin inc -> 0): only psi + gamma enters (the patterns rotate by 2 psi, the orbit by 2
  gamma); gamma is fixed and ``d_psi`` is the error on psi + gamma; at exactly face-on inc itself is
  not measured (d_inc s = 0) and is dropped too. Flag ``face_on``.

They apply when e < 1e-3 or sin(inc) < 1e-3, or when cond(Gamma~) > 1e10 and the pair's
correlation is > 1 - 1e-6. A dropped parameter's error is NaN and named in ``flags``; every other
variance is finite and positive (a matrix that is still not positive definite raises).

Conditional errors hold parameters known (their rows and columns dropped before inversion): the
error of zeta when the inclination is known (e.g. from an electromagnetic counterpart) and of l0
when gamma is known. They never exceed the marginal errors (:data:`CONDITIONAL`).
"""

from __future__ import annotations

import numpy as np

from .matrix import PARAMETERS, fisher_matrix

__all__ = ["COND_LIMIT", "CONDITIONAL", "covariance", "sky_area_deg2", "fisher_errors"]

#: condition number of the normalised matrix above which degeneracies are looked for
COND_LIMIT = 1e10
_SMALL = 1e-3
_I = {name: k for k, name in enumerate(PARAMETERS)}
#: conditional errors reported by :func:`fisher_errors`: name -> (parameter, parameters held known)
CONDITIONAL = {"d_zeta_rel_inc_known": ("zeta", ("inc",)), "d_l0_gamma_known": ("l0", ("gamma",))}


def _normalised(gamma):
    d = np.sqrt(np.diag(gamma))
    return gamma / np.outer(d, d), d


def covariance(gamma, source, known=()):
    """Covariance of the measurable parameters, the condition number and the flags.

    Parameters
    ----------
    gamma : ndarray, shape (9, 9)
        :func:`eccpta.fisher.fisher_matrix` (order :data:`PARAMETERS`).
    source : mapping
        The source (its e and inc decide the degenerate cases).
    known : sequence of str
        Parameters (:data:`PARAMETERS` names) held fixed: the covariance is conditional on them.

    Returns
    -------
    cov : ndarray, shape (9, 9)
        Covariance; rows and columns of dropped parameters are NaN.
    cond : float
        Condition number of the diagonal-normalised matrix (all 9 parameters; inf if singular).
    flags : list of str
    """
    gamma = np.asarray(gamma, dtype=float)
    if np.any(np.diag(gamma) < 0) or not np.all(np.isfinite(gamma)):
        raise ValueError("the Fisher matrix must be finite with a non-negative diagonal")
    flags = []
    if np.any(np.diag(gamma) <= 0):
        flags.append("unmeasured:" + ",".join(PARAMETERS[i] for i in np.flatnonzero(np.diag(gamma) <= 0)))
    keep = np.diag(gamma) > 0
    sub, d = _normalised(gamma[np.ix_(keep, keep)])
    cond = float(np.linalg.cond(sub)) if keep.all() else np.inf
    names = [p for p, k in zip(PARAMETERS, keep) if k]

    def corr(a, b):
        return abs(sub[names.index(a), names.index(b)]) if a in names and b in names else 0.0

    circular = float(source["e"]) < _SMALL or (cond > COND_LIMIT and corr("l0", "gamma") > 1 - 1e-6)
    face_on = abs(np.sin(float(source["inc"]))) < _SMALL or (cond > COND_LIMIT and corr("psi", "gamma") > 1 - 1e-6)
    if circular:
        flags.append("e_degenerate: gamma fixed, d_l0 is the error on l0 + gamma")
    if face_on:
        flags.append("face_on: gamma fixed, d_psi is the error on psi + gamma")
    if circular and face_on:  # only l0 + gamma + psi enters
        flags.append("circular_face_on: psi fixed too, d_l0 is the error on l0 + gamma + psi")
        keep[_I["psi"]] = False
    if circular or face_on:
        keep[_I["gamma"]] = False
    for name in known:
        keep[_I[name]] = False
    sub, d = _normalised(gamma[np.ix_(keep, keep)])
    inv = np.linalg.inv(sub)
    var = np.diag(inv)
    if not np.all(np.isfinite(var)) or np.any(var <= 0):
        raise np.linalg.LinAlgError(f"the reduced Fisher matrix is not positive definite (flags {flags})")
    cov = np.full((9, 9), np.nan)
    cov[np.ix_(keep, keep)] = inv / np.outer(d, d)
    return cov, cond, flags


def sky_area_deg2(cov, theta):
    """Sky-location error ellipse 2 pi |sin theta| sqrt(S_thth S_phph - S_thph^2) [deg^2]
    (theta the colatitude; the same in latitude and cos-theta parametrisations)."""
    it, ip = _I["theta"], _I["phi"]
    det = cov[it, it] * cov[ip, ip] - cov[it, ip] ** 2
    return float(2 * np.pi * abs(np.sin(theta)) * np.sqrt(det) * (180 / np.pi) ** 2)


def fisher_errors(source, pta, background=None, **conventions):
    """1-sigma errors of the source parameters from the Fisher matrix.

    Parameters
    ----------
    source, pta, background, **conventions
        As for :func:`eccpta.snr.snr` (``background_psd`` and the SNR conventions; defaults the
        physical conventions).

    Returns
    -------
    dict
        ``d_zeta_rel`` (d zeta / zeta), ``d_fk_rel`` (d f_k / f_k), ``d_e``, ``d_inc``, ``d_psi``,
        ``d_l0``, ``d_gamma`` [rad], ``sky_area_deg2``, ``snr`` (= sqrt(Gamma_zeta,zeta) zeta),
        ``cond``, ``flags`` (str, ";"-joined; empty when nothing was fixed) and the conditional
        errors :data:`CONDITIONAL` (``d_zeta_rel_inc_known`` relative, ``d_l0_gamma_known`` [rad]).
    """
    gamma, _ = fisher_matrix(source, pta, background, **conventions)
    cov, cond, flags = covariance(gamma, source)
    sig = np.sqrt(np.diag(cov))
    conditional = {}
    for key, (name, known) in CONDITIONAL.items():
        value = np.sqrt(covariance(gamma, source, known)[0][_I[name], _I[name]])
        conditional[key] = value / source["zeta"] if name == "zeta" else value
    out = {
        "d_zeta_rel": sig[_I["zeta"]] / source["zeta"],
        "d_fk_rel": sig[_I["fk"]] / source["fk"],
        **{f"d_{name}": sig[_I[name]] for name in ("e", "inc", "psi", "l0", "gamma")},
        "sky_area_deg2": sky_area_deg2(cov, np.pi / 2 - source["dec"]),
        "snr": float(np.sqrt(gamma[0, 0]) * source["zeta"]),
        "cond": cond,
        "flags": ";".join(flags),
        **conditional,
    }
    return {k: float(v) if k != "flags" else v for k, v in out.items()}
