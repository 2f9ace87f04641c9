"""The Fisher matrix: SNR identity (I29), circular frequency error (I31), step robustness (I30),
the parametrisation-invariant sky area (I8), 1/SNR scaling, a brute-force time-domain Fisher, and
the degenerate e = 0 and face-on cases (I32-I34)."""

import numpy as np
import pytest
from helpers import approx

from eccpta.arrays.pta import PTA
from eccpta.constants import DAY, YR
from eccpta.fisher import PARAMETERS, covariance, fisher_errors, fisher_matrix
from eccpta.fisher.matrix import derivative_step
from eccpta.settings import CONVENTION_PRESETS
from eccpta.signal.background import Background, n_bins
from eccpta.signal.harmonics import n_max
from eccpta.signal.snr import NoHarmonicsWarning
from eccpta.signal.waveform import residuals
from eccpta.snr import snr

SPAN, CAD = 10 * YR, 14 * DAY
KEYS = {
    "d_zeta_rel",
    "d_fk_rel",
    "d_e",
    "d_inc",
    "d_psi",
    "d_l0",
    "d_gamma",
    "sky_area_deg2",
    "snr",
    "cond",
    "flags",
    "d_zeta_rel_inc_known",
    "d_l0_gamma_known",
}


@pytest.fixture
def pta(rng):
    n = 20
    return PTA(rng.uniform(0, 2 * np.pi, n), np.arcsin(rng.uniform(-1, 1, n)), SPAN, CAD, 1e-7)


@pytest.fixture
def loud():
    """An eccentric source with SNR ~ 30 in the 20-pulsar array, f_k T = 12.6."""
    return dict(zeta=3e-10, fk=4e-8, e=0.4, inc=1.1, psi=0.4, l0=2.3, gamma=0.8, ra=4.0, dec=-0.5)


@pytest.mark.parametrize("conventions", [{}, {"subtract_t0": True, "harmonics_below_band": True}])
def test_zeta_element_is_snr_squared(loud, pta, conventions):
    """Gamma_zz zeta^2 = SNR^2 (I29), with a background and in both presets."""
    low = dict(loud, fk=0.7 / SPAN, e=0.6)  # harmonics below 1/T count in the paper preset
    bg = Background.from_binaries(
        np.full(50, 1e-11), np.geomspace(2e-9, 5e-8, 50), np.full(50, 0.3), np.full(50, 1.0), SPAN, CAD
    )
    for src in (loud, low):
        gamma, names = fisher_matrix(src, pta, bg, **conventions)
        assert names == PARAMETERS
        assert gamma[0, 0] * src["zeta"] ** 2 == approx(snr(src, pta, bg, **conventions) ** 2, rel=1e-9)


def test_circular_frequency_error(pta):
    """Circular source, only (f_k, l0) free: sigma_f = sqrt(3) / (2 pi T SNR) (I31)."""
    for fkT in (2.5, 7.3):
        src = dict(zeta=1e-10, fk=fkT / SPAN, e=0.0, inc=0.7, psi=0.3, l0=0.5, gamma=0.2, ra=1.0, dec=0.3)
        gamma, _ = fisher_matrix(src, pta)
        sub = gamma[np.ix_([1, 5], [1, 5])]
        sigma_f = np.sqrt(np.linalg.inv(sub)[0, 0])
        expected = np.sqrt(3) / (2 * np.pi * SPAN * snr(src, pta))
        assert sigma_f == approx(expected, rel=0.01)


def test_derivative_steps():
    """docs/equations.md §9: zeta, f_k relative; e relative to max(e, 1e-2); angles max(|lambda|, 1) rad."""
    assert derivative_step("zeta", 3e-10) == approx(3e-15, rel=1e-12)
    assert derivative_step("fk", -4e-8) == approx(4e-13, rel=1e-12)
    assert derivative_step("e", 0.4) == approx(4e-6, rel=1e-12) and derivative_step("e", 0.0) == approx(1e-7, rel=1e-12)
    assert derivative_step("psi", 0.3) == 1e-5 and derivative_step("theta", -2.5, rel_step=1e-3) == approx(
        2.5e-3, rel=1e-12
    )


def test_diagonal_is_stable_against_the_step(loud, pta):
    """The central differences (e, sky angles) do not depend on the step from 1e-4 to 1e-6 (I30)."""
    diags = [np.diag(fisher_matrix(loud, pta, rel_step=h)[0]) for h in (1e-4, 1e-5, 1e-6)]
    for d in diags[::2]:
        np.testing.assert_allclose(d, diags[1], rtol=1e-5)
    at_zero = dict(loud, e=0.0, l0=0.0, gamma=0.0, psi=0.0, ra=0.0)  # the paper's delta = 1e-5 lambda fails here
    assert np.all(np.isfinite(fisher_matrix(at_zero, pta)[0]))


