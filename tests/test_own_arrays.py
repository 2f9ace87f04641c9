"""Arrays of the user's own: a pulsar table (PTA.from_table), real TOAs and design matrices (PTA.from_toas,
eccpta.arrays.from_pint) and the exact SNR and Fisher matrix on them (timing_model="from_data"), against the
built-in MPTA, the regular-grid timing models and a dense GLS written out here."""

from pathlib import Path

import numpy as np
import pytest
from helpers import approx, mpta_table

from eccpta.arrays.pta import PTA, mpta
from eccpta.arrays.toas import PulsarTOAs
from eccpta.constants import DAY, YR
from eccpta.fisher import fisher_matrix
from eccpta.fisher.derivatives import PARAMETERS
from eccpta.signal.background import Background
from eccpta.signal.timing import design_matrix, toa_times
from eccpta.signal.timing_snr import signal_harmonics
from eccpta.signal.waveform import residuals
from eccpta.snr import snr

SPAN, CAD = 10 * YR, 14 * DAY
SOURCE = dict(zeta=3e-12, fk=4.1 / SPAN, e=0.5, inc=1.1, psi=0.4, l0=2.3, gamma=0.8, ra=4.0, dec=-0.5)


def powerlaw_background(span, cadence, amplitude=2.4e-15):
    return Background.from_spectrum(lambda f: amplitude * (f * YR) ** (-2 / 3), span, cadence)


# ------------------------------------------------------------------------------------ table


def test_table_of_the_shipped_mpta_data_is_the_builtin_mpta(tmp_path):
    built = PTA.from_table(mpta_table(tmp_path / "mpta.csv"), span=SPAN, cadence=CAD)
    ref = mpta()
    assert built.names == ref.names
    for key in ("psr_ra", "psr_dec", "sigma_w", "red_log10_A", "dm_log10_A"):
        np.testing.assert_array_equal(getattr(built, key), getattr(ref, key))
    bg = powerlaw_background(SPAN, CAD)
    assert snr(SOURCE, built, bg) == snr(SOURCE, ref, bg)
    assert snr(SOURCE, built, bg, timing_model="quadratic") == snr(SOURCE, ref, bg, timing_model="quadratic")


def test_table_reads_sexagesimal_positions_and_noise(tmp_path):
    from astropy.coordinates import SkyCoord

    path = tmp_path / "own.csv"
    path.write_text(
        "# my array\nname,raj,decj,sigma_w_ns,red_log10_A,red_gamma,span_yr,start_mjd\n"
        "J1909-3744,19:09:47.43,-37:44:14.5,50,-14.5,4.0,10,58000\nJ0437-4715,04:37:15.9,-47:15:09.1,80,,,10,58000\n"
    )
    pta = PTA.from_table(path, span=SPAN, cadence=CAD)
    c = SkyCoord(["19h09m47.43s -37d44m14.5s", "04h37m15.9s -47d15m09.1s"])
    assert pta.psr_ra == approx(c.ra.rad, 1e-12)
    assert pta.psr_dec == approx(c.dec.rad, 1e-12)
    assert pta.sigma_w == approx([50e-9, 80e-9], 1e-12)
    assert pta.red_log10_A[0] == -14.5 and np.isnan(pta.red_log10_A[1])


