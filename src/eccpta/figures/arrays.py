"""Figures of the arrays: Fig. 1 (sky map), Fig. 2 (sensitivity curves), catalogue comparison.

All functions draw on a new matplotlib figure and return it; :func:`save` writes PNG and PDF
with fixed metadata so the bytes are reproducible.
"""

from __future__ import annotations

import numpy as np

from ..constants import YR
from .style import MPTA_COLOUR, SKA_COLOUR, pyplot


def _mollweide_lon(ra_rad):
    """Mollweide x coordinate of RA: RA = 0 at the centre, increasing to the left."""
    lon = np.mod(np.asarray(ra_rad) + np.pi, 2 * np.pi) - np.pi
    return -lon


def fig1_sky(mpta_ra, mpta_dec, pool_ra, pool_dec, ska_ra=None, ska_dec=None):
    """Fig. 1: equatorial Mollweide maps of the MPTA pulsars and of the SKA pool.

    The pool (~1e5 pulsars) is drawn as its density on the sky (pulsars per 3 x 3 deg cell,
    log colour scale), with one SKA draw on top.

    Parameters
    ----------
    mpta_ra, mpta_dec : array_like, shape (78,)
        [rad].
    pool_ra, pool_dec : array_like, shape (n_pool,)
        [rad].
    ska_ra, ska_dec : array_like, shape (n_psr,), optional
        One SKA PTA draw [rad].
    """
    plt = pyplot()
    from matplotlib.colors import LogNorm

    fig, axes = plt.subplots(2, 1, figsize=(7.0, 7.8), subplot_kw={"projection": "mollweide"})
    axes[0].scatter(_mollweide_lon(mpta_ra), mpta_dec, s=12, c=MPTA_COLOUR, linewidths=0)
    axes[0].set_title(f"MPTA ({np.size(mpta_ra)} pulsars)", fontsize=10)
    lon_edges, lat_edges = np.radians(np.arange(-180, 181, 3)), np.radians(np.arange(-90, 91, 3))
    counts, _, _ = np.histogram2d(_mollweide_lon(pool_ra), np.asarray(pool_dec), bins=(lon_edges, lat_edges))
    mesh = axes[1].pcolormesh(
        lon_edges,
        lat_edges,
        np.where(counts > 0, counts, np.nan).T,
        cmap="Oranges",
        norm=LogNorm(vmin=1, vmax=max(counts.max(), 2)),
        rasterized=True,
    )
    fig.colorbar(
        mesh, ax=axes[1], orientation="horizontal", fraction=0.05, pad=0.08, label="pool pulsars per 3° × 3° cell"
    )
    title = f"SKA pool ({np.size(pool_ra)} pulsars)"
    if ska_ra is not None:
        axes[1].scatter(
            _mollweide_lon(ska_ra), ska_dec, s=7, c="k", linewidths=0, label=f"one SKA draw ({np.size(ska_ra)})"
        )
        axes[1].legend(loc="lower right", fontsize=7)
        title += " and one SKA PTA draw"
    axes[1].set_title(title, fontsize=10)
    for ax in axes:
        ticks = np.radians(np.arange(-150, 181, 30))
        ax.set_xticks(ticks)
        ax.set_xticklabels([f"{int(round(np.mod(-np.degrees(t), 360) / 15)) % 24}h" for t in ticks], fontsize=7)
        ax.grid(True, lw=0.4)
    fig.tight_layout()
    return fig


