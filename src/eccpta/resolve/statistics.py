"""Statistics of resolved sources that the paper quotes (Sect. 5.1 and the abstract), shared by the
figures (eccpta.figures.sources) and the headline table (eccpta.report.headline)."""

from __future__ import annotations

import numpy as np

__all__ = ["SNR_SPLIT", "E_SPLIT", "fisher_snr_bins", "source_statistics"]

#: Sect. 5.1: "90% of the detected systems present SNR < 15" (SKA)
SNR_SPLIT = 15.0
#: abstract: the resolved binaries "prefer low eccentricity values (< 0.6)"
E_SPLIT = 0.6


def fisher_snr_bins(array, snr_threshold=None):
    """SNR bin edges of an array's Fisher errors (Figs 8, A1): from its threshold, the paper's 3 for the
    MPTA and 5 for the SKA, or ``snr_threshold`` (a custom array's), through 10 and 15 (those above it) to inf."""
    lo = float(snr_threshold) if snr_threshold is not None else (3.0 if array == "mpta" else 5.0)
    return (lo, *(e for e in (10.0, 15.0) if e > lo), np.inf)


def source_statistics(table, span):
    """The statistics of a set of resolved sources the paper quotes.

    Parameters
    ----------
    table : pandas.DataFrame
        Resolved sources of one array (columns mc [Msun], z, f2 [Hz], e, snr).
    span : float
        The array's T [s].

    Returns
    -------
    dict
        n_sources; ``<x>_median``, ``<x>_p16``, ``<x>_p84`` of mc [Msun], z, f2 [Hz] and e;
        ``frac_e_below_0.6``, ``frac_f2_below_1_over_T``, ``frac_snr_below_15`` (NaN without sources).
    """
    n = len(table)
    out = {"n_sources": n}
    for col in ("mc", "z", "f2", "e"):
        q = np.percentile(table[col], [50, 16, 84]) if n else [np.nan] * 3
        out.update({f"{col}_median": q[0], f"{col}_p16": q[1], f"{col}_p84": q[2]})

    def fraction(mask):
        return float(np.mean(mask)) if n else np.nan

    out[f"frac_e_below_{E_SPLIT:g}"] = fraction(table["e"].to_numpy(float) < E_SPLIT)
    out["frac_f2_below_1_over_T"] = fraction(table["f2"].to_numpy(float) * span < 1)
    out["frac_snr_below_15"] = fraction(table["snr"].to_numpy(float) < SNR_SPLIT)
    return out
