"""Sky convention and antenna patterns: identities I5-I7 and I8b."""

import numpy as np
from helpers import approx

from eccpta.signal.geometry import antenna_patterns, polarisation_basis, unit_vector


def paper_latitude_vectors(lat, phi, psi):
    """The paper's n, u, v (latitude form) with the u_x misprint corrected (docs/equations.md §3)."""
    st, ct, sp, cp, ss, cs = np.sin(lat), np.cos(lat), np.sin(phi), np.cos(phi), np.sin(psi), np.cos(psi)
    n = np.array([ct * cp, ct * sp, st])
    u = np.array([cs * st * cp - ss * sp, cs * st * sp + ss * cp, -cs * ct])
    v = np.array([ss * st * cp + cs * sp, ss * st * sp - cs * cp, -ss * ct])
    return n, u, v


def test_basis_is_orthonormal(rng):
    """I5: {n, u, v} orthonormal with v = u x n, over random angles."""
    for ra, dec, psi in zip(
        rng.uniform(0, 2 * np.pi, 200), np.arcsin(rng.uniform(-1, 1, 200)), rng.uniform(0, np.pi, 200)
    ):
        n, u, v = polarisation_basis(ra, dec, psi)
        gram = np.array([n, u, v]) @ np.array([n, u, v]).T
        np.testing.assert_allclose(gram, np.eye(3), atol=1e-12)
        np.testing.assert_allclose(np.cross(u, n), v, atol=1e-12)


def test_printed_u_is_not_orthogonal():
    """I5: with the paper's printed u_x (-sin psi cos(lat) where -sin psi sin(phi) belongs) u differs from
    polarisation_basis's u in x only, by sin psi (sin phi - cos lat), so u.n = that times n_x, O(0.3)."""
    phi = 0.7
    dots, expected = [], []
    for lat in np.linspace(-1.5, 1.5, 31):
        for psi in np.linspace(0, np.pi, 31):
            n, u, _ = polarisation_basis(phi, lat, psi)
            printed = u.copy()
            printed[0] = np.cos(psi) * np.sin(lat) * np.cos(phi) - np.sin(psi) * np.cos(lat)
            dots.append(printed @ n)
            expected.append(np.sin(psi) * (np.sin(phi) - np.cos(lat)) * np.cos(lat) * np.cos(phi))
    np.testing.assert_allclose(dots, expected, rtol=0, atol=1e-12)
    assert np.max(np.abs(dots)) > 0.25


def test_colatitude_vectors_equal_corrected_paper_vectors(rng):
    """I6: our colatitude basis equals the paper's latitude form at theta_lat = DEC."""
    for ra, dec, psi in zip(
        rng.uniform(0, 2 * np.pi, 50), np.arcsin(rng.uniform(-1, 1, 50)), rng.uniform(0, np.pi, 50)
    ):
        ours = polarisation_basis(ra, dec, psi)
        for a, b in zip(ours, paper_latitude_vectors(dec, ra, psi)):
            np.testing.assert_allclose(a, b, atol=1e-12)
        np.testing.assert_allclose(ours[0], unit_vector(ra, dec), atol=1e-15)


def test_sky_averages_of_patterns(rng):
    """I7: <F+^2> = <Fx^2> = 1/6, <F+ Fx> = 0 over isotropic sources and psi (MC, 4e5 draws)."""
    m = 400_000
    p = unit_vector(rng.uniform(0, 2 * np.pi, m), np.arcsin(rng.uniform(-1, 1, m)))
    fp, fx = antenna_patterns(0.3, 0.2, 0.0, p)  # isotropic pulsars = isotropic sources
    rot = rng.uniform(0, np.pi, m)  # random psi: rotate (F+, Fx) by 2 psi
    fp, fx = fp * np.cos(2 * rot) + fx * np.sin(2 * rot), -fp * np.sin(2 * rot) + fx * np.cos(2 * rot)
    assert np.mean(fp**2) == approx(1 / 6, abs=1.5e-3)
    assert np.mean(fx**2) == approx(1 / 6, abs=1.5e-3)
    assert np.mean(fp * fx) == approx(0, abs=1.5e-3)


def test_patterns_rotate_with_psi(rng):
    """Spin 2: psi -> psi + pi leaves F unchanged; psi -> psi + pi/4 maps (F+, Fx) to (-Fx, F+)."""
    p = unit_vector(rng.uniform(0, 2 * np.pi, 30), np.arcsin(rng.uniform(-1, 1, 30)))
    fp, fx = antenna_patterns(1.0, 0.4, 0.3, p)
    fp2, fx2 = antenna_patterns(1.0, 0.4, 0.3 + np.pi, p)
    np.testing.assert_allclose([fp2, fx2], [fp, fx], atol=1e-12)
    fp4, fx4 = antenna_patterns(1.0, 0.4, 0.3 + np.pi / 4, p)
    np.testing.assert_allclose(fp4, -fx, atol=1e-12)
    np.testing.assert_allclose(fx4, fp, atol=1e-12)


def test_exact_form_of_patterns(rng):
    """I7 exact form: F+^2 + Fx^2 = (1 + cos mu)^2 / 4, mu the source-pulsar angle."""
    p = unit_vector(rng.uniform(0, 2 * np.pi, 100), np.arcsin(rng.uniform(-1, 1, 100)))
    fp, fx = antenna_patterns(2.0, -0.3, 1.1, p)
    cos_mu = p @ unit_vector(2.0, -0.3)
    np.testing.assert_allclose(fp**2 + fx**2, (1 + cos_mu) ** 2 / 4, rtol=1e-10)


def test_pulsar_at_source_position_is_finite():
    """I8b: a pulsar at the source position gives finite, non-NaN patterns."""
    ra, dec = 1.2, 0.4
    p = np.array([unit_vector(ra, dec), unit_vector(ra + 1e-9, dec), unit_vector(ra + np.pi, -dec)])
    with np.errstate(all="raise"):
        fp, fx = antenna_patterns(ra, dec, 0.7, p)
    assert np.all(np.isfinite(fp)) and np.all(np.isfinite(fx))
    assert fp[0] == 0.0 and fx[0] == 0.0
    assert abs(fp[1]) <= 1 and abs(fx[1]) <= 1


def test_patterns_vectorise_over_sources(rng):
    p = unit_vector(rng.uniform(0, 2 * np.pi, 9), np.arcsin(rng.uniform(-1, 1, 9)))
    ra, dec, psi = rng.uniform(0, 2 * np.pi, 5), np.arcsin(rng.uniform(-1, 1, 5)), rng.uniform(0, np.pi, 5)
    fp, fx = antenna_patterns(ra, dec, psi, p)
    assert fp.shape == (5, 9)
    for i in range(5):
        fp1, fx1 = antenna_patterns(ra[i], dec[i], psi[i], p)
        np.testing.assert_allclose(fp[i], fp1, rtol=1e-14, atol=1e-15)
        np.testing.assert_allclose(fx[i], fx1, rtol=1e-14, atol=1e-15)


def test_one_source_basis_is_bit_for_bit_that_of_a_batch():
    """The scalar path of polarisation_basis performs the array path's operations: the same bits."""
    rng = np.random.default_rng(4)
    ra, dec, psi = rng.uniform([0, -1.5, 0], [2 * np.pi, 1.5, np.pi], (200, 3)).T
    batch = polarisation_basis(ra, dec, psi)
    for k in range(ra.size):
        for one, many in zip(polarisation_basis(float(ra[k]), float(dec[k]), float(psi[k])), batch, strict=True):
            np.testing.assert_array_equal(one, many[k])
