"""Pulsar timing arrays and their noise: the public entry point of :mod:`eccpta.arrays.pta`
(``from eccpta.pta import PTA, mpta, ska``)."""

from .arrays.pta import (
    ARRAY_NAMES,
    MPTA_DEFAULTS,
    PTA,
    SKA_DEFAULTS,
    mpta,
    powerlaw_psd,
    ska,
)

__all__ = ["PTA", "mpta", "ska", "array_from_config", "powerlaw_psd", "ARRAY_NAMES", "MPTA_DEFAULTS", "SKA_DEFAULTS"]


def array_from_config(name, arrays=None, *, seed=None, pool=None):
    """One of :data:`ARRAY_NAMES` or of the section's ``custom`` arrays, built from the config section
    ``arrays`` (a dict; None: the defaults).

    ``seed``: the SKA draw's seed (e.g. a population's SeedSequence entropy; unused for the others);
    ``pool``: the SKA pool. Equal to ``eccpta.settings.ArraysSettings.parse(arrays).array(name, ...)``."""
    from .settings import ArraysSettings

    return ArraysSettings.parse(arrays).array(name, seed=seed, pool=pool)
