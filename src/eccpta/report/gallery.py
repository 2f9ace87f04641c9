"""The results gallery: a finished run's figures, headline table and comparison summary on one
Markdown page (docs/results.md), with figures small enough to keep in the repository."""

from __future__ import annotations

import io
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
from PIL import Image

__all__ = [
    "GALLERY_FIGURES",
    "ROBUSTNESS_FIGURE",
    "POSTERIOR_FIGURE",
    "MAX_PNG_BYTES",
    "shrink_png",
    "nres_markdown",
    "headline_markdown",
    "summary_lines",
    "gallery_markdown",
    "config_label",
    "read_headline",
]

#: largest PNG the gallery keeps [bytes]
MAX_PNG_BYTES = 300_000
#: the gallery's figures: (file stem under figures/ with ``{preset}`` for the per-preset ones, title)
GALLERY_FIGURES = (
    ("fig01_sky", "Fig. 1: the MPTA pulsars, the SKA pool and one SKA draw on the sky"),
    ("fig02_sensitivity", "Fig. 2: sensitivity curves of the two arrays"),
    ("fig03_threshold", "Fig. 3: N_res against the candidate threshold h_th"),
    ("fig04_nres_vs_e0", "Fig. 4: N_res against e0 in every preset, beside the paper"),
    ("{preset}/fig05_snr_distribution", "Fig. 5: SNR of the SKA detections ({preset} preset)"),
    ("{preset}/fig06_source_properties", "Fig. 6: properties of the resolved sources ({preset} preset)"),
    ("fig07_strain_examples", "Fig. 7: strain of two example binaries, the background and the SKA curve"),
    ("{preset}/fig08_fisher_ska", "Fig. 8: Fisher errors of the SKA sources ({preset} preset)"),
    ("{preset}/fig09_frequency_drift", "Fig. 9: frequency drift during the observation ({preset} preset)"),
    ("{preset}/fig10_precession", "Fig. 10: periastron precession during the observation ({preset} preset)"),
    ("{preset}/figA1_fisher_mpta", "Fig. A1: Fisher errors of the MPTA sources ({preset} preset)"),
)
#: the robustness study's figure, in the gallery of a run with ``robustness.enabled``
ROBUSTNESS_FIGURE = ("robustness", "Which claims are robust: each claim per variant, beside the paper's value")
#: the posterior check's figure (its preset in place of ``{preset}``), in the gallery of a run with
#: ``resolve.posterior.in_report``
POSTERIOR_FIGURE = (
    "{preset}/posterior_validation",
    "The posterior check: posterior 68% half-width / Fisher error against SNR ({preset} preset)",
)


def shrink_png(source, target, max_bytes=MAX_PNG_BYTES):
    """Copy the PNG ``source`` to ``target``, downscaled by factors of 0.8 (then reduced to a 256-colour
    palette) until it has at most ``max_bytes``. Deterministic: the same input gives the same bytes."""
    source, target = Path(source), Path(target)
    if source.stat().st_size <= max_bytes:
        shutil.copyfile(source, target)
        return
    image = Image.open(source).convert("RGB")
    scale = 1.0
    while True:
        size = (max(1, round(image.width * scale)), max(1, round(image.height * scale)))
        candidate = image.resize(size, Image.Resampling.LANCZOS).quantize(256)
        buffer = io.BytesIO()
        candidate.save(buffer, format="PNG", optimize=True)
        if buffer.tell() <= max_bytes or min(size) < 64:
            break
        scale *= 0.8
    if buffer.tell() > max_bytes:
        raise ValueError(f"{source}: cannot be reduced to {max_bytes} bytes")
    target.write_bytes(buffer.getvalue())


def _interval(row):
    def fmt(x):
        return f"{x:.3g}"

    return f"{fmt(row['value'])} [{fmt(row['p16'])}, {fmt(row['p84'])}]"


