"""Full posteriors of a resolved source beside its Fisher errors (docs/fisher.md, "Posterior check").

The likelihood is :class:`eccpta.fisher.likelihood.TimingLikelihood` (zero-noise data at the
truth, the timing-preset noise and timing model), sampled with dynesty's static nested sampler
(multi-ellipsoid bounds, random-direction slice sampling within them; Speagle 2020) over flat priors on the
physical ranges (:class:`SourcePrior`):

    ln zeta      within +- ``zeta_decades`` dex of the truth
    ln f_k       the frequency bin [i, i + 1) / T of the truth (i = floor(f_k T); i >= 1)
    e            [0, ``e_max``]
    cos inc      [-1, 1]
    psi, gamma   [0, pi) (the signal has period pi in both), periodic
    l0, phi      [0, 2 pi), periodic
    cos theta    [-1, 1] (theta the colatitude: the sky uniform on the sphere)

The summaries (:func:`summarise`) are the half-widths of the central 68.27 % credible intervals
(= sigma for a Gaussian; the periodic angles wrapped about the truth), the 68.27 % credible sky area,
the number of separated modes and the parameters whose posterior reaches a prior edge.
"""

from __future__ import annotations

import time
import warnings

import numpy as np
from scipy import stats

from ..validation import check_source
from .derivatives import PARAMETERS
from .likelihood import TimingLikelihood

__all__ = [
    "CREDIBLE",
    "SAMPLER_DEFAULTS",
    "SAMPLE_METHODS",
    "SourcePrior",
    "run_sampler",
    "summarise",
    "sky_area_credible",
    "fisher_sigmas",
    "posterior_errors",
]

#: probability of the credible intervals and the sky area: erf(1 / sqrt 2), the Gaussian's +-1 sigma
CREDIBLE = 0.6826894921370859
#: dynesty settings of :func:`run_sampler`: ``nlive`` live points, drawn by ``sample`` (one of
#: :data:`SAMPLE_METHODS`: random-direction slices, dynesty's default number of them); the run stops when
#: the remaining evidence estimate falls below ``dlogz`` (in ln Z), or after ``maxcall`` likelihood calls
#: (the budget; then ``converged`` is False)
SAMPLER_DEFAULTS = {"nlive": 250, "sample": "rslice", "dlogz": 0.1, "maxcall": 1_000_000}
#: dynesty's ways of drawing a new live point within the bounds
SAMPLE_METHODS = ("rslice", "slice", "rwalk", "unif")
#: key of the sampler's seed in its SeedSequence([seed, key])
SAMPLER_SEED_KEY = 8104
#: the convention keywords of the likelihood (the rest of ``posterior_errors``'s keywords go to the sampler)
LIKELIHOOD_OPTIONS = ("background_psd", "nmax_factor", "harmonics_above_nyquist", "subtract_t0")
_DEG2 = (180 / np.pi) ** 2
_FULL_SKY = 4 * np.pi * _DEG2
_PERIOD = {"psi": np.pi, "l0": 2 * np.pi, "gamma": np.pi, "phi": 2 * np.pi}
#: the periodic coordinates of :class:`SourcePrior` (psi, l0, gamma, phi) and their periods
PERIODIC = {4: np.pi, 5: 2 * np.pi, 6: np.pi, 7: 2 * np.pi}


