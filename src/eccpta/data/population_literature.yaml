# Parameters for reimplementing the MBHB population of Truant et al. (paper.tex, Sec. 4.1 "The population of binaries")
# Every entry has a `source:`.  Status flags:
#   verified      = read by us in the primary paper (PDF text extracted from docs/references/ of nanograv/holodeck,
#                   commit a2e39c0e8297df57128c749e9146590fc41481ff), or in paper.tex itself
#   abstract      = read in the paper's abstract only (stored web page / arXiv abstract)
#   transcribed   = read in a third-party code/compilation; check against the original table before relying on it
#   substitute    = the literature table the paper used was NOT found; this is the closest usable parametrisation
#   not_found     = searched, not found; do not invent
# Units: masses Msun, phi in Mpc^-3 dex^-1 unless stated.  "log" = log10.
# Text extraction of the PDFs: the PDFs kept under docs/references/ of nanograv/holodeck.

paper_setup:
  source: "paper.tex Sec. 4.1 + 4.1.1 (lines ~332-423)"
  status: verified
  redshift_max: 1.3            # "analysis was restricted to z<1.3"
  mstar_min: 1.0e10            # "and M* > 1e10 Msun"
  gsmf_systematic_dex: 0.1     # "additional 0.1 dex systematic error" on stellar masses
  gsmf_variants: "best fit + upper + lower limit from the authors' best-fit-parameter errors (x3 per GSMF)"
  n_population_models: 108     # down-selected combinations consistent with PTA amplitude (Fig. 2 of EPTA 2023 interpretation paper)
  e0_values: [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]
  C_values: [0.1, 1.0, 10.0]   # stellar density normalisation rho = C rho_i (r/r_i)^-1.5
  mc_draws_per_distribution: 10
  n_distributions: 3240        # 108 x 10 x 3
  n_populations: 32400
  binaries_per_population: "~1e5 (chirp mass, z, orbital frequency, eccentricity)"
  fisher_subsample: 3240       # 10%
  h_threshold_for_snr: 6.0e-17 # h = 2 zeta G^{5/3} (pi f_k)^{2/3}/c^4 cut (Sec. 4.3)
  not_stated_in_paper:
    - "frequency range / frequency binning of the population (not given in Sec. 4.1)"
    - "q range (min mass ratio of MBHB) and MBH mass range"
    - "which 108 of the (5 GSMF x 3 err) x 4 pairs x 2 tau x 3 relations (x accretion?) combinations were kept"
    - "initial separation at which e0 is imposed (Sesana 2010 uses a0, eq. 5 there)"
  notes:
    - "Sec.4.1 eq. for F(e) prints (1-e)^{7/2} in the denominator; Peters-Mathews (and Sesana 2010 eq.11) has (1-e^2)^{7/2}. Treat as a typo."
    - "Paper writes M* = f_b M_bulge; the intended relation is M_bulge = f_b M* (Sesana 2016, commented text in paper.tex)."
    - "Footnote: F(z,M*,q*) = -f0 (1+z)^gamma / (q* ln q_m), so that int_{q_m}^1 F dq* = f0(1+z)^gamma."
    - "Merger rate eq: d3nG/dz dM* dq* = phi(M*,z)/(M* ln10) * F/tau * dt/dz ; phi is dn/dlog10M."

cosmology:
  source: "paper.tex Sec.1 last paragraph (Planck Collaboration 2014)"
  status: verified
  Om0: 0.315
  Ode0: 0.685
  Ob0: 0.045
  sigma8: 0.9
  h: 0.673
  H0: 67.3
  astropy: "FlatLambdaCDM(H0=67.3, Om0=0.315, Ob0=0.045) -> Ode0=0.685 exactly (flat); checked with astropy 6.0.1: D_L(z=1)=6812.6 Mpc, age=13.82 Gyr (Tcmb0=0, radiation ignored). sigma8 not an astropy parameter (irrelevant here)."
  other_codes:
    holodeck: "WMAP9 (Om0=0.2880, h=0.6933) via cosmopy; holodeck/__init__.py"
    chen2019_rosado2015_tomczak2014: "h=0.7, Om=0.3, OL=0.7 (the GSMFs' native cosmology; rescale phi ~h^3, M ~h^-2 if being pedantic)"

