"""Galaxy ingredients: GSMFs against their source tables, pair fractions, timescales, bulges."""

from importlib import resources

import numpy as np
import pytest
import yaml
from helpers import approx
from scipy.integrate import quad

from eccpta.population import galaxies as gal

LN10 = np.log(10.0)


@pytest.fixture(scope="module")
def lit():
    # Read the table independently of eccpta.population.galaxies.load_literature.
    text = resources.files("eccpta").joinpath("data/population_literature.yaml").read_text()
    return yaml.safe_load(text)


@pytest.fixture(scope="module")
def lib():
    return gal.gsmf_library()


def test_library_has_the_papers_five_gsmfs(lib):
    assert list(lib) == ["borch2006", "drory2009", "ilbert2010", "muzzin2013", "tomczak2014"]
    # not_found sources are flagged substitutes and say so
    for key in ("borch2006", "drory2009", "ilbert2010"):
        assert lib[key].status == "substitute"
        assert any(s.startswith("gsmf:") for s in lib[key].substitutes)
    assert lib["tomczak2014"].status == "verified"
    assert lib["muzzin2013"].status == "transcribed"


@pytest.mark.parametrize("kind,gtype", [("quiescent", "early"), ("starforming", "late")])
def test_tomczak_reproduces_table2_at_tabulated_points(lib, lit, kind, gtype):
    t = lit["gsmf"]["tomczak2014"]
    for zlo, zhi, lms, a1, lp1, a2, lp2 in t[f"double_{kind}"]:
        zc = 0.5 * (zlo + zhi)
        # at M = M*: Phi = ln10 e^-1 (phi1 + phi2)
        expect = LN10 * np.exp(-1.0) * (10.0**lp1 + 10.0**lp2)
        got = lib["tomczak2014"].phi(lms, zc, gtype, "best")
        assert got == approx(expect, rel=1e-12)
        # half a dex above M*
        x = 0.5
        expect = LN10 * np.exp(-(10.0**x)) * 10.0**x * (10.0 ** (lp1 + a1 * x) + 10.0 ** (lp2 + a2 * x))
        assert lib["tomczak2014"].phi(lms + x, zc, gtype) == approx(expect, rel=1e-12)


def test_muzzin_reproduces_table_values(lib, lit):
    m = lit["gsmf"]["muzzin2013"]
    for rows, gtype in ((m["starforming"], "late"), (m["quiescent"], "early")):
        for zlo, zhi, lms, p1, _a1, p2, _a2 in rows:
            expect = LN10 * np.exp(-1.0) * (p1 + p2)
            got = lib["muzzin2013"].phi(lms, 0.5 * (zlo + zhi), gtype)
            assert got == approx(expect, rel=1e-12)
    zlo, zhi, lms, p1, a1, p2, a2 = m["total_alpha_free"][-1]  # 1.0 < z < 1.5, total only
    got = lib["muzzin2013"].phi(lms, 0.5 * (zlo + zhi), "total")
    assert got == approx(LN10 * np.exp(-1.0) * p1, rel=1e-12)


def test_ilbert_slot_reproduces_ilbert2013_rows(lib, lit):
    for zc, lms, p1, _a1, p2, _a2 in lit["gsmf"]["ilbert2010"]["closest_available"]["rows"]:
        got = lib["ilbert2010"].phi(lms, zc, "total")
        assert got == approx(LN10 * np.exp(-1.0) * (p1 + p2), rel=1e-12)


def test_chen2019_and_leja2020_substitutes(lib, lit):
    c = lit["gsmf"]["substitutes"]["chen2019_redshift_schechter"]
    for z in (0.0, 0.5, 1.2):
        lphi = c["Phi0"]["median"] + c["PhiI"]["median"] * z
        got = lib["borch2006"].phi(c["log10M0"]["median"], z, "total")
        assert got == approx(LN10 * 10.0**lphi * np.exp(-1.0), rel=1e-12)
    lj = lit["gsmf"]["substitutes"]["holodeck_double_schechter_leja2020"]
    for z in (0.0, 0.7):
        ev = [np.polyval(lj[k][::-1], z) for k in ("log10_phi1", "log10_phi2", "log10_mstar")]
        got = lib["drory2009"].phi(ev[2], z, "total")
        assert got == approx(LN10 * np.exp(-1.0) * (10.0 ** ev[0] + 10.0 ** ev[1]), rel=1e-12)