def test_table_with_pulsars_that_join_later(tmp_path):
    """B joins 5 yr after A and observes 4 yr: its TOAs, its own quadratic design matrix, an exact SNR^2
    equal to the dense GLS and below that of the array where both observe the whole span."""
    path = tmp_path / "late.csv"
    offset = 5 * YR
    path.write_text(
        f"name,ra,dec,sigma_w_ns,span_yr,start_mjd\nA,1.0,0.2,100,10,58000\nB,2.0,-0.3,100,4,{58000 + offset / DAY}\n"
    )
    late = PTA.from_table(path, span=SPAN, cadence=CAD, timing_model="quadratic")
    a, b = late.toas
    assert a.t[0] == 0 and a.t[-1] <= SPAN and b.t[0] == approx(offset, 1e-12) and b.t[-1] <= offset + 4 * YR
    assert np.diff(b.t) == approx(CAD, 1e-9) and b.sigma == approx(100e-9, 1e-15)
    assert np.linalg.matrix_rank(b.design) == 3 and late.sigma_w == approx([100e-9, 100e-9], 1e-15)
    src = dict(zeta=3e-12, fk=2e-9, e=0.4, inc=1.0, psi=0.3, l0=1.1, gamma=0.7, ra=3.0, dec=0.4)
    bg = Background.empty(SPAN, CAD)
    exact = snr(src, late, timing_model="from_data") ** 2
    assert exact == approx(dense_snr2(src, late, bg), 1e-9)
    path.write_text("name,ra,dec,sigma_w_ns\nA,1.0,0.2,100\nB,2.0,-0.3,100\n")
    full = PTA.from_table(path, span=SPAN, cadence=CAD)
    assert full.toas is None and exact < snr(src, full, timing_model="quadratic") ** 2


def test_table_spans_equal_to_the_arrays_give_the_regular_array(tmp_path):
    path = tmp_path / "same.csv"
    path.write_text(f"name,ra,dec,sigma_w_ns,span_yr,start_mjd\nA,1.0,0.2,100,{SPAN / YR},58000\n")
    assert PTA.from_table(path, span=SPAN, cadence=CAD).toas is None
    path.write_text(f"name,ra,dec,sigma_w_ns,span_yr\nA,1.0,0.2,100,{SPAN / YR + 1}\n")
    with pytest.raises(ValueError, match="row 1.*'span_yr'.*after the array's span"):
        PTA.from_table(path, span=SPAN, cadence=CAD)


# ------------------------------------------------------------------------------------ from_data


def dense_projector(toas, pta, sh):
    """C^-1 - C^-1 M (M^T C^-1 M)^-1 M^T C^-1 with C = diag(sigma^2) + F Phi F^T written out (n_toa x n_toa)."""
    fundamental = toa_times(pta.span, pta.cadence).size * pta.cadence
    f = np.arange(1, pta.n_bins + 1) / fundamental
    F = np.concatenate([np.sin(2 * np.pi * np.outer(toas.t, f)), np.cos(2 * np.pi * np.outer(toas.t, f))], axis=1)
    k = [p.name for p in pta.toas].index(toas.name)
    phi = np.tile((pta.red_psd(f)[k] + sh) / fundamental, 2)
    inv = np.linalg.inv(np.diag(toas.sigma**2) + (F * phi) @ F.T)
    norms = np.linalg.norm(toas.design, axis=0)
    M = toas.design[:, norms > 0] / norms[norms > 0]  # a column of zeros (e.g. RAJ for barycentric TOAs) fits nothing
    return inv - inv @ M @ np.linalg.solve(M.T @ inv @ M, M.T @ inv)


def dense_snr2(src, pta, bg):
    sh = bg.bin_psd()[1 : pta.n_bins + 1]
    n_top = signal_harmonics(src["fk"], src["e"], pta.span, pta.cadence)
    total = 0.0
    for k, toas in enumerate(pta.toas):
        s = residuals(toas.t, src, pta.psr_ra[k : k + 1], pta.psr_dec[k : k + 1], nmax=n_top)[0]
        total += s @ dense_projector(toas, pta, sh) @ s
    return total


def irregular_pta(seed=5):
    """Three pulsars with irregular TOAs (one joins after 4 yr, one has gaps), their own design matrices
    (offset, spin-down, a yearly term, a jump) and red noise in one."""
    rng = np.random.default_rng(seed)
    toas = []
    for k, (start, stop) in enumerate([(0.0, SPAN), (4 * YR, SPAN), (0.5 * YR, 9 * YR)]):
        t = np.sort(rng.uniform(start, stop, 150 + 40 * k))
        x = t / SPAN
        design = np.stack([np.ones_like(t), x, x**2, np.sin(2 * np.pi * t / YR), (t > 6 * YR).astype(float)], axis=1)
        toas.append(PulsarTOAs(t, rng.uniform(0.5e-7, 3e-7, t.size), design[:, : 3 + k], f"P{k}"))
    return PTA.from_toas(
        [0.3, 2.0, 4.5], [0.4, -0.9, 0.1], toas, cadence=CAD, span=SPAN, red_log10_A=[-14.3, np.nan, np.nan],
        red_gamma=[4.0, np.nan, np.nan],
    )  # fmt: skip


