"""Frequency drift and pericentre precession during the observation (eccpta.population.diagnostics):
D_f against the orbital-evolution rates, gamma'' as the time derivative of gamma' along the
GW-driven orbit, its circular limit = the paper's printed form, and the paper's shortfall."""

import numpy as np
import pytest

from eccpta.constants import MSUN, YR, G
from eccpta.constants import C as C_LIGHT
from eccpta.population.diagnostics import (
    frequency_drift,
    observed_gw_rates,
    precession_acceleration,
    precession_drift,
    precession_rate,
    total_mass,
)
from eccpta.population.evolution import chirp_mass, gw_rates

MC = np.array([3e8, 1e9, 5e9])
Q = np.array([0.2, 0.5, 1.0])
Z = np.array([0.05, 0.5, 1.2])
FK = np.array([2e-9, 1e-8, 3e-8])
T = 30 * YR


def test_total_mass_inverts_the_chirp_mass():
    """M = Mc (1+q)^(6/5)/q^(3/5) is the inverse of evolution.chirp_mass, symmetric in q <-> 1/q."""
    np.testing.assert_allclose(chirp_mass(total_mass(MC, Q), Q), MC, rtol=1e-12)
    np.testing.assert_allclose(total_mass(MC, Q), total_mass(MC, 1 / Q), rtol=1e-12)


@pytest.mark.parametrize("e", [0.0, 0.3, 0.9])
def test_rates_are_the_evolution_rates_in_the_observer_frame(e):
    """df_k/dt = df_k,r/dt_r / (1+z)^2 and de/dt = de/dt_r / (1+z) of evolution.gw_rates at
    f_k,r = (1+z) f_k; so D_f = (df_k/dt) T^2."""
    dfdt_r, dedt_r = gw_rates(FK * (1 + Z), e, total_mass(MC, Q), Q)
    dfdt, dedt = observed_gw_rates(MC, Z, FK, e)
    np.testing.assert_allclose(dfdt, dfdt_r / (1 + Z) ** 2, rtol=1e-12)
    np.testing.assert_allclose(dedt, dedt_r / (1 + Z), rtol=1e-12, atol=0)
    np.testing.assert_allclose(frequency_drift(MC, Z, FK, e, T), dfdt_r / (1 + Z) ** 2 * T**2, rtol=1e-12)


@pytest.mark.parametrize("e", [0.0, 0.3, 0.6, 0.9])
def test_full_gamma_ddot_is_the_time_derivative_of_gamma_dot(e):
    """gamma'' (full) = d(gamma')/dt by a central difference along the GW-driven (f_k, e) of
    evolution.gw_rates (observer frame); the paper's form fails it once e > 0."""
    m = total_mass(MC, Q)
    dfdt_r, dedt_r = gw_rates(FK * (1 + Z), e, m, Q)
    dfdt, dedt = dfdt_r / (1 + Z) ** 2, dedt_r / (1 + Z)
    h = 1e-5 * FK / dfdt  # a 1e-5 relative change of f_k
    numeric = (
        precession_rate(MC, Q, Z, FK + dfdt * h, e + dedt * h) - precession_rate(MC, Q, Z, FK - dfdt * h, e - dedt * h)
    ) / (2 * h)
    np.testing.assert_allclose(precession_acceleration(MC, Q, Z, FK, e), numeric, rtol=1e-7)
    if e > 0:
        assert np.all(np.abs(precession_acceleration(MC, Q, Z, FK, e, form="paper") / numeric - 1) > 0.3)


def test_circular_limit_is_the_papers_printed_form():
    """At e = 0 the full gamma'' equals 96 (2 pi)^(13/3) M_z^(2/3) Mc_z^(5/3) G^(7/3) f_k^(13/3) / c^7."""
    m_z, mc_z = total_mass(MC, Q) * MSUN * (1 + Z), MC * MSUN * (1 + Z)
    printed = (
        96 * (2 * np.pi) ** (13 / 3) * m_z ** (2 / 3) * mc_z ** (5 / 3) * G ** (7 / 3) * FK ** (13 / 3) / C_LIGHT**7
    )
    np.testing.assert_allclose(precession_acceleration(MC, Q, Z, FK, 0.0), printed, rtol=1e-12)
    np.testing.assert_allclose(precession_acceleration(MC, Q, Z, FK, 0.0, form="paper"), printed, rtol=1e-12)


@pytest.mark.parametrize("e, ratio", [(0.3, 1.61), (0.6, 7.74), (0.9, 789.0)])
def test_papers_form_is_low_by_a_function_of_e(e, ratio):
    """full / paper = F(e) - e G(e)/(240 (1 - e^2)): 1.61, 7.74, 789 at e = 0.3, 0.6, 0.9, for any binary."""
    full = precession_acceleration(MC, Q, Z, FK, e)
    paper = precession_acceleration(MC, Q, Z, FK, e, form="paper")
    np.testing.assert_allclose(full / paper, ratio, rtol=5e-3)
    assert np.ptp(full / paper) < 1e-12 * ratio


def test_drifts_broadcast_and_the_form_switch():
    """D_gamma = gamma'' T^2 in either form; arguments broadcast; an unknown form is an error."""
    e = np.array([0.0, 0.2, 0.5, 0.8])
    d = precession_drift(MC[:, None], Q[:, None], Z[:, None], FK[:, None], e, T)
    assert d.shape == (3, 4)
    for form in ("full", "paper"):
        np.testing.assert_allclose(
            precession_drift(MC, Q, Z, FK, 0.5, T, form=form),
            precession_acceleration(MC, Q, Z, FK, 0.5, form=form) * T**2,
            rtol=1e-12,
        )
    assert frequency_drift(MC[:, None], Z[:, None], FK[:, None], e, T).shape == (3, 4)
    with pytest.raises(ValueError, match="form"):
        precession_acceleration(MC, Q, Z, FK, 0.5, form="printed")
    with pytest.raises(ValueError, match="e must"):
        frequency_drift(MC, Z, FK, 1.0, T)
    with pytest.raises(ValueError, match="z must"):
        precession_rate(MC, Q, -0.1, FK, 0.5)