def test_bell2003_local_match_below_first_bin(lib, lit):
    b = lit["gsmf"]["bell2003_local"]["all_galaxies_K_band"]
    conv = lit["eccpta_model_choices"]["bell2003_conversion"]
    h = conv["h_target"]
    lms = b["logMstar_h2"] + 2 * np.log10(1 / h) + conv["imf_offset_dex"]
    expect = LN10 * b["phi_star_h3"] * h**3 * np.exp(-1.0)
    for key in ("tomczak2014", "muzzin2013", "ilbert2010"):
        assert lib[key].phi(lms, 0.1, "total") == approx(expect, rel=1e-12)
    # the split of a total-only piece follows the Tomczak quiescent fraction
    fe = gal.early_type_fraction(lms, 0.1)
    assert lib["tomczak2014"].phi(lms, 0.1, "early") == approx(expect * fe, rel=1e-12)


def test_variants_bracket_best_and_types_add_up(lib):
    x = np.linspace(10.0, 12.5, 41)[None, :]
    z = np.linspace(0.0, 1.29, 27)[:, None]
    for g in lib.values():
        for t in ("early", "late"):
            best = g.phi(x, z, t, "best")
            assert np.all(g.phi(x, z, t, "upper") >= best)
            assert np.all(g.phi(x, z, t, "lower") <= best)
            assert np.all(best >= 0) and np.all(best[:, x[0] <= 11.5] > 0)
        tot = g.phi(x, z, "total")
        np.testing.assert_allclose(g.phi(x, z, "early") + g.phi(x, z, "late"), tot, rtol=1e-12)
    # with no parameter errors and no systematic the variants collapse onto the best fit
    d = lib["drory2009"]
    np.testing.assert_array_equal(d.phi(x, z, "late", "upper", sys_dex=0.0), d.phi(x, z, "late", "best"))
    # the systematic alone moves the upper variant
    assert np.all(d.phi(11.5, 0.5, "late", "upper") > d.phi(11.5, 0.5, "late", "best"))


def test_gsmf_bad_input(lib):
    g = lib["tomczak2014"]
    with pytest.raises(ValueError, match="variant"):
        g.phi(11.0, 0.5, "early", "median")
    with pytest.raises(ValueError, match="galaxy_type"):
        g.phi(11.0, 0.5, "spiral")
    with pytest.raises(ValueError, match="z"):
        g.phi(11.0, -0.1)
    with pytest.raises(ValueError, match="z"):
        g.phi(11.0, 2.0)  # beyond the last Tomczak bin used here
    with pytest.raises(ValueError, match="sys_dex"):
        g.phi(11.0, 0.5, sys_dex=-0.1)


@pytest.mark.parametrize("key", ["bundy2009", "deravel2009", "lopezsanjuan2012", "xu2012"])
def test_pair_fraction_integrates_to_f0_1pz_gamma(key):
    pf = gal.pair_fraction_library()[key]
    for z in (0.0, 0.4, 1.25):
        val, _ = quad(lambda q: float(pf.differential(z, q)), pf.q_min, 1.0, epsabs=0, epsrel=1e-12)
        assert val == approx(pf.f0 * (1 + z) ** pf.gamma, rel=1e-10)
    assert pf.differential(0.5, 0.5 * pf.q_min) == 0.0
    assert pf.differential(0.5, 1.5) == 0.0


