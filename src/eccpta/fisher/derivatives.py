"""Derivatives of the residual coefficients and antenna patterns in the Fisher parameters
(docs/equations.md §9): analytic in inc, gamma and psi, central differences in e and the sky position."""

from __future__ import annotations

import numpy as np

from ..signal.geometry import antenna_patterns
from ..signal.harmonics import bessel_table, bessel_terms
from ..signal.waveform import polarisation_coefficients

__all__ = ["PARAMETERS", "derivative_step", "coefficient_derivatives", "pattern_derivatives"]

#: the Fisher parameters, in the order of the matrix
PARAMETERS = ("zeta", "fk", "e", "inc", "psi", "l0", "gamma", "phi", "theta")


def derivative_step(name, value, rel_step=1e-5):
    """Central-difference step of a parameter (docs/equations.md §9): ``rel_step`` relative for
    zeta and f_k, rel_step max(e, 1e-2) for e, rel_step max(|lambda|, 1) rad for the angles (never
    rel_step lambda, which vanishes at lambda = 0)."""
    if name in ("zeta", "fk"):
        return rel_step * abs(value)
    if name == "e":
        return rel_step * max(value, 1e-2)
    return rel_step * max(abs(value), 1.0)


def coefficient_derivatives(src, n, delta_e):
    """(p_plus, p_cross, q_plus, q_cross) and their derivatives in e, inc and gamma, each of
    shape (4, n_h): keys "value", "e", "inc", "gamma"."""
    A, B, J = (v[n - 1] for v in bessel_table(src["e"], int(n.max())))
    value = np.array(polarisation_coefficients(src["zeta"], src["fk"], src["e"], src["inc"], src["gamma"], n, A, B, J))
    e_hi, e_lo = src["e"] + delta_e, src["e"] - delta_e
    hi = np.array(
        polarisation_coefficients(src["zeta"], src["fk"], e_hi, src["inc"], src["gamma"], n, *bessel_terms(n, e_hi))
    )
    # below e = 0 the series continues analytically: A_n, B_n, J_n(ne) at -e are (-1)^n times those at e
    sign = (-1.0) ** n if e_lo < 0 else 1.0
    lo = np.array(
        polarisation_coefficients(
            src["zeta"], src["fk"], e_lo, src["inc"], src["gamma"], n, *(sign * v for v in bessel_terms(n, abs(e_lo)))
        )
    )
    # inc and gamma, analytic (docs/equations.md §2b with c = cos inc)
    amp = src["zeta"] * (2 * np.pi * src["fk"]) ** (-1.0 / 3.0)
    alpha, beta, kappa = -amp * B, amp * np.sqrt(1 - src["e"] ** 2) * A, (2.0 / n) * amp * J
    c, s_inc = np.cos(src["inc"]), np.sin(src["inc"])
    c2g, s2g = np.cos(2 * src["gamma"]), np.sin(2 * src["gamma"])
    d_c = np.array([-2 * c * alpha * c2g - 2 * c * kappa, 2 * alpha * s2g, 2 * c * beta * s2g, 2 * beta * c2g])
    d_gamma = np.array(
        [2 * (1 + c**2) * alpha * s2g, 4 * c * alpha * c2g, 2 * beta * (1 + c**2) * c2g, -4 * c * beta * s2g]
    )
    return {"value": value, "e": (hi - lo) / (2 * delta_e), "inc": -s_inc * d_c, "gamma": d_gamma}


def pattern_derivatives(src, psr_unit_vectors, rel_step):
    """F+, Fx of every pulsar and their derivatives in psi, phi (= RA) and theta (colatitude):
    dict of (fplus, fcross) pairs, each (n_psr,)."""
    ra, dec, psi = src["ra"], src["dec"], src["psi"]
    fp, fx = antenna_patterns(ra, dec, psi, psr_unit_vectors)
    out = {"value": (fp, fx), "psi": (-2 * fx, 2 * fp)}
    h_ra = derivative_step("phi", ra, rel_step)
    theta = np.pi / 2 - dec
    h_th = derivative_step("theta", theta, rel_step)
    p_hi, x_hi = antenna_patterns(ra + h_ra, dec, psi, psr_unit_vectors)
    p_lo, x_lo = antenna_patterns(ra - h_ra, dec, psi, psr_unit_vectors)
    out["phi"] = ((p_hi - p_lo) / (2 * h_ra), (x_hi - x_lo) / (2 * h_ra))
    p_hi, x_hi = antenna_patterns(ra, np.pi / 2 - (theta + h_th), psi, psr_unit_vectors)
    p_lo, x_lo = antenna_patterns(ra, np.pi / 2 - (theta - h_th), psi, psr_unit_vectors)
    out["theta"] = ((p_hi - p_lo) / (2 * h_th), (x_hi - x_lo) / (2 * h_th))
    return out