class SourcePrior:
    """The flat priors of the module docstring around a source (``source``: the truth).

    ``box`` (shape (9,), optional) cuts every range to the truth +- box in the sampled coordinates
    (NaN: the full range): a local prior for a posterior far narrower than the physical ranges.

    Attributes
    ----------
    lower, upper : ndarray, shape (9,)
        Bounds of the sampled coordinates (ln zeta, ln f_k, e, cos inc, psi, l0, gamma, phi, cos theta).
    periodic : list of int
        Indices of the periodic coordinates.
    """

    names = ("ln_zeta", "ln_fk", "e", "cos_inc", "psi", "l0", "gamma", "phi", "cos_theta")

    def __init__(self, source, span, *, zeta_decades=1.5, e_max=0.99, box=None):
        src = check_source(source)
        if not 0 < e_max < 1:
            raise ValueError(f"e_max must lie in (0, 1), got {e_max}")
        if not zeta_decades > 0:
            raise ValueError(f"zeta_decades must be positive, got {zeta_decades}")
        if src["e"] > e_max:
            raise ValueError(f"the source's e = {src['e']} lies above the prior's e_max = {e_max}")
        b = max(int(np.floor(src["fk"] * span)), 1)
        lz = np.log(src["zeta"])
        dz = zeta_decades * np.log(10.0)
        self.lower = np.array([lz - dz, np.log(b / span), 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, -1.0])
        self.upper = np.array([lz + dz, np.log((b + 1) / span), e_max, 1.0, np.pi, 2 * np.pi, np.pi, 2 * np.pi, 1.0])
        self.periodic = list(PERIODIC)
        if box is not None:
            self._restrict(src, np.asarray(box, dtype=float))

    def _restrict(self, src, half):
        """Ranges cut to the truth +- ``half`` (shape (9,), in the sampled coordinates; NaN: the full
        range); a periodic coordinate cut below its period becomes a plain interval."""
        centre = self.coordinates(np.array([src[k] for k in PARAMETERS[:7]] + [src["ra"], np.pi / 2 - src["dec"]]))
        for i in np.flatnonzero(np.isfinite(half)):
            if i in self.periodic:
                if 2 * half[i] >= self.upper[i] - self.lower[i]:
                    continue
                self.periodic.remove(i)
                self.lower[i], self.upper[i] = centre[i] - half[i], centre[i] + half[i]
            else:
                self.lower[i] = max(self.lower[i], centre[i] - half[i])
                self.upper[i] = min(self.upper[i], centre[i] + half[i])

    def coordinates(self, theta):
        """Sampled coordinates of Fisher-order parameter vectors ``theta`` (shape (..., 9))."""
        th = np.asarray(theta, dtype=float)
        out = th.copy()
        out[..., 0], out[..., 1] = np.log(th[..., 0]), np.log(th[..., 1])
        out[..., 3], out[..., 8] = np.cos(th[..., 3]), np.cos(th[..., 8])
        for i, period in PERIODIC.items():  # into [lower, lower + period)
            out[..., i] = self.lower[i] + np.mod(th[..., i] - self.lower[i], period)
        return out

    def parameters(self, x):
        """Fisher-order parameters (:data:`eccpta.fisher.PARAMETERS`) of coordinates ``x`` (shape (..., 9))."""
        th = np.array(x, dtype=float)
        th[..., 0], th[..., 1] = np.exp(th[..., 0]), np.exp(th[..., 1])
        th[..., 3], th[..., 8] = np.arccos(np.clip(th[..., 3], -1, 1)), np.arccos(np.clip(th[..., 8], -1, 1))
        return th

    def transform(self, u):
        """The unit cube to Fisher-order parameters (dynesty's prior transform), shape (9,)."""
        return self.parameters(self.lower + (self.upper - self.lower) * np.mod(u, 1.0))