def test_pair_fraction_values_from_table(lit):
    ch = lit["eccpta_model_choices"]["pair_fraction_slots"]
    lib = gal.pair_fraction_library()
    assert lib["xu2012"].gamma == lit["pair_fraction"]["xu2012"]["m"]["value"]
    assert lib["deravel2009"].gamma == lit["pair_fraction"]["deravel2009"]["m_all"]["value"]
    assert lib["bundy2009"].f0 == lit["pair_fraction"]["bundy2009"]["f_pair_typical"]
    # de Ravel f0: the fit passes between the two abstract fractions (geometric mean)
    (z1, f1), (z2, f2) = ch["deravel2009"]["f0_fit_points"]["value"]
    pf = lib["deravel2009"]
    r1, r2 = pf.fraction(z1) / f1, pf.fraction(z2) / f2
    assert r1 * r2 == approx(1.0, rel=1e-12)
    for p in lib.values():
        assert p.q_min == ch["q_min"]["value"]
        assert any(s.startswith("pair_q_min") for s in p.substitutes)


def test_man2012_fills_exactly_the_substituted_pair_fraction_values(lit):
    """pair_fraction_substitutes = man2012: every substituted f0 and gamma becomes Man et al. 2012's
    (f0 0.07, gamma 0.6), the values the sources give stay, and a model key with the slot
    ``<slot>~man2012`` round-trips to the same ingredients."""
    from eccpta.population.merger_rate import PopulationModel

    man = lit["pair_fraction"]["substitutes"]["man2012_abstract"]
    mundy, alt = gal.pair_fraction_library(), gal.pair_fraction_library("man2012")
    assert set(alt) == {"bundy2009~man2012", "deravel2009", "lopezsanjuan2012~man2012", "xu2012~man2012"}
    assert alt["bundy2009~man2012"].gamma == man["gamma"]["value"] == 0.6
    assert alt["bundy2009~man2012"].f0 == mundy["bundy2009"].f0  # Bundy's f0 is its own
    for slot in ("lopezsanjuan2012", "xu2012"):
        assert alt[f"{slot}~man2012"].f0 == man["f0"]["value"] == 0.07
        assert alt[f"{slot}~man2012"].gamma == mundy[slot].gamma  # the slope is the source's
        assert "pair_f0:0.07(man2012)" in alt[f"{slot}~man2012"].substitutes
    assert alt["deravel2009"] == mundy["deravel2009"]  # nothing substituted but q_min
    key = "tomczak2014.best+xu2012~man2012+lotz2010+kormendy_ho_2013"
    model = PopulationModel.from_key(key)
    assert model.key == key and model.ingredients[1] == alt["xu2012~man2012"]
    assert gal.find_pair_fraction("xu2012") == mundy["xu2012"]
    with pytest.raises(ValueError, match="pair_fraction must be one of"):
        gal.find_pair_fraction("xu2012~mundy2017")
    with pytest.raises(ValueError, match="substitutes"):
        gal.pair_fraction_library("chen2019")


