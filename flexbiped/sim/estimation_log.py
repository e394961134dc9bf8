"""A walk with the controller's internal estimates logged beside the ground truth, for the
estimators that are not (yet) in the loop: touchdown from the joint DOBs
(``control.estimation.touchdown``) and the ground under the beams
(``control.estimation.ground``).

Per period (after the controller's step; arrays of n rows, the walk's log length):

* ``tau_load`` (n, 12) [N m], actuator order: each joint's load torque as its DOB sees it,
  J_n d̂ (``Controller.load_torques``: the observers' estimates through the nominal inertia
  matrix), plus the spring
  feed-forward the support ankle carried (it is left out of the DOB input, so the DOB
  estimates only what the feed-forward missed);
* ``J_f`` (n, 3, 12): the swing sole's Jacobian in the support frame, controller order
  (support leg first): columns 6–11 are the swing leg's;
* ``perm`` (n, 12): controller order → actuator index (``joint_order.SUPPORT_FIRST``);
* ``laser`` (n, 2), ``laser_valid`` (n, 2), ``laser_pred`` (n, 2) the rigid prediction
  [m], ``beam_uz`` (n, 2) the beams' z direction, ``lever`` (n,) [m];
* ``t_touchdown_planned``: the pattern's touchdown times (ends of single support) [s].

The summary gains ``touchdowns``: the early / late / on-time counts of
``control.estimation.touchdown`` replayed on the log (not in the loop: the walker owns the
swing), and how many true touchdowns the contact forces show.
"""

from __future__ import annotations

import numpy as np

from flexbiped.params import Config
from flexbiped.sim.walk import SETTLE, run_walk


def run_walk_logged(cfg: Config, controller: str) -> tuple[dict, dict, dict]:
    """``run_walk`` plus the internal log above: (columns, summary, internals)."""
    dt = cfg.sim.control_period
    rows: dict[str, list] = {k: [] for k in ("tau_load", "J_f", "perm", "laser", "laser_valid",
                                             "laser_pred", "beam_uz", "lever")}

    def observe(rig, k):
        c = rig.controller
        m = rig.loop.measurement
        tau = np.array(c.load_torques(), dtype=float)
        if c.spring_ff and c.beta > 0.0:
            tau[c._ankle] += c.beta * c.k_theta * c.dq_ankle
        rows["tau_load"].append(tau)
        rows["J_f"].append(np.array(c.kin.J_f, dtype=float))
        rows["perm"].append(np.array(c._perm))
        rows["laser"].append(np.array(m.laser, dtype=float))
        rows["laser_valid"].append(np.array(m.laser_valid, dtype=bool))
        g = c.kin.vectors
        rows["laser_pred"].append(np.array([-g[2, 2] / g[4, 2], -g[3, 2] / g[5, 2]]))
        rows["beam_uz"].append(np.array([g[4, 2], g[5, 2]]))
        rows["lever"].append(0.5 * float(g[2, 0] + g[3, 0]))

    cols, summary, pattern = run_walk(cfg, controller, observer=observe)
    n = len(cols["t"])
    internals = {k: np.array(v[:n]) for k, v in rows.items()}
    internals["t_touchdown_planned"] = np.array(
        [SETTLE + ph.t1 for ph in pattern.phases if ph.kind == "single"])
    internals["dt"] = dt
    if n:
        from flexbiped.analysis.terrain_metrics import replay_touchdowns, true_touchdowns

        det, _ = replay_touchdowns(cols, internals)
        truth = true_touchdowns(cols, internals["t_touchdown_planned"])
        summary["touchdowns"] = {**det.counts(), "source": "DOB replay (not in the loop)",
                                 "true_found": int(sum(t == t for t in truth))}
    return cols, summary, internals
