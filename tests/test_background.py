"""Binned background (docs/equations.md §5c): bin counts (I23c), bookkeeping (I23d), one-source
normalisation (I23)."""

import numpy as np
import pytest
from helpers import approx
from scipy.special import jv

from eccpta.constants import DAY, MPC, MSUN, YR, C, G
from eccpta.signal.background import (
    Background,
    GTable,
    harmonic_bin,
    harmonic_contributions,
    n_bins,
)
from eccpta.signal.harmonics import n_max


def population(rng, m=300):
    return (
        10 ** rng.uniform(-13, -11, m),
        10 ** rng.uniform(-9.7, -7.5, m),
        rng.uniform(0, 0.9, m),
        np.arccos(rng.uniform(-1, 1, m)),
    )


def test_bin_counts():
    """I23c: N = floor(T/(2 dt)) - 1 is 390 for SKA (30 yr) and 129 for MPTA (10 yr)."""
    assert n_bins(30 * YR, 14 * DAY) == 390
    assert n_bins(10 * YR, 14 * DAY) == 129
    assert 1 / (30 * YR) == approx(1.0563e-9, rel=1e-4)
    assert 1 / (10 * YR) == approx(3.1688e-9, rel=1e-4)
    assert 1 / (2 * 14 * DAY) == approx(4.1336e-7, rel=1e-4)
    bg = Background.empty(30 * YR, 14 * DAY)
    assert bg.hc2.shape == (391,) and bg.n_bins == 390
    np.testing.assert_allclose(bg.bin_centres[[0, 1, 390]], np.array([0.5, 1.5, 390.5]) / (30 * YR))


def test_harmonics_go_to_floor_bin(rng):
    """I23d: harmonic n of binary j lands in bin floor(n f_k T), only if that bin exists."""
    zeta, fk, e, inc = population(rng, 50)
    span, cad = 10 * YR, 14 * DAY
    seen = set()
    for binary, b, _hc2, f in harmonic_contributions(zeta, fk, e, inc, span, cad):
        np.testing.assert_array_equal(b, np.floor(f * span).astype(int))
        assert b.min() >= 0 and b.max() <= n_bins(span, cad)
        n = np.rint(f / fk[binary]).astype(int)
        assert np.all((n >= 1) & (n <= n_max(e[binary])))
        seen.update(zip(binary.tolist(), n.tolist()))
    expected = {
        (j, n) for j in range(50) for n in range(1, n_max(e[j]) + 1) if n * fk[j] * span < n_bins(span, cad) + 1
    }
    assert seen == expected


def test_removing_a_source_restores_the_rest(rng):
    """I23d: background(all).without(j) equals background(all but j)."""
    zeta, fk, e, inc = population(rng)
    span, cad = 30 * YR, 14 * DAY
    full = Background.from_binaries(zeta, fk, e, inc, span, cad)
    j = 17
    rest = np.arange(zeta.size) != j
    expect = Background.from_binaries(zeta[rest], fk[rest], e[rest], inc[rest], span, cad)
    got = full.without(zeta[j], fk[j], e[j], inc[j])
    np.testing.assert_allclose(got.hc2, expect.hc2, rtol=1e-10, atol=1e-12 * full.hc2.max())
    np.testing.assert_allclose(got.sh_vp, expect.sh_vp, rtol=1e-10, atol=1e-12 * full.sh_vp.max())
    assert np.all(got.hc2 >= 0)


def test_chunking_does_not_change_the_background(rng):
    zeta, fk, e, inc = population(rng)
    span, cad = 30 * YR, 14 * DAY
    pieces = [(b, h) for _, b, h, _ in harmonic_contributions(zeta, fk, e, inc, span, cad, chunk=37)]
    small = np.zeros(391)
    for b, h in pieces:
        small += np.bincount(b, weights=h, minlength=391)
    assert len(pieces) > 10
    np.testing.assert_allclose(small, Background.from_binaries(zeta, fk, e, inc, span, cad).hc2, rtol=1e-12)


def test_one_circular_source_in_one_bin():
    """I23: an orientation-averaged circular source gives S_h Delta f = h_s^2 / (12 pi^2 f^2)."""
    span, cad = 30 * YR, 14 * DAY
    mc, dl = 1e9 * MSUN, 100 * MPC
    zeta = (G * mc) ** (5 / 3) / (C**4 * dl)
    f2 = 40.5 / span  # at a bin centre
    fk = f2 / 2
    # (A^2 + B^2)/2 = 8/5 (its orientation average) at cos^2 i = (-6 + sqrt(44.8)) / 2
    inc = np.arccos(np.sqrt((-6 + np.sqrt(44.8)) / 2))
    bg = Background.from_binaries([zeta], [fk], [0.0], [inc], span, cad)
    hs = np.sqrt(32 / 5) * (G * mc) ** (5 / 3) * (np.pi * f2) ** (2 / 3) / (C**4 * dl)
    for mode in ("bin_centre", "variance_preserving"):
        assert bg.psd(f2, mode) / span == approx(hs**2 / (12 * np.pi**2 * f2**2), rel=1e-12)
    assert np.count_nonzero(bg.hc2) == 1 and harmonic_bin(f2, span) == 40


