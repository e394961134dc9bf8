"""The walking stabilizer (issue 15): DCM feedback on the LIPM and capture-point step
adaptation, composed by :class:`flexbiped.control.walker.Walker`.

* :mod:`.dcm_stabilizer` — the measured DCM of the load modifies the COG (and so the ZMP)
  reference within the support polygon;
* :mod:`.support_polygon` — the box the stabilizer's ZMP must stay in;
* :mod:`.step_adaptation` — where the swing foot must land when the ZMP is not enough;
* :mod:`.loop_model` — the combined linear loop (DCM + the COG law on the pendulum plant),
  for its poles;
* :mod:`.swing_ankle_rate` — the swing ankle's level target with its rate (eq. 19 damping the
  velocity error; ``gait.swing_level_rate``);
* :mod:`.terrain_lean` — the COG over the ankle along gravity on a tilted support sole
  (``balance.terrain_lean``).
"""

from flexbiped.control.balance.dcm_stabilizer import DcmStabilizer
from flexbiped.control.balance.step_adaptation import StepAdapter
from flexbiped.control.balance.support_polygon import support_box

__all__ = ["DcmStabilizer", "StepAdapter", "support_box"]