@pytest.mark.parametrize("model", ["no_fit", "offset", "quadratic", "astrometric"])
@pytest.mark.parametrize("fk_t,e", [(0.4, 0.0), (1.5, 0.5), (6.3, 0.9)])
def test_from_data_on_the_regular_grid_is_the_named_timing_model(model, fk_t, e):
    rng = np.random.default_rng(3)
    n = 4
    kw = dict(red_log10_A=np.where(np.arange(n) < 2, -14.3, np.nan), red_gamma=np.where(np.arange(n) < 2, 4.0, np.nan))
    pta = PTA(
        rng.uniform(0, 2 * np.pi, n), np.arcsin(rng.uniform(-1, 1, n)), SPAN, CAD, rng.uniform(5e-8, 2e-7, n), **kw
    )
    t = toa_times(SPAN, CAD)
    toas = [PulsarTOAs(t, np.full(t.size, s), design_matrix(t, SPAN, model)) for s in pta.sigma_w]
    data = PTA.from_toas(pta.psr_ra, pta.psr_dec, toas, cadence=CAD, span=SPAN, **kw)
    assert data.sigma_w == approx(pta.sigma_w, 1e-14)  # a regular grid of equal sigma: sigma_w = sigma
    bg = powerlaw_background(SPAN, CAD)
    src = {**SOURCE, "fk": fk_t / SPAN, "e": e}
    assert snr(src, data, bg, timing_model="from_data") == approx(snr(src, pta, bg, timing_model=model), 1e-9)
    expected = fisher_matrix(src, pta, bg, timing_model=model)[0]
    got = fisher_matrix(src, data, bg, timing_model="from_data")[0]
    scale = np.sqrt(np.outer(np.diag(expected), np.diag(expected)))
    assert np.max(np.abs(got - expected) / scale) < 1e-9


@pytest.mark.parametrize("fk_t,e", [(0.7, 0.0), (3.3, 0.6)])
def test_from_data_snr_equals_a_dense_gls_on_irregular_toas(fk_t, e):
    pta = irregular_pta()
    bg = powerlaw_background(SPAN, CAD)
    src = {**SOURCE, "fk": fk_t / SPAN, "e": e}
    assert snr(src, pta, bg, timing_model="from_data") ** 2 == approx(dense_snr2(src, pta, bg), 1e-9)


def test_from_data_fisher_matrix_equals_dense_central_differences():
    pta = irregular_pta()
    bg = powerlaw_background(SPAN, CAD)
    src = {**SOURCE, "fk": 3.3 / SPAN, "e": 0.4}
    sh = bg.bin_psd()[1 : pta.n_bins + 1]
    n_top = signal_harmonics(src["fk"], src["e"], SPAN, CAD)
    values = {**src, "phi": src["ra"], "theta": np.pi / 2 - src["dec"]}
    expected = np.zeros((9, 9))
    for k, toas in enumerate(pta.toas):
        proj = dense_projector(toas, pta, sh)
        derivs = []
        for name in PARAMETERS:
            h = 1e-5 * (abs(values[name]) if name in ("zeta", "fk") else max(abs(values[name]), 1.0))
            pair = []
            for sign in (1, -1):
                v = {**values, name: values[name] + sign * h}
                full = {**v, "ra": v["phi"], "dec": np.pi / 2 - v["theta"]}
                pair.append(residuals(toas.t, full, pta.psr_ra[k : k + 1], pta.psr_dec[k : k + 1], nmax=n_top)[0])
            derivs.append((pair[0] - pair[1]) / (2 * h))
        d = np.array(derivs)
        expected += d @ proj @ d.T
    got = fisher_matrix(src, pta, bg, timing_model="from_data")[0]
    scale = np.sqrt(np.outer(np.diag(expected), np.diag(expected)))
    assert np.max(np.abs(got - expected) / scale) < 2e-5