def brute_force_fisher(src, pta, sky="colatitude", dt_factor=8):
    """Gamma from time-domain residuals on a grid dt_factor times denser than the cadence, white
    noise: (2 / S_w) int d_i s d_j s dt with S_w = 2 dt sigma^2, derivatives by central differences of
    eccpta.signal.residuals. Sky parameters: (phi, colatitude), (phi, latitude) or (phi, cos theta)."""
    t = (np.arange(int(SPAN / CAD * dt_factor)) + 0.5) * CAD / dt_factor
    weight = (CAD / dt_factor) * 2 / (2 * CAD * pta.sigma_w**2)

    def s(p):
        q = dict(p)
        if sky == "colatitude":
            q["dec"] = np.pi / 2 - q.pop("theta")
        elif sky == "latitude":
            q["dec"] = q.pop("theta")
        else:
            q["dec"] = np.pi / 2 - np.arccos(q.pop("theta"))
        q["ra"] = q.pop("phi")
        return residuals(t, q, pta.psr_ra, pta.psr_dec)

    base = {k: v for k, v in src.items() if k not in ("ra", "dec")}
    base["phi"] = src["ra"]
    theta = np.pi / 2 - src["dec"]
    base["theta"] = {"colatitude": theta, "latitude": src["dec"], "cos": np.cos(theta)}[sky]
    derivs = []
    for name in PARAMETERS:
        h = (
            1e-6 * max(abs(base[name]), 1e-2 if name == "e" else 1.0)
            if name not in ("zeta", "fk")
            else 1e-6 * base[name]
        )
        hi, lo = dict(base), dict(base)
        hi[name] += h
        lo[name] -= h if base[name] - h >= 0 or name != "e" else 0.0  # forward difference at e = 0
        derivs.append((s(hi) - s(lo)) / (hi[name] - lo[name]))
    d = np.array(derivs)  # (9, n_psr, n_t)
    return np.einsum("ikt,jkt,k->ij", d, d, weight)


def _compare(src, pta, keep=slice(None)):
    """Largest element difference in units of sqrt(Gamma_ii Gamma_jj) and the error ratios."""
    gamma, ref = fisher_matrix(src, pta)[0][keep][:, keep], brute_force_fisher(src, pta)[keep][:, keep]
    scale = np.sqrt(np.outer(np.diag(ref), np.diag(ref)))
    ratio = np.sqrt(np.diag(np.linalg.inv(gamma)) / np.diag(np.linalg.inv(ref)))
    return np.max(np.abs(gamma - ref) / scale), ratio


def test_matches_a_brute_force_time_domain_fisher(pta):
    """The harmonic-sum Fisher against the time-domain Fisher (white noise). A single harmonic
    (circular; e, whose derivative mixes harmonics 1-3, left out) agrees to 0.1% at f_k T = 5.3.
    With several harmonics the sum neglects their cross terms over the finite span, ~1/(2 pi f_k T)
    each: measured 4% in the f_k-e element at f_k T = 6.2, 3% at 12.5, < 1% at 25.3 (the paper's
    formula, like its SNR, assumes orthogonal harmonics)."""
    base = dict(zeta=2e-10, e=0.3, inc=1.0, psi=0.7, l0=1.9, gamma=2.4, ra=2.2, dec=0.4)
    not_e_gamma = [k for k, p in enumerate(PARAMETERS) if p not in ("e", "gamma")]
    worst, ratio = _compare(dict(base, fk=5.3 / SPAN, e=0.0), pta, np.ix_(not_e_gamma)[0])
    assert worst < 1e-3 and np.all(np.abs(ratio - 1) < 1e-3)
    worst, ratio = _compare(dict(base, fk=25.3 / SPAN), pta)
    assert worst < 0.01 and np.all(np.abs(ratio - 1) < 0.01)
    worst, ratio = _compare(dict(base, fk=6.2 / SPAN), pta)
    assert 0.01 < worst < 0.06 and np.all(np.abs(ratio - 1) < 0.05)


