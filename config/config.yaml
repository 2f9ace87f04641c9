# eccpta configuration reproducing Truant et al. (the paper). Every key is documented here and
# in workflow/schemas/*.schema.yaml (the schemas are authoritative and fill in defaults).

# Directory of every output of this config (config/quick.yaml writes to results/quick/).
results_dir: results
# Directory of the results gallery that `snakemake --cores 2 gallery` writes after a finished run
# (results.md and its figures; docs/ holds the full run's).
gallery_dir: docs

# Base seed. Every random draw comes from numpy.random.SeedSequence([seed, ...ids]) keyed by
# what it draws (pool, array draw, population), so results never depend on job order.
seed: 20240917

# Conventions of the signal, strain and SNR (README "Conventions"; docs/equations.md).
signal:
  # Preset of the open switches: paper = the paper's printed procedure, s(t) - s(t0) and
  # harmonics below 1/T counted (what reproduces its numbers); corrected = the harmonic sum without
  # the offset and only harmonics inside a background bin; timing = what a timing analysis
  # measures: the exact SNR on the TOAs with each pulsar's timing model marginalised
  # (docs/equations.md §10). Every population is resolved with this preset; resolve.subsample
  # adds the others on the subsample.
  conventions: paper
  # Subtract s(t0) from the residuals (docs/equations.md §2b); null = as the preset.
  subtract_t0: null
  # Count harmonics below 1/T, with noise from background bin 0 (§6); null = as the preset.
  harmonics_below_band: null
  # Timing model marginalised in every pulsar: null = the preset's (astrometric for timing, none
  # for paper and corrected); no_fit, offset, quadratic (offset, F0, F1) or astrometric
  # (quadratic + position, proper motion, parallax).
  timing_model: null
  # Count harmonics above the Nyquist frequency 1/(2 dt) against pulsar noise only.
  harmonics_above_nyquist: false
  # n_max = ceil(nmax_factor * n_peak(e)); 4 keeps >= 99.8% of the emitted power.
  nmax_factor: 4
  # Threshold amplitude h compared with h_th: zeta_pi_fk = 2 zeta (pi f_k)^(2/3).
  threshold_definition: zeta_pi_fk
  # S_h of a background bin: bin_centre (paper) or variance_preserving.
  background_psd: bin_centre

# The two PTAs, the SKA pulsar pool and the sensitivity curves (docs/arrays.md;
# workflow/schemas/arrays.schema.yaml).
arrays:
  mpta:
    span_yr: 10.0            # MPTA observing span [yr] (paper: 10-yr MPTA)
    cadence_days: 14.0       # cadence [d] (Miles et al. 2023: typical two weeks)
    white_noise: tres        # per-TOA rms = tempo2 post-fit rms; or efac_equad / efac_equad_ecorr
    epoch_average: true      # sigma_w^2 = sigma_TOA^2 / N over the N TOAs of an epoch (median 13.3)
  ska:
    n_psr: 200               # pulsars per SKA draw (paper)
    span_yr: 30.0            # SKA observing span [yr] (paper)
    cadence_days: 14.0       # cadence [d] (paper)
    sigma_w_ns: 100.0        # white-noise rms [ns] (paper)
    red_fraction: 0.3        # fraction of a draw's pulsars with red noise (paper: 30%)
    red_log10_A_min: -15.0   # log10 A_red ~ U(min, max) (paper: -15 < log A < -14)
    red_log10_A_max: -14.0
    red_fit_gamma_min: 3.0   # gamma = a log10 A + b fitted to pulsars with gamma > 3
    curve_draw: 0            # population id of the SKA draw shown in Fig. 2
  # Your own arrays (none by default), each resolved, Fisher'd, plotted and reported beside the MPTA
  # and the SKA (docs/arrays.md, "Your own array"). Uncomment and point `table` at your CSV:
  custom: {}
  # custom:
  #   mine:                    # the array's name: letters, digits, _; not mpta, ska, ska_white, candidates
  #     table: my_array.csv    # one row per pulsar (PTA.from_table columns); relative to the run directory
  #     span_yr: 10.0          # observing span [yr], at least four cadences
  #     cadence_days: 14.0     # cadence [d]; with the MPTA's or the SKA's span and cadence the stored
  #                            # backgrounds are reused, any other adds one to the draws (they rerun)
  #     snr_threshold: 3.0     # a candidate with SNR above it is resolved
  ska_pool:
    size: 100000             # SKA-detectable pulsars in the pool (paper: 1e5)
    chunk: 200000            # MSPs simulated per seeded chunk
  comparison:
    n_sim: 1000000           # MSPs simulated for the catalogue-like survey
    log10_gain_min: -3.0     # effective-gain grid [log10 K/Jy] of the depth fit
    log10_gain_max: 0.0
    n_gain: 31
    ks_tolerance: 0.15       # accepted KS distance to the known-MSP catalogue (|b|, log DM)
  curves:
    n_psr: null              # pulsars of the SKA draw whose curves are computed; null = ska.n_psr
    n_freq: 300              # hasasia frequencies, log-spaced from f_min_factor/T to 1/(2 dt)
    f_min_factor: 0.2
  fig2:
    curve: gwb               # gwb (GWBSensitivityCurve) or det (DeterSensitivityCurve)
    # overlay the rms background h_c of this run's populations per e0 (rule population_summary)
    background: true

