"""Parameter estimation (paper Sect. 3.2, 5.3): the 9-parameter Fisher matrix of a resolved binary
(:mod:`~eccpta.fisher.matrix`), its inversion with the known degeneracies and the sky area
(:mod:`~eccpta.fisher.errors`), the study's subsample (:mod:`~eccpta.fisher.study`), and the
posterior check of the Fisher errors (:mod:`~eccpta.fisher.likelihood`, :mod:`~eccpta.fisher.posterior`;
``posterior_errors`` needs the ``posterior`` extra, dynesty).

``fisher_errors(source, pta, background=None, **conventions)`` takes the arguments of
:func:`eccpta.snr.snr`.
"""

from .errors import covariance, fisher_errors, sky_area_deg2
from .matrix import PARAMETERS, fisher_matrix
from .posterior import posterior_errors

__all__ = ["PARAMETERS", "fisher_matrix", "fisher_errors", "covariance", "sky_area_deg2", "posterior_errors"]
