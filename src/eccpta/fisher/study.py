"""Fisher errors of every source resolved in the study's subsample (paper Sect. 5.3).

Every source resolved in a subsample population (``resolve.subsample.draws`` of every
distribution) gets its Fisher errors with the same harmonic set, conventions and noise as the SNR
that resolved it: the population's final background in that array (every resolved source
subtracted, so its own contributions are out), as the resolve step stored it
(:mod:`eccpta.resolve.catalogue`), plus pulsar noise.
"""

from __future__ import annotations

import pandas as pd

from ..arrays.msp_population import MSPPool
from ..population.distribution import population_seed
from ..population.store import COLUMNS
from ..resolve.catalogue import POPULATION_KEYS, read_final_backgrounds, read_resolved
from ..resolve.study import fixed_arrays
from .errors import CONDITIONAL, fisher_errors

__all__ = ["ERROR_COLUMNS", "fisher_chunk"]

#: columns of :func:`eccpta.fisher.fisher_errors` in the output table (the SNR is ``snr``)
ERROR_COLUMNS = (
    "d_zeta_rel",
    "d_fk_rel",
    "d_e",
    "d_inc",
    "d_psi",
    "d_l0",
    "d_gamma",
    "sky_area_deg2",
    "cond",
    "flags",
    *CONDITIONAL,
)


def fisher_chunk(resolved_h5, settings, *, draws=None, arrays=None, pool=None):
    """Fisher errors of the resolved sources of the subsample populations of a resolve chunk file.

    Parameters
    ----------
    resolved_h5 : path
        The resolve step's catalogue of a draws chunk (:func:`eccpta.resolve.catalogue.write_resolved`,
        resolved with the conventions of ``settings``), holding the final backgrounds of ``draws``.
    settings : eccpta.settings.StudySettings
        The study's settings (the conventions: ``settings.signal``).
    draws : sequence of int, optional
        Draw numbers to treat; default ``resolve.subsample.draws``.
    arrays : sequence of str, optional
        Arrays; default the SKA and the MPTA (the paper's) and the custom arrays (``arrays.custom``).
    pool : MSPPool or path, optional

    Returns
    -------
    pandas.DataFrame
        One row per resolved source, in the order of the catalogue's populations and then of
        ``arrays``: model, e0, C, draw, array, the population columns, ``snr`` (of the resolve step),
        ``snr_fisher`` (sqrt(Gamma_zz) zeta, the same number) and :data:`ERROR_COLUMNS`.
    """
    study, options = settings.draws, settings.signal.snr_options
    arrays = ("ska", "mpta", *settings.arrays.custom_names) if arrays is None else tuple(arrays)
    fixed = fixed_arrays(settings, arrays)
    keep = {int(d) for d in (settings.resolve.subsample.draws if draws is None else draws)}
    if pool is not None and not isinstance(pool, MSPPool):
        pool = MSPPool.from_hdf5(pool)
    columns = ["model", "e0", "C", "draw", "array", *COLUMNS, "snr", "snr_fisher", *ERROR_COLUMNS]
    sources, _ = read_resolved(resolved_h5)
    if sources.empty:
        return pd.DataFrame(columns=columns)
    finals = read_final_backgrounds(resolved_h5)
    rows = []
    sources = sources[sources["draw"].isin(keep) & sources["array"].isin(arrays)]
    for key, group in sources.groupby(list(POPULATION_KEYS), sort=False):
        model, e0, C, draw = key
        seed = population_seed(study, model, e0, C, draw).entropy
        by_array = dict(tuple(group.groupby("array", sort=False)))
        for array in (a for a in arrays if a in by_array):
            background = finals.get((array, *key))
            if background is None:
                raise ValueError(
                    f"{resolved_h5} holds no final background of population (model={model}, e0={e0:g}, C={C:g}, "
                    f"draw={draw}) in {array}: resolve it with draw {draw} among the kept draws "
                    "(resolve.subsample.draws)"
                )
            pta = fixed[array] if array in fixed else settings.arrays.array(array, seed=seed, pool=pool)
            for source in by_array[array].to_dict("records"):
                binary = {c: float(source[c]) for c in COLUMNS}  # stored in single precision but f_k
                err = fisher_errors(binary, pta, background, **options)
                rows.append(
                    {
                        **{k: source[k] for k in ("model", "e0", "C", "draw", "array")},
                        **binary,
                        "snr": float(source["snr"]),
                        "snr_fisher": err["snr"],
                        **{c: err[c] for c in ERROR_COLUMNS},
                    }
                )
    return pd.DataFrame(rows, columns=columns)
