"""Diagnostic: where are the resolved sources whose frequency drifts by more than a bin (D_f > 1)?

Usage:  python diagnostics/drift_tail.py [results_dir] [preset] [config.yaml]
(defaults results, paper, config/config.yaml; the config must hold arrays.ska.span_yr, so pass
config/config.yaml for the quick config's results too, which inherit its span).

For the SKA (red + white noise) and the SKA with white noise only, over every resolved source of
the preset (results_dir/resolve/<preset>/chunk~*.h5): the number of sources, the median log10 D_f
(D_f = f_k' T^2, docs/equations.md §8; the paper: "the bulk ~1e-3"), the fraction with D_f > 1,
and per log10 f_2 bin the share of the sources, their fraction with D_f > 1 and the share of all
D_f > 1 sources the bin holds.
"""

import sys
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from eccpta.constants import YR
from eccpta.figures.evolution import drift_values
from eccpta.resolve.catalogue import read_resolved

F2_EDGES = (-np.inf, -8.5, -8.0, -7.5, np.inf)


def main(results="results", preset="paper", config="config/config.yaml"):
    span = float(yaml.safe_load(Path(config).read_text())["arrays"]["ska"]["span_yr"]) * YR
    files = sorted(Path(results, "resolve", preset).glob("chunk~*.h5"))
    if not files:
        sys.exit(f"no resolved catalogues under {Path(results, 'resolve', preset)}")
    sources = pd.concat([read_resolved(f)[0] for f in files], ignore_index=True)
    labels = [f"{lo:g}..{hi:g}" for lo, hi in zip(F2_EDGES[:-1], F2_EDGES[1:])]
    for array in ("ska", "ska_white"):
        s = sources[sources["array"] == array]
        d_f = drift_values(s, span)["D_f"].to_numpy()
        above = d_f > 1
        print(
            f"{array}: {len(s)} sources from {len(files)} catalogues, median log10 D_f "
            f"{np.median(np.log10(d_f)):.2f}, D_f > 1: {above.mean():.4f} ({above.sum()})"
        )
        bins = pd.cut(np.log10(s["f2"].to_numpy()), F2_EDGES, labels=labels, right=False)
        table = pd.DataFrame({"f2_bin": bins, "above": above}).groupby("f2_bin", observed=False)["above"]
        out = pd.DataFrame(
            {
                "share_of_sources": table.size() / len(s),
                "frac_D_f_above_1": table.mean(),
                "share_of_D_f_above_1": table.sum() / max(above.sum(), 1),
            }
        )
        print(out.to_string(float_format=lambda v: f"{v:.4f}"), "\n")


if __name__ == "__main__":
    main(*sys.argv[1:])
