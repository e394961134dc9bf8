"""What the paper states: its numbers and, per figure, its claim in one sentence.

Everything here is quoted from Oda & Ito (equation, table and figure numbers are the paper's);
none of it is a result of ours. Values the paper does not print but that follow directly from
its printed ones (ω_a from eq. 25, K from eq. 27) are marked as derived.
"""

from __future__ import annotations

import math

#: Eq. (5): the two-mass COG model identified from Fig. 3.
M_G = 30.0  # [kg]
K_G = 1200.0  # [N/m], "≈"
D_G = 30.0  # [N s/m], "≈"

#: Eq. (29) as printed (rounded): k_gp = ω_a² ≈ 40, k_gv = 4ω_a ≈ 25, K_r = 4/M_g ≈ 0.13.
K_GP = 40.0  # [1/s²]
K_GV = 25.0  # [1/s]
K_R = 0.13  # [1/kg]

#: Derived from the printed values: ω_a = sqrt(K_g/M_g) (eq. 25), K = sqrt(1 + K_r M_g) with
#: K_r = 4/M_g (eq. 27), i.e. sqrt(5).
OMEGA_A = math.sqrt(K_G / M_G)  # [rad/s]
RESONANCE_RATIO = math.sqrt(5.0)

#: Table I: the robust controller (K_r = 0, stiff PD on every axis).
ROBUST = {"K_r": 0.0, "K_gp": (2500.0, 2500.0, 2500.0), "K_gv": (100.0, 100.0, 100.0)}
#: Table I: the proposed controller (x axis from eq. 29).
PROPOSED = {"K_r": 0.13, "K_gp": (40.0, 2500.0, 2500.0), "K_gv": (25.0, 100.0, 100.0)}

#: Sec. IV-C / Fig. 8: the walking pattern.
GAIT = {"step_time": 1.2, "first_step_time": 2.0, "single_support": 0.8,
        "double_support": 0.4, "step_length": 0.25, "first_step_length": 0.125,
        "foot_height": 0.045, "z_g": 0.56}

#: The paper's claim per figure (or design step), in one sentence, quoted or closely
#: paraphrased from the text around it.
CLAIMS: dict[str, str] = {
    "fig3": ("Fig. 3: pushed backward for 0.5 s and released under robust control, the "
             "laser-measured Δx_g (eq. 4) rings — \u201cthe ankle stiffness is not enough and "
             "it cause the shaking behavior due to the mechanical resonance\u201d — and its "
             "natural response gives M_g = 30 kg, D_g ≈ 30 N s/m, K_g ≈ 1200 N/m (eq. 5)."),
    "design": ("Eqs. (24)–(29): with ideal acceleration control and D_g = 0, placing all four "
               "poles of the Fig. 6 loop at −ω_a (critical damping) gives k_gp = ω_a² ≈ 40, "
               "k_gv = 4ω_a ≈ 25, K_r = 4/M_g ≈ 0.13 (Table I, proposed control)."),
    "fig8": ("Fig. 8: the LIPM pattern (eqs. 30–31) has 1.2 s steps (the first 2.0 s) of "
             "0.8 s single and 0.4 s double support, 0.25 m steps (the first 0.125 m) and a "
             "0.045 m swing-foot peak height."),
    "fig9": ("Fig. 9: simulating the Fig. 6 block diagram on the Fig. 8 command, "
             "\u201calthough the some phase delay is appeared, the response is well tracked to "
             "the commanded waveform without oscillation\u201d, and the ZMP becomes step-like."),
    "fig12": ("Fig. 12: after a manual push and release in single-leg stance, the absolute COG "
              "x_g + Δx_g oscillates under robust control while \u201cthe remarkable effect of "
              "vibration suppression was successfully demonstrated\u201d with the proposed "
              "control."),
    "fig13": ("Fig. 13: while walking the Fig. 8 pattern, \u201cunder robust control, the "
              "resonant oscillation is gradually raised up\u201d, whereas \u201cthe COG response "
              "under proposed controller keep stable\u201d."),
    "fig14": ("Fig. 14: the ZMP estimated by eq. (30) from the twice-differentiated COG of "
              "Fig. 13 vibrates less with the proposed control than with robust control, but "
              "shows \u201clarge unreliable fluctuations\u201d at the support exchanges."),
}