# ---------------------------------------------------------------------------------------------
# (a) Galaxy stellar mass functions
# ---------------------------------------------------------------------------------------------
gsmf:
  functional_forms:
    single_schechter: "Phi(logM) = ln10 * phi* * 10^{(logM-logM*)(1+alpha)} * exp(-10^{(logM-logM*)})   [per dex]"
    double_schechter: "Phi = ln10 exp(-10^{x}) 10^{x} [phi1* 10^{x alpha1} + phi2* 10^{x alpha2}], x=logM-logM*, one M* (Tomczak 2014 eq. 4; Baldry 2008 form)"
    source: "Tomczak et al. 2014, ApJ 783, 85, eqs. 3-4 (verified, txt/Tomczak_2014_ApJ_783_85.txt)"
  early_late_split_note: >
    The paper splits early/late type for all GSMFs. Tomczak 2014 and Muzzin 2013 give star-forming (SF)
    and quiescent (Q) fits; we map late=SF, early=Q (an assumption; Sesana 2013 used red/blue).

  tomczak2014:
    source: "Tomczak et al. 2014, ApJ 783, 85, Table 2 (double Schechter) and Table 3 (single Schechter, fit at logM>10). Read in holodeck docs/references/Tomczak_2014_ApJ_783_85.pdf"
    status: verified
    imf: Chabrier
    cosmology: "h=0.7, Om=0.3, OL=0.7"
    columns_double: [zlo, zhi, logMstar, alpha1, logphi1, alpha2, logphi2]
    double_total:
      - [0.20, 0.50, 10.78, -0.98, -2.54, -1.90, -4.29]
      - [0.50, 0.75, 10.70, -0.39, -2.55, -1.53, -3.15]
      - [0.75, 1.00, 10.66, -0.37, -2.56, -1.61, -3.39]
      - [1.00, 1.25, 10.54,  0.30, -2.72, -1.45, -3.17]
      - [1.25, 1.50, 10.61, -0.12, -2.78, -1.56, -3.43]
    double_total_errors:   # +/- on [logM*, a1, logphi1, a2, logphi2]
      - [0.11, 0.24, 0.12, 0.36, 0.55]
      - [0.10, 0.50, 0.09, 0.12, 0.23]
      - [0.13, 0.49, 0.09, 0.16, 0.28]
      - [0.12, 0.65, 0.10, 0.12, 0.19]
      - [0.08, 0.49, 0.08, 0.16, 0.23]
    double_starforming:
      - [0.20, 0.50, 10.59, -1.08, -2.67, -2.00, -4.46]
      - [0.50, 0.75, 10.65, -0.97, -2.97, -1.58, -3.34]
      - [0.75, 1.00, 10.56, -0.46, -2.81, -1.61, -3.36]
      - [1.00, 1.25, 10.44,  0.53, -2.98, -1.44, -3.11]
      - [1.25, 1.50, 10.69, -0.55, -3.04, -1.62, -3.59]
    double_starforming_errors:
      - [0.09, 0.23, 0.11, 0.49, 0.63]
      - [0.23, 1.32, 0.28, 0.54, 0.67]
      - [0.13, 0.63, 0.10, 0.17, 0.28]
      - [0.11, 0.73, 0.14, 0.11, 0.16]
      - [0.12, 0.69, 0.12, 0.24, 0.35]
    double_quiescent:
      - [0.20, 0.50, 10.75, -0.47, -2.76, -1.97, -5.21]
      - [0.50, 0.75, 10.68, -0.10, -2.67, -1.69, -4.29]
      - [0.75, 1.00, 10.63,  0.04, -2.81, -1.51, -4.40]
      - [1.00, 1.25, 10.63,  0.11, -3.03, -1.57, -4.80]
      - [1.25, 1.50, 10.49,  0.85, -3.36, -0.54, -3.72]
    double_quiescent_errors:
      - [0.10, 0.20, 0.09, 0.34, 0.48]
      - [0.07, 0.27, 0.05, 0.24, 0.33]
      - [0.12, 0.44, 0.05, 0.67, 0.56]
      - [0.12, 0.44, 0.05, 0.81, 0.61]
      - [0.11, 1.07, 0.30, 0.66, 0.44]
    columns_single: [zlo, zhi, logMstar, alpha, logphi]
    single_total:
      - [0.20, 0.50, 11.05, -1.35, -2.96]
      - [0.50, 0.75, 11.00, -1.35, -2.93]
      - [0.75, 1.00, 11.16, -1.38, -3.17]
      - [1.00, 1.25, 11.09, -1.33, -3.19]
      - [1.25, 1.50, 10.88, -1.29, -3.11]
    single_starforming:
      - [0.20, 0.50, 10.73, -1.37, -2.94]
      - [0.50, 0.75, 10.79, -1.42, -3.04]
      - [0.75, 1.00, 10.86, -1.43, -3.16]
      - [1.00, 1.25, 10.85, -1.37, -3.20]
      - [1.25, 1.50, 10.89, -1.38, -3.27]
    single_quiescent:
      - [0.20, 0.50, 11.11, -0.98, -3.18]
      - [0.50, 0.75, 11.03, -0.98, -3.15]
      - [0.75, 1.00, 10.88, -0.59, -3.00]
      - [1.00, 1.25, 10.84, -0.47, -3.16]
      - [1.25, 1.50, 10.60, -0.03, -3.17]
    note: "Tables also list 1.5<z<3 bins (not needed for z<1.3). Single-Schechter fits were done at logM>10 only (Tomczak Sec. 3.2)."

  muzzin2013:
    source: "Muzzin et al. 2013, ApJ 777, 18, Table 1 (UltraVISTA). TRANSCRIBED from third-party code: S. Wellons 'massfunctions.py' (code-index id 22589907041) for Total; 'Sarrouh & Muzzin 2021' plotting script (code-index id 17718377906) for SF/Q at 0.2<z<1.0. Not checked against the original table."
    status: transcribed
    imf: "Kroupa (per third-party comment: 'Muzzin et al. 2013 is using Kroupa IMF')"
    phi_units: "linear phi* in Mpc^-3 dex^-1"
    columns: [zlo, zhi, logMstar, phi1, alpha1, phi2, alpha2]
    total_alpha_free:
      - [0.2, 0.5, 10.97, 16.27e-4, -0.53, 9.47e-4, -1.37]   # double Schechter in lowest bin
      - [0.5, 1.0, 11.00, 16.25e-4, -1.17, 0.0, null]
      - [1.0, 1.5, 10.87, 13.91e-4, -1.02, 0.0, null]
    total_alpha_fixed:   # alpha fixed at -1.2 above z=0.5
      - [0.5, 1.0, 11.04, 14.48e-4, -1.2, 0.0, null]
      - [1.0, 1.5, 10.99,  9.30e-4, -1.2, 0.0, null]
    starforming:
      - [0.2, 0.5, 10.81, 11.35e-4, -1.34, 0.0, null]   # +/- (0.03, +1.60/-1.51e-4, 0.01)
      - [0.5, 1.0, 10.78, 12.71e-4, -1.26, 0.0, null]   # +/- (+0.01/-0.02, +1.07/-0.91e-4, +0.02/-0.01)
    quiescent:
      - [0.2, 0.5, 10.92, 19.68e-4, -0.38, 0.58e-4, -1.52]
      - [0.5, 1.0, 10.84, 14.55e-4, -0.36, 0.005e-4, -2.32]
    total_errors_0.2_0.5: {logM: [0.06, 0.06], phi1: [3.88e-4, 2.41e-4], alpha1: [0.16, 0.28], phi2: [2.32e-4, 3.83e-4], alpha2: [0.01, 0.06]}
    missing: "SF/Q fits for 1.0<z<1.5 not found"

  ilbert2010:
    source: "Ilbert et al. 2010, ApJ 709, 644 (S-COSMOS). Stored page https://www.arxiv-vanity.com/papers/0903.0102/ exists but only excerpts are retrievable; Schechter table not obtained."
    status: not_found
    closest_available:
      source: "Ilbert et al. 2013 (A&A 556, 55) total double-Schechter, TRANSCRIBED from Wellons massfunctions.py (code-index id 22589907041) - a DIFFERENT paper (UltraVISTA DR1), not Ilbert 2010"
      status: transcribed_substitute
      columns: [z_centre, logMstar, phi1, alpha1, phi2, alpha2]
      rows:
        - [0.35, 10.88, 1.68e-3, -0.69, 0.77e-3, -1.42]
        - [0.65, 11.03, 1.22e-3, -1.00, 0.16e-3, -1.64]
        - [0.95, 10.87, 2.03e-3, -0.52, 0.29e-3, -1.62]
        - [1.30, 10.71, 1.35e-3, -0.08, 0.67e-3, -1.46]

  drory2009:
    source: "Drory et al. 2009, ApJ 707, 1595 (COSMOS). Only references to the binned data file (cosmos_mf_2009.dat; h=0.7, Chabrier) found in third-party code; no Schechter parameters found."
    status: not_found

  borch2006:
    source: "Borch et al. 2006, A&A 453, 869 (COMBO-17). Not found in any searched corpus."
    status: not_found

  bell2003_local:
    source: "Bell et al. 2003, ApJS 149, 289. TRANSCRIBED from third-party C code (code-index id 41743012209: 'implements the Bell et al. (2003) ... stellar mass functions'). Matches Bell 2003 K-band-derived all-galaxy fit as commonly quoted; units h=1 (phi* in h^3 Mpc^-3, M* in h^-2 Msun), 'diet Salpeter' IMF."
    status: transcribed
    all_galaxies_K_band: {phi_star_h3: 0.0133, logMstar_h2: 10.63, alpha: -0.86}
    early_late_split: not_found
    conversion_note: "diet Salpeter -> Chabrier: ~-0.1 dex (third-party comments quote -0.15 dex to Kroupa, -0.05 dex to 'Chabrier' for M/L); decide consistently with the 0.1 dex systematic."

  substitutes:
    chen2019_redshift_schechter:
      source: "Chen, Sesana & Conselice 2019, MNRAS 488, 401, eqs. 8-11 and Table 1 (verified, txt/Chen+Sesan+Conselice-2019.txt); priors built from the Conselice 2016 compilation, h=0.7"
      status: substitute
      form: "Phi(M,z) = ln10 Phi0(z) (M/M0)^{1+alpha0(z)} exp(-M/M0); log10 Phi0(z) = Phi0 + PhiI z; M0 const; alpha0(z) = alpha0 + alphaI z"
      Phi0: {median: -2.77, lo90: -0.29, hi90: 0.27}
      PhiI: {median: -0.27, lo90: -0.21, hi90: 0.23}
      log10M0: {median: 11.24, lo90: -0.17, hi90: 0.20}
      alpha0: {median: -1.24, lo90: -0.16, hi90: 0.16}
      alphaI: {median: -0.03, lo90: -0.14, hi90: 0.16}
      prior_box: "Phi0 in [-3.4,-2.4], PhiI in [-0.6,0.2], log M0 in [11,11.5], alpha0 in [-1.5,-1.0], alphaI in [-0.2,0.2] accepted if within Conselice-2016 envelope (Chen+19 Sec 5.1)"
      used_by: "holodeck GSMF_Schechter defaults (holodeck/sams/components.py: phi0=-2.77, phiz=-0.27, mchar0_log10=11.24, alpha0=-1.24, alphaz=-0.03)"
    holodeck_double_schechter_leja2020:
      source: "holodeck/sams/components.py GSMF_Double_Schechter defaults = Leja et al. 2020 best fits (as transcribed by holodeck)"
      status: substitute
      log10_phi1: [-2.383, -0.264, -0.107]   # a0 + a1 z + a2 z^2
      log10_phi2: [-2.818, -0.368, 0.046]
      log10_mstar: [10.767, 0.124, -0.033]
      alpha1: -0.28
      alpha2: -1.48

