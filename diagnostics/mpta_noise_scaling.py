"""Diagnostic: MPTA N_res against the level of its white noise.

Usage:  python diagnostics/mpta_noise_scaling.py DRAWS_H5 [config.yaml] [every]
(a draws chunk file of rule population_draws; default config/config.yaml; every 4th population).

Resolves the chosen populations of the chunk in the MPTA with its configured per-pulsar sigma_w
multiplied by 1, 0.5, 0.3, 0.2 and 0.1 (same pulsars, span, cadence, threshold, background)
and prints the median sigma_w and the mean, median and 16/84 % of N_res for each factor.
"""

import sys
from pathlib import Path

import numpy as np
import yaml

from eccpta.arrays.pta import PTA
from eccpta.population.store import DrawsFile
from eccpta.resolve.study import resolve_in_array
from eccpta.settings import StudySettings

FACTORS = (1.0, 0.5, 0.3, 0.2, 0.1)


def main(path, config_path, every):
    settings = StudySettings.parse(yaml.safe_load(Path(config_path).read_text()))
    draws = DrawsFile(path)
    base = settings.arrays.array("mpta")
    rows = range(0, len(draws.records), every)
    pops = [draws.binaries(k) for k in rows]
    for factor in FACTORS:
        pta = PTA(base.psr_ra, base.psr_dec, base.span, base.cadence, base.sigma_w * factor)
        n = [
            resolve_in_array(pop, draws.background("mpta", k), "mpta", pta, settings).index.size
            for k, pop in zip(rows, pops)
        ]
        print(
            f"sigma_w x {factor}: median sigma_w {np.median(pta.sigma_w) * 1e9:.0f} ns; N_res mean {np.mean(n):.2f}, "
            f"median {np.median(n):g}, 16/84% {np.percentile(n, 16):g}/{np.percentile(n, 84):g} "
            f"({len(n)} populations)",
            flush=True,
        )


if __name__ == "__main__":
    main(
        sys.argv[1],
        sys.argv[2] if len(sys.argv) > 2 else "config/config.yaml",
        int(sys.argv[3]) if len(sys.argv) > 3 else 4,
    )
