"""Our source parameters in other codes (docs/equations.md §11): enterprise_extensions' eccentric residuals and
holodeck's single-source SNR reproduced from our parameters (optional extra ``peers``)."""

import numpy as np
import pytest
from helpers import approx

from eccpta.arrays.pta import PTA
from eccpta.constants import DAY, YR
from eccpta.signal.harmonics import n_max
from eccpta.signal.waveform import residuals
from eccpta.snr import snr

SPAN, CAD = 10 * YR, 14 * DAY


def pulsars(n=6, seed=2):
    rng = np.random.default_rng(seed)
    ra, dec = rng.uniform(0, 2 * np.pi, n), np.arcsin(rng.uniform(-1, 1, n))
    return PTA(ra, dec, SPAN, CAD, rng.uniform(1e-7, 3e-7, n))


@pytest.mark.parametrize("e", [0.0, 0.3, 0.7])
@pytest.mark.parametrize("psi,l0,gamma", [(0.4, 2.3, 0.8), (2.9, 5.1, -1.2)])
def test_enterprise_extensions_eccentric_residuals(e, psi, l0, gamma):
    deterministic = pytest.importorskip(
        "enterprise_extensions.deterministic", reason="enterprise_extensions is an optional extra: 'eccpta[peers]'"
    )
    src = dict(zeta=3e-12, fk=4e-9, e=e, inc=1.1, psi=psi, l0=l0, gamma=gamma, ra=4.0, dec=-0.5)
    pta = pulsars()
    t = np.linspace(0, SPAN, 400)
    nmax = int(n_max(e))
    ours = residuals(t, src, pta.psr_ra, pta.psr_dec, nmax=nmax)
    for k in range(pta.n_psr):
        theirs = deterministic.compute_eccentric_residuals(
            toas=t,
            theta=np.pi / 2 - pta.psr_dec[k],
            phi=pta.psr_ra[k],
            cos_gwtheta=np.sin(src["dec"]),
            gwphi=src["ra"],
            log10_mc=-6.0,  # enters only the periastron advance gammadot (negligible here); the amplitude is log10_h
            log10_dist=0.0,
            log10_h=np.log10(2 * src["zeta"] * (2 * np.pi * src["fk"]) ** (2 / 3)),
            log10_F=np.log10(src["fk"]),
            cos_inc=np.cos(src["inc"]),
            psi=src["psi"],
            gamma0=src["gamma"],
            e0=src["e"],
            l0=src["l0"],
            q=1.0,
            nmax=nmax + 1,  # harmonics 1..nmax - 1
            tref=0.0,
        )
        assert theirs == approx(ours[k], 1e-9, abs=1e-9 * np.abs(ours[k]).max())


def holodeck_snr(src, pta):
    """holodeck's single-source SNR (detstats._snr_ss_5dim) of a circular source, in our parameters:
    theta = pi/2 - dec, phi = ra, xi = -psi, A = 2 zeta (pi f_gw)^(2/3), f_gw = 2 f_k, Phi_0 = 2 (l0 + gamma)."""
    detstats = pytest.importorskip("holodeck.detstats", reason="holodeck is an optional extra: 'eccpta[peers]'")

    def cube(x):
        return np.full((1, 1, 1), float(x))

    fgw = 2 * src["fk"]
    theta, phi, xi = cube(np.pi / 2 - src["dec"]), cube(src["ra"]), cube(-src["psi"])
    m_hat = detstats._m_unitary_vector(theta, phi, xi)
    n_hat = detstats._n_unitary_vector(theta, phi, xi)
    omega_hat = detstats._Omega_unitary_vector(theta, phi)
    fplus, fcross = detstats._antenna_pattern_functions(
        m_hat, n_hat, omega_hat, detstats._pi_unitary_vector(pta.psr_ra, np.pi / 2 - pta.psr_dec)
    )
    noise = pta.noise_psd([fgw])[:, :, None, None]  # (P, F, R, L)
    amp = cube(2 * src["zeta"] * (np.pi * fgw) ** (2 / 3))
    phase = cube(2 * (src["l0"] + src["gamma"]))
    out = detstats._snr_ss_5dim(amp, fplus, fcross, cube(src["inc"]), pta.span, phase, noise, np.array([fgw]))
    return float(out.ravel()[0])


def offset_snr2_from(src, pta, start):
    """sum_k (2 / S_k) int_start^T (s_k(t) - s_k(0))^2 dt by Gauss-Legendre quadrature of our residuals (circular:
    only n = 2)."""
    x, w = np.polynomial.legendre.leggauss(600)
    t = 0.5 * (pta.span - start) * (x + 1) + start
    s = residuals(t, src, pta.psr_ra, pta.psr_dec, nmax=2) - residuals(
        np.zeros(1), src, pta.psr_ra, pta.psr_dec, nmax=2
    )
    return float(np.sum(2 / pta.white_psd[:, None] * s**2 * w * 0.5 * (pta.span - start)))


@pytest.mark.parametrize("fk_t", [0.7, 3.3, 12.1])
@pytest.mark.parametrize("psi,l0,gamma", [(0.4, 2.3, -2.3), (2.9, 0.3, 1.9), (1.2, 5.0, 0.4)])
def test_holodeck_single_source_snr_edge_on(fk_t, psi, l0, gamma):
    """Edge-on (b = -2 cos i = 0) holodeck's closed form is the integral of the offset-subtracted residual
    over the GW phase from 0 to Phi_0 + 2 pi f T, i.e. from t = -Phi_0 / (2 pi f_gw) in our time: exactly
    our SNR with the s(t0) offset when Phi_0 = 0."""
    pta = pulsars()
    src = dict(zeta=3e-12, fk=fk_t / SPAN, e=0.0, inc=np.pi / 2, psi=psi, l0=l0, gamma=gamma, ra=4.0, dec=-0.5)
    theirs = holodeck_snr(src, pta)
    start = -2 * (l0 + gamma) / (2 * np.pi * 2 * src["fk"])
    assert theirs**2 == approx(offset_snr2_from(src, pta, start), 1e-9)
    if l0 + gamma == 0:
        assert theirs == approx(snr(src, pta, subtract_t0=True, harmonics_below_band=True), 1e-9)


@pytest.mark.parametrize("psi,l0,gamma", [(0.4, 2.3, -2.3), (2.9, 0.3, 1.9)])
def test_holodeck_single_source_snr_any_inclination(psi, l0, gamma):
    """At any inclination holodeck's cross term differs from the exact integral by O(1 / (2 pi f T)): for
    f_k T = 12.1 its SNR^2 is the same integral to 5e-4."""
    pta = pulsars()
    src = dict(zeta=3e-12, fk=12.1 / SPAN, e=0.0, inc=1.1, psi=psi, l0=l0, gamma=gamma, ra=4.0, dec=-0.5)
    start = -2 * (l0 + gamma) / (2 * np.pi * 2 * src["fk"])
    assert holodeck_snr(src, pta) ** 2 == approx(offset_snr2_from(src, pta, start), 5e-4)
