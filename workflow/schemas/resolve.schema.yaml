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
required: []
