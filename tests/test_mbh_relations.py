"""MBH-bulge relations and the scatter kernels."""

import numpy as np
import pytest
from helpers import approx

from eccpta.population import galaxies as gal
from eccpta.population import mbh_relations as mr


@pytest.fixture(scope="module")
def lib():
    return mr.mbh_relation_library()


def test_library_values_from_table(lib):
    lit = gal.load_literature()["mbh_bulge"]
    assert list(lib) == ["kormendy_ho_2013", "mcconnell_ma_2013", "graham_scott_2013"]
    for key in ("kormendy_ho_2013", "mcconnell_ma_2013"):
        r = lib[key]
        assert (r.alpha, r.beta, r.scatter_dex) == (lit[key]["alpha"], lit[key]["beta"], lit[key]["scatter_dex"])
    assert lib["graham_scott_2013"].status == "substitute"
    assert lib["graham_scott_2013"].substitutes


@pytest.mark.parametrize("key", ["kormendy_ho_2013", "mcconnell_ma_2013"])
def test_zero_scatter_maps_bulge_to_mbh_exactly(lib, key):
    r = lib[key]
    lb = np.array([9.0, 10.0, 11.0, 11.7, 12.3])
    np.testing.assert_array_equal(r.log10_mbh(lb, 0.0), r.alpha + r.beta * (lb - 11.0))
    assert r.log10_mbh(11.0) == r.alpha


def test_bent_relation_branches(lib):
    r = lib["graham_scott_2013"]
    lb = np.array([9.0, 10.0, 11.5, 12.0])
    steep = 8.38 + 1.92 * (lb - np.log10(7e10))
    linear = np.log10(0.0036) + lb
    np.testing.assert_allclose(r.log10_mbh(lb), np.minimum(steep, linear), rtol=0, atol=1e-12)
    # steep below the crossing, linear above; the crossing is near 7.4e10 Msun
    x = (8.38 - 1.92 * np.log10(7e10) - np.log10(0.0036)) / (1 - 1.92)
    assert 10.8 < x < 10.95
    assert r.log10_mbh(x - 0.5) == approx(8.38 + 1.92 * (x - 0.5 - np.log10(7e10)))
    assert r.log10_mbh(x + 0.5) == approx(np.log10(0.0036) + x + 0.5)


def test_zero_scatter_kernel_keeps_mass_and_mean():
    y = np.linspace(5.0, 10.0, 201)
    dy = y[1] - y[0]
    mu = np.array([6.0, 7.3141, 8.00001, 9.987])
    k = mr.log_mass_kernel(y, mu, 0.0)
    np.testing.assert_allclose(k.sum(-1) * dy, 1.0, rtol=1e-13)
    np.testing.assert_allclose((k * y).sum(-1) * dy, mu, rtol=0, atol=1e-12)
    # on a node the whole mass sits on that node
    assert k[0, 40] * dy == approx(1.0)


def test_scatter_kernel_moments():
    y = np.arange(3.0, 12.0, 0.02)
    dy = y[1] - y[0]
    k = mr.log_mass_kernel(y, 7.77, 0.3)
    assert k.sum() * dy == approx(1.0, abs=1e-12)
    mean = (k * y).sum() * dy
    assert mean == approx(7.77, abs=1e-10)
    var = (k * (y - mean) ** 2).sum() * dy
    assert var == approx(0.3**2 + dy**2 / 12, rel=1e-6)


def test_mbh_mass_kernel_zero_scatter_early_type(lib):
    r = lib["mcconnell_ma_2013"].with_scatter(0.0)
    y = np.arange(4.0, 11.0, 0.01)
    dy = y[1] - y[0]
    lm = np.array([10.3, 10.9, 11.2, 11.8])
    k = mr.mbh_mass_kernel(r, y, lm, "early")
    fb = np.where(lm > 11.0, 1.0, 0.5)
    np.testing.assert_allclose((k * y).sum(-1) * dy, r.alpha + r.beta * (lm + np.log10(fb) - 11), rtol=0, atol=1e-12)
    # late type: the mean over the uniform bulge fraction
    kl = mr.mbh_mass_kernel(r, y, lm, "late", 8)
    fbn, w = gal.bulge_fraction_nodes(lm, "late", 8)
    expect = (w * (r.alpha + r.beta * (lm[:, None] + np.log10(fbn) - 11))).sum(-1)
    np.testing.assert_allclose((kl * y).sum(-1) * dy, expect, rtol=0, atol=1e-12)


def test_bad_input(lib):
    with pytest.raises(ValueError, match="sigma"):
        mr.log_mass_kernel(np.linspace(0, 1, 11), 0.5, -0.1)
    with pytest.raises(ValueError, match="y_grid"):
        mr.log_mass_kernel(np.array([0.0, 0.1, 0.3]), 0.1, 0.1)
    with pytest.raises(ValueError, match="scatter_dex"):
        mr.MBHBulgeRelation("x", 8.0, 1.0, -0.2)
    with pytest.raises(ValueError, match="beta"):
        mr.MBHBulgeRelation("x", 8.0, 0.0, 0.2)
