"""The paper's published numbers, in one place: the figures draw them as reference marks, the
N_res summary sets them beside ours, and the comparison report (:mod:`eccpta.report.comparison`)
checks each one. Where quoted: abstract, Sects. 5.1-5.3 (results), 6 (drifts) and the conclusions.
"""

from __future__ import annotations

#: N_res median and 68% interval per (array, e0) (conclusions; Sect. 5.1: MPTA 4 for every e0)
NRES = {
    ("mpta", 0.0): (4, 2, 7),
    ("mpta", 0.9): (4, 2, 7),
    ("ska", 0.0): (30, 20, 41),
    ("ska", 0.9): (40, 25, 55),
}
#: the candidate threshold amplitude h_th the paper uses throughout (Sect. 4.3, from its Fig. 3)
H_THRESHOLD = 6e-17
#: the SKA with white noise only resolves ~30% more than with red noise (Sect. 5.1)
WHITE_EXCESS = 0.30
#: 90% of the SKA detections have SNR < 15 (Sect. 5.1)
FRAC_SNR_BELOW_15 = 0.90
#: medians of the resolved sources (conclusions): Mc [Msun] and f_2 [Hz] per array
SOURCE_MEDIANS = {
    "ska": {"mc": 1e9, "f2": 10**-8.5},
    "mpta": {"mc": 10**9.5, "f2": 1e-8},
}
#: the redshift distribution of the resolved sources peaks at z < 0.25 for both arrays (Sect. 5.2)
REDSHIFT_PEAK_BELOW = 0.25
#: "up to half" of the MPTA detections at e0 = 0.9 have f_2 < 1/T (Sect. 5.2)
FRAC_F2_BELOW_1_OVER_T = {("mpta", 0.9): 0.5}
#: fractions with D > 1 (Sect. 6, computed with the paper's printed gamma''): D_f for < 0.1% of the
#: binaries with h > h_th and 0.1% of the SKA-resolved; D_gamma for 0.1% of the SKA-resolved
FRAC_DRIFT_ABOVE_1 = {
    ("h_above_threshold", "D_f"): 0.001,
    ("ska_resolved", "D_f"): 0.001,
    ("ska_resolved", "D_gamma"): 0.001,
    ("ska_resolved", "D_gamma_paper"): 0.001,
}
#: Fisher medians of the SKA sources (Sect. 5.3, conclusions): Delta f_k/f_k < 1% always;
#: Delta zeta/zeta 0.2-0.3 at SNR > 15, ~30% for e < 0.1 and ~20% for "high eccentric cases" (read
#: as e > 0.6, the paper's high-e bin of Delta l_0); Delta Omega ~200 deg^2 at 5 < SNR < 10 and
#: ~20 deg^2 at SNR > 15; Delta l_0 ~10 deg (e < 0.2) and ~1 deg (e > 0.6) at 10 < SNR < 15
FISHER_SKA = {
    "d_fk_rel_max": 0.01,
    "d_zeta_rel_snr15": 0.25,
    "d_zeta_rel_snr15_low_e": 0.30,
    "d_zeta_rel_snr15_high_e": 0.20,
    "sky_area_deg2_snr5_10": 200.0,
    "sky_area_deg2_snr15": 20.0,
    "d_l0_deg_low_e": 10.0,
    "d_l0_deg_high_e": 1.0,
}
