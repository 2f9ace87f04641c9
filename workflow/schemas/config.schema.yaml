$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  eccpta configuration, top level. Each section is an object validated against its own
  schema file workflow/schemas/<section>.schema.yaml (see workflow/rules/common.smk).
type: object
additionalProperties: false
properties:
  seed:
    type: integer
    minimum: 0
    description: Base seed; every random draw derives from SeedSequence(seed, ...).
  signal:
    type: object
    description: Conventions of the residual, strain and SNR calculations.
required: [seed, signal]
