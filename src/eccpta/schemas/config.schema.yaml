$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  eccpta configuration, top level. Each section is an object validated against its own
  schema file workflow/schemas/<section>.schema.yaml (see workflow/rules/common.smk).
type: object
additionalProperties: false
properties:
  results_dir:
    type: string
    minLength: 1
    pattern: "^[^{}]*$"
    default: results
    description: Directory of every output of the run (a quick look does not overwrite a full run).
  gallery_dir:
    type: string
    minLength: 1
    pattern: "^[^{}]*$"
    default: docs
    description: Directory of the results gallery (results.md and its PNGs) that the rule gallery writes.
  seed:
    type: integer
    minimum: 0
    default: 20240917
    description: Base seed; every random draw derives from SeedSequence(seed, ...).
  signal:
    type: object
    description: Conventions of the residual, strain and SNR calculations.
  arrays:
    type: object
    description: The MPTA and SKA arrays, SKA pulsar pool and sensitivity curves (arrays.schema.yaml).
  population_models:
    type: object
    description: MBHB population-model library, grids and A_yr selection (population_models.schema.yaml).
  populations:
    type: object
    description: Orbital evolution tracks and the Monte-Carlo MBHB populations (populations.schema.yaml).
  resolve:
    type: object
    description: Candidates, SNR thresholds and the resolve-and-subtract loop (resolve.schema.yaml).
  robustness:
    type: object
    default: {}
    description: The robustness study, one switch at a time (robustness.schema.yaml).
required: [seed, signal, arrays, population_models, populations, resolve]
