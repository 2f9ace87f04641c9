"""Resolving individual binaries (paper Sect. 4.3): iterative SNR evaluation and background
subtraction (:mod:`~eccpta.resolve.iterate`), the study's populations in the named arrays
(:mod:`~eccpta.resolve.study`), the resolved catalogue file (:mod:`~eccpta.resolve.catalogue`)
and the h_th and convention studies (:mod:`~eccpta.resolve.experiments`).
"""

from .iterate import Resolution, resolve_one_at_a_time, resolve_sources, resolve_sweep
from .study import nres_summary, resolve_chunk, resolve_in_array, resolve_population

__all__ = [
    "Resolution",
    "resolve_sources",
    "resolve_sweep",
    "resolve_one_at_a_time",
    "resolve_population",
    "resolve_in_array",
    "resolve_chunk",
    "nres_summary",
]