# ---------------------------------------------------------------------------------------------
# (b) Galaxy pair fractions f(z) = f0 (1+z)^gamma
# ---------------------------------------------------------------------------------------------
pair_fraction:
  form_in_paper:
    source: "paper.tex footnote to eq. (Galaxy_and_MBH_Merger_ratio)"
    status: verified
    differential: "F(z,M*,q*) = -f0 (1+z)^gamma / (q* ln q_m)"
  # Evolution slopes below are from the papers' ABSTRACTS (stored abstract pages); the full tables (f0 per sample,
  # mass cuts, q_m) were not found. Use the slope with an f0 chosen and documented (e.g. from the substitute family
  # below, or from the abstract's quoted fractions), and flag it.
  bundy2009:
    source: "Bundy et al. 2009, ApJ 697, 1369, abstract (Subaru/MOIRCS GOODS-N + GOODS-S, mass-limited)"
    status: abstract
    text: "fraction of paired systems that could result in major mergers is low (~4%) and does not increase significantly with redshift to z~1.2; the slope value was stripped from the stored abstract text (not found)"
    f_pair_typical: 0.04
  deravel2009:
    source: "de Ravel et al. 2009, A&A 498, 379 (arXiv:0807.2578), abstract (VVDS, spectroscopic pairs dr<20 h^-1 kpc, dv<500 km/s, dM_B<1.5)"
    status: abstract
    m_all: {value: 2.49, err: 0.56, sample: "M_B(z) < -18 - Qz"}
    m_bright: {value: 1.88, err: 0.40, sample: "M_B(z=0) < -18.77; flatter with increasing stellar mass"}
    fractions: "10.9 +/- 3.2 % at z~0.9 and 3.76 +/- 1.71 % at z~0.5 (M_B(z) < -18 - Qz)"
    merger_rate: "N_mg = (9.05 +/- 3.76)e-4 (1+z)^(2.43 +/- 0.76) using Kitzbichler & White 2008 timescales"
  lopezsanjuan2012:
    source: "Lopez-Sanjuan et al. 2012, A&A 548, A7, abstract (COSMOS + zCOSMOS close pairs 10-30 h^-1 kpc, dv<=500 km/s, massive ETGs M*>=1e11)"
    status: abstract
    n_major: {value: 1.4, note: "merger fraction/rate ~ (1+z)^n; major = mass ratio >= 1/4; a proceedings abstract quotes n_MM = 1.8 for the rate"}
    n_minor: {value: 0.0, note: "1/10 <= mu < 1/4, little evolution"}
    mergers_since_z1: "0.89 (0.43 major, 0.46 minor)"
  xu2012:
    source: "Xu et al. 2012, ApJ 747, 85 (arXiv:1109.3693), abstract (COSMOS CPAIR mass-limited sample + local K-band pairs)"
    status: abstract
    m: {value: 2.2, err: 0.2, note: "pair fraction shows no significant dependence on stellar mass, 1e10-3e11 Msun"}
  q_min_used_by_paper: {status: not_found, note: "major-merger pair samples are typically 1:4 (q_m=0.25); holodeck uses obs_conv_qlo=0.25 when converting an all-q f0"}
  substitutes:
    mundy2017_via_chen2019:
      source: "Chen+2019 eq. 30, quoting Mundy et al. 2017 Table 3 (All+GAMA+D17, 5-30 kpc) (verified in Chen+2019 text)"
      status: substitute
      logM_gt_10: {f0: 0.028, f0_err: 0.002, gamma: 0.80, gamma_err: 0.09}
      logM_gt_11: {f0: 0.024, f0_err: 0.004, gamma: 0.78, gamma_err: 0.20}
      chen2019_priors: {f0: [0.02, 0.03], beta_f: [0.6, 1.0], alpha_f: [-0.2, 0.2], gamma_q: [-0.2, 0.2], extended_f0: [0.01, 0.05], extended_beta_f: [0.0, 2.0]}
      chen2019_form: "dfpair/dq = f0' (M/1e11)^alpha_f (1+z)^beta_f q^gamma_f ; f0 = f0' int q^gamma_f dq (eqs. 12-15)"
    man2012_abstract:
      source: "Man et al. 2012 (arXiv:1109.2895) abstract: F(z) = (0.07+/-0.04)(1+z)^(0.6+/-0.5), 1:1-1:4 flux ratio, 30 kpc, massive galaxies"
      status: abstract
      f0: {value: 0.07, err: 0.04, from: "the source's F(z) above"}
      gamma: {value: 0.6, err: 0.5, from: "the source's F(z) above"}
    holodeck_GPF_Power_Law_defaults:
      source: "holodeck/sams/components.py GPF_Power_Law"
      frac_norm_allq: 0.025
      mref: 1.0e11
      malpha: 0.0
      zbeta: 0.8
      qgamma: 0.0
      obs_conv_qlo: 0.25
      max_frac: 1.0

