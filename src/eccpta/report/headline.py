"""The study's headline numbers (``headline.csv``): N_res per preset, array and e0, and the other
quantities the paper quotes — the SNR and source-property statistics of the resolved sources and
the Fisher medians — each computed from the pipeline's outputs.

The table is long: one row per (quantity, conventions, populations, array, e0, selection) with the
value, its 16/84 percentiles where it is a distribution's median, and the number of objects.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..resolve.statistics import fisher_snr_bins, source_statistics

__all__ = [
    "HEADLINE_COLUMNS",
    "nres_rows",
    "source_rows",
    "fisher_rows",
    "drift_rows",
    "headline_table",
]

HEADLINE_COLUMNS = ("quantity", "conventions", "populations", "array", "e0", "selection", "value", "p16", "p84", "n")


def _row(quantity, preset, pops, array, e0, value, *, selection="", p16=np.nan, p84=np.nan, n=np.nan):
    return {
        "quantity": quantity,
        "conventions": preset,
        "populations": pops,
        "array": array,
        "e0": e0,
        "selection": selection,
        "value": value,
        "p16": p16,
        "p84": p84,
        "n": n,
    }


def nres_rows(presets):
    """N_res median and 16/84% per (preset, population set, array, e0), and the SKA white-noise excess
    (median N_res of the SKA with white noise only over the SKA's, minus 1) per e0 and over all e0.

    Parameters
    ----------
    presets : pandas.DataFrame
        :func:`eccpta.resolve.study.preset_table` (``nres_presets.csv``).
    """
    rows = [
        _row(
            "n_res",
            r.conventions,
            r.populations,
            r.array,
            float(r.e0),
            float(r.median),
            p16=float(r.p16),
            p84=float(r.p84),
            n=int(r.n_populations),
        )
        for r in presets.itertuples()
    ]
    for (preset, pops), grp in presets.groupby(["conventions", "populations"], sort=False):
        wide = grp.pivot(index="e0", columns="array", values="median")
        if not {"ska", "ska_white"} <= set(wide.columns):
            continue
        for e0, r in wide.iterrows():
            rows.append(_row("white_excess", preset, pops, "ska_white", float(e0), r["ska_white"] / r["ska"] - 1))
        rows.append(
            _row(
                "white_excess",
                preset,
                pops,
                "ska_white",
                np.nan,
                float(np.median(wide["ska_white"] / wide["ska"]) - 1),
                selection="median over e0",
            )
        )
    return rows


def _median_rows(quantity, values, preset, pops, array, e0, transform=None):
    v = np.asarray(values, dtype=float)
    if transform is not None:
        v = transform(v)
    if v.size == 0:
        return []
    p16, med, p84 = np.percentile(v, [16, 50, 84])
    return [_row(quantity, preset, pops, array, e0, med, p16=p16, p84=p84, n=v.size)]


#: bin width of the redshift histogram whose peak ``peak_z`` is (that of Fig. 6)
Z_BIN = 0.05


def redshift_peak(z):
    """Centre of the most populated bin of width :data:`Z_BIN` from z = 0 (the first of equal ones)."""
    counts = np.bincount(np.floor(np.asarray(z) / Z_BIN).astype(np.int64))
    return (np.argmax(counts) + 0.5) * Z_BIN


def source_rows(sources, preset, pops, spans):
    """Statistics of the resolved sources of one preset, per array and e0 (and over all e0):
    the fraction with SNR < 15, medians of log10 Mc, z, log10 f_2 and e, the fraction with
    e < 0.6 and the fraction with f_2 < 1/T (:func:`eccpta.resolve.statistics.source_statistics`), and
    the peak of the redshift distribution (:func:`redshift_peak`).

    Parameters
    ----------
    sources : pandas.DataFrame
        Resolved sources (:func:`eccpta.resolve.catalogue.read_resolved`): array, e0, mc, z, f2, e, snr.
    preset, pops : str
        Labels of the rows (conventions, population set).
    spans : dict
        ``{array: T [s]}``.
    """
    rows = []
    for array, by_array in sources.groupby("array", sort=True):
        groups = [(float(e0), g) for e0, g in by_array.groupby("e0", sort=True)] + [(np.nan, by_array)]
        for e0, g in groups:
            st = source_statistics(g, spans[array])
            n = st["n_sources"]
            for quantity, key, log in (
                ("median_log10_mc", "mc", True),
                ("median_z", "z", False),
                ("median_log10_f2", "f2", True),
                ("median_e", "e", False),
            ):
                f = np.log10 if log else float
                rows.append(
                    _row(
                        quantity,
                        preset,
                        pops,
                        array,
                        e0,
                        f(st[f"{key}_median"]),
                        p16=f(st[f"{key}_p16"]),
                        p84=f(st[f"{key}_p84"]),
                        n=n,
                    )
                )
            for quantity in ("frac_snr_below_15", "frac_e_below_0.6", "frac_f2_below_1_over_T"):
                rows.append(_row(quantity, preset, pops, array, e0, st[quantity], n=n))
            if n:
                rows.append(_row("peak_z", preset, pops, array, e0, redshift_peak(g["z"].to_numpy(float)), n=n))
    return rows


def fisher_rows(fisher, preset, pops, snr_thresholds=None):
    """Medians (16/84%) of the Fisher errors the paper quotes, per array and SNR bin: Δf_k/f_k,
    ΔΩ [deg^2], Δζ/ζ (all e, e < 0.1, e > 0.6); Δl_0 [deg] for e < 0.2 and e > 0.6, and Δe for
    e > 0.6; and the conditional errors Δζ/ζ with the inclination known (the same e bins) and
    Δl_0 [deg] with γ known (e < 0.2).

    Parameters
    ----------
    fisher : pandas.DataFrame
        Per-source Fisher errors (``fisher_chunk~*.csv``: array, snr, e, d_fk_rel, sky_area_deg2,
        d_zeta_rel, d_l0 [rad], d_e, d_zeta_rel_inc_known, d_l0_gamma_known [rad]).
    snr_thresholds : dict, optional
        ``{array: SNR threshold}`` of the custom arrays (:func:`eccpta.resolve.statistics.fisher_snr_bins`).
    """
    deg = 180 / np.pi
    rows = []
    for array, by_array in fisher.groupby("array", sort=True):
        edges = fisher_snr_bins(array, (snr_thresholds or {}).get(array))
        for lo, hi in zip(edges[:-1], edges[1:]):
            g = by_array[(by_array["snr"] > lo) & (by_array["snr"] <= hi)]
            snr = f"SNR {lo:g}-{hi:g}" if np.isfinite(hi) else f"SNR > {lo:g}"
            for quantity, column, scale, sel in (
                ("fisher_d_fk_rel", "d_fk_rel", 1.0, None),
                ("fisher_sky_area_deg2", "sky_area_deg2", 1.0, None),
                *(
                    (f"fisher_{column}", column, 1.0, sel)
                    for column in ("d_zeta_rel", "d_zeta_rel_inc_known")
                    for sel in (None, ("e < 0.1", g["e"] < 0.1), ("e > 0.6", g["e"] > 0.6))
                ),
                ("fisher_d_l0_deg", "d_l0", deg, ("e < 0.2", g["e"] < 0.2)),
                ("fisher_d_l0_deg", "d_l0", deg, ("e > 0.6", g["e"] > 0.6)),
                ("fisher_d_l0_gamma_known_deg", "d_l0_gamma_known", deg, ("e < 0.2", g["e"] < 0.2)),
                ("fisher_d_e", "d_e", 1.0, ("e > 0.6", g["e"] > 0.6)),
            ):
                part, selection = (g, snr) if sel is None else (g[sel[1]], f"{snr}, {sel[0]}")
                values = part[column].dropna().to_numpy(float) * scale
                for r in _median_rows(quantity, values, preset, pops, array, np.nan):
                    rows.append({**r, "selection": selection})
    return rows


def drift_rows(drift, preset, resolved_pops):
    """The fractions with D_f > 1 and D_gamma > 1 (Figs 9, 10) of the binaries with h > h_th
    (the subsample; array "candidates") and of the SKA-resolved sources (``resolved_pops``).

    Parameters
    ----------
    drift : pandas.DataFrame
        The rows of ``fig09_frequency_drift.csv`` and ``fig10_precession.csv`` (sample, quantity,
        n_total, frac_above_1).
    """
    rows = []
    for (sample, quantity), g in drift.groupby(["sample", "quantity"], sort=True):
        array, pops = ("candidates", "subsample") if sample == "h_above_threshold" else ("ska", resolved_pops)
        rows.append(
            _row(
                f"frac_{quantity}_above_1",
                preset,
                pops,
                array,
                np.nan,
                float(g["frac_above_1"].iloc[0]),
                n=int(g["n_total"].iloc[0]),
            )
        )
    return rows


def headline_table(presets, sources, fisher, spans, subsample_draws, drift=None, snr_thresholds=None):
    """The headline table.

    Parameters
    ----------
    presets : pandas.DataFrame
        ``nres_presets.csv``.
    sources : dict
        ``{preset: resolved sources}``; a preset whose sources all come from ``subsample_draws``
        counts as having resolved the subsample only.
    fisher : dict
        ``{preset: per-source Fisher errors}`` (the subsample).
    spans : dict
        ``{array: T [s]}``.
    subsample_draws : sequence of int
    drift : dict, optional
        ``{preset: rows of the Fig. 9 and 10 tables}`` (:func:`drift_rows`).
    snr_thresholds : dict, optional
        ``{array: SNR threshold}`` of the custom arrays (their Fisher SNR bins).

    Returns
    -------
    pandas.DataFrame
        Columns :data:`HEADLINE_COLUMNS`.
    """
    sub = [int(d) for d in subsample_draws]
    rows = nres_rows(presets)
    for preset, table in sources.items():
        if not set(table["draw"].unique()) <= set(sub):
            rows += source_rows(table, preset, "all", spans)
        rows += source_rows(table[table["draw"].isin(sub)], preset, "subsample", spans)
    for preset, table in fisher.items():
        rows += fisher_rows(table, preset, "subsample", snr_thresholds)
    for preset, table in (drift or {}).items():
        resolved = sources.get(preset)
        only_sub = resolved is None or set(resolved["draw"].unique()) <= set(sub)
        rows += drift_rows(table, preset, "subsample" if only_sub else "all")
    return pd.DataFrame(rows, columns=list(HEADLINE_COLUMNS))