def run_sampler(loglike, prior, *, seed=0, **options):
    """Weighted posterior samples of ``loglike`` (a function of Fisher-order parameters) under ``prior``.

    Parameters
    ----------
    loglike : callable
        theta (shape (9,)) -> log L.
    prior : SourcePrior
    seed : int
        The sampler draws from default_rng(SeedSequence([seed, SAMPLER_SEED_KEY])): same seed, same samples.
    **options
        :data:`SAMPLER_DEFAULTS` keys.

    Returns
    -------
    dict
        ``samples`` (n, 9) Fisher-order parameters, ``weights`` (n,) summing to 1, ``logz``,
        ``logz_err``, ``n_likelihood_calls``, ``ess`` (Kish effective sample size), ``converged``
        (the run stopped on ``dlogz``, not on the budget ``maxcall``), ``seconds``.
    """
    import dynesty

    unknown = set(options) - set(SAMPLER_DEFAULTS)
    if unknown:
        raise ValueError(f"unknown sampler options {sorted(unknown)}; known: {sorted(SAMPLER_DEFAULTS)}")
    opt = {**SAMPLER_DEFAULTS, **options}
    if opt["sample"] not in SAMPLE_METHODS:
        raise ValueError(f"sample must be one of {SAMPLE_METHODS}, got {opt['sample']!r}")
    rng = np.random.default_rng(np.random.SeedSequence([int(seed), SAMPLER_SEED_KEY]))
    t0 = time.perf_counter()
    sampler = dynesty.NestedSampler(
        loglike,
        prior.transform,
        9,
        nlive=int(opt["nlive"]),
        bound="multi",
        sample=opt["sample"],
        bootstrap=0,
        periodic=prior.periodic,
        rstate=rng,
    )
    with warnings.catch_warnings():  # the budget's own warning: ``converged`` records it
        warnings.filterwarnings("ignore", message="The sampling was stopped short")
        sampler.run_nested(dlogz=float(opt["dlogz"]), maxcall=int(opt["maxcall"]), print_progress=False)
    res = sampler.results
    w = np.asarray(res.importance_weights())
    w = w / w.sum()
    calls = int(np.sum(res.ncall))
    return {
        "samples": np.asarray(res.samples),
        "weights": w,
        "logz": float(res.logz[-1]),
        "logz_err": float(res.logzerr[-1]),
        "n_likelihood_calls": calls,
        "ess": float(1.0 / np.sum(w**2)),
        "converged": calls < int(opt["maxcall"]),
        "seconds": time.perf_counter() - t0,
    }


def _quantiles(x, w, q):
    """Weighted quantiles ``q`` of samples x (n,) with weights w (n,) summing to 1."""
    order = np.argsort(x)
    cdf = np.cumsum(w[order]) - 0.5 * w[order]
    return np.interp(q, cdf, x[order])


def _half_width(x, w):
    lo, hi = _quantiles(x, w, [(1 - CREDIBLE) / 2, (1 + CREDIBLE) / 2])
    return 0.5 * (hi - lo)


def _wrapped(x, centre, period):
    """x - centre wrapped into [-period / 2, period / 2)."""
    return np.mod(x - centre + period / 2, period) - period / 2


def _clusters(x, w, lo, hi, periodic, bins=40, empty=2e-3, least=0.03):
    """Separated clusters of a one-dimensional marginal: runs of histogram bins (``bins`` over
    [lo, hi], circular if ``periodic``) holding more than ``empty`` of the mass, counted when they hold
    at least ``least`` of it."""
    h, _ = np.histogram(x, bins=bins, range=(lo, hi), weights=w)
    full = h > empty
    if full.all():
        return 1
    if periodic:  # start the scan at an empty bin so that a run across the wrap is one run
        k = int(np.flatnonzero(~full)[0])
        h, full = np.roll(h, -k), np.roll(full, -k)
    edges = np.diff(np.concatenate([[0], full.astype(int), [0]]))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
    return max(1, int(sum(h[a:b].sum() >= least for a, b in zip(starts, ends))))


