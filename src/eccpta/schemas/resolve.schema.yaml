$schema: "https://json-schema.org/draft/2020-12/schema"
description: Resolving individual binaries by iterative SNR evaluation and subtraction (paper Sect. 4.3).
type: object
additionalProperties: false
properties:
  h_threshold:
    type: number
    exclusiveMinimum: 0
    default: 6.0e-17
    description: Candidates are the binaries with threshold amplitude h > h_threshold (paper 6e-17).
  snr_threshold:
    type: object
    additionalProperties: false
    description: SNR above which a candidate is resolved, per array.
    properties:
      mpta: {type: number, exclusiveMinimum: 0, default: 3.0, description: 10-yr MPTA (paper 3).}
      ska: {type: number, exclusiveMinimum: 0, default: 5.0, description: 30-yr SKA, white + red noise (paper 5).}
      ska_white: {type: number, exclusiveMinimum: 0, default: 5.0, description: 30-yr SKA, white noise only (paper 5).}
    default: {mpta: 3.0, ska: 5.0, ska_white: 5.0}
  threshold_study:
    type: object
    additionalProperties: false
    description: N_res against h_th on catalogues stored with the deep cut (paper Fig. 3).
    properties:
      n_per_e0: {type: integer, minimum: 1, default: 96, description: Catalogues per e0 (paper 96).}
      array: {enum: [mpta, ska, ska_white], default: ska_white, description: Array of the study (paper SKA white noise only).}
      h_thresholds:
        type: array
        minItems: 2
        items: {type: number, exclusiveMinimum: 0}
        default: [1.0e-17, 1.5e-17, 2.0e-17, 3.0e-17, 4.0e-17, 6.0e-17, 1.0e-16, 2.0e-16, 4.0e-16, 1.0e-15]
        description: Candidate thresholds; the smallest must not lie below populations.deep_h_min.
    default:
      n_per_e0: 96
      array: ska_white
      h_thresholds: [1.0e-17, 1.5e-17, 2.0e-17, 3.0e-17, 4.0e-17, 6.0e-17, 1.0e-16, 2.0e-16, 4.0e-16, 1.0e-15]
  convention_study:
    type: object
    additionalProperties: false
    description: N_res of a seeded sample of populations with each open convention switched.
    properties:
      n_populations: {type: integer, minimum: 1, default: 200, description: Populations in the sample.}
      arrays:
        type: array
        minItems: 1
        items: {enum: [mpta, ska, ska_white]}
        default: [mpta, ska]
        description: Arrays of the study.
    default: {n_populations: 200, arrays: [mpta, ska]}
  subsample:
    type: object
    additionalProperties: false
    description: >
      The subsample (paper: 10% of the populations, for the Fisher matrices): these draws of every
      distribution, resolved also with the listed convention presets besides signal.conventions.
    properties:
      draws:
        type: array
        minItems: 1
        items: {type: integer, minimum: 0}
        default: [0]
        description: Draw numbers of the subsample (draw 0 of 10 = the paper's 10%).
      conventions:
        type: array
        items: {enum: [paper, corrected, timing]}
        default: [corrected]
        description: Presets resolved on the subsample in addition to signal.conventions.
    default: {draws: [0], conventions: [corrected]}
  posterior:
    type: object
    additionalProperties: false
    description: >
      The posterior check of the Fisher errors (docs/fisher.md; snakemake posterior_validation, outside
      rule all): a seeded sample of the subsample's resolved sources of one preset, sampled with dynesty.
    properties:
      preset: {enum: [paper, corrected, timing], default: timing, description: Preset whose Fisher tables the sample comes from (it must be resolved).}
      snr_edges:
        type: object
        additionalProperties: false
        description: SNR bin edges per array; the last bin is open.
        properties:
          ska: {type: array, minItems: 1, items: {type: number, minimum: 0}, default: [5.0, 10.0, 15.0], description: SKA bins.}
          mpta: {type: array, minItems: 1, items: {type: number, minimum: 0}, default: [3.0, 10.0, 15.0], description: MPTA bins.}
        default: {ska: [5.0, 10.0, 15.0], mpta: [3.0, 10.0, 15.0]}
      per_bin:
        type: object
        additionalProperties: false
        description: Sources per SNR bin and eccentricity class (e < 0.2, e >= 0.5), per array.
        properties:
          ska: {type: integer, minimum: 0, default: 8, description: SKA sources per bin and class.}
          mpta: {type: integer, minimum: 0, default: 4, description: MPTA sources per bin and class.}
        default: {ska: 8, mpta: 4}
      max_sources: {type: [integer, "null"], minimum: 1, default: null, description: At most this many sources in all (null = the whole sample).}
      sources_per_job: {type: integer, minimum: 1, default: 2, description: Sources per posterior job.}
      nlive: {type: integer, minimum: 20, default: 250, description: dynesty live points.}
      sample: {enum: [rslice, slice, rwalk, unif], default: rslice, description: "How dynesty draws a new live point within its bounds (rslice: random-direction slices)."}
      dlogz: {type: number, exclusiveMinimum: 0, default: 0.1, description: Stop when the remaining evidence is below this (ln Z).}
      maxcall: {type: integer, minimum: 100, default: 1000000, description: Likelihood budget per run (then converged is false).}
      zeta_decades: {type: number, exclusiveMinimum: 0, default: 1.5, description: Prior on ln zeta within +- this many dex of the truth.}
      e_max: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.99, description: "Prior on e: [0, e_max]."}
      in_report: {type: boolean, default: false, description: "The comparison report sets the posterior check beside the Fisher claims (then rule all runs the check)."}
    default:
      preset: timing
      snr_edges: {ska: [5.0, 10.0, 15.0], mpta: [3.0, 10.0, 15.0]}
      per_bin: {ska: 8, mpta: 4}
      max_sources: null
      sources_per_job: 2
      nlive: 250
      sample: rslice
      dlogz: 0.1
      maxcall: 1000000
      zeta_decades: 1.5
      e_max: 0.99
      in_report: false
  draws:
    type: [array, "null"]
    items: {type: integer, minimum: 0}
    default: null
    description: >
      Draws the headline preset (signal.conventions) resolves: null = every population (the
      study); a list (e.g. the subsample's [0]) for a faster partial run.
required: []