# ---------------------------------------------------------------------------------------------
# (c) Merger timescales
# ---------------------------------------------------------------------------------------------
merger_timescale:
  kitzbichler_white_2008:
    source: "Kitzbichler & White 2008, MNRAS 391, 1489, abstract (stored arXiv abstract 0804.1965 / arxiv-vanity page)"
    status: abstract
    form: "T ~ T0 * r25 * Mstar^-0.3, valid z<=2 ; r25 = max projected pair separation / (25 h^-1 kpc) ; Mstar = typical pair stellar mass / (3e10 h^-1 Msun)"
    T0_Gyr_dv_lt_300kms: 1.1
    T0_Gyr_dv_unconstrained: 1.6
    redshift_dependence: "'increase slightly with redshift' - exact z-dependent fitting formula (body of paper) not verified here"
  lotz2010:
    source: "Lotz et al. 2010, MNRAS 404, 575 (arXiv:0912.1590, 'The effect of mass ratio on the morphology and time-scales of disc galaxy mergers')"
    status: not_found
    abstract_only: "morphological (G-M20) observability 0.2-0.4 Gyr for 9:1 to 1:1 mergers; asymmetry 0.2-0.4 Gyr for moderate-gas major mergers, <0.06 Gyr minor; the close-pair timescale values vs projected separation and mass ratio (what the paper needs) are in the body, not found"
  substitutes:
    chen2019:
      source: "Chen+2019 eq. 16 and Table 1 (verified)"
      status: substitute
      form: "tau = tau0 (M/(0.4/h 1e11 Msun))^alpha_tau (1+z)^beta_tau q^gamma_tau ; includes galaxy merger + MBHB hardening delay"
      tau0_Gyr: [0.1, 2.0]
      alpha_tau: [-0.2, 0.2]
      beta_tau: [-2.0, 1.0]
      gamma_tau: [-0.2, 0.2]
      extended: {tau0_Gyr: [0.1, 10.0], alpha_tau: [-0.5, 0.5], beta_tau: [-3.0, 1.0]}
      merger_redshift: "z' solves int_{z'}^{z} (dt/dz) dz = tau (eq. 6); pairs with z'<0 dropped"
    holodeck_GMT_Power_Law_defaults:
      source: "holodeck/sams/components.py GMT_Power_Law"
      time_norm_Gyr: 0.55
      mref: "1e11 Msun * 0.4/h"
      malpha: 0.0
      zbeta: -0.5
      qgamma: 0.0