def test_chen2019_local_gsmf_replaces_exactly_the_z_below_the_first_bin(lit):
    """local_gsmf = chen2019: the binned surveys' z < 0.2 becomes Chen et al. 2019 at its median
    parameters (every variant: only the systematic moves it, as for Bell 2003); z >= 0.2 and the
    two slots with no local piece are unchanged; the keys round-trip."""
    from eccpta.population.merger_rate import PopulationModel

    base, alt = gal.gsmf_library(), gal.gsmf_library("chen2019")
    assert list(alt) == ["borch2006", "drory2009"] + [
        f"{k}~local_chen2019" for k in ("ilbert2010", "muzzin2013", "tomczak2014")
    ]
    c = lit["gsmf"]["substitutes"]["chen2019_redshift_schechter"]
    log_m = np.array([9.5, 10.5, 11.0, 11.6])
    for slot in ("ilbert2010", "muzzin2013", "tomczak2014"):
        g, g0 = alt[f"{slot}~local_chen2019"], base[slot]
        for z in (0.0, 0.1, 0.19):
            log_phi = c["Phi0"]["median"] + c["PhiI"]["median"] * z
            alpha = c["alpha0"]["median"] + c["alphaI"]["median"] * z
            x = 10.0 ** (log_m - c["log10M0"]["median"])
            direct = np.log(10.0) * 10.0**log_phi * x ** (1.0 + alpha) * np.exp(-x)
            assert g.phi(log_m, z) == approx(direct, rel=1e-12)
            for v in ("upper", "lower"):  # the 0.1 dex systematic only
                shifted = [
                    gal.double_schechter(log_m - s, c["log10M0"]["median"], log_phi, alpha) for s in (-0.1, 0, 0.1)
                ]
                want = np.max(shifted, axis=0) if v == "upper" else np.min(shifted, axis=0)
                assert g.phi(log_m, z, variant=v) == approx(want, rel=1e-12)
        for z in (0.2, 0.5, 1.0):
            for v in gal.VARIANTS:
                np.testing.assert_array_equal(g.phi(log_m, z, "early", v), g0.phi(log_m, z, "early", v))
        assert "local_gsmf(z<0.2):chen2019_median" in g.substitutes
        assert not any("bell2003" in s for s in g.substitutes)
    for slot in ("borch2006", "drory2009"):
        assert (alt[slot].used, alt[slot].substitutes) == (base[slot].used, base[slot].substitutes)
        for v in gal.VARIANTS:
            np.testing.assert_array_equal(alt[slot].phi(log_m, 0.1, "late", v), base[slot].phi(log_m, 0.1, "late", v))
    key = "muzzin2013~local_chen2019.upper+xu2012+lotz2010+kormendy_ho_2013"
    model = PopulationModel.from_key(key)
    assert model.key == key and model.ingredients[0] is alt["muzzin2013~local_chen2019"]
    assert gal.find_gsmf("muzzin2013") is base["muzzin2013"]
    with pytest.raises(ValueError, match="gsmf must be one of"):
        gal.find_gsmf("borch2006~local_chen2019")
    with pytest.raises(ValueError, match="local GSMF"):
        gal.gsmf_library("bell2003_local")


def test_pair_fraction_bad_input():
    with pytest.raises(ValueError, match="q_min"):
        gal.PairFraction("x", 0.02, 1.0, 1.5)
    with pytest.raises(ValueError, match="f0"):
        gal.PairFraction("x", 0.0, 1.0, 0.25)
    pf = gal.pair_fraction_library()["xu2012"]
    with pytest.raises(ValueError, match="q_star"):
        pf.differential(0.5, 0.0)


def test_merger_timescales(lit):
    lib = gal.merger_timescale_library()
    kw = lib["kitzbichler_white_2008"]
    h = lit["cosmology"]["h"]
    assert kw.tau_gyr(0.3, np.log10(3e10 / h), 0.5) == approx(1.1, rel=1e-12)
    assert kw.tau_gyr(0.3, np.log10(3e11 / h), 0.5) == approx(1.1 * 10**-0.3, rel=1e-12)
    lz = lib["lotz2010"]
    assert lz.tau_gyr(0.0, 11.0, 0.3) == approx(0.55, rel=1e-12)
    assert lz.tau_gyr(3.0, 11.0, 0.3) == approx(0.275, rel=1e-12)
    with pytest.raises(ValueError, match="q_star"):
        lz.tau_gyr(0.0, 11.0, -1.0)


def test_bulge_fractions():
    fb, w = gal.bulge_fraction_nodes([10.5, 11.0, 11.01], "early")
    np.testing.assert_array_equal(fb[:, 0], [0.5, 0.5, 1.0])
    assert w.tolist() == [1.0]
    fb, w = gal.bulge_fraction_nodes(11.0, "late", 6)
    assert w.sum() == approx(1.0)
    assert np.all((fb >= 0.1) & (fb <= 0.3))
    # uniform on [0.1, 0.3]: mean 0.2 and second moment (0.3^3 - 0.1^3) / (3 * 0.2)
    assert np.dot(w, fb) == approx(0.2, rel=1e-12)
    assert np.dot(w, fb**2) == approx((0.3**3 - 0.1**3) / 0.6, rel=1e-12)
    with pytest.raises(ValueError, match="galaxy_type"):
        gal.bulge_fraction_nodes(11.0, "lenticular")
    with pytest.raises(ValueError, match="n_nodes"):
        gal.bulge_fraction_nodes(11.0, "late", 0)