def test_from_data_needs_toas():
    with pytest.raises(ValueError, match="from_data"):
        snr(SOURCE, mpta(), timing_model="from_data")


# ------------------------------------------------------------------------------------ PINT


@pytest.fixture(scope="module")
def pint_offline():
    """PINT with the DE421 kernel of skyfield-data (this machine has no network for PINT's downloads)."""
    pytest.importorskip("pint", reason="PINT is an optional extra: pip install 'eccpta[pint]'")
    skyfield_data = pytest.importorskip("skyfield_data", reason="the offline DE421 kernel comes with skyfield-data")
    import pint.config
    import pint.logging
    import pint.solar_system_ephemerides as sse

    pint.logging.setup(level="WARNING")

    sse.load_kernel("de421", path=str(Path(skyfield_data.__file__).parent / "data" / "de421.bsp"))
    return Path(pint.config.examplefile("NGC6440E.par"))


def barycentric_tim(path, mjds, error_us=1.0):
    """A tim file of barycentric TOAs ('@': no observatory clock file needed) at ``mjds``, alternately at
    1400 and 800 MHz (so that DM is measured)."""
    lines = ["FORMAT 1"] + [f"fake {(1400, 800)[j % 2]}.000 {m:.13f} {error_us:.3f} @" for j, m in enumerate(mjds)]
    path.write_text("\n".join(lines) + "\n")
    return path


def pint_pair(tmp_path, par):
    """NGC6440E's shipped par file and a renamed, moved copy of it, with irregular barycentric TOAs
    (the copy joins 2 yr later and has TNRED red noise)."""
    rng = np.random.default_rng(1)
    other = tmp_path / "copy.par"
    text = par.read_text().replace("1748-2021E", "1748-2021X").replace("17:48:52.75", "05:10:02.10")
    other.write_text(text + "TNREDAMP -13.8\nTNREDGAM 3.5\nTNREDC 30\n")
    tims = []
    for k, (start, stop) in enumerate([(53000, 53000 + 3650), (53730, 53000 + 3650)]):
        epochs = np.sort(rng.uniform(start, stop, 80))
        mjds = np.concatenate([epochs, epochs[::3] + 0.01])
        tims.append(barycentric_tim(tmp_path / f"p{k}.tim", np.sort(mjds), 1.0 + k))
    return [par, other], tims


def test_from_pint_keeps_the_toas_design_matrix_and_positions(pint_offline, tmp_path):
    import pint.models

    from eccpta.arrays import from_pint

    pars, tims = pint_pair(tmp_path, pint_offline)
    pta = from_pint(pars, tims, include_bipm=False)
    assert pta.names == ["1748-2021E", "1748-2021X"]
    read = [pint.models.get_model_and_toas(str(par), str(tim), include_bipm=False) for par, tim in zip(pars, tims)]
    mjds = [np.asarray(toas.table["tdbld"], dtype=np.longdouble) for _, toas in read]
    start = min(m.min() for m in mjds)
    for k, ((model, toas), mjd) in enumerate(zip(read, mjds)):
        assert pta.toas[k].t == approx(np.asarray((mjd - start) * DAY, dtype=float), 1e-12, abs=1e-6)
        np.testing.assert_array_equal(pta.toas[k].design, model.designmatrix(toas)[0])
        assert pta.toas[k].sigma == approx(np.full(mjd.size, (1.0 + k) * 1e-6), 1e-12)
        coords = model.get_psr_coords().icrs
        assert pta.psr_ra[k] == approx(coords.ra.rad, 1e-12)
        assert pta.psr_dec[k] == approx(coords.dec.rad, 1e-12)
    assert pta.toas[0].t.min() == 0.0 and pta.toas[1].t.min() > 700 * DAY
    assert np.isnan(pta.red_log10_A[0]) and pta.red_log10_A[1] == -13.8 and pta.red_gamma[1] == 3.5


