"""Shared fixtures: seeded generators, small reference arrays and the study config."""

from pathlib import Path

import numpy as np
import pytest
import yaml
from snakemake.utils import validate

from eccpta.arrays.pta import PTA
from eccpta.constants import DAY, YR


@pytest.fixture
def rng():
    return np.random.default_rng(20240917)


@pytest.fixture
def source():
    """A generic eccentric source (observed frame, SI)."""
    return dict(zeta=3e-12, fk=4e-9, e=0.45, inc=1.1, psi=0.4, l0=2.3, gamma=0.8, ra=4.0, dec=-0.5)


@pytest.fixture
def white_pta(rng):
    """20 isotropic pulsars, 10 yr, 14 d cadence, 100 ns white noise."""
    n = 20
    ra = rng.uniform(0, 2 * np.pi, n)
    dec = np.arcsin(rng.uniform(-1, 1, n))
    return PTA(ra, dec, 10 * YR, 14 * DAY, 1e-7)


@pytest.fixture(scope="module")
def study_config():
    """config/config.yaml with every section's defaults filled in, as the workflow loads it."""
    root = Path(__file__).resolve().parents[1]
    config = yaml.safe_load((root / "config" / "config.yaml").read_text())
    for section in ("signal", "arrays", "population_models", "populations", "resolve"):
        validate(config[section], str(root / "workflow" / "schemas" / f"{section}.schema.yaml"))
    return config
