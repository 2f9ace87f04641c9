$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  The MBHB population-model library (paper Sect. 4.1; docs/population_models.md): grids of the
  galaxy merger rate and of the MBH-pair density, and the A_yr selection of the models.
  The library's defaults are these (eccpta.population.parameters).
type: object
additionalProperties: false
properties:
  cosmology:
    type: object
    description: Flat Lambda-CDM (astropy FlatLambdaCDM, Tcmb0 = 0) of the paper (Planck 2013).
    additionalProperties: false
    default: {H0: 67.3, Om0: 0.315, Ob0: 0.045}
    properties:
      H0:
        type: number
        exclusiveMinimum: 0
        default: 67.3
        description: Hubble constant [km/s/Mpc].
      Om0:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.315
        description: Matter density parameter today.
      Ob0:
        type: number
        minimum: 0
        maximum: 1
        default: 0.045
        description: Baryon density parameter today.
  z_max:
    type: number
    exclusiveMinimum: 0
    default: 1.3
    description: Upper redshift of the galaxy merger rate (paper, z < 1.3).
  n_z:
    type: integer
    minimum: 1
    default: 130
    description: Number of equal redshift cells on [0, z_max] (midpoint rule).
  log10_mstar_min:
    type: number
    default: 10.0
    description: Lower stellar mass of the primary galaxy, log10 M* [Msun] (paper, M* > 1e10).
  log10_mstar_max:
    type: number
    default: 12.5
    description: Upper end of the stellar-mass grid, log10 M* [Msun].
  n_log10_mstar:
    type: integer
    minimum: 1
    default: 100
    description: Number of equal log10 M* cells.
  n_q_star:
    type: integer
    minimum: 1
    default: 32
    description: Number of log-spaced stellar mass-ratio cells on [q_min, 1].
  log10_mbh_min:
    type: number
    default: 2.0
    description: Lowest node of the log10 M_BH grid [Msun] (scatter convolution grid).
  log10_mbh_max:
    type: number
    default: 11.5
    description: Highest node of the log10 M_BH grid [Msun].
  d_log10_mbh:
    type: number
    exclusiveMinimum: 0
    default: 0.025
    description: Spacing of the log10 M_BH grid [dex].
  n_bulge_fraction_nodes:
    type: integer
    minimum: 1
    default: 8
    description: Gauss-Legendre nodes for the late-type bulge fraction, uniform in [0.1, 0.3].
  gsmf_systematic_dex:
    type: number
    minimum: 0
    default: 0.1
    description: Stellar-mass systematic [dex] entering the upper/lower GSMF variants (paper, 0.1).
  log10_a_yr_range:
    type: array
    items: {type: number}
    minItems: 2
    maxItems: 2
    default: [-15.0, -14.5]
    description: Inclusive selection range of log10 A_yr (paper, 1e-15 to 10^-14.5).
  n_models:
    type: integer
    minimum: 1
    default: 108
    description: Number of models to select (paper, 108).
  complete_if_short:
    type: boolean
    default: true
    description: >
      If fewer than n_models candidates lie in range, complete the set with the candidates
      nearest to the range (flagged in_range = false).
  selection:
    enum: [band, measured]
    default: measured
    description: >
      band = n_models spread evenly in log10 A_yr over log10_a_yr_range (the paper's draft
      criterion); measured = the n_models candidates most likely under measured_a_yr (nearest in
      units of its log-normal width).
  calibration:
    enum: [none, measured]
    default: measured
    description: >
      none = the as-built densities; measured = each selected model's merger-rate density scaled so
      its A_yr equals the quantile (i + 1/2)/n_models of measured_a_yr in rank order (the models'
      ordering and shapes are kept). models.csv gives the A_yr the populations are drawn with,
      A_yr_built and density_scale.
  calibration_by:
    enum: [density, mbh_mass]
    default: density
    description: >
      How calibration = measured reaches each model's target A_yr: density = its merger-rate
      density scaled by (A_target/A_yr)^2 (models.csv density_scale); mbh_mass = its MBH-bulge
      normalisation shifted (every M_BH x 10^shift, the shift root-found per model and carried in
      its model_key as +mbh_shift_dex=...) with the density unchanged.
  pair_fraction_substitutes:
    enum: [mundy2017, man2012]
    default: mundy2017
    description: >
      Which shipped literature values fill the pair-fraction values the paper's sources do not give
      (the f0 of Lopez-Sanjuan 2012 and Xu 2012, the slope of Bundy 2009): mundy2017 = Mundy et al.
      2017 (log M* > 10 and > 11); man2012 = Man et al. 2012, f0 = 0.07 and gamma = 0.6 (its slots
      keyed <slot>~man2012 in model_key). The robustness study's variant pair_fraction_substitutes_man2012.
  local_gsmf:
    enum: [bell2003, chen2019]
    default: bell2003
    description: >
      Which shipped GSMF fills z < 0.2, below the first bin of the binned surveys (Tomczak 2014,
      Muzzin 2013, Ilbert 2013): bell2003 = Bell et al. 2003 (h = 0.7, Chabrier IMF, -0.1 dex);
      chen2019 = Chen et al. 2019's redshift Schechter at its median parameters (those slots keyed
      <slot>~local_chen2019 in model_key). The robustness study's variant local_gsmf_chen2019.
  measured_a_yr:
    type: object
    additionalProperties: false
    description: Measured GWB amplitude at 1/yr (gamma = 13/3) as median and credible interval.
    properties:
      median: {type: number, exclusiveMinimum: 0, default: 2.4e-15, description: Median (NANOGrav 15 yr).}
      low: {type: number, exclusiveMinimum: 0, default: 1.8e-15, description: Lower end of the credible interval.}
      high: {type: number, exclusiveMinimum: 0, default: 3.1e-15, description: Upper end of the credible interval.}
      credible: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.9, description: "Credibility of the interval low-high (NANOGrav 15 yr: 90%)."}
    default: {median: 2.4e-15, low: 1.8e-15, high: 3.1e-15, credible: 0.9}
required: []