def fig2_sensitivity(curves, curve="gwb", background=None):
    """Fig. 2: hasasia sensitivity h_c(f) of the MPTA and SKA, white only and white + red.

    Parameters
    ----------
    curves : dict
        {"mpta": read_curves(...), "ska": read_curves(...)} (:func:`eccpta.arrays.sensitivity.read_curves`).
    curve : {"gwb", "det"}
        Which hasasia curve to show.
    background : dict, optional
        ``{"freqs": (n_f,), "e0": (n_e0,), "hc_mean": (n_e0, n_f)}`` mean background h_c to
        overlay (from the population workflow); none is drawn when omitted.
    """
    if curve not in ("gwb", "det"):
        raise ValueError(f"curve must be 'gwb' or 'det', got {curve!r}")
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    for name, colour, label in (("mpta", MPTA_COLOUR, "MPTA"), ("ska", SKA_COLOUR, "SKA")):
        c = curves[name]
        f = c["freqs"]
        span_yr = float(c["attrs"]["span_yr"])
        ax.loglog(
            f,
            c["white"][f"hc_{curve}"],
            color=colour,
            alpha=0.4,
            lw=1.2,
            label=f"{label} {span_yr:.0f} yr, white noise",
        )
        red_label = f"{label} {span_yr:.0f} yr, white + red noise"
        if not bool(c["attrs"]["red_noise_available"]):
            red_label += " (no red-noise values: = white)"
        ax.loglog(f, c["red"][f"hc_{curve}"], color=colour, lw=1.6, label=red_label)
        ax.axvline(1.0 / (span_yr * YR), color=colour, ls="--", lw=0.9)
    if background is not None:
        cmap = plt.get_cmap("viridis")
        e0 = np.atleast_1d(background["e0"])
        for i, e in enumerate(e0):
            hc = np.asarray(background["hc_mean"][i], dtype=float)
            # bins without power are left out (on log axes they would draw vertical drops)
            ax.loglog(
                background["freqs"],
                np.where(hc > 0, hc, np.nan),
                color=cmap(i / max(len(e0) - 1, 1)),
                lw=1.2,
                label=f"mean background, e0 = {e:g}",
            )
        # bins that are empty in most populations fall far below every curve: keep them off the plot
        floor = min(np.nanmin(c["white"][f"hc_{curve}"]) for c in curves.values()) / 30
        ax.set_ylim(bottom=floor)
    ax.set_xlabel("frequency f [Hz]")
    ax.set_ylabel("characteristic strain $h_c$")
    kind = "stochastic (HD)" if curve == "gwb" else "deterministic"
    ax.set_title(f"hasasia {kind} sensitivity", fontsize=10)
    ax.grid(True, which="both", lw=0.3, alpha=0.5)
    ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    return fig


def fig_catalogue_comparison(catalogue, pool_b, pool_dm, like_b, like_dm, best_gain, stats):
    """CDFs of |b| and log10 DM: known MSPs, the SKA pool and the catalogue-like survey."""
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(9.0, 3.8))
    sets = (
        (f"known MSPs (galmsps, {catalogue['dm'].size})", catalogue["b_deg"], catalogue["dm"], "k", "-"),
        (f"SKA pool ({np.size(pool_b)})", pool_b, pool_dm, SKA_COLOUR, "-"),
        (f"same model, G = {best_gain:.3g} K/Jy ({np.size(like_b)})", like_b, like_dm, "tab:green", "--"),
    )
    for label, b, dm, colour, ls in sets:
        for ax, v in ((axes[0], np.abs(b)), (axes[1], np.log10(dm))):
            v = np.sort(v)
            ax.step(v, np.arange(1, v.size + 1) / v.size, where="post", color=colour, ls=ls, label=label)
    axes[0].set_xlabel("|b| [deg]")
    axes[1].set_xlabel("log10 DM [pc cm$^{-3}$]")
    for ax in axes:
        ax.set_ylabel("cumulative fraction")
        ax.grid(True, lw=0.3)
    axes[0].set_title(
        f"KS: pool {stats['pool']['abs_b']['ks']:.2f}, G-survey {stats['catalogue_like']['abs_b']['ks']:.2f}",
        fontsize=9,
    )
    axes[1].set_title(
        f"KS: pool {stats['pool']['log10_dm']['ks']:.2f}, G-survey {stats['catalogue_like']['log10_dm']['ks']:.2f}",
        fontsize=9,
    )
    axes[1].legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    return fig