# ---------------------------------------------------------------------------------------------
# (d) MBH - bulge relations: log10 MBH = alpha + beta log10(Mbulge/1e11 Msun), scatter eps (dex)
# ---------------------------------------------------------------------------------------------
mbh_bulge:
  kormendy_ho_2013:
    source: "Kormendy & Ho 2013, ARA&A 51, 511, eq. 10 as TRANSCRIBED in holodeck/host_relations.py MMBulge_KH2013 (KH13 PDF absent from holodeck mirror; not checked against original)"
    status: transcribed
    alpha: 8.69          # = log10(0.49e9); holodeck comment '0.49 +0.06 -0.05 x 1e9'
    beta: 1.17           # holodeck value; '1.17 +/- 0.08'
    scatter_dex: 0.28
    mass_convention: "dynamical bulge mass of classical bulges + ellipticals (K-band M/L); Mref=1e11"
  mcconnell_ma_2013:
    source: "McConnell & Ma 2013, ApJ 764, 184, Table 2, M-Mbulge 'Dynamical masses' MPFITEXY row (verified, txt/McConnell+Ma-2013.txt)"
    status: verified
    alpha: 8.46
    alpha_err: 0.08
    beta: 1.05
    beta_err: 0.11
    scatter_dex: 0.34
    alt_LINMIX_ERR: {alpha: 8.46, beta: 1.05, scatter_dex: 0.36}
    alt_stellar_masses_18gal: {alpha: 8.56, beta: 1.34, scatter_dex: 0.17}
    mass_convention: "bulge stellar mass from dynamics (35 early-type galaxies)"
  graham_scott_2013:
    source: "Graham & Scott 2013, ApJ 764, 151"
    status: not_found
    abstract_only: "M_bh - L_Ks: M_bh ~ L^1.10+/-0.20 (core-Sersic, dry mergers); ~ L^2.73+/-0.55 (Sersic) (abstract, ar5iv 1211.3199). Mass-based (M_sph) fit parameters not obtained."
    related_abstracts:
      - source: "Graham, Scott & Schombert, 'Super-massive black hole mass scaling relations' (stored preprint page of A. Graham)"
        status: abstract
        text: "core-Sersic galaxies follow a near-linear M_bh - M_sph,* relation with mean M_bh/M_sph,* ~ 0.5%; Sersic galaxies follow M_bh ~ M_sph,*^(2.22 +/- 0.58)"
      - source: "Graham 2012, ApJ 746, 113 (arXiv:1202.1878) abstract, dynamical spheroid mass"
        status: abstract
        text: "core galaxies: linear, median M_bh/M_sph = 0.36%; lower-mass (non-pseudobulge) systems: log(M_bh/Msun) = (1.92 +/- 0.38) log(M_sph/7e10 Msun) + (8.38 +/- 0.17)"
    suggested_substitute: "a bent relation built from these abstract values (near-linear above the core/Sersic transition, ~quadratic below), flagged as a substitute for the mass-based Graham & Scott 2013 fit"
  chen2019_prior:
    source: "Chen+2019 Table 1 / Sec 5.4 (verified)"
    status: substitute
    log10Mstar: {median: 8.17, lo90: -0.32, hi90: 0.35}
    alpha_star: {median: 1.01, lo90: -0.10, hi90: 0.08}
    scatter_dex: [0.3, 0.5]
    note: "holodeck MMBulge_Standard defaults: 8.17, 1.01, 0.3, bulge fraction 0.615"
  scatter_range_paper: {value: "0.3-0.5 dex", source: "paper.tex Sec 4.1 (citing Sesana 2016)", status: verified}
  msigma_for_reference:
    source: "holodeck/host_relations.py MSigma_MM2013 / MSigma_KH2013; MM13 values verified in MM13 Table 2"
    MM2013_all: {alpha: 8.32, beta: 5.64, scatter_dex: 0.38, sigma0_kms: 200}
    KH2013_transcribed: {alpha: 8.46, beta: 4.26, scatter_dex: 0.30, sigma0_kms: 200}