def sky_area_credible(phi, theta, weights, centre, *, seed=0, n_draws=4000, n_kde=4000):
    """The ``CREDIBLE`` highest-posterior-density sky area [deg^2] of weighted samples.

    The samples (RA phi, colatitude theta [rad], shape (n,)) are projected with the Lambert
    azimuthal equal-area projection about ``centre`` = (phi, theta) (area-preserving over the whole
    sphere), ``n_kde`` of them (systematic resampling of the weights) make a Gaussian kernel density
    estimate p (Scott's bandwidth), the region {p > p*} holds ``CREDIBLE`` of the samples, and its area
    is the Monte-Carlo integral E_p[1(p > p*) / p] over ``n_draws`` draws from p. For a Gaussian
    posterior the region is the exact credible ellipse (the estimate's level sets are the
    posterior's) and the area is exact up to the Monte-Carlo error (~1 %).
    """
    rng = np.random.default_rng(np.random.SeedSequence([int(seed), SAMPLER_SEED_KEY, 2]))
    pick = np.searchsorted(np.cumsum(weights), (rng.random() + np.arange(n_kde)) / n_kde).clip(0, weights.size - 1)
    v = np.stack([np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi), np.cos(theta)])[:, pick]
    c = np.array([np.sin(centre[1]) * np.cos(centre[0]), np.sin(centre[1]) * np.sin(centre[0]), np.cos(centre[1])])
    east = np.cross([0.0, 0.0, 1.0], c) if abs(c[2]) < 0.999 else np.array([1.0, 0.0, 0.0])
    east /= np.linalg.norm(east)
    north = np.cross(c, east)
    cos_d = np.clip(c @ v, -1, 1)
    radius = np.sqrt(2 * (1 - cos_d))  # 2 sin(delta / 2)
    az = np.arctan2(north @ v, east @ v)
    xy = radius * np.stack([np.cos(az), np.sin(az)])
    if np.ptp(xy, axis=1).min() == 0:
        return 0.0
    kde = stats.gaussian_kde(xy)
    level = np.quantile(kde(xy), 1 - CREDIBLE)
    draws = kde.resample(n_draws, seed=rng)
    p = kde(draws)
    inside = (p > level) & (np.hypot(*draws) <= 2)
    return float(np.mean(np.where(inside, 1 / p, 0.0)) * _DEG2)


def summarise(run, source, prior, *, seed=0):
    """The credible widths, modes and prior edges of a :func:`run_sampler` result.

    Returns
    -------
    dict
        ``d_zeta_rel``, ``d_fk_rel`` (relative to the truth), ``d_e``, ``d_inc``, ``d_psi``,
        ``d_l0``, ``d_gamma``, ``d_l0_plus_gamma`` [rad]: half-widths of the central ``CREDIBLE``
        intervals; ``sky_area_deg2`` (:func:`sky_area_credible`); ``n_modes``: the most separated
        clusters in any one marginal (:func:`_clusters`); ``prior_bounded``: the bounded coordinates
        (ln zeta, ln f_k, e, cos inc) with at least 1 % of the mass in the outer 2 % of their range,
        the periodic ones whose interval is at least 90 % of a flat posterior's, and ``sky`` when the
        sky area is at least 90 % of a flat posterior's.
    """
    src = check_source(source)
    s, w = run["samples"], run["weights"]
    truth = dict(zip(PARAMETERS, [src[k] for k in PARAMETERS[:7]] + [src["ra"], np.pi / 2 - src["dec"]]))
    col = {name: s[:, i] for i, name in enumerate(PARAMETERS)}
    out = {
        "d_zeta_rel": _half_width(col["zeta"], w) / src["zeta"],
        "d_fk_rel": _half_width(col["fk"], w) / src["fk"],
        "d_e": _half_width(col["e"], w),
        "d_inc": _half_width(col["inc"], w),
    }
    for name in ("psi", "l0", "gamma"):
        out[f"d_{name}"] = _half_width(_wrapped(col[name], truth[name], _PERIOD[name]), w)
    out["d_l0_plus_gamma"] = _half_width(_wrapped(col["l0"] + col["gamma"], truth["l0"] + truth["gamma"], np.pi), w)
    out["sky_area_deg2"] = sky_area_credible(col["phi"], col["theta"], w, (truth["phi"], truth["theta"]), seed=seed)
    x = prior.coordinates(s)
    width = prior.upper - prior.lower
    modes, bounded = [], []
    for i, name in enumerate(prior.names):
        periodic = i in prior.periodic
        modes.append(_clusters(x[:, i], w, prior.lower[i], prior.upper[i], periodic))
        if periodic:
            if out.get(f"d_{name}", 0.0) >= 0.9 * CREDIBLE * width[i] / 2:
                bounded.append(name)
        elif i < 4:
            edge = (x[:, i] < prior.lower[i] + 0.02 * width[i]) | (x[:, i] > prior.upper[i] - 0.02 * width[i])
            if np.sum(w[edge]) >= 0.01:
                bounded.append(PARAMETERS[i])
    if out["sky_area_deg2"] >= 0.9 * CREDIBLE * _FULL_SKY:
        bounded.append("sky")
    out["n_modes"] = int(max(modes))
    out["prior_bounded"] = tuple(bounded)
    return out