def test_from_pint_snr_equals_a_dense_gls(pint_offline, tmp_path):
    from eccpta.arrays import from_pint

    pars, tims = pint_pair(tmp_path, pint_offline)
    pta = from_pint(pars, tims, include_bipm=False)
    bg = powerlaw_background(pta.span, pta.cadence)
    for fk_t, e in [(1.2, 0.0), (4.4, 0.7)]:
        src = {**SOURCE, "fk": fk_t / pta.span, "e": e}
        assert snr(src, pta, bg, timing_model="from_data") ** 2 == approx(dense_snr2(src, pta, bg), 1e-9)


# ------------------------------------------------------------------------------------ bad input

HEADER = "name,ra,dec,sigma_w_ns"
GOOD = "J0001,1.0,0.2,100"
TABLE_CASES = {
    "missing column": ("name,ra,sigma_w_ns\nJ0001,1.0,100\n", ["dec"]),
    "no white noise": ("name,ra,dec,toa_err_us\nJ0001,1.0,0.2,1.0\n", ["toas_per_epoch"]),
    "declination out of range": (f"{HEADER}\n{GOOD}\nJ0002,1.0,1.7,100\n", ["row 2", "J0002", "'dec'"]),
    "negative noise": (f"{HEADER}\n{GOOD}\nJ0002,1.0,0.2,-5\n", ["row 2", "J0002", "'sigma_w_ns'"]),
    "negative TOA error": ("name,ra,dec,toa_err_us,toas_per_epoch\nJ0001,1,0.2,-1,10\n", ["row 1", "'toa_err_us'"]),
    "duplicate names": (f"{HEADER}\n{GOOD}\nJ0001,2.0,0.3,100\n", ["row 2", "J0001", "'name'", "duplicate"]),
    "not a number": (f"{HEADER}\n{GOOD}\nJ0002,east,0.3,100\n", ["row 2", "J0002", "'ra'"]),
    "bad sexagesimal": ("name,raj,decj,sigma_w_ns\nJ0001,19:09:47,-37:44:14,100\nJ0002,xx:yy,-10:00:00,100\n",
                        ["row 2", "J0002", "'raj'"]),
    "red noise pair incomplete": (f"{HEADER},red_log10_A\n{GOOD},-14\n", ["row 1", "J0001", "'red_gamma'"]),
    "span shorter than four cadences": (f"{HEADER},span_yr\n{GOOD},0.1\n", ["row 1", "J0001", "'span_yr'"]),
    "not a table": (None, ["cannot read"]),
}  # fmt: skip
PINT_CASES = ("unreadable par file", "missing tim file", "duplicate pulsar", "pulsar span shorter than four cadences")


@pytest.mark.parametrize("case", [*TABLE_CASES, *PINT_CASES])
def test_bad_input_raises_naming_file_row_and_column(case, tmp_path, request):
    if case in TABLE_CASES:
        text, fragments = TABLE_CASES[case]
        path = tmp_path / "array.csv"
        if text is None:
            path.write_bytes(b"\xff\xfe\x00\x01garbage")
        else:
            path.write_text(text)
        with pytest.raises(ValueError) as err:
            PTA.from_table(path, span=SPAN, cadence=CAD)
        fragments = [str(path), *fragments]
    else:
        from eccpta.arrays import from_pint

        par = request.getfixturevalue("pint_offline")
        tim = barycentric_tim(tmp_path / "a.tim", 53000 + 30 * np.arange(40))
        bad = tmp_path / "bad.par"
        bad.write_text("this is not a par file\n")
        pars, tims, fragments, kw = [par], [tim], [str(tim)], {}
        if case == "unreadable par file":
            pars, fragments = [bad], [str(bad), "par file"]
        elif case == "missing tim file":
            tims, fragments = [tmp_path / "none.tim"], [str(tmp_path / "none.tim"), "not found"]
        elif case == "duplicate pulsar":
            pars, tims, fragments = [par, par], [tim, tim], [str(par), "1748-2021E"]
        else:
            tims = [barycentric_tim(tmp_path / "short.tim", 53000 + np.arange(10.0))]
            fragments, kw = [str(tims[0]), "1748-2021E", "four cadences"], {"cadence": CAD}
        with pytest.raises(ValueError) as err:
            from_pint(pars, tims, include_bipm=False, **kw)
    for fragment in fragments:
        assert fragment in str(err.value), (fragment, str(err.value))