def nres_markdown(headline):
    """N_res median [16-84%] per preset, array and e0 (rows) from the headline table, as Markdown."""
    nres = headline[headline["quantity"] == "n_res"]
    arrays = list(dict.fromkeys(nres["array"]))
    lines = ["| preset (populations) | e0 | " + " | ".join(arrays) + " |", "|---|---|" + "---|" * len(arrays)]
    for (preset, pops, e0), group in nres.groupby(["conventions", "populations", "e0"], sort=False):
        cells = {r["array"]: _interval(r) for r in group.to_dict("records")}
        lines.append(f"| {preset} ({pops}) | {e0:g} | " + " | ".join(cells.get(a, "–") for a in arrays) + " |")
    return "\n".join(lines)


def headline_markdown(headline, e0_values):
    """Every other headline quantity at the given e0 (and those without an e0), one column per preset."""
    rest = headline[
        (headline["quantity"] != "n_res") & (headline["e0"].isna() | headline["e0"].isin(list(e0_values)))
    ].copy()
    rest["column"] = rest["conventions"] + " (" + rest["populations"] + ")"
    rest["e0"] = [f"{e0:g}" if np.isfinite(e0) else "" for e0 in rest["e0"]]
    columns = list(dict.fromkeys(rest["column"]))
    keys = ["quantity", "array", "e0", "selection"]
    lines = [
        "| quantity | array | e0 | selection | " + " | ".join(columns) + " |",
        "|---|---|---|---|" + "---|" * len(columns),
    ]
    for key, group in rest.groupby(keys, sort=False):
        values = {
            r["column"]: (f"{r['value']:.3g}" + ("" if np.isnan(r["n"]) else f" (n = {r['n']:.0f})"))
            for r in group.to_dict("records")
        }
        lines.append("| " + " | ".join(key) + " | " + " | ".join(values.get(c, "–") for c in columns) + " |")
    return "\n".join(lines)


def summary_lines(comparison_md):
    """The summary that opens ``report/comparison.md``: the lines between its title and its table notes."""
    body = comparison_md.splitlines()[1:]
    end = next(i for i, line in enumerate(body) if line.startswith("In the table,"))
    return "\n".join(body[:end]).strip()


def config_label(paths, base="config/config.yaml"):
    """The config files of a run in words: ``base`` first, then the overlays merged on top of it
    ("`config/config.yaml` with `a.yaml` and `b.yaml`")."""
    names = [f"`{p}`" for p in sorted(paths, key=lambda p: p != base)]
    return " with ".join([names[0], " and ".join(names[1:])]) if len(names) > 1 else "".join(names)


def gallery_markdown(*, provenance, provenance_path, config_name, summary, nres, headline, figures):
    """The gallery page. ``figures``: (title, relative PNG path) pairs; ``provenance``: the run's record,
    read from ``provenance_path``; ``config_name``: the config files of the run."""
    lines = [
        "# Results of the study",
        "",
        f"Made by `snakemake --cores 2 gallery` from a finished run of {config_name} at commit "
        f"`{provenance['git_commit']}` (config SHA-256 `{provenance['config_sha256'][:16]}…`, "
        f"`{provenance_path}`). Every number and figure below comes from that run's outputs: "
        "`report/comparison.md` (the paper beside us, each difference with its measured cause), "
        "`tables/headline.csv` and `figures/`. The presets are explained in docs/conventions.md.",
        "",
        "## The paper beside this run",
        "",
        summary,
        "",
        "## N_res: median [16–84%] of the populations",
        "",
        nres,
        "",
        "## Other headline numbers (medians and fractions)",
        "",
        headline,
        "",
        "## Figures",
        "",
    ]
    for title, path in figures:
        lines += [f"### {title}", "", f"![{title}]({path})", ""]
    return "\n".join(lines)


def read_headline(path):
    """The headline table with the empty strings of its key columns kept (not read as NaN)."""
    return pd.read_csv(
        path, keep_default_na=False, na_values={"value": [""], "p16": [""], "p84": [""], "n": [""], "e0": [""]}
    )