# MBHB population-model library (paper Sect. 4.1; docs/population_models.md).
population_models:
  # Flat Lambda-CDM of the paper (Planck 2013): H0 [km/s/Mpc], Omega_m, Omega_b.
  cosmology: {H0: 67.3, Om0: 0.315, Ob0: 0.045}
  # Galaxy merger rate restricted to z < z_max, on n_z equal redshift cells.
  z_max: 1.3
  n_z: 130
  # Primary stellar mass range log10 M* [Msun] (paper: M* > 1e10) and number of cells.
  log10_mstar_min: 10.0
  log10_mstar_max: 12.5
  n_log10_mstar: 100
  # Log-spaced stellar mass-ratio cells on [q_min, 1].
  n_q_star: 32
  # Grid of log10 M_BH [Msun] for the scatter convolution: range and spacing [dex].
  log10_mbh_min: 2.0
  log10_mbh_max: 11.5
  d_log10_mbh: 0.025
  # Gauss-Legendre nodes of the late-type bulge fraction (uniform in 0.1-0.3).
  n_bulge_fraction_nodes: 8
  # Stellar-mass systematic [dex] of the upper/lower GSMF variants (paper: 0.1 dex).
  gsmf_systematic_dex: 0.1
  # Selection (docs/population_models.md): measured = the n_models candidates most likely under the
  # measured amplitude measured_a_yr; band = n_models spread evenly in log10 A_yr over
  # log10_a_yr_range (inclusive; with complete_if_short, the nearest candidates fill a short band).
  selection: measured
  log10_a_yr_range: [-15.0, -14.5]
  n_models: 108
  complete_if_short: true
  # Calibration: measured = each selected model's density scaled so that its A_yr is the quantile
  # (i + 1/2)/n_models of measured_a_yr in rank order (our as-built candidates stay below the
  # measured amplitude: docs/population_models.md); none = the as-built densities.
  calibration: measured
  # How the calibration reaches each target: density = the merger-rate density scaled (the
  # binaries' number); mbh_mass = the MBH-bulge normalisation shifted per model, root-found (the
  # binaries' masses; the density unchanged).
  calibration_by: density
  # Which shipped values fill the pair-fraction values the paper's sources do not give (f0 of
  # Lopez-Sanjuan 2012 and Xu 2012, the slope of Bundy 2009): mundy2017 = Mundy et al. 2017;
  # man2012 = Man et al. 2012 (f0 = 0.07, gamma = 0.6), the robustness study's alternative.
  pair_fraction_substitutes: mundy2017
  # Which shipped GSMF fills z < 0.2, below the first bin of Tomczak 2014, Muzzin 2013 and Ilbert
  # 2013: bell2003 = Bell et al. 2003 (h = 0.7, Chabrier); chen2019 = Chen et al. 2019 at its
  # median parameters, the robustness study's alternative.
  local_gsmf: bell2003
  # The measured GWB amplitude at 1/yr for gamma = 13/3: NANOGrav 15 yr (Agazie et al. 2023),
  # median and 90% credible interval.
  measured_a_yr: {median: 2.4e-15, low: 1.8e-15, high: 3.1e-15, credible: 0.9}

# Orbital evolution and the Monte-Carlo MBHB populations (paper Sect. 4.1; docs/populations.md;
# workflow/schemas/populations.schema.yaml).
populations:
  # Initial eccentricities at the pairing separation and stellar-density normalisations C
  # (rho = C rho_i); the paper's 10 x 3 values.
  e0_values: [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]
  C_values: [0.1, 1.0, 10.0]
  # Monte-Carlo populations per distribution (paper: 10).
  n_draws: 10
  # Model ids (rows of models.csv) to use; null = all population_models.n_models models.
  models: null
  # The models are split into this many chunks; one job per (chunk, e0, C) holds all draws.
  n_model_chunks: 9
  # The population-model table: null = <results_dir>/model_library/models.csv (rule
  # population_models); a path reuses a library built elsewhere.
  models_csv: null
  # Redshift cells on [0, population_models.z_max] and sub-nodes of the volume factor per cell.
  n_z: 26
  n_z_sub: 16
  # Total binary mass range log10 M [Msun] and cell width [dex].
  log10_m_min: 9.0
  log10_m_max: 11.5
  d_log10_m: 0.1
  # Mass ratio q = m2/m1 on log-spaced cells over [q_min, 1].
  q_min: 0.01
  n_q: 16
  # Observed Keplerian frequency range [Hz] (below 1/T and above the Nyquist frequency) and the
  # cell width in ln f_k.
  fk_min: 1.0e-10
  fk_max: 5.0e-7
  d_ln_f: 0.05
  # ln f step of the orbital-evolution tracks (RK4 in ln f).
  track_step: 0.01
  # Binaries with threshold amplitude h >= storage_h_min are stored per population (6e-17 = the
  # paper's h_th); the threshold-study subset (draws deep_draws of e0 in deep_e0_values and C in
  # deep_C_values) keeps h >= deep_h_min (paper Fig. 3 sweeps h_th below 6e-17).
  storage_h_min: 6.0e-17
  deep_h_min: 1.0e-17
  deep_draws: [0]
  deep_e0_values: [0.0, 0.5, 0.9]
  deep_C_values: [1.0]
  # Draws whose binaries the draws files store (null = all). The others (the paper-preset resolving
  # reads them once) are drawn again from their seeds, bit for bit and checksum-verified, by the jobs
  # that read them, from the density and tracks files they were drawn from: about 2.4 GB of draws
  # files instead of 11.4 GB. Draw 0 is the subsample, read by every preset and the Fisher step.
  stored_draws: [0]
  # Bins of the eccentricity histogram of all binaries on [0, 1].
  n_e_hist: 50
  # g(n, e) table of the binned backgrounds: largest tabulated e and node spacing in -ln(1-e).
  g_table_e_max: 0.97
  g_table_du: 0.005
  # A_yr of a population: median of h_c(f_i) (f_i yr)^(2/3) over bins 1..f_i <= a_yr_f_max [Hz].
  a_yr_f_max: 3.0e-8

