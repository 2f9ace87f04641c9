"""Benchmark: all candidate population models and their A_yr (budget: <= 5 minutes).

Usage:  /work/venv/bin/python benchmarks/bench_model_library.py [config.yaml]
(default config/config.yaml; its population_models section is used).  Prints wall times.
"""

import sys
import time
from pathlib import Path

import yaml

from eccpta.population.model_library import build_library


def main(path: str) -> None:
    cfg = yaml.safe_load(Path(path).read_text()).get("population_models", {})
    t0 = time.perf_counter()
    rows, models, summary = build_library(cfg)
    dt = time.perf_counter() - t0
    print(f"config: {path}")
    print(
        f"candidates: {summary['n_candidates']}, in range: {summary['n_in_range']}, "
        f"selected: {summary['n_selected']} (completed: {summary['n_completed']})"
    )
    print(f"wall time, all candidates + A_yr + selection: {dt:.2f} s (budget 300 s)")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "config/config.yaml")
