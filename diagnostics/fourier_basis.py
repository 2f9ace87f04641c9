"""How much the timing preset's SNR depends on the fundamental frequency 1/T_F of the noise model's
Fourier basis (docs/equations.md §10): a dense GLS on the TOAs of one 30-yr, 14-d pulsar (100 ns white
noise, a log10 A = -14, gamma = 5 red noise and the h_c = 2.4e-15 (f yr)^(-2/3) background) for
sinusoids at f T = 0.4..100, with T_F = n_t dt (the grid's own basis, what eccpta uses), T (the span)
and (n_t - 1) dt (enterprise's t_last - t_first). Prints SNR^2(T_F) / SNR^2(T) - 1, the largest over
three phases, with no timing model, the quadratic and the astrometric one.

    python diagnostics/fourier_basis.py
"""

import numpy as np

from eccpta.constants import DAY, YR
from eccpta.signal.timing import design_matrix, toa_times

SPAN, CADENCE, SIGMA = 30 * YR, 14 * DAY, 1e-7


def covariance(t, fundamental, psd, n_bins):
    f = np.arange(1, n_bins + 1) / fundamental
    F = np.concatenate([np.sin(2 * np.pi * np.outer(t, f)), np.cos(2 * np.pi * np.outer(t, f))], axis=1)
    return SIGMA**2 * np.eye(t.size) + (F * np.tile(psd(f) / fundamental, 2)) @ F.T


def snr2(inverse, M, s):
    value = s @ inverse @ s
    if M.shape[1]:
        b = M.T @ inverse @ s
        value -= b @ np.linalg.solve(M.T @ inverse @ M, b)
    return value


def main():
    t = toa_times(SPAN, CADENCE)
    n_bins = int(np.floor(SPAN / (2 * CADENCE))) - 1

    def psd(f):
        background = (2.4e-15 * (f * YR) ** (-2 / 3)) ** 2 / (12 * np.pi**2 * f**3)
        red = 1e-28 / (12 * np.pi**2) * (f * YR) ** -5.0 * YR**3
        return background + red

    inverse = {
        name: np.linalg.inv(covariance(t, tf, psd, n_bins))
        for name, tf in (("span", SPAN), ("grid", t.size * CADENCE), ("enterprise", (t.size - 1) * CADENCE))
    }
    models = {m: design_matrix(t, SPAN, m) for m in ("no_fit", "quadratic", "astrometric")}
    rng = np.random.default_rng(1)
    print("f T    model        grid (eccpta)  enterprise   [SNR^2 / SNR^2(T_F = T) - 1, largest over 3 phases]")
    for ft in (0.4, 0.8, 1.5, 3.0, 10.0, 33.3, 100.0):
        for name, M in models.items():
            worst = {"grid": 0.0, "enterprise": 0.0}
            for phase in rng.uniform(0, 2 * np.pi, 3):
                s = 1e-7 * np.sin(2 * np.pi * ft / SPAN * t + phase)
                ref = snr2(inverse["span"], M, s)
                for key in worst:
                    change = snr2(inverse[key], M, s) / ref - 1
                    worst[key] = change if abs(change) > abs(worst[key]) else worst[key]
            print(f"{ft:5.1f}  {name:12s} {worst['grid']:+.2e}      {worst['enterprise']:+.2e}")


if __name__ == "__main__":
    main()
