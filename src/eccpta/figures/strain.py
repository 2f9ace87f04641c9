"""Fig. 7: the characteristic strain of the harmonics of two example binaries at e = 0, 0.5, 0.9
against the rms background of the populations and the SKA sensitivity curve."""

from __future__ import annotations

import numpy as np
import pandas as pd
from astropy import units as u

from ..cosmology import make_cosmology
from ..signal.amplitude import amplitude_parameter, hc2_harmonic
from ..signal.harmonics import n_max
from .style import E0_COLOURS, pyplot

__all__ = [
    "AVERAGE_INCLINATION",
    "EXAMPLE_BINARIES",
    "EXAMPLE_ECCENTRICITIES",
    "harmonic_strain",
    "plot_strain_examples",
]

#: the inclination whose orientation factor (A^2 + B^2)/2 equals its average 8/5 over cos i
#: (cos^2 i = sqrt(11.2) - 3), so h_c,n is the orientation-averaged strain (docs/equations.md §5a)
AVERAGE_INCLINATION = float(np.arccos(np.sqrt(np.sqrt(11.2) - 3)))
#: the paper's two examples (Fig. 7): Mc ~ 10^8.5 Msun at f_k ~ 1e-8 Hz and Mc ~ 1e10 Msun at
#: f_k ~ 10^-9.5 Hz (below 1/T of the SKA). The paper gives neither redshift nor orientation: we
#: put both at z = 0.1 (where the resolved sources lie, Fig. 6) with AVERAGE_INCLINATION.
EXAMPLE_BINARIES = (
    {"mc": 10**8.5, "fk": 1e-8, "z": 0.1, "inc": AVERAGE_INCLINATION},
    {"mc": 1e10, "fk": 10**-9.5, "z": 0.1, "inc": AVERAGE_INCLINATION},
)
EXAMPLE_ECCENTRICITIES = (0.0, 0.5, 0.9)


def harmonic_strain(binaries, eccentricities, span, cosmology=None, nmax_factor=4.0):
    """h_c,n of every harmonic n = 1..n_max(e) with power (docs/equations.md §5a) of each binary
    at each eccentricity.

    Parameters
    ----------
    binaries : sequence of dict
        ``mc`` rest-frame chirp mass [Msun], ``fk`` observed Keplerian frequency [Hz], ``z``,
        ``inc`` [rad] (:data:`EXAMPLE_BINARIES`).
    eccentricities : sequence of float
    span : float
        Observing span T [s] (sets h_c,n^2 ~ n f_k T).
    cosmology : dict, optional
        Keywords of :func:`eccpta.cosmology.make_cosmology` (D_L of z); default the paper's.
    nmax_factor : float
        n_max = ceil(nmax_factor n_peak(e)) (config ``signal.nmax_factor``).

    Returns
    -------
    pandas.DataFrame
        One row per (binary, e, n) with h_c,n > 0: binary (index into ``binaries``), mc, fk, z,
        inc, e, n, f = n f_k [Hz], hc.
    """
    cosmo = make_cosmology(**(cosmology or {}))
    rows = []
    for k, b in enumerate(binaries):
        dl = cosmo.luminosity_distance(b["z"]).to_value(u.m)
        zeta = amplitude_parameter(b["mc"], b["z"], dl)
        for e in eccentricities:
            n = np.arange(1, n_max(e, nmax_factor) + 1)
            hc = np.sqrt(hc2_harmonic(zeta, b["fk"], e, b["inc"], n, span))
            keep = hc > 0
            rows.append(
                pd.DataFrame(
                    {
                        "binary": k,
                        "mc": b["mc"],
                        "fk": b["fk"],
                        "z": b["z"],
                        "inc": b["inc"],
                        "e": float(e),
                        "n": n[keep],
                        "f": n[keep] * b["fk"],
                        "hc": hc[keep],
                    }
                )
            )
    return pd.concat(rows, ignore_index=True)


def plot_strain_examples(harmonics, background, sensitivity, title=""):
    """Fig. 7: one panel per binary of :func:`harmonic_strain`, its harmonics as points per e,
    the background h_c per e0 and the sensitivity curve.

    Parameters
    ----------
    harmonics : pandas.DataFrame
        :func:`harmonic_strain` rows.
    background : dict
        ``freqs`` (n_f,) [Hz], ``e0`` (n_e0,), ``hc_mean`` (n_e0, n_f) (e.g. the rms h_c of
        :func:`eccpta.population.store.read_mean_background`, the e0 to draw already selected).
    sensitivity : dict
        ``freqs`` (n_s,) [Hz], ``hc`` (n_s,), ``label``.
    """
    plt = pyplot()
    groups = list(harmonics.groupby("binary", sort=True))
    fig, axes = plt.subplots(len(groups), 1, figsize=(6.4, 4.0 * len(groups)), squeeze=False)
    f_lo, f_hi = sensitivity["freqs"].min(), sensitivity["freqs"].max()
    floor = sensitivity["hc"].min() / 30
    for ax, (_, h) in zip(axes[:, 0], groups):
        for k, e0 in enumerate(background["e0"]):
            hc = np.asarray(background["hc_mean"][k], dtype=float)
            ax.loglog(
                background["freqs"],
                np.where(hc > 0, hc, np.nan),
                color=E0_COLOURS[k % len(E0_COLOURS)],
                lw=1.0,
                alpha=0.8,
                label=f"rms background, $e_0 = {e0:g}$",
            )
        ax.loglog(sensitivity["freqs"], sensitivity["hc"], "k-", lw=1.5, label=sensitivity["label"])
        for k, (e, g) in enumerate(h.groupby("e", sort=True)):
            ax.loglog(
                g["f"],
                g["hc"],
                "o",
                ms=3.5,
                color=E0_COLOURS[k % len(E0_COLOURS)],
                mec="k",
                mew=0.3,
                label=f"harmonics, $e = {e:g}$",
            )
        b = h.iloc[0]
        ax.set_title(
            rf"$\mathcal{{M}} = 10^{{{np.log10(b['mc']):.1f}}}\,M_\odot$, "
            rf"$f_k = 10^{{{np.log10(b['fk']):.1f}}}$ Hz, $z = {b['z']:g}$, "
            rf"$\iota = {np.degrees(b['inc']):.0f}^\circ$",
            fontsize=9,
        )
        ax.set_xlim(f_lo, f_hi)
        ax.set_ylim(floor, 3 * max(np.nanmax(background["hc_mean"]), h["hc"].max()))
        ax.set_xlabel("frequency f [Hz]")
        ax.set_ylabel("characteristic strain $h_c$")
        ax.grid(True, which="both", lw=0.3, alpha=0.5)
    axes[0, 0].legend(fontsize=7, loc="lower left", ncol=2)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig
