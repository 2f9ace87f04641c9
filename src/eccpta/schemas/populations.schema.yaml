$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Orbital evolution (stellar hardening + GW) and the Monte-Carlo MBHB populations (paper
  Sect. 4.1; docs/populations.md). The library's defaults are these (eccpta.population.parameters).
type: object
additionalProperties: false
properties:
  e0_values:
    type: array
    items: {type: number, minimum: 0, exclusiveMaximum: 1}
    minItems: 1
    uniqueItems: true
    default: [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]
    description: Initial eccentricities e0 at the pairing separation (paper, 0 to 0.9).
  C_values:
    type: array
    items: {type: number, exclusiveMinimum: 0}
    minItems: 1
    uniqueItems: true
    default: [0.1, 1.0, 10.0]
    description: Stellar-density normalisations C, rho = C rho_i (r/r_i)^-1.5 (paper, 0.1, 1, 10).
  n_draws:
    type: integer
    minimum: 1
    default: 10
    description: Monte-Carlo populations per (model, e0, C) distribution (paper, 10).
  models:
    type: [array, "null"]
    items: {type: integer, minimum: 0}
    minItems: 1
    default: null
    description: Model ids (rows of models.csv) to use; null = all population_models.n_models.
  n_model_chunks:
    type: integer
    minimum: 1
    default: 9
    description: Number of model chunks; one job per (model chunk, e0, C) draws all its populations.
  models_csv:
    type: [string, "null"]
    default: null
    description: >
      The population-model table; null = the one rule population_models writes,
      <results_dir>/model_library/models.csv. A path reuses a library built elsewhere.
  n_z:
    type: integer
    minimum: 1
    default: 26
    description: Redshift cells on [0, population_models.z_max].
  n_z_sub:
    type: integer
    minimum: 1
    default: 16
    description: Sub-intervals per redshift cell for the volume integral and the within-cell z CDF.
  log10_m_min:
    type: number
    default: 9.0
    description: Lowest total binary mass, log10 M [Msun].
  log10_m_max:
    type: number
    default: 11.5
    description: Highest total binary mass, log10 M [Msun].
  d_log10_m:
    type: number
    exclusiveMinimum: 0
    default: 0.1
    description: Cell width in log10 M [dex].
  q_min:
    type: number
    exclusiveMinimum: 0
    exclusiveMaximum: 1
    default: 0.01
    description: Lowest mass ratio q = m2/m1 (log-spaced cells on [q_min, 1]).
  n_q:
    type: integer
    minimum: 1
    default: 16
    description: Mass-ratio cells.
  fk_min:
    type: number
    exclusiveMinimum: 0
    default: 1.0e-10
    description: Lowest observed Keplerian frequency [Hz] (below 1/T of both arrays).
  fk_max:
    type: number
    exclusiveMinimum: 0
    default: 5.0e-7
    description: Highest observed Keplerian frequency [Hz] (above the Nyquist frequency 1/(2 dt)).
  d_ln_f:
    type: number
    exclusiveMinimum: 0
    default: 0.05
    description: Cell width in ln f_k.
  track_step:
    type: number
    exclusiveMinimum: 0
    default: 0.01
    description: ln f step of the RK4 evolution tracks.
  storage_h_min:
    type: number
    exclusiveMinimum: 0
    default: 6.0e-17
    description: Binaries with threshold amplitude h >= this are stored per population (paper h_th).
  deep_h_min:
    type: number
    exclusiveMinimum: 0
    default: 1.0e-17
    description: Storage cut of the threshold-study subset (deep_draws x deep_e0_values x deep_C_values).
  deep_draws:
    type: array
    items: {type: integer, minimum: 0}
    default: [0]
    description: Draws whose populations keep binaries down to deep_h_min.
  deep_e0_values:
    type: array
    items: {type: number, minimum: 0, exclusiveMaximum: 1}
    default: [0.0, 0.5, 0.9]
    description: e0 values of the threshold-study subset (paper Fig. 3 uses 0, 0.5, 0.9).
  deep_C_values:
    type: array
    items: {type: number, exclusiveMinimum: 0}
    default: [1.0]
    description: C values of the threshold-study subset.
  stored_draws:
    type: [array, "null"]
    items: {type: integer, minimum: 0}
    default: [0]
    description: >-
      Draws whose binaries the draws files store (null = every draw). The other populations are drawn
      again from their seeds, bit for bit, by the jobs that read them (paper preset resolving only,
      by default); storing every draw costs about 10 GB at the paper's scale.
  n_e_hist:
    type: integer
    minimum: 1
    default: 50
    description: Bins on [0, 1] of the eccentricity histogram of all binaries.
  g_table_e_max:
    type: number
    exclusiveMinimum: 0
    exclusiveMaximum: 1
    default: 0.97
    description: Largest eccentricity of the g(n, e) table (higher e are computed exactly).
  g_table_du:
    type: number
    exclusiveMinimum: 0
    default: 0.005
    description: Node spacing of the g(n, e) table in u = -ln(1 - e).
  a_yr_f_max:
    type: number
    exclusiveMinimum: 0
    default: 3.0e-8
    description: A_yr = median of h_c(f_i) (f_i yr)^(2/3) over bins 1.. with f_i <= this [Hz].
