"""The posterior check of the validation sample (docs/fisher.md, "Posterior check"): each selected
source with the array draw and final background of its Fisher errors (from the resolve step's
catalogue), two seeded posterior runs, and their widths beside the source's Fisher errors.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..population.distribution import population_seed
from ..population.store import COLUMNS
from ..resolve.catalogue import read_final_backgrounds, read_resolved
from .derivatives import PARAMETERS
from .posterior import CREDIBLE, posterior_errors

__all__ = [
    "WIDTHS",
    "WIDTH_PARAMETER",
    "POSTERIOR_SEED_KEY",
    "TRUST_TOLERANCE",
    "TRUST_GROUPS",
    "fisher_within",
    "source_mask",
    "locate_source",
    "posterior_row",
    "median_table",
    "trust_limits",
]

#: the compared widths: posterior key -> Fisher column (e-degenerate Fisher rows: d_l0 is l0 + gamma)
WIDTHS = ("d_zeta_rel", "d_fk_rel", "d_e", "d_inc", "d_psi", "d_l0", "d_gamma", "sky_area_deg2")
#: the parameter of each width, as ``prior_bounded`` names it (:func:`eccpta.fisher.posterior.summarise`)
WIDTH_PARAMETER = dict(zip(WIDTHS, (*PARAMETERS[:7], "sky")))
#: key of the posterior runs' seeds in SeedSequence([seed, key, source, run])
POSTERIOR_SEED_KEY = 2122
#: the Fisher sky area 2 pi sin(theta) sqrt(det) holds 1 - e^-1; this factor makes it the CREDIBLE area
SKY_TO_CREDIBLE = -np.log(1 - CREDIBLE)
#: a Fisher error is trusted where it lies within this fraction of the posterior width
TRUST_TOLERANCE = 0.2


def source_mask(sources, row):
    """The rows of a resolve catalogue (``sources``, :func:`eccpta.resolve.catalogue.read_resolved`) that
    are the source of a Fisher-table ``row``: its population (model, draw, array, e0, C) and its f_k and
    zeta to a relative 1e-5 (the tables print 7 digits) with no absolute tolerance (both are far below
    numpy's default of 1e-8, which would match every source). Boolean Series."""
    return (
        (sources["model"] == int(row["model"]))
        & (sources["draw"] == int(row["draw"]))
        & (sources["array"] == str(row["array"]))
        & np.isclose(sources["e0"], row["e0"])
        & np.isclose(sources["C"], row["C"])
        & np.isclose(sources["fk"], row["fk"], rtol=1e-5, atol=0.0)
        & np.isclose(sources["zeta"], row["zeta"], rtol=1e-5, atol=0.0)
    )


def locate_source(row, resolved_paths, settings, pool=None):
    """The source of a Fisher-table row, its array and its population's final background.

    Parameters
    ----------
    row : mapping
        A row of :func:`eccpta.fisher.study.fisher_chunk` (model, e0, C, draw, array, fk, zeta, ...).
    resolved_paths : sequence of path
        The resolve step's catalogues of the row's preset (:func:`eccpta.resolve.catalogue.write_resolved`);
        the one holding the row's source is used.
    settings : eccpta.settings.StudySettings
        The settings of the row's preset.
    pool : MSPPool, optional

    Returns
    -------
    source : dict
    pta : eccpta.arrays.pta.PTA
    background : eccpta.signal.background.Background
    """
    model, draw, array = int(row["model"]), int(row["draw"]), str(row["array"])
    for path in resolved_paths:
        sources, _ = read_resolved(path)
        if sources.empty:
            continue
        match = source_mask(sources, row)
        if match.sum() > 1:
            raise LookupError(
                f"{int(match.sum())} resolved sources of {path} match f_k = {row['fk']} Hz, zeta = {row['zeta']} "
                f"in model {model}, draw {draw}, e0 = {row['e0']}, C = {row['C']}, array {array}"
            )
        if match.any():
            hit = sources[match].iloc[0]
            key = (array, model, float(hit["e0"]), float(hit["C"]), draw)
            background = read_final_backgrounds(path)[key]
            seed = population_seed(settings.draws, model, key[2], key[3], draw).entropy
            source = {c: float(hit[c]) for c in COLUMNS}
            return source, settings.arrays.array(array, seed=seed, pool=pool), background
    raise LookupError(
        f"no resolved source with f_k = {row['fk']} Hz, zeta = {row['zeta']} in model {model}, draw {draw}, "
        f"e0 = {row['e0']}, C = {row['C']}, array {array}"
    )


def posterior_row(row, source_id, resolved_paths, settings, sampler, pool=None):
    """Two seeded posterior runs of a Fisher-table row and their comparison with its Fisher errors.

    Parameters
    ----------
    row : mapping
        A row of the selection (:func:`eccpta.fisher.selection.select_sources`).
    source_id : int
        The source's number in the selection (keys its seeds).
    resolved_paths, settings, pool
        As for :func:`locate_source`.
    sampler : mapping
        Keywords of :func:`eccpta.fisher.posterior_errors` (sampler and prior options).

    Returns
    -------
    dict
        The row's identity columns, ``post_<w>``, ``fisher_<w>`` (the sky area as the CREDIBLE
        area), ``ratio_<w>`` = posterior / Fisher and ``agree_<w>`` = |first run / second run - 1| for
        every width of :data:`WIDTHS` (of the compared quantity: l0 + gamma for e-degenerate rows'
        ``d_l0``), ``n_modes``, ``prior_bounded`` (";"-joined), ``converged`` (both runs),
        ``run_agreement`` (the largest ``agree_<w>``), ``ess``, ``n_likelihood_calls`` and ``seconds``
        (both runs).
    """
    src, pta, background = locate_source(row, resolved_paths, settings, pool)
    options = settings.signal.snr_options
    timing_model = options.pop("timing_model") or "astrometric"
    runs = []
    for run in (0, 1):
        key = [settings.seed, POSTERIOR_SEED_KEY, int(source_id), run]
        seed = int(np.random.SeedSequence(key).generate_state(1)[0])
        runs.append(posterior_errors(src, pta, background, timing_model=timing_model, seed=seed, **options, **sampler))
    a, b = runs
    degenerate = "e_degenerate" in str(row.get("flags", ""))
    out = {k: row[k] for k in ("model", "e0", "C", "draw", "array", "snr_bin", "e_class", "snr", "e")}
    out["source"] = int(source_id)
    for w in WIDTHS:
        compared = "d_l0_plus_gamma" if (w == "d_l0" and degenerate) else w
        fisher = float(row[w]) * (SKY_TO_CREDIBLE if w == "sky_area_deg2" else 1.0)
        out[f"post_{w}"], out[f"fisher_{w}"] = a[compared], fisher
        out[f"ratio_{w}"] = a[compared] / fisher if fisher > 0 else np.nan
        out[f"agree_{w}"] = abs(a[compared] / b[compared] - 1) if b[compared] > 0 else np.nan
    diffs = [out[f"agree_{w}"] for w in WIDTHS if np.isfinite(out[f"agree_{w}"])]
    out.update(
        n_modes=a["n_modes"],
        prior_bounded=";".join(a["prior_bounded"]),
        converged=bool(a["converged"] and b["converged"]),
        run_agreement=max(diffs) if diffs else np.nan,
        ess=a["ess"],
        n_likelihood_calls=a["n_likelihood_calls"] + b["n_likelihood_calls"],
        seconds=a["seconds"] + b["seconds"],
    )
    return out


def median_table(table, by=("array", "snr_bin")):
    """Per group of the columns ``by`` (default: array and SNR bin; ``("array", "e_class", "snr_bin")``
    splits each bin by e class), in the table's order: the number of sources (``n``), the median ratio
    posterior / Fisher of every width (``ratio_<w>``) and the median relative difference of its two
    runs (``agree_<w>``)."""
    by = list(by)
    columns = [f"{kind}_{w}" for kind in ("ratio", "agree") for w in WIDTHS]
    if table.empty:
        return pd.DataFrame(columns=[*by, "n", *columns])
    groups = table.groupby(by, sort=False)
    med = groups[columns].median().reset_index()
    med.insert(len(by), "n", groups.size().to_numpy())
    return med


def fisher_within(ratio, tolerance=TRUST_TOLERANCE):
    """Whether a Fisher error lies within ``tolerance`` of the posterior width, from ``ratio`` =
    posterior width / Fisher error (array_like): |1/ratio - 1| <= tolerance; False for a ratio that is
    not positive or NaN. Same shape as ``ratio`` (bool)."""
    r = np.asarray(ratio, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return (r > 0) & (np.abs(1 / r - 1) <= tolerance)


def _lower_edge(label):
    """The lower SNR edge of a bin label of :func:`eccpta.fisher.selection.select_sources` ("5-10", ">15")."""
    return float(str(label).lstrip(">").split("-")[0])


#: the columns of a :func:`median_table` that :func:`trust_limits` keeps apart (all but the SNR bin)
TRUST_GROUPS = ("array", "e_class")


def trust_limits(medians, tolerance=TRUST_TOLERANCE):
    """Per array (and e class, where ``medians`` has one) and width, the SNR above which the Fisher
    error lies within ``tolerance`` of the posterior width.

    That is the lower edge of the lowest SNR bin from which, in every bin up to the last, the median
    ratio posterior / Fisher of :func:`median_table` passes :func:`fisher_within`; NaN where the last
    bin does not.

    Returns
    -------
    pandas.DataFrame
        Columns array, [e_class,] width, snr_above, bins_within (the bins that meet the tolerance, of all).
    """
    keys = [c for c in TRUST_GROUPS if c in medians.columns]
    rows = []
    for key, grp in medians.groupby(keys, sort=False):
        grp = grp.assign(edge=grp["snr_bin"].map(_lower_edge)).sort_values("edge")
        for w in WIDTHS:
            ratio = grp[f"ratio_{w}"].to_numpy(float)
            within = fisher_within(ratio, tolerance)
            above = np.nan
            for k in range(ratio.size - 1, -1, -1):  # from the last bin down, while they all meet it
                if not within[k]:
                    break
                above = float(grp["edge"].iloc[k])
            within_text = f"{within.sum()} of {ratio.size}"
            rows.append({**dict(zip(keys, key)), "width": w, "snr_above": above, "bins_within": within_text})
    return pd.DataFrame(rows, columns=[*keys, "width", "snr_above", "bins_within"])