def test_one_eccentric_source_in_every_bin():
    """S_h of each bin holding one harmonic of one eccentric binary, from docs/equations.md §4, §5a and
    §5c written out here: h_c,n^2 = 4 (A^2 + B^2)/2 zeta^2 (2 pi f_k)^(4/3) g(n, e) (2/n)^2 n f_k T,
    S_h = h_c,n^2 / (12 pi^2 f^3) at the bin centre or at f_n (variance-preserving)."""
    span, cad = 10 * YR, 14 * DAY
    zeta, fk, e, inc = 2e-12, 3.5 / span, 0.6, 0.8  # harmonic n lands in bin floor(3.5 n): one per bin
    bg = Background.from_binaries([zeta], [fk], [e], [inc], span, cad)
    n = np.arange(1, n_max(e) + 1)
    n = n[n * fk * span < n_bins(span, cad) + 1]
    x = n * e
    a_n = jv(n - 2, x) - 2 * jv(n, x) + jv(n + 2, x)
    b_n = jv(n - 2, x) - 2 * e * jv(n - 1, x) + (2 / n) * jv(n, x) + 2 * e * jv(n + 1, x) - jv(n + 2, x)
    g = n**4 / 32 * (b_n**2 + (1 - e**2) * a_n**2 + 4 / (3 * n**2) * jv(n, x) ** 2)
    c = np.cos(inc)
    hc2 = (
        4 * ((1 + c**2) ** 2 + 4 * c**2) / 2 * zeta**2 * (2 * np.pi * fk) ** (4 / 3) * g * (2 / n) ** 2 * n * fk * span
    )
    i = np.floor(n * fk * span).astype(int)
    assert np.unique(i).size == n.size and np.count_nonzero(bg.hc2) == n.size
    f_i = (i + 0.5) / span
    np.testing.assert_allclose(bg.bin_psd("bin_centre")[i], hc2 / (12 * np.pi**2 * f_i**3), rtol=1e-12)
    np.testing.assert_allclose(bg.bin_psd("variance_preserving")[i], hc2 / (12 * np.pi**2 * (n * fk) ** 3), rtol=1e-12)


def test_psd_modes_and_range(rng):
    span, cad = 10 * YR, 14 * DAY
    zeta, fk, e, inc = population(rng)
    bg = Background.from_binaries(zeta, fk, e, inc, span, cad)
    f = np.array([0.2, 3.3, 129.9, 130.5, 500.0]) / span
    vals = bg.psd(f)
    assert vals[-1] == 0 and vals[-2] == 0  # no bins above N
    assert np.all(vals[:3] > 0)
    ratio = bg.bin_psd("variance_preserving")[1:] / bg.bin_psd("bin_centre")[1:]
    live = bg.hc2[1:] > 0
    # f_n / f_i lies in [i, i+1)/(i + 1/2): the ratio (f_i/f_n)^3 lies in ((i+1/2)/(i+1))^3 .. ((i+1/2)/i)^3
    i = np.arange(1, bg.n_bins + 1)[live]
    assert np.all(ratio[live] <= ((i + 0.5) / i) ** 3 * (1 + 1e-12))
    assert np.all(ratio[live] >= ((i + 0.5) / (i + 1)) ** 3 * (1 - 1e-12))
    with pytest.raises(ValueError, match="background_psd"):
        bg.bin_psd("median")


def test_removing_what_is_not_there_leaves_zero():
    """Background.without clips at 0: removing a binary from an empty background leaves no power."""
    got = Background.empty(10 * YR, 14 * DAY).without([1e-12], [4e-9], [0.3], [0.5])
    assert np.all(got.hc2 == 0) and np.all(got.sh_vp == 0)


def test_g_table_checks_its_range():
    """e outside [0, e_max], n outside [1, n_cols] and e_max outside (0, 1) are rejected."""
    table = GTable(e_max=0.5, du=0.05)
    with pytest.raises(ValueError, match=r"e must lie in \[0, e_max=0.5\]"):
        table(2, 0.6)
    with pytest.raises(ValueError, match=f"n must lie in \\[1, {table.n_cols}\\]"):
        table(table.n_cols + 1, 0.1)
    with pytest.raises(ValueError, match="e_max must lie in"):
        GTable(e_max=0.0)


def test_background_validation():
    with pytest.raises(ValueError, match="fk must"):
        Background.from_binaries([1e-12], [0.0], [0.1], [0.2], YR, DAY)
    with pytest.raises(ValueError, match="e must"):
        Background.from_binaries([1e-12], [1e-8], [1.1], [0.2], YR, DAY)
