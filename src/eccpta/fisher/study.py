"""Fisher errors of every source resolved in the study's subsample (paper Sect. 5.3).

Each subsample population (``resolve.subsample.draws`` of every distribution) is resolved again in
the array, exactly as in the resolve step, and every resolved source gets its Fisher errors with
the same harmonic set, conventions and noise as the SNR that resolved it: the population's final
background in that array (every resolved source subtracted, so its own contributions are out) plus
pulsar noise.
"""

from __future__ import annotations

import pandas as pd

from ..arrays.msp_population import MSPPool
from ..population.distribution import population_seed
from ..population.store import COLUMNS, DrawsFile
from ..resolve.study import fixed_arrays, resolve_in_array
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


def fisher_chunk(draws_h5, settings, *, draws=None, arrays=None, pool=None):
    """Fisher errors of the resolved sources of the subsample populations of a draws chunk file.

    Parameters
    ----------
    draws_h5 : path
        Draws chunk file (:class:`eccpta.population.store.DrawsFile`).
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
        One row per resolved source: model, e0, C, draw, array, the population columns, ``snr``
        (of the resolve step), ``snr_fisher`` (sqrt(Gamma_zz) zeta, the same number) and
        :data:`ERROR_COLUMNS`.
    """
    study, options = settings.draws, settings.signal.snr_options
    arrays = ("ska", "mpta", *settings.arrays.custom_names) if arrays is None else tuple(arrays)
    fixed = fixed_arrays(settings, arrays)
    keep = {int(d) for d in (settings.resolve.subsample.draws if draws is None else draws)}
    if pool is not None and not isinstance(pool, MSPPool):
        pool = MSPPool.from_hdf5(pool)
    chunk = DrawsFile(draws_h5)
    rows = []
    for k, rec in enumerate(chunk.records):
        model, draw = int(rec["model"]), int(rec["draw"])
        if draw not in keep:
            continue
        pop = chunk.binaries(k)
        seed = population_seed(study, model, chunk.e0, chunk.C, draw).entropy
        for array in arrays:
            pta = fixed[array] if array in fixed else settings.arrays.array(array, seed=seed, pool=pool)
            res = resolve_in_array(pop, chunk.background(settings.arrays.background(array), k), array, pta, settings)
            for j, s in zip(res.index, res.snr):
                source = pop.iloc[j]
                err = fisher_errors(source.to_dict(), pta, res.background, **options)
                rows.append(
                    {
                        "model": model,
                        "e0": chunk.e0,
                        "C": chunk.C,
                        "draw": draw,
                        "array": array,
                        **source.to_dict(),
                        "snr": float(s),
                        "snr_fisher": err["snr"],
                        **{c: err[c] for c in ERROR_COLUMNS},
                    }
                )
    return pd.DataFrame(
        rows, columns=["model", "e0", "C", "draw", "array", *COLUMNS, "snr", "snr_fisher", *ERROR_COLUMNS]
    )