bulge_fraction:
  paper_commented_text:
    source: "paper.tex lines ~364 (commented-out sentence, attributed to Sesana 2016 procedure)"
    status: verified_but_commented_out
    early_type_Mstar_gt_1e11: 1.0
    early_type_Mstar_lt_1e11: 0.5
    late_type: "uniform random in [0.1, 0.3]"
    definition: "M_bulge = f_b * M_star"
  bernardi2014_sesana2016_fit:
    source: "Chen+2019 eq. 19 (verified), 'phenomenological fitting function (Bernardi et al. 2014; Sesana et al. 2016)'"
    status: verified
    form: "Mbulge/M* = sqrt(6.9) (logM*-10)^-1.5 exp(-3.45/(logM*-10)) + 0.615 for logM*>10 ; 0.615 for logM*<10"
    note: "Appropriate for ellipticals/spheroidals; Chen+19 apply to all galaxies (checked <0.05 dex effect on GWB vs Sesana 2013 red/blue split)"
  holodeck_defaults: {BF_Constant: 0.615, BF_Sigmoid: {lo: 0.5, hi: 1.0, mchar_log10: 11.0, width_dex: 1.0}, source: "holodeck/host_relations.py"}

# ---------------------------------------------------------------------------------------------
# (e) Stellar environment and hardening
# ---------------------------------------------------------------------------------------------
tremaine2002_msigma:
  source: "Tremaine et al. 2002, ApJ 574, 740, abstract (stored pages: paperexplained.cn / mendeley)"
  status: abstract
  form: "log10(MBH/Msun) = alpha + beta log10(sigma/200 km/s)"
  alpha: 8.13
  alpha_err: 0.06
  beta: 4.02
  beta_err: 0.32
  intrinsic_scatter_dex: "<= 0.25-0.3"
  sesana2010_version:
    source: "Sesana 2010, ApJ 719, 851, eq. 4 (verified, txt/Sesana-2010.txt)"
    form: "M6 = 0.84 sigma70^4  (M6 = M/1e6 Msun total binary mass, sigma70 = sigma/70 km/s)"
    warning: "0.84 sigma70^4 gives 5.6e7 Msun at 200 km/s, vs 1.35e8 from Tremaine's fit (factor ~2.4). The 1.2 pc r_i normalisation of the paper follows from the 0.84 version (see below). Use 0.84 to reproduce the paper's r_i."

stellar_environment_sesana2010:
  source: "Sesana 2010 eqs. 1-3, 5, 8-10, 19-20 (verified); paper.tex Sec 4.1.1 item 1"
  status: verified
  profile: "rho = C rho_i (r/r_i)^-gamma for r<r_i (gamma=1.5 in paper) ; rho = sigma^2/(2 pi G r^2) (isothermal) for r>r_i"
  gamma_cusp: 1.5
  r_inf: "r_i = (3-gamma) G M / sigma^2 ~= 0.8 pc (3-gamma) M6^{1/2}  -> 1.2 pc M6^0.5 for gamma=1.5 (M = m1+m2)"
  rho_i: "rho_i = sigma^2 / (2 pi G r_i^2)"
  sigma: "from M-sigma (Sesana 2010 eq.4 form: M6 = 0.84 sigma70^4, i.e. sigma = 70 km/s (M6/0.84)^{1/4})"
  check: "G=4.301e-3 pc Msun^-1 (km/s)^2 => G M/sigma^2 = 0.805 pc M6^0.5 (we computed), consistent with eq.3"
  C_meaning: "C multiplies rho_i in the unbound-scattering rates (Sesana 2010 tested 0.1 rho_inf, 10 rho_inf; paper uses C in {0.1,1,10})"
  a0_pairing: "a0 = r_inf (q/(1+q))^{1/(3-gamma)} (eq.5): separation where secondary stops DF and three-body scattering starts"
  a_h: "a_h = G M2/(4 sigma^2) (eq.10; SHM06 eq.13, M2 = secondary mass) ; for gamma=1.5 a_h ~ 0.2 pc M6^{1/2} q/(1+q) (eq.19)"
  a_gw: "a_GW ~ 0.00027 pc (3-gamma)^{1/5} F(e)^{1/5} M6^{3/4} q^{1/5}(1+q)^{2/5} (eq.20)"
  bound_cusp_phase: "Sesana 2010 also includes erosion of the bound cusp (SHM08, Table 1 there) between a0 and ~0.1 a0 - NOT in the paper's eq. 9-10; paper uses only unbound H,K term + GW"
  rate_equations:
    dadt_stars: "da/dt = - a^2 G rho H / sigma   (Sesana 2010 eq. 8; SHM06 eq.7 H = (sigma/(G rho)) d(1/a)/dt)"
    dedt_stars: "de/dt = a G rho H K / sigma     (eq. 9; SHM06 eq.9 K = de/dln(1/a))"
    in_terms_of_fk: "df/dt = 3 G^{4/3} M^{1/3} H rho/(2 (2pi)^{2/3} sigma) f^{1/3} ; de/dt = G^{4/3} M^{1/3} rho H K/((2pi)^{2/3} sigma) f^{-2/3}  (paper eqs; we re-derived them from the a-equations with f=(2pi)^-1 sqrt(GM/a^3) - consistent)"
    gw: "df/dt = 96/5 (G Mc)^{5/3}/c^5 (2pi)^{8/3} f^{11/3} F(e), F(e) = (1+73/24 e^2+37/96 e^4)/(1-e^2)^{7/2} ; de/dt = -(G Mc)^{5/3}/(15 c^5) (2 pi f)^{8/3} (304 e + 121 e^3)/(1-e^2)^{5/2}  (re-derived from Peters-Mathews; consistent with paper up to the (1-e) typo)"