def fisher_sigmas(source, pta, background, timing_model, like_opts):
    """The Fisher 1-sigma errors in the sampled coordinates of :class:`SourcePrior`, shape (9,)
    (NaN where the Fisher matrix leaves a parameter unmeasured)."""
    from .errors import covariance
    from .matrix import fisher_matrix

    src = check_source(source)
    gamma, _ = fisher_matrix(src, pta, background, timing_model=timing_model, **like_opts)
    sig = np.sqrt(np.diag(covariance(gamma, src)[0]))
    colat = np.pi / 2 - src["dec"]
    jacobian = np.array([1 / src["zeta"], 1 / src["fk"], 1, np.sin(src["inc"]), 1, 1, 1, 1, np.sin(colat)])
    return sig * jacobian


def posterior_errors(source, pta, background=None, *, timing_model="astrometric", seed=0, **sampler_options):
    """Posterior credible widths of ``source`` beside :func:`eccpta.fisher.fisher_errors`.

    Parameters
    ----------
    source : mapping
        The truth (keys of :data:`eccpta.validation.SOURCE_KEYS`).
    pta : eccpta.arrays.pta.PTA
    background : eccpta.signal.background.Background, optional
        The population's background without the source (noise).
    timing_model : str
        A key of :data:`eccpta.signal.timing.TIMING_MODELS`, marginalised in every pulsar.
    seed : int
        Seed of the sampler and of the sky-area estimate: same seed, same numbers.
    **sampler_options
        :data:`SAMPLER_DEFAULTS` keys, the prior's ``zeta_decades`` and ``e_max``, ``fisher_box``
        (None, the default: the physical ranges; k: a local prior, every range cut to the truth +- k
        Fisher errors, :func:`fisher_sigmas`, for a posterior far narrower than them), and the SNR
        conventions :data:`LIKELIHOOD_OPTIONS` (``harmonics_below_band`` and ``timing_model`` of a
        settings' ``snr_options`` are accepted and ignored: every harmonic below the last bin counts).

    Returns
    -------
    dict
        The keys of :func:`summarise` (those of :func:`eccpta.fisher.fisher_errors`' errors and
        ``d_l0_plus_gamma``, ``n_modes``, ``prior_bounded``) plus ``n_likelihood_calls``,
        ``seconds``, ``logz``, ``logz_err``, ``ess`` and ``converged``.
    """
    options = dict(sampler_options)
    options.pop("harmonics_below_band", None)
    options.pop("timing_model", None)
    like_opts = {k: options.pop(k) for k in LIKELIHOOD_OPTIONS if k in options}
    prior_opts = {k: options.pop(k) for k in ("zeta_decades", "e_max") if k in options}
    fisher_box = options.pop("fisher_box", None)
    t0 = time.perf_counter()
    like = TimingLikelihood(source, pta, background, timing_model=timing_model, **like_opts)
    if fisher_box is not None:
        prior_opts["box"] = fisher_box * fisher_sigmas(source, pta, background, timing_model, like_opts)
    prior = SourcePrior(source, pta.span, **prior_opts)
    run = run_sampler(like, prior, seed=seed, **options)
    out = summarise(run, source, prior, seed=seed)
    out.update({k: run[k] for k in ("n_likelihood_calls", "logz", "logz_err", "ess", "converged")})
    out["seconds"] = time.perf_counter() - t0
    return out
