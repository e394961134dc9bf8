"""Issue 15's combined loop: the poles of the DCM stabilizer around the gravity-aware COG law
on the pendulum plant, per phase and loop delay, and the Floquet multipliers of one step
(single + double support) at the paper's cadence and two others
(``control.balance.loop_model``; x axis, the default belief: M 30 kg, K_g 1200 N/m,
D_g 30 N s/m, ℓ 0.5 m, z_g 0.56 m; k = 1 rad/s, ω_f = 25 rad/s as ``params.balance``).

As the walker runs it: in single support the stabilizer's offset relaxes to the plan
(``law="relax"``) and the COG law reads the load x_g + Δx_g; in double support the feedback
acts on the encoder COG plus the deflection held at touchdown (``measure="held"``), and the
reaction force (22) acts there too (``balance.double_support_reaction``, on with the
stabilizer; "double, no reaction" is the paper's controller's double support, where only D_g
damps the ankle mode). The delay is one first-order Padé state on the acceleration command.
Usage::

    python examples/combined_loop_poles.py
"""

import numpy as np

from flexbiped.control.balance.loop_model import combined_loop_poles, step_cycle_multipliers
from flexbiped.control.resonance_ratio import gravity_aware_design
from flexbiped.params import Config


def main() -> None:
    b = Config().belief
    plant = (b.mass, b.stiffness, b.damping, b.pendulum_length, b.z_g)
    gains = gravity_aware_design(b.mass, b.stiffness, b.pendulum_length, b.gravity)
    k, wf = 1.0, 25.0
    phases = {"single": {"phase": "single", "law": "relax", "measure": "load"},
              "double": {"phase": "double", "law": "measured", "measure": "held",
                         "double_support_reaction": True},
              "double, no reaction": {"phase": "double", "law": "measured",
                                      "measure": "held"}}
    for delay in (0.0, 0.001, 0.004):
        for label, kw in phases.items():
            p = combined_loop_poles(gains, *plant, k, wf, b.gravity, delay=delay, **kw)
            p = p[(np.abs(p) > 1e-9) & (np.abs(p) < 60.0)]  # the held h is a pole at 0
            text = ", ".join(f"{z.real:.2f}{z.imag:+.2f}j" if abs(z.imag) > 1e-9
                             else f"{z.real:.2f}" for z in p if z.imag >= -1e-9)
            print(f"delay {delay * 1e3:.0f} ms  {label:19s}  poles [rad/s]: {text}")
    for delay in (0.0, 0.004):
        for single, double in ((0.8, 0.4), (0.4, 0.2), (1.0, 0.2)):
            lam = step_cycle_multipliers(
                gains, *plant, k, wf, single, double, b.gravity,
                single={"law": "relax", "measure": "load", "delay": delay},
                double={"measure": "held", "double_support_reaction": True, "delay": delay})
            print(f"step {single} s + {double} s, delay {delay * 1e3:.0f} ms: largest Floquet "
                  f"multiplier |λ| = {np.abs(lam).max():.3f}")

if __name__ == "__main__":
    main()
