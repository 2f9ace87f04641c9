"""Signal-to-noise ratio of an eccentric binary in a PTA (equations.md Sect. 6).

    SNR^2 = sum_k sum_{n in N} 2 I_n^(k) / S_k(n f_k),   I_n = int_0^T s_n(t)^2 dt,

with the exact finite-T integral of ``s_n = P_n sin(n l) + Q_n cos(n l)`` and per-pulsar noise
``S_k = S_h + S_p,k``. Default harmonic set N: the harmonics whose bin index floor(n f_k T)
lies in 1..N, i.e. 1/T <= n f_k < (N + 1)/T <= 1/(2 dt). Switches add the harmonics below 1/T
(noise from bin 0) and above the last bin (pulsar noise only).
"""

from __future__ import annotations

import numpy as np

from .background import PSD_MODES, harmonic_bin
from .geometry import antenna_patterns
from .signal import harmonic_numbers, polarisation_harmonics
from .validation import check_source


def harmonic_integrals(P, Q, x0, omega, span, *, subtract_t0=False):
    """Exact integral of s_n(t)^2 over the span (equations.md Sect. 6 closed form).

    Parameters
    ----------
    P, Q : array_like, shape (..., n_h)
        Coefficients of sin(x) and cos(x), x = x0 + omega t [s].
    x0 : array_like, shape (n_h,)
        Phase n l0 at t = 0 [rad].
    omega : array_like, shape (n_h,)
        Angular frequency 2 pi n f_k [rad/s].
    span : float
        T [s].
    subtract_t0 : bool
        Integrate (s_n(t) - s_n(0))^2 instead (the paper's offset, equations.md 2b).

    Returns
    -------
    ndarray, shape of ``P``
        I_n [s^3].
    """
    P, Q = np.asarray(P, dtype=float), np.asarray(Q, dtype=float)
    delta = omega * span  # x1 - x0
    mid = 2 * x0 + delta  # x1 + x0
    # [sin 2x] = 2 cos(x1 + x0) sin(x1 - x0) and [cos 2x] = -2 sin(x1 + x0) sin(x1 - x0):
    # well conditioned for delta -> 0.
    sin_d_over_omega = np.sin(delta) / omega
    I = (P**2 + Q**2) * span / 2 + (Q**2 - P**2) * np.cos(mid) * sin_d_over_omega / 2 + P * Q * np.sin(mid) * sin_d_over_omega
    if subtract_t0:
        C = -(P * np.sin(x0) + Q * np.cos(x0))
        half = 2 * np.sin(delta / 2) / omega
        # int_0^T s_n dt = (-P [cos x] + Q [sin x]) / omega
        integral_s = P * np.sin(mid / 2) * half + Q * np.cos(mid / 2) * half
        I = I + C**2 * span + 2 * C * integral_s
    return I


def harmonic_selection(bins, n_bins, *, below_band=False, above_nyquist=False):
    """Mask of harmonics that count, from their bin indices floor(n f_k T).

    Default: 1 <= bin <= n_bins. ``below_band`` adds bin 0, ``above_nyquist`` adds bins > n_bins.
    """
    bins = np.asarray(bins)
    mask = (bins >= 1) & (bins <= n_bins)
    if below_band:
        mask |= bins == 0
    if above_nyquist:
        mask |= bins > n_bins
    return mask


