# eccpta configuration reproducing Truant et al. (the paper). Every key is documented here and
# in workflow/schemas/*.schema.yaml (the schemas are authoritative and fill in defaults).

# Base seed. Every random draw comes from numpy.random.SeedSequence([seed, ...ids]) keyed by
# what it draws (pool, array draw, population), so results never depend on job order.
seed: 20240917

# Conventions of the signal, strain and SNR (notes: README "Conventions").
signal:
  # Subtract s(t0) from the residuals (paper's literal Eq. 13). Off: a constant offset is
  # absorbed by the timing fit and is not part of the line at n f_k (equations.md 2b).
  subtract_t0: false
  # Count harmonics below 1/T (no background bin there; the timing fit absorbs them).
  harmonics_below_band: false
  # Count harmonics above the Nyquist frequency 1/(2 dt) against pulsar noise only.
  harmonics_above_nyquist: false
  # n_max = ceil(nmax_factor * n_peak(e)); 4 keeps >= 99.8% of the emitted power.
  nmax_factor: 4
  # Threshold amplitude h compared with h_th: zeta_pi_fk = 2 zeta (pi f_k)^(2/3).
  threshold_definition: zeta_pi_fk
  # S_h of a background bin: bin_centre (paper) or variance_preserving.
  background_psd: bin_centre