def per_harmonic_fisher(src, pta, harmonics, noise, subtract_t0, n_nodes=400, rel_step=1e-6):
    """Gamma = sum_n sum_k (2 / noise[k, n]) int_0^T d_i s_n d_j s_n dt, with s_n harmonic n alone of
    eccpta.signal.residuals (the series to n minus the series to n - 1), minus its value at t = 0
    if ``subtract_t0``; derivatives by central differences in (phi, colatitude), Gauss-Legendre nodes."""
    x, w = np.polynomial.legendre.leggauss(n_nodes)
    t = np.concatenate([[0.0], 0.5 * pta.span * (x + 1)])
    weight = 0.5 * pta.span * w

    def s_n(p, n):
        q = {k: v for k, v in p.items() if k not in ("phi", "theta")}
        q.update(ra=p["phi"], dec=np.pi / 2 - p["theta"])
        s = residuals(t, q, pta.psr_ra, pta.psr_dec, nmax=n)
        if n > 1:
            s = s - residuals(t, q, pta.psr_ra, pta.psr_dec, nmax=n - 1)
        return s[:, 1:] - s[:, :1] if subtract_t0 else s[:, 1:]

    base = {k: v for k, v in src.items() if k not in ("ra", "dec")}
    base.update(phi=src["ra"], theta=np.pi / 2 - src["dec"])
    gamma = np.zeros((9, 9))
    for j, n in enumerate(harmonics):
        derivs = []
        for name in PARAMETERS:
            h = rel_step * (abs(base[name]) if name in ("zeta", "fk", "e") else max(abs(base[name]), 1.0))
            hi, lo = dict(base), dict(base)
            hi[name] += h
            lo[name] -= h
            derivs.append((s_n(hi, n) - s_n(lo, n)) / (2 * h))
        d = np.array(derivs)  # (9, n_psr, n_t)
        gamma += np.einsum("ikt,jkt,t,k->ij", d, d, weight, 2 / noise[:, j])
    return gamma


def _normalised_difference(gamma, ref):
    return np.max(np.abs(gamma - ref) / np.sqrt(np.outer(np.diag(ref), np.diag(ref))))


def test_paper_preset_matches_a_per_harmonic_brute_force_fisher(pta):
    """Paper preset (s(t0) offset subtracted per harmonic, the harmonic below 1/T counted, noise from
    bin 0): fisher_matrix equals the per-harmonic brute force to 1e-7 of sqrt(Gamma_ii Gamma_jj)."""
    src = dict(zeta=2e-10, fk=0.7 / SPAN, e=0.3, inc=1.0, psi=0.7, l0=1.9, gamma=2.4, ra=2.2, dec=0.4)
    bg = Background.from_binaries([3e-11], [1.2 / SPAN], [0.5], [0.9], SPAN, CAD)
    n = np.arange(1, n_max(src["e"]) + 1)
    n = n[np.floor(n * src["fk"] * SPAN) <= n_bins(SPAN, CAD)]  # every emitted harmonic, bin 0 included
    assert np.floor(src["fk"] * SPAN) == 0  # n = 1 lies below 1/T
    noise = 2 * CAD * pta.sigma_w[:, None] ** 2 + bg.psd(n * src["fk"])[None, :]
    ref = per_harmonic_fisher(src, pta, n, noise, subtract_t0=True)
    gamma = fisher_matrix(src, pta, bg, **CONVENTION_PRESETS["paper"])[0]
    assert _normalised_difference(gamma, ref) < 1e-7


def test_red_noise_variance_preserving_and_aliased_harmonics_match_the_brute_force(rng):
    """Corrected preset with red noise, a variance-preserving background and the harmonics above the
    last bin counted (pulsar noise only there): fisher_matrix equals the per-harmonic brute force."""
    cad = 200 * DAY  # N = 8 bins: harmonics n >= 4 of f_k T = 2.5 lie above them
    n_psr = 6
    red = np.where(np.arange(n_psr) % 2 == 0, -14.0, np.nan)
    pta = PTA(
        rng.uniform(0, 2 * np.pi, n_psr),
        np.arcsin(rng.uniform(-1, 1, n_psr)),
        SPAN,
        cad,
        1e-7,
        red_log10_A=red,
        red_gamma=np.where(np.isfinite(red), 4.0, np.nan),
    )
    src = dict(zeta=2e-10, fk=2.5 / SPAN, e=0.3, inc=1.0, psi=0.7, l0=1.9, gamma=2.4, ra=2.2, dec=0.4)
    bg = Background.from_binaries([3e-11, 5e-11], [1.3 / SPAN, 3.1 / SPAN], [0.5, 0.2], [0.9, 2.0], SPAN, cad)
    n = np.arange(1, n_max(src["e"]) + 1)
    n = n[n * src["fk"] * SPAN >= 1]
    assert n.max() * src["fk"] * SPAN > n_bins(SPAN, cad) + 1
    f = n * src["fk"]
    white = 2 * cad * pta.sigma_w[:, None] ** 2
    red_psd = np.where(np.isfinite(red)[:, None], 1e-28 / (12 * np.pi**2) * (f * YR) ** -4.0 * YR**3, 0.0)
    noise = white + red_psd + bg.psd(f, "variance_preserving")[None, :]
    ref = per_harmonic_fisher(src, pta, n, noise, subtract_t0=False)
    gamma = fisher_matrix(src, pta, bg, background_psd="variance_preserving", harmonics_above_nyquist=True)[0]
    assert _normalised_difference(gamma, ref) < 1e-7


