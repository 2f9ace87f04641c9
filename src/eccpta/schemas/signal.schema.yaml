$schema: "https://json-schema.org/draft/2020-12/schema"
description: Conventions of the residual, strain and SNR calculations (docs/equations.md §2b, 5, 6).
type: object
additionalProperties: false
properties:
  conventions:
    enum: [paper, corrected, timing]
    default: corrected
    description: >
      Preset of the open switches below: paper = the paper's printed procedure (s(t) - s(t0),
      harmonics below 1/T counted; it reproduces the paper's numbers); corrected = the physics of
      docs/equations.md (no offset, only harmonics in a background bin); timing = what a timing
      analysis measures (the exact SNR on the TOAs with each pulsar's timing model marginalised,
      timing_model astrometric).
  subtract_t0:
    type: [boolean, "null"]
    default: null
    description: Subtract the residual at the start of the data, s(t0) (null = the preset).
  harmonics_below_band:
    type: [boolean, "null"]
    default: null
    description: Count harmonics with n f_k < 1/T, noise from background bin 0 = [0, 1/T) (null = the preset).
  timing_model:
    enum: [null, no_fit, offset, quadratic, astrometric]
    default: null
    description: >
      null = the preset (none for paper and corrected: the harmonic closed-form SNR; astrometric
      for timing). Otherwise the exact finite-span SNR and Fisher matrix with this timing model
      marginalised in every pulsar (docs/equations.md §10): no_fit (nothing fitted), offset,
      quadratic (offset, spin frequency, spin-down), astrometric (quadratic + position, proper
      motion, parallax).
  harmonics_above_nyquist:
    type: boolean
    default: false
    description: Count harmonics with n f_k >= 1/(2 dt) against pulsar noise only (no background).
  nmax_factor:
    type: number
    exclusiveMinimum: 0
    default: 4
    description: Highest harmonic n_max = ceil(nmax_factor * n_peak(e)) (Hamers 2021 n_peak).
  threshold_definition:
    enum: [zeta_pi_fk, zeta_pi_f2, h_s]
    default: zeta_pi_fk
    description: >
      Threshold amplitude h for the h_th cut: 2 zeta (pi f_k)^(2/3) (zeta_pi_fk, default),
      2 zeta (2 pi f_k)^(2/3) (zeta_pi_f2), or sqrt(32/5) zeta (2 pi f_k)^(2/3) (h_s).
  background_psd:
    enum: [bin_centre, variance_preserving]
    default: bin_centre
    description: >
      S_h of a bin: h_c^2(f_i)/(12 pi^2 f_i^3) at the bin centre (bin_centre, the paper), or
      the sum of h_c,n^2/(12 pi^2 f_n^3) over the bin's contributions (variance_preserving).
required: []