sesana2006_scattering:
  source: "Sesana, Haardt & Madau 2006, ApJ 651, 392, eqs. 16 & 18, Tables 1 & 3 (verified, txt/Sesana+Haardt+Madau-2006.txt). Also holodeck/data/SHM06_scattering_experiments.json"
  status: verified
  H_fit: "H(a) = A (1 + a/a0)^gamma ; a and a0 in units of a_h ; circular binaries"
  H_table1:   # [1/q, A, a0, gamma]
    - [1,   14.55, 3.48, -0.95]
    - [3,   15.82, 4.18, -0.90]
    - [9,   17.17, 3.59, -0.79]
    - [27,  18.15, 3.32, -0.77]
    - [81,  18.81, 3.87, -0.82]
    - [243, 19.16, 4.16, -0.86]
  H_notes:
    - "H ~ const for a < a_h (hard binary); H drops to 0 for a >~ 10 a_h; H decreases with q and increases with e (SHM06 Sec.3), but Table 1 is only for e=0"
    - "Sesana 2010 Sec 4.1: H basically unaffected by eccentricity in bound/unbound phases"
    - "holodeck JSON lists q-inverse as [1,3,9,27,891,243] - '891' is a typo for 81 (SHM06 Table 1)."
  K_fit: "K(a) = A (1 + a/a0)^gamma + B ; a, a0 in units of a_h"
  K_table3:   # per 1/q: rows [e, A, a0, gamma, B]
    q1:
      - [0.15, 0.037, 0.339, -3.335, -0.012]
      - [0.30, 0.075, 0.151, -1.548, -0.008]
      - [0.45, 0.105, 0.088, -0.893, -0.005]
      - [0.60, 0.121, 0.090, -0.895, -0.008]
      - [0.75, 0.134, 0.064, -0.544, -0.006]
      - [0.90, 0.082, 0.085, -0.663, -0.004]
    q1_3:
      - [0.15, 0.082, 0.042, -0.168, -0.048]
      - [0.30, 0.095, 0.213, -1.152, -0.012]
      - [0.45, 0.129, 0.137, -0.655, -0.006]
      - [0.60, 0.166, 0.081, -0.546, -0.006]
      - [0.75, 0.159, 0.079, -0.497, -0.010]
      - [0.90, 0.095, 0.122, -0.716, -0.008]
    q1_9:
      - [0.15, 0.051, 0.385, -0.891, -0.011]
      - [0.30, 0.111, 0.307, -1.107, -0.007]
      - [0.45, 0.172, 0.526, -1.174, -0.016]
      - [0.60, 0.181, 0.251, -1.169, -0.007]
      - [0.75, 0.179, 0.195, -0.846, -0.004]
      - [0.90, 0.117, 0.400, -1.170, -0.001]
    q1_27:
      - [0.15, 0.064, 0.284, -1.206, 0.021]    # PDF text shows +0.021 (no minus glyph); holodeck JSON has -0.021. CHECK.
      - [0.30, 0.143, 1.033, -1.537, -0.021]
      - [0.45, 0.212, 0.722, -1.257, -0.022]
      - [0.60, 0.216, 0.430, -1.163, -0.014]
      - [0.75, 0.173, 0.771, -1.934, -0.014]
      - [0.90, 0.129, 0.329, -1.125, -0.020]
  K_notes:
    - "K = 0 for e = 0 (circular stays circular); K ~ 0 at a ~ a_h, grows as binary shrinks; larger for smaller q"
    - "No K fits below q=1/27 or for e<0.15 / e>0.9: interpolate/extrapolate (holodeck: bilinear RectBivariateSpline in (q,e), clip K to [0,0.4], H to [0,40])"
    - "Sesana 2010 used the raw scattering-experiment grids (incl. new q=1/729 runs), interpolated in (a,e); not public"
  J_mass_ejection_table2: "available in SHM06 Table 2 (not needed here)"

