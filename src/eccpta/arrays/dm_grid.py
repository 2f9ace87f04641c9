"""Dispersion measure DM(l, b, d) of the NE2001 electron-density model on a lookup grid.

The SKA pulsar pool (:mod:`eccpta.arrays.msp_population`) needs the DM of ~10^5-10^6 simulated
pulsars. The maintained Python NE2001 on PyPI, ``mwprop`` (NE2001p, Ocker & Cordes 2024,
RNAAS 8, 17; GPL), works with numpy 2 but takes ~0.2 s per line of sight, so the DM is
tabulated once, by :func:`build_dm_grid`, and interpolated by :class:`DMGrid`.

The shipped table ``eccpta/data/ne2001p_dm_grid.npz`` was produced by
``python workflow/scripts/make_dm_grid.py`` (docs/arrays.md gives the command and its run
time). Only that script needs ``mwprop`` (optional extra ``eccpta[dmgrid]``); the pool build
reads the table with numpy alone.

Integration along one line of sight follows mwprop's own ``dmdsm_d2dm`` (NE2001p): the smooth
components (thick disk, thin disk, spiral arms) are evaluated on a coarse step and
cubic-spline interpolated onto a fine step, on which the small-scale components (Galactic
centre, local ISM, clumps, voids) are evaluated, and the components are combined with the
model weights exactly as there. Steps here are coarser than mwprop's defaults (0.1 kpc /
0.0025 kpc) to make the table affordable: see :data:`DEFAULT_GRID`.
"""

from __future__ import annotations

import warnings
from importlib import resources
from pathlib import Path

import numpy as np
from scipy.interpolate import RegularGridInterpolator

#: Grid and integration settings of the shipped table (degrees, kpc).
DEFAULT_GRID = {
    # Galactic longitude nodes [deg]: 4 deg steps (as PsrPopPy's sky-temperature table)
    "l_step_deg": 4.0,
    # Galactic latitude nodes [deg], denser near the plane where DM changes fastest
    "b_nodes_deg": [
        -90,
        -70,
        -50,
        -35,
        -25,
        -18,
        -12,
        -8,
        -5,
        -3,
        -2,
        -1,
        -0.5,
        0,
        0.5,
        1,
        2,
        3,
        5,
        8,
        12,
        18,
        25,
        35,
        50,
        70,
        90,
    ],
    # distance nodes [kpc]: 0 and 60 log-spaced nodes from 0.05 to 30 kpc
    "d_min_kpc": 0.05,
    "d_max_kpc": 30.0,
    "n_d": 60,
    # lines of sight stop at |z| = z_stop (the NE2001 thick disk has a 0.97 kpc sech^2
    # scale height, so n_e is negligible beyond); DM is constant beyond the stop.
    "z_stop_kpc": 5.0,
    # integration steps: smooth components / small-scale components [kpc]
    "ds_coarse_kpc": 0.15,
    "ds_fine_kpc": 0.02,
}

GRID_FILE = "ne2001p_dm_grid.npz"


def grid_nodes(grid=None):
    """The (l, b, d) nodes of a DM grid.

    Parameters
    ----------
    grid : dict, optional
        Settings as in :data:`DEFAULT_GRID` (default: that).

    Returns
    -------
    l_deg : ndarray, shape (n_l,)
        Longitudes in [0, 360) [deg].
    b_deg : ndarray, shape (n_b,)
        Latitudes [deg].
    d_kpc : ndarray, shape (n_d + 1,)
        Distances, starting at 0 [kpc].
    """
    g = dict(DEFAULT_GRID if grid is None else grid)
    l_deg = np.arange(0.0, 360.0, g["l_step_deg"])
    b_deg = np.asarray(g["b_nodes_deg"], dtype=float)
    d_kpc = np.concatenate([[0.0], np.geomspace(g["d_min_kpc"], g["d_max_kpc"], g["n_d"])])
    return l_deg, b_deg, d_kpc


def _sightline_dm(args):
    """Cumulative NE2001p DM at the distance nodes for one line of sight (worker)."""
    l_deg, b_deg, d_nodes, z_stop, ds_coarse, ds_fine = args
    import mwprop.nemod.NE2001  # noqa: F401  (selects NE2001p and loads its parameters)
    from mwprop.nemod import dmdsm as m
    from scipy.integrate import cumulative_trapezoid
    from scipy.interpolate import CubicSpline

    warnings.simplefilter("ignore")  # mwprop warns on every clump/void a sightline crosses
    lr, br = np.deg2rad(l_deg), np.deg2rad(b_deg)
    sb = abs(np.sin(br))
    d_stop = d_nodes[-1] if sb < z_stop / d_nodes[-1] else z_stop / sb
    n_c = max(int(np.ceil(d_stop / ds_coarse)) + 1, 20)
    n_f = max(int(np.ceil(d_stop / ds_fine)) + 1, 20)
    sc, xc, yc, zc = m.calc_galcentric_vecs(lr, br, d_stop, n_c)
    sf, xf, yf, zf = m.calc_galcentric_vecs(lr, br, d_stop, n_f)
    smooth = np.array([m.density_2001_smooth_comps(xc[j], yc[j], zc[j]) for j in range(n_c)]).T
    ne_smooth = np.clip(CubicSpline(sc, smooth[7])(sf), 0.0, None)
    rel = m.relevant_clumps(lr, br, d_stop, m.rcmult)
    small = np.array([m.density_2001_smallscale_comps(xf[j], yf[j], zf[j], inds_relevant=rel) for j in range(n_f)]).T
    negc, nelism, necN, nevN = small[0], small[1], small[2], small[3]
    wlism, wvoid = small[8], small[15]
    ne_ex = (1.0 - m.wglism * wlism) * (ne_smooth + m.wggc * negc) + m.wglism * wlism * nelism
    ne = (1.0 - m.wgvN * wvoid) * ne_ex + m.wgvN * wvoid * nevN + m.wgcN * necN
    dm = 1000.0 * cumulative_trapezoid(ne, sf, initial=0.0)  # pc cm^-3 (kpc -> pc)
    return np.interp(d_nodes, sf, dm)  # constant beyond d_stop


