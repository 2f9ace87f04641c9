"""The study's figures: arrays (Figs 1, 2 and the catalogue comparison: :mod:`~eccpta.figures.arrays`),
resolving (Fig. 3: :mod:`~eccpta.figures.resolve`), the resolved sources (Figs 5, 6:
:mod:`~eccpta.figures.sources`), the strain of example binaries (Fig. 7: :mod:`~eccpta.figures.strain`),
parameter estimation (Figs 8, A1: :mod:`~eccpta.figures.fisher`) and the binaries' drift during the
observation (Figs 9, 10: :mod:`~eccpta.figures.evolution`); shared style in :mod:`~eccpta.figures.style`."""
