"""Shared figure style: the Agg pyplot, colours and labels of the arrays, reproducible saving."""

from __future__ import annotations

__all__ = ["MPTA_COLOUR", "SKA_COLOUR", "ARRAY_LABELS", "array_label", "E0_COLOURS", "pyplot", "save"]

MPTA_COLOUR = "tab:blue"
SKA_COLOUR = "tab:orange"
#: colours of the three reference e0 of the paper's Figs 5-7 (e0 = 0, 0.5, 0.9)
E0_COLOURS = ("tab:blue", "tab:orange", "tab:purple")
#: axis and legend labels of the arrays
ARRAY_LABELS = {"mpta": "MPTA", "ska": "SKA", "ska_white": "SKA, white noise only"}


def array_label(array) -> str:
    """The label of an array: :data:`ARRAY_LABELS`, or its name (a custom array)."""
    return ARRAY_LABELS.get(array, array)


def pyplot():
    """matplotlib.pyplot on the non-interactive Agg backend."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save(fig, png, pdf):
    """Save ``fig`` as PNG and PDF (PDF without CreationDate, so the bytes are reproducible)."""
    fig.savefig(png, dpi=150, format="png", metadata={"Software": None})
    fig.savefig(pdf, format="pdf", metadata={"CreationDate": None})
    pyplot().close(fig)