class SourceResponse:
    """Everything of one source's SNR in one PTA that does not depend on the GW background.

    Parameters
    ----------
    source : mapping
        Source parameters (see :mod:`eccpta.signal`).
    pta : eccpta.pta.PTA
    subtract_t0, harmonics_below_band, harmonics_above_nyquist, nmax_factor
        Conventions; see the module docstring and config/config.yaml ``signal``.

    Attributes
    ----------
    n : ndarray of int, shape (n_h,)
        The harmonics that count.
    f : ndarray, shape (n_h,)
        Their frequencies n f_k [Hz].
    bins : ndarray of int, shape (n_h,)
        Their background bins floor(n f_k T).

    ``snr2(sh)`` then costs one weighted sum per harmonic; when every pulsar has the same
    noise (white noise of one level) the sum over pulsars is precomputed.
    """

    def __init__(
        self,
        source,
        pta,
        *,
        subtract_t0=False,
        harmonics_below_band=False,
        harmonics_above_nyquist=False,
        nmax_factor=4.0,
    ):
        src = check_source(source)
        self.span, self.cadence = pta.span, pta.cadence
        n = harmonic_numbers(src["e"], nmax_factor=nmax_factor)
        bins = harmonic_bin(n * src["fk"], pta.span)
        keep = harmonic_selection(
            bins, pta.n_bins, below_band=harmonics_below_band, above_nyquist=harmonics_above_nyquist
        )
        self.n, self.bins = n[keep], bins[keep]
        self.f = self.n * src["fk"]
        if self.n.size == 0:
            return
        self._basis = pattern_basis_integrals(
            polarisation_harmonics(src, self.n), src["l0"], src["fk"], pta.span, subtract_t0=subtract_t0
        )
        fplus, fcross = antenna_patterns(src["ra"], src["dec"], src["psi"], pta.unit_vectors)
        self._patterns = np.stack([fplus**2, fplus * fcross, fcross**2])  # (3, n_psr)
        noise = pta.noise_psd(self.f)  # (n_psr, n_h)
        self._common_noise = noise[0] if np.all(noise == noise[0]) else None
        if self._common_noise is not None:
            self._pattern_sums = self._patterns.sum(axis=1)
        else:
            self._pulsar_noise = noise

    def check_background(self, background):
        """Raise ValueError unless ``background`` belongs to this response's span and cadence."""
        if not np.isclose(background.span, self.span) or not np.isclose(background.cadence, self.cadence):
            raise ValueError(
                f"background (span {background.span} s, cadence {background.cadence} s) does not belong "
                f"to this PTA (span {self.span} s, cadence {self.cadence} s)"
            )

    def snr2(self, sh=None):
        """Per-harmonic SNR^2 summed over pulsars, shape (n_h,).

        Parameters
        ----------
        sh : array_like, shape (n_h,), optional
            Background PSD S_h at each harmonic [s^2/Hz]; None: no background.
        """
        if self.n.size == 0:
            return np.zeros(0)
        sh = np.zeros(self.n.size) if sh is None else np.asarray(sh, dtype=float)
        if self._common_noise is not None:
            weights = self._pattern_sums[:, None] / (self._common_noise + sh)[None, :]
        else:
            weights = self._patterns @ (1.0 / (self._pulsar_noise + sh[None, :]))  # (3, n_h)
        return 2 * (self._basis * weights).sum(axis=0)


def snr2_per_harmonic(source, pta, background=None, *, background_psd="bin_centre", **conventions):
    """Per-harmonic SNR^2 summed over the pulsars of ``pta``.

    Parameters
    ----------
    source : mapping
        Source parameters (see :mod:`eccpta.signal`).
    pta : eccpta.pta.PTA
    background : eccpta.background.Background, optional
        GW background added to each pulsar's noise (None: no background). It must belong to
        the same span and cadence as ``pta``; remove the source's own contribution first
        (:meth:`~eccpta.background.Background.without`).
    background_psd : {"bin_centre", "variance_preserving"}
        How a bin's S_h is formed (:meth:`~eccpta.background.Background.bin_psd`).
    **conventions
        ``subtract_t0``, ``harmonics_below_band``, ``harmonics_above_nyquist``, ``nmax_factor``
        (see :class:`SourceResponse`).

    Returns
    -------
    n : ndarray of int, shape (n_sel,)
        The harmonics that count.
    snr2 : ndarray, shape (n_sel,)
        Their SNR^2.
    """
    if background_psd not in PSD_MODES:
        raise ValueError(f"background_psd must be one of {PSD_MODES}, got {background_psd!r}")
    response = SourceResponse(source, pta, **conventions)
    if background is None:
        return response.n, response.snr2()
    response.check_background(background)
    return response.n, response.snr2(background.psd(response.f, background_psd))


def pattern_basis_integrals(harmonics, l0, fk, span, *, subtract_t0=False):
    """Coefficients of I_n as a quadratic form in the antenna patterns.

    ``I_n = F+^2 c[0, n] + F+ Fx c[1, n] + Fx^2 c[2, n]`` exactly, because P_n and Q_n are
    linear in (F+, Fx). This lets the SNR sum over pulsars reduce to three weighted sums of
    antenna patterns per harmonic.

    Parameters
    ----------
    harmonics : eccpta.signal.PolarisationHarmonics
    l0, fk, span : float
        Mean anomaly at t0 [rad], Keplerian frequency [Hz], span T [s].

    Returns
    -------
    ndarray, shape (3, n_h)
        Coefficients [s^3].
    """
    patterns = np.array([[1.0, 0.0], [0.0, 1.0], [1.0, 1.0]])
    P, Q = harmonics.combine(patterns[:, 0], patterns[:, 1])
    n = harmonics.n
    i_plus, i_cross, i_both = harmonic_integrals(
        P, Q, n * l0, 2 * np.pi * n * fk, span, subtract_t0=subtract_t0
    )
    return np.stack([i_plus, i_both - i_plus - i_cross, i_cross])


def snr(source, pta, background=None, **conventions):
    """Total SNR of ``source`` in ``pta`` (quadrature sum over pulsars and harmonics).

    ``background=None`` means no GW background in the noise. Keyword conventions are those
    of :func:`snr2_per_harmonic`.
    """
    _, snr2 = snr2_per_harmonic(source, pta, background, **conventions)
    return float(np.sqrt(snr2.sum()))
