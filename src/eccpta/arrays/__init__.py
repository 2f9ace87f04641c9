"""Pulsar timing arrays (paper Sect. 4.2): the MPTA and SKA arrays and their noise
(:mod:`~eccpta.arrays.pta`, also importable as :mod:`eccpta.pta`), the simulated Galactic MSP
population and SKA survey behind the SKA pool (:mod:`~eccpta.arrays.msp_population`,
:mod:`~eccpta.arrays.dm_grid`) and the hasasia sensitivity curves
(:mod:`~eccpta.arrays.sensitivity`).

Arrays of your own: :meth:`eccpta.pta.PTA.from_table` (a CSV table, :mod:`~eccpta.arrays.table`),
:meth:`eccpta.pta.PTA.from_toas` and :func:`from_pint` (real TOAs and design matrices, read with PINT,
:mod:`~eccpta.arrays.pint_data`).
"""

from .pint_data import from_pint

__all__ = ["from_pint"]
