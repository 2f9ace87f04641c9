$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  The robustness study (rule robustness_study, its own target; docs/resolve.md "Which claims are
  robust"): a seeded subsample drawn and resolved under the baseline and each variant one switch
  away from it (eccpta.resolve.robustness).
type: object
additionalProperties: false
properties:
  enabled:
    type: boolean
    default: false
    description: >
      The comparison report reads results_dir/tables/robustness.csv and cites, for each differing
      claim, the variant that moves it most (so `snakemake all` then runs the study too).
  models:
    type: [array, "null"]
    items: {type: integer, minimum: 0}
    minItems: 1
    default: null
    description: Model ids (rows of each variant's models.csv) of the subsample; null = all population_models.n_models.
  e0_values:
    type: array
    items: {type: number, minimum: 0, exclusiveMaximum: 1}
    minItems: 2
    default: [0.0, 0.5, 0.9]
    description: e0 of the subsample (each one of populations.e0_values, for the study's seeds); the e0 ratio is the largest over the smallest.
  C_values:
    type: array
    items: {type: number, exclusiveMinimum: 0}
    minItems: 1
    default: [0.1, 1.0, 10.0]
    description: C of the subsample (each one of populations.C_values); with more than one, each C alone is a variant.
  draws:
    type: array
    items: {type: integer, minimum: 0}
    minItems: 1
    default: [0]
    description: Draw numbers of each (model, e0, C).
  presets:
    type: array
    items: {enum: [paper, corrected, timing]}
    minItems: 1
    uniqueItems: true
    default: [paper, timing]
    description: Convention presets every population is resolved with (timing adds about 80% to paper's cost).
  variants:
    type: [array, "null"]
    items: {type: string}
    default: null
    description: Variants besides the baseline (names of eccpta.resolve.robustness.study_variants); null = all.
  red_noise_factor:
    type: number
    exclusiveMinimum: 0
    default: 3.0
    description: Factor on every SKA red-noise amplitude of the scaled-red-noise variant.
  workers:
    type: integer
    minimum: 1
    default: 2
    description: Processes of the study job (its threads; one model per task, results independent of it).
