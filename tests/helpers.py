"""Shared by the tests: the float comparison, small population studies (a few hundred cells,
seconds to draw), random binaries and the shipped MPTA data as a user table."""

import numpy as np
import pandas as pd
import pytest

from eccpta.arrays.pta import read_mpta_table, toas_per_epoch
from eccpta.population.distribution import cell_grid
from eccpta.settings import StudySettings
from eccpta.signal.amplitude import threshold_amplitude


def approx(expected, rel=1e-6, abs=0.0):
    """pytest.approx with no absolute floor unless one is given (docs/testing.md): pytest's default
    abs=1e-12 exceeds every strain, PSD and amplitude of this study, so it would let 0 pass."""
    return pytest.approx(expected, rel=rel, abs=abs)


#: a small cell grid (a few hundred cells) for fast tests
SMALL = {
    "n_z": 6,
    "log10_m_min": 9.0,
    "log10_m_max": 10.0,
    "d_log10_m": 0.5,
    "n_q": 3,
    "q_min": 0.1,
    "d_ln_f": 0.25,
    "track_step": 0.02,
    "g_table_e_max": 0.9,
    "g_table_du": 0.01,
    "n_draws": 2,
    "e0_values": [0.0, 0.5],
    "C_values": [1.0],
}


def small_study(**over):
    pop = dict(SMALL)
    pop.update(over)
    return StudySettings.parse({"populations": pop}).draws


def synthetic_density(study, level=1e-6, seed=3):
    """A smooth positive d3n/(dz dlog10M dq) [Mpc^-3] on the study's cells."""
    g = cell_grid(study)
    rng = np.random.default_rng(seed)
    return level * rng.uniform(0.5, 1.5, g.shape[:3]) * (10.0 ** (9.0 - g.lm))[None, :, None] ** 2


def mpta_table(path, **extra):
    """The shipped MPTA table as a user table (``PTA.from_table``): positions in rad, the per-TOA rms and
    TOAs per epoch; ``extra``: more columns. Returns ``path``."""
    t = read_mpta_table()
    out = t[["psr"]].rename(columns={"psr": "name"})
    out["ra"], out["dec"] = np.deg2rad(t["raj_deg"].to_numpy(float)), np.deg2rad(t["decj_deg"].to_numpy(float))
    out["toa_err_us"], out["toas_per_epoch"] = t["tres_us_par"], toas_per_epoch(t)
    for key, value in extra.items():
        out[key] = value
    out.to_csv(path, index=False)
    return path


def random_population(rng, m, log_zeta=(-12.0, -9.8), fk=(1e-9, 2e-8), e_max=0.8):
    """``m`` random binaries: log-uniform zeta [s^(2/3)] and f_k [Hz] over the given ranges, e uniform
    on [0, e_max), isotropic orientations and sky, and their threshold amplitude h."""
    pop = pd.DataFrame(
        dict(
            zeta=10 ** rng.uniform(*log_zeta, m),
            fk=10 ** rng.uniform(np.log10(fk[0]), np.log10(fk[1]), m),
            e=rng.uniform(0, e_max, m),
            inc=np.arccos(rng.uniform(-1, 1, m)),
            psi=rng.uniform(0, np.pi, m),
            l0=rng.uniform(0, 2 * np.pi, m),
            gamma=rng.uniform(0, 2 * np.pi, m),
            ra=rng.uniform(0, 2 * np.pi, m),
            dec=np.arcsin(rng.uniform(-1, 1, m)),
        )
    )
    pop["h"] = threshold_amplitude(pop["zeta"], pop["fk"])
    return pop