def test_fisher_without_a_harmonic_in_band_and_near_e_one(pta, loud):
    """No harmonic in a bin: Gamma = 0 (and a NoHarmonicsWarning); e + delta_e >= 1: no e derivative."""
    with pytest.warns(NoHarmonicsWarning, match="Fisher matrix is 0"):
        gamma, names = fisher_matrix(dict(loud, fk=0.05 / SPAN, e=0.0), pta)
    assert names == PARAMETERS and np.array_equal(gamma, np.zeros((9, 9)))
    for e, rel_step in ((1 - 5e-6, 1e-5), (0.95, 0.1)):
        with pytest.raises(ValueError, match="no room for the e derivative"):
            fisher_matrix(dict(loud, e=e), pta, rel_step=rel_step)


def _correlated(pair, rho):
    """A 9 x 9 Fisher matrix: unit diagonal, the two parameters of ``pair`` correlated by rho."""
    gamma = np.eye(9)
    i, j = (PARAMETERS.index(p) for p in pair)
    gamma[i, j] = gamma[j, i] = rho
    return gamma


def test_covariance_finds_the_degeneracies_from_the_matrix():
    """Away from e = 0 and face-on, a correlation > 1 - 1e-6 with cond > 1e10 flags the degeneracy
    and fixes gamma; an unmeasured parameter (zero diagonal) is dropped and named; shape (9, 9)."""
    generic = {"e": 0.5, "inc": 1.0}
    for pair, flag in ((("l0", "gamma"), "e_degenerate"), (("psi", "gamma"), "face_on")):
        cov, cond, flags = covariance(_correlated(pair, 1 - 1e-12), generic)
        assert cov.shape == (9, 9) and cond > 1e10 and any(f.startswith(flag) for f in flags)
        assert np.isnan(cov[PARAMETERS.index("gamma")]).all()
        np.testing.assert_allclose(np.diag(cov)[[0, 1, 2]], 1.0, rtol=1e-12)
    gamma = _correlated(("l0", "gamma"), 1 - 1e-12)
    gamma[4, 4] = 0.0  # psi unmeasured
    cov, cond, flags = covariance(gamma, generic)
    assert flags[0] == "unmeasured:psi" and cond == np.inf and np.isnan(cov[4, 4])
    assert flags[1].startswith("e_degenerate") and len(flags) == 2
    with pytest.raises(ValueError, match="must be finite with a non-negative diagonal"):
        covariance(np.full((9, 9), np.nan), generic)


def test_circular_face_on_flags_name_what_was_fixed(loud, pta):
    res = fisher_errors(dict(loud, e=0.0, inc=0.0), pta)
    assert res["flags"].split(";") == [
        "unmeasured:inc",
        "e_degenerate: gamma fixed, d_l0 is the error on l0 + gamma",
        "face_on: gamma fixed, d_psi is the error on psi + gamma",
        "circular_face_on: psi fixed too, d_l0 is the error on l0 + gamma + psi",
    ]
    assert np.isnan(res["d_psi"]) and np.isfinite(res["d_l0"]) and res["cond"] == np.inf


def test_sky_area_is_the_same_in_three_parametrisations(pta):
    """Delta Omega from (phi, colatitude), (phi, latitude) and (phi, cos theta) Fisher matrices (I8)."""
    src = dict(zeta=2e-10, fk=6.2 / SPAN, e=0.3, inc=1.0, psi=0.7, l0=1.9, gamma=2.4, ra=2.2, dec=0.4)
    areas = {}
    it, ip = PARAMETERS.index("theta"), PARAMETERS.index("phi")
    for sky in ("colatitude", "latitude", "cos"):
        cov = np.linalg.inv(brute_force_fisher(src, pta, sky, dt_factor=2))
        det = np.sqrt(cov[it, it] * cov[ip, ip] - cov[it, ip] ** 2)
        factor = {"colatitude": abs(np.cos(src["dec"])), "latitude": abs(np.cos(src["dec"])), "cos": 1.0}[sky]
        areas[sky] = 2 * np.pi * factor * det * (180 / np.pi) ** 2
    ours = fisher_errors(src, pta)["sky_area_deg2"]
    for area in areas.values():
        assert area == approx(ours, rel=0.01)