# ---------------------------------------------------------------------------------------------
# eccpta additions.  Everything above is a verbatim copy of
# ../shared/data/population_literature.yaml.  This block only (i) restates, as numbers, values
# that the entries above quote in comments or free text, and (ii) records which flagged
# substitute fills each slot the paper names.  No value here is new: every number is a copy of
# one above, and `from:` says which.
# ---------------------------------------------------------------------------------------------
eccpta_model_choices:
  gsmf_slots:               # paper slot -> parametrisation actually used (its key under gsmf:)
    borch2006:   {use: substitutes.chen2019_redshift_schechter, status: substitute, why: "borch2006 status not_found"}
    drory2009:   {use: substitutes.holodeck_double_schechter_leja2020, status: substitute, why: "drory2009 status not_found"}
    ilbert2010:  {use: ilbert2010.closest_available, status: substitute, why: "ilbert2010 status not_found; Ilbert 2013 (transcribed) used"}
    muzzin2013:  {use: muzzin2013, status: transcribed}
    tomczak2014: {use: tomczak2014, status: verified}
  early_late_split_substitute:
    use: tomczak2014.double_quiescent / (double_quiescent + double_starforming), best fit
    status: substitute
    why: "early/late split not available for bell2003_local, ilbert2013, chen2019, leja2020, muzzin2013 1.0<z<1.5 (gsmf.*.missing / early_late_split: not_found); early = quiescent, late = star-forming (gsmf.early_late_split_note)"
  # population_models.local_gsmf: which shipped GSMF matches the binned surveys below their first bin
  # (z < 0.2). bell2003 = gsmf.bell2003_local converted as below (the default); chen2019 =
  # gsmf.substitutes.chen2019_redshift_schechter at its medians, without its parameter errors.
  bell2003_conversion:
    from: "gsmf.bell2003_local (units h=1, diet Salpeter) and gsmf.tomczak2014.cosmology (h=0.7 of the high-z GSMFs)"
    h_target: 0.7
    imf_offset_dex: -0.1      # gsmf.bell2003_local.conversion_note: "diet Salpeter -> Chabrier: ~-0.1 dex"
    status: substitute
  muzzin2013_starforming_errors:   # the comments on gsmf.muzzin2013.starforming rows, as numbers
    from: "gsmf.muzzin2013.starforming row comments '+/- (logM, phi1, alpha1)'"
    status: transcribed
    columns: [logMstar_plus, logMstar_minus, phi1_plus, phi1_minus, alpha1_plus, alpha1_minus]
    rows:
      - [0.03, 0.03, 1.60e-4, 1.51e-4, 0.01, 0.01]
      - [0.01, 0.02, 1.07e-4, 0.91e-4, 0.02, 0.01]
  pair_fraction_slots:     # f(z) = f0 (1+z)^gamma for q* in [q_min, 1]
    q_min: {value: 0.25, status: substitute, from: "pair_fraction.q_min_used_by_paper (not_found; 1:4 major-merger pairs, holodeck obs_conv_qlo)"}
    bundy2009:
      f0: {value: 0.04, status: abstract, from: "pair_fraction.bundy2009.f_pair_typical"}
      gamma: {value: 0.80, status: substitute, from: "pair_fraction.substitutes.mundy2017_via_chen2019.logM_gt_10.gamma (bundy2009 slope not_found)"}
    deravel2009:
      gamma: {value: 2.49, status: abstract, from: "pair_fraction.deravel2009.m_all"}
      f0_fit_points: {value: [[0.5, 0.0376], [0.9, 0.109]], status: abstract, from: "pair_fraction.deravel2009.fractions (z, fraction); f0 = geometric mean of f_i/(1+z_i)^gamma"}
    lopezsanjuan2012:
      gamma: {value: 1.4, status: abstract, from: "pair_fraction.lopezsanjuan2012.n_major"}
      f0: {value: 0.024, status: substitute, from: "pair_fraction.substitutes.mundy2017_via_chen2019.logM_gt_11.f0 (massive-ETG sample; f0 not_found)"}
    xu2012:
      gamma: {value: 2.2, status: abstract, from: "pair_fraction.xu2012.m"}
      f0: {value: 0.028, status: substitute, from: "pair_fraction.substitutes.mundy2017_via_chen2019.logM_gt_10.f0 (f0 not_found)"}
  # population_models.pair_fraction_substitutes: which shipped literature values fill the pair-fraction
  # values that are substitutes above (status substitute). mundy2017 = the slots above; man2012 = Man et
  # al. 2012's f0 and gamma in place of every substituted f0 and gamma (massive galaxies, 1:1-1:4 pairs
  # as q_min; the next-best alternative shipped, for the robustness study).
  pair_fraction_alternatives:
    man2012:
      f0: {value: 0.07, status: abstract, from: "pair_fraction.substitutes.man2012_abstract.f0"}
      gamma: {value: 0.6, status: abstract, from: "pair_fraction.substitutes.man2012_abstract.gamma"}
  merger_timescale_slots:
    kitzbichler_white_2008:
      T0_Gyr: {value: 1.1, status: abstract, from: "merger_timescale.kitzbichler_white_2008.T0_Gyr_dv_lt_300kms"}
      mass_pivot_h_inv_msun: {value: 3.0e+10, status: abstract, from: "merger_timescale.kitzbichler_white_2008.form"}
      mass_slope: {value: -0.3, status: abstract, from: "merger_timescale.kitzbichler_white_2008.form"}
      r25: {value: 1.0, status: substitute, from: "pair separations of the four samples not all known; r25 = 1 is the formula's reference separation 25 h^-1 kpc"}
      h: {value: 0.673, status: verified, from: "cosmology.h (the analysis cosmology converts the h^-1 pivot)"}
    lotz2010:
      use: merger_timescale.substitutes.holodeck_GMT_Power_Law_defaults
      status: substitute
      why: "lotz2010 status not_found"
  mbh_relation_slots:
    kormendy_ho_2013: {use: mbh_bulge.kormendy_ho_2013, status: transcribed}
    mcconnell_ma_2013: {use: mbh_bulge.mcconnell_ma_2013, status: verified}
    graham_scott_2013:
      status: substitute
      why: "graham_scott_2013 status not_found; mbh_bulge.graham_scott_2013.suggested_substitute (bent relation) built from the Graham 2012 abstract values"
      linear_branch_ratio: {value: 0.0036, from: "related_abstracts Graham 2012: core galaxies median M_bh/M_sph = 0.36%"}
      steep_branch: {slope: 1.92, zero_point: 8.38, pivot_msun: 7.0e+10, from: "related_abstracts Graham 2012: log M_bh = 1.92 log(M_sph/7e10) + 8.38"}
      combination: "log M_bh = min(linear branch, steep branch); the branches cross near M_sph = 7.4e10 Msun"
      scatter_dex: {value: 0.3, status: substitute, from: "mbh_bulge.scatter_range_paper (0.3-0.5 dex, verified), lower end; GS13 scatter not_found"}
  bulge_fraction:
    use: bulge_fraction.paper_commented_text
    status: verified_but_commented_out
    early_threshold_msun: 1.0e+11
    late_type_range: [0.1, 0.3]   # bulge_fraction.paper_commented_text.late_type "uniform random in [0.1, 0.3]"