def build_dm_grid(path, grid=None, processes=1):
    """Tabulate the NE2001p DM on a (l, b, d) grid with ``mwprop`` and save it (npz).

    Parameters
    ----------
    path : str or Path
        Output file (``.npz``).
    grid : dict, optional
        Settings (keys of :data:`DEFAULT_GRID`).
    processes : int
        Worker processes (each line of sight is independent).

    Returns
    -------
    ndarray, shape (n_l, n_b, n_d + 1)
        DM [pc cm^-3].
    """
    import importlib.metadata

    g = dict(DEFAULT_GRID if grid is None else grid)
    l_deg, b_deg, d_kpc = grid_nodes(g)
    jobs = [(lv, bv, d_kpc, g["z_stop_kpc"], g["ds_coarse_kpc"], g["ds_fine_kpc"]) for lv in l_deg for bv in b_deg]
    if processes > 1:
        import multiprocessing

        with multiprocessing.get_context("spawn").Pool(processes) as pool:
            rows = pool.map(_sightline_dm, jobs, chunksize=4)
    else:
        rows = [_sightline_dm(j) for j in jobs]
    dm = np.asarray(rows, dtype=float).reshape(l_deg.size, b_deg.size, d_kpc.size)
    np.savez_compressed(
        path,
        l_deg=l_deg,
        b_deg=b_deg,
        d_kpc=d_kpc,
        dm=dm.astype(np.float32),
        model=np.array("NE2001p (mwprop)"),
        mwprop_version=np.array(importlib.metadata.version("mwprop")),
        settings=np.array(repr(sorted(g.items()))),
    )
    return dm


class DMGrid:
    """Trilinear interpolation of a tabulated DM(l, b, d).

    Parameters
    ----------
    path : str or Path, optional
        An npz file written by :func:`build_dm_grid`; default: the shipped NE2001p table.
    """

    def __init__(self, path=None):
        if path is None:
            with resources.as_file(resources.files("eccpta") / "data" / GRID_FILE) as p:
                data = dict(np.load(p))
        else:
            data = dict(np.load(Path(path)))
        self.l_deg = data["l_deg"]
        self.b_deg = data["b_deg"]
        self.d_kpc = data["d_kpc"]
        self.model = str(data["model"])
        self.mwprop_version = str(data["mwprop_version"])
        dm = data["dm"].astype(float)
        # periodic in l: append l = 360 (= l = 0)
        l_ext = np.concatenate([self.l_deg, [360.0]])
        dm_ext = np.concatenate([dm, dm[:1]], axis=0)
        self._interp = RegularGridInterpolator((l_ext, self.b_deg, self.d_kpc), dm_ext, method="linear")

    @property
    def d_max(self) -> float:
        """Largest tabulated distance [kpc]."""
        return float(self.d_kpc[-1])

    def __call__(self, l_deg, b_deg, d_kpc):
        """DM [pc cm^-3] towards (l, b) at distance d.

        Parameters
        ----------
        l_deg, b_deg : array_like
            Galactic longitude (any value, taken modulo 360) and latitude in [-90, 90] [deg].
        d_kpc : array_like
            Distance from the Sun [kpc], >= 0; beyond the table (30 kpc) DM is held at its
            value at the table edge.

        Returns
        -------
        ndarray
            DM, broadcast shape of the inputs.
        """
        l_deg, b_deg, d_kpc = np.broadcast_arrays(
            np.asarray(l_deg, dtype=float), np.asarray(b_deg, dtype=float), np.asarray(d_kpc, dtype=float)
        )
        if np.any(~np.isfinite(l_deg)) or np.any(~np.isfinite(b_deg)) or np.any(~np.isfinite(d_kpc)):
            raise ValueError("l_deg, b_deg and d_kpc must be finite")
        if np.any(np.abs(b_deg) > 90):
            raise ValueError("b_deg must lie in [-90, 90] deg")
        if np.any(d_kpc < 0):
            raise ValueError("d_kpc must be >= 0")
        pts = np.stack([np.mod(l_deg, 360.0), b_deg, np.minimum(d_kpc, self.d_max)], axis=-1)
        return self._interp(pts.reshape(-1, 3)).reshape(l_deg.shape)