def test_errors_scale_with_snr(loud, pta):
    a = fisher_errors(loud, pta)
    b = fisher_errors(dict(loud, zeta=2 * loud["zeta"]), pta)
    assert set(a) == KEYS and a["flags"] == ""
    assert b["snr"] == approx(2 * a["snr"], rel=1e-12)
    for key in ("d_zeta_rel", "d_fk_rel", "d_e", "d_inc", "d_psi", "d_l0", "d_gamma"):
        assert b[key] == approx(a[key] / 2, rel=1e-9)
    assert b["sky_area_deg2"] == approx(a["sky_area_deg2"] / 4, rel=1e-9)
    assert 1 < a["cond"] < 1e6


def test_conditional_errors(loud, pta):
    """Holding parameters known never raises an error; with all eight others known the error of
    zeta is zeta / SNR (1 / sqrt(Gamma_zz)); the reported conditional errors are the inverse of Gamma
    without the known parameter's row and column; for a circular source gamma is already fixed."""
    src = dict(loud, e=0.1, inc=0.4)
    res = fisher_errors(src, pta)
    assert 0 < res["d_zeta_rel_inc_known"] < res["d_zeta_rel"]
    assert 0 < res["d_l0_gamma_known"] < res["d_l0"]
    gamma, _ = fisher_matrix(src, pta)
    cov, _, _ = covariance(gamma, src, known=[p for p in PARAMETERS if p != "zeta"])
    assert np.sqrt(cov[0, 0]) / src["zeta"] == approx(1 / res["snr"], rel=1e-9)
    assert np.isnan(cov[1:, 1:]).all()
    for key, name, known in (("d_l0_gamma_known", "l0", "gamma"), ("d_zeta_rel_inc_known", "zeta", "inc")):
        keep = [k for k, p in enumerate(PARAMETERS) if p != known]
        sub = gamma[np.ix_(keep, keep)]
        d = np.sqrt(np.diag(sub))
        cov = np.linalg.inv(sub / np.outer(d, d)) / np.outer(d, d)
        i = keep.index(PARAMETERS.index(name))
        assert res[key] == approx(np.sqrt(cov[i, i]) / (src["zeta"] if name == "zeta" else 1.0), rel=1e-9)
    circular = fisher_errors(dict(src, e=0.0), pta)
    assert circular["d_l0_gamma_known"] == approx(circular["d_l0"], rel=1e-12)


def test_circular_and_face_on_sources_are_flagged_with_finite_errors(loud, pta):
    circular = fisher_errors(dict(loud, e=0.0), pta)
    assert "e_degenerate" in circular["flags"] and np.isnan(circular["d_gamma"])
    face_on = fisher_errors(dict(loud, inc=0.0), pta)
    assert "face_on" in face_on["flags"] and "unmeasured:inc" in face_on["flags"]
    assert np.isnan(face_on["d_gamma"]) and np.isnan(face_on["d_inc"])
    for res, measurable in (
        (circular, ("d_zeta_rel", "d_fk_rel", "d_e", "d_inc", "d_psi", "d_l0")),
        (face_on, ("d_zeta_rel", "d_fk_rel", "d_e", "d_psi", "d_l0")),
    ):
        assert all(np.isfinite(res[k]) and res[k] > 0 for k in measurable)
        assert np.isfinite(res["sky_area_deg2"]) and res["sky_area_deg2"] > 0
    # e -> 0: the reparametrised error on l0 + gamma equals the normalised pseudo-inverse's (I34)
    gamma, _ = fisher_matrix(dict(loud, e=0.0), pta)
    d = np.sqrt(np.diag(gamma))
    pinv = np.linalg.pinv(gamma / np.outer(d, d), rcond=1e-10) / np.outer(d, d)
    keep = [k for k in range(9) if PARAMETERS[k] not in ("l0", "gamma")]
    cov, _, _ = covariance(gamma, dict(loud, e=0.0))
    np.testing.assert_allclose(np.sqrt(np.diag(cov))[keep], np.sqrt(np.diag(pinv))[keep], rtol=1e-6)
    # near e = 0 the l0-gamma correlation approaches 1 and cond grows as e^-2 (I32)
    conds = [fisher_errors(dict(loud, e=e), pta)["cond"] for e in (1e-2, 1e-1)]
    assert conds[0] / conds[1] == approx(100, rel=0.2)