# Resolving individual binaries (paper Sect. 4.3; docs/resolve.md).
resolve:
  # Candidates: binaries with threshold amplitude h > h_threshold (h as signal.threshold_definition).
  h_threshold: 6.0e-17
  # A candidate is resolved when its SNR exceeds the array's threshold (paper: MPTA 3, SKA 5).
  snr_threshold:
    mpta: 3.0
    ska: 5.0
    ska_white: 5.0
  # h_th study (paper Fig. 3): catalogues per e0 drawn (seeded) from the deep-stored populations
  # (populations.deep_*), the array, and the thresholds swept.
  threshold_study:
    n_per_e0: 96
    array: ska_white
    h_thresholds: [1.0e-17, 1.5e-17, 2.0e-17, 3.0e-17, 4.0e-17, 6.0e-17, 1.0e-16, 2.0e-16, 4.0e-16, 1.0e-15]
  # Sensitivity of N_res to the open conventions (subtract_t0, harmonics below 1/T,
  # variance-preserving background), on a seeded sample of populations.
  convention_study:
    n_populations: 200
    arrays: [mpta, ska]
  # The subsample (draws of every distribution; draw 0 of 10 = the paper's 10% for the Fisher
  # matrices), resolved also with these presets besides signal.conventions (results/resolve/<preset>/).
  subsample:
    draws: [0]
    conventions: [timing]
  # The posterior check of the Fisher errors (docs/fisher.md, "Posterior check"; run it with
  # `snakemake --cores 2 posterior_validation`, outside `all`; needs the `posterior` extra).
  posterior:
    preset: timing           # preset whose Fisher tables the sample is drawn from (must be resolved)
    snr_edges:               # SNR bin edges per array; the last bin is open (> 15)
      ska: [5.0, 10.0, 15.0]
      mpta: [3.0, 10.0, 15.0]
    per_bin:                 # sources per SNR bin and e class (e < 0.2, e >= 0.5)
      ska: 8
      mpta: 4
    max_sources: null        # at most this many sources in all; null = the whole sample
    sources_per_job: 2       # sources per posterior job
    nlive: 250               # dynesty live points
    sample: rslice           # how dynesty draws a live point: rslice (random-direction slices), slice, rwalk, unif
    dlogz: 0.1               # stop when the remaining evidence is below this (in ln Z)
    maxcall: 1000000         # likelihood budget per run (a run that reaches it is not converged)
    zeta_decades: 1.5        # prior on ln zeta: the truth +- this many dex
    e_max: 0.99              # prior on e: [0, e_max]
    in_report: false         # set the check's medians beside the report's Fisher claims (rule all then runs it)
  # Draws the headline preset resolves: null = every population (the study), or a list of draws.
  draws: null

# The robustness study (rule robustness_study, its own target: `snakemake --cores 2 robustness_study`;
# docs/resolve.md "Which claims are robust"): a seeded subsample drawn and resolved under the
# baseline (this config) and each variant one switch away from it, in results_dir/tables/robustness.csv.
robustness:
  # The comparison report cites the variant that moves each differing claim most (then rule all
  # runs the study too).
  enabled: false
  # The subsample: model ids (null = all population_models.n_models), e0 (the e0 ratio is the
  # largest over the smallest), C (each one alone is a variant) and draws, with the study's seeds.
  models: null
  e0_values: [0.0, 0.5, 0.9]
  C_values: [0.1, 1.0, 10.0]
  draws: [0]
  # Convention presets every population is resolved with (at the paper scale on the README's
  # machine: both 23.2 min, the paper preset alone 12.6 min; docs/resolve.md).
  presets: [paper, timing]
  # Variants besides the baseline (eccpta.resolve.robustness.study_variants); null = all.
  variants: null
  # Factor on the SKA red-noise amplitudes of the scaled-red-noise variant.
  red_noise_factor: 3.0
  # Processes of the study job.
  workers: 2
