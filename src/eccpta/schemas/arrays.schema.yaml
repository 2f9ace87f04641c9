$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  The two pulsar timing arrays (MPTA and SKA), your own arrays (custom), the SKA pulsar pool, the
  comparison of the pool's population model with the known-MSP catalogue, and the hasasia
  sensitivity curves (paper Sect. 3.3, 4.2; docs/arrays.md). eccpta.pta.MPTA_DEFAULTS, SKA_DEFAULTS and
  SKA_POOL_DEFAULTS are read from these defaults.
type: object
additionalProperties: false
properties:
  mpta:
    type: object
    description: The 10-yr MeerKAT PTA of the 78 MPTA DR1 pulsars.
    additionalProperties: false
    default: {}
    properties:
      span_yr:
        type: number
        exclusiveMinimum: 0
        default: 10.0
        description: Observing span T [yr].
      cadence_days:
        type: number
        exclusiveMinimum: 0
        default: 14.0
        description: Cadence between observations of one pulsar [d].
      white_noise:
        enum: [tres, efac_equad, efac_equad_ecorr]
        default: tres
        description: >
          Per-TOA rms sigma_TOA: tres = tempo2 post-fit rms tres_us_par; efac_equad =
          sqrt((EFAC tres)^2 + EQUAD^2) from the unofficial MPTAGW values; efac_equad_ecorr
          adds the epoch-correlated ECORR^2 (not averaged down) where present.
      epoch_average:
        type: boolean
        default: true
        description: >
          Average the N TOAs of an epoch (N = ntoa_par / span x cadence, median 13.3):
          sigma_w^2 = sigma_TOA^2 / N (+ ECORR^2). false = one TOA per epoch (discards most data).
  ska:
    type: object
    description: One 30-yr SKA PTA drawn from the pool per MBHB population.
    additionalProperties: false
    default: {}
    properties:
      n_psr:
        type: integer
        minimum: 1
        default: 200
        description: Pulsars per SKA draw.
      span_yr:
        type: number
        exclusiveMinimum: 0
        default: 30.0
        description: Observing span T [yr].
      cadence_days:
        type: number
        exclusiveMinimum: 0
        default: 14.0
        description: Cadence [d].
      sigma_w_ns:
        type: number
        exclusiveMinimum: 0
        default: 100.0
        description: White-noise rms of every SKA pulsar [ns].
      red_fraction:
        type: number
        minimum: 0
        maximum: 1
        default: 0.3
        description: Fraction of the pulsars of a draw that carry red noise.
      red_log10_A_min:
        type: number
        default: -15.0
        description: Lower end of the uniform log10 A_red distribution.
      red_log10_A_max:
        type: number
        default: -14.0
        description: Upper end of the uniform log10 A_red distribution.
      red_fit_gamma_min:
        type: number
        default: 3.0
        description: Only pulsars with gamma > this enter the log10 A - gamma fit.
      curve_draw:
        type: integer
        minimum: 0
        default: 0
        description: >
          Population id of the SKA draw (seed [seed, curve_draw]) whose sensitivity curves are
          stored and shown in Fig. 2.
  custom:
    type: object
    description: >
      Your own arrays by name (none by default; a name must not be mpta, ska, ska_white or
      candidates): each built from a pulsar table with eccpta.pta.PTA.from_table (docs/arrays.md,
      "Your own array") and resolved, Fisher'd, plotted and reported beside the built-in arrays. An
      array with the span and cadence of the MPTA or the SKA uses the background binned for it;
      another span or cadence adds a binned background to every draws file (the draws rerun).
    default: {}
    propertyNames:
      pattern: "^[A-Za-z][A-Za-z0-9_]*$"
    additionalProperties:
      type: object
      additionalProperties: false
      required: [table, span_yr, cadence_days, snr_threshold]
      properties:
        table:
          type: string
          minLength: 1
          description: >
            CSV pulsar table (columns in docs/arrays.md: name, ra/dec or raj/decj, sigma_w_ns or
            toa_err_us with toas_per_epoch, optional red/DM noise); a relative path is relative to
            the working directory (the repository root). Checked row by row before any job.
        span_yr:
          type: number
          exclusiveMinimum: 0
          description: Observing span T [yr] (at least four cadences).
        cadence_days:
          type: number
          exclusiveMinimum: 0
          description: Cadence between observations of one pulsar [d].
        snr_threshold:
          type: number
          exclusiveMinimum: 0
          description: SNR above which a candidate is resolved in this array.
  ska_pool:
    type: object
    description: The pool of SKA-detectable simulated MSPs (seeded by the top-level seed).
    additionalProperties: false
    default: {}
    properties:
      size:
        type: integer
        minimum: 1
        default: 100000
        description: Number of detected pulsars kept in the pool (paper 1e5).
      chunk:
        type: integer
        minimum: 1
        default: 200000
        description: MSPs simulated per seeded chunk (changing it changes the pool).
  comparison:
    type: object
    description: >
      Check of the population model against PsrPopPy's catalogue of known Galactic MSPs,
      observed with a survey of fitted effective depth (docs/arrays.md).
    additionalProperties: false
    default: {}
    properties:
      n_sim:
        type: integer
        minimum: 1000
        default: 1000000
        description: MSPs simulated for the catalogue-like survey.
      log10_gain_min:
        type: number
        default: -3.0
        description: Lowest log10 of the effective gain [K/Jy] tried in the depth fit.
      log10_gain_max:
        type: number
        default: 0.0
        description: Highest log10 of the effective gain [K/Jy] tried in the depth fit.
      n_gain:
        type: integer
        minimum: 2
        default: 31
        description: Number of log-spaced gains tried.
      ks_tolerance:
        type: number
        exclusiveMinimum: 0
        default: 0.15
        description: Largest accepted KS distance (|b| and log10 DM) for the catalogue-like survey.
  curves:
    type: object
    description: hasasia sensitivity curves.
    additionalProperties: false
    default: {}
    properties:
      n_psr:
        type: [integer, "null"]
        minimum: 1
        default: null
        description: Pulsars of the SKA draw whose curves are computed; null = arrays.ska.n_psr.
      n_freq:
        type: integer
        minimum: 2
        default: 300
        description: Number of log-spaced frequencies.
      f_min_factor:
        type: number
        exclusiveMinimum: 0
        default: 0.2
        description: Lowest frequency = f_min_factor / T (hasasia's default 1/(5T)); the highest is 1/(2 dt).
  fig2:
    type: object
    description: Fig. 2 (sensitivity curves).
    additionalProperties: false
    default: {}
    properties:
      curve:
        enum: [gwb, det]
        default: gwb
        description: Curve shown, hasasia GWBSensitivityCurve (gwb) or DeterSensitivityCurve (det).
      background:
        type: boolean
        default: true
        description: >
          Overlay the mean background of this run's populations (rule population_summary; the
          rms h_c over populations per e0, SKA bins); false = curves only.
required: []
