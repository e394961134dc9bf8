"""Step-timing adaptation: the lift-off held back until the front foot can carry the body.

At the end of a double support the rear foot lifts off and the front foot becomes the only
support. From then on the ankle can hold the load's DCM ξ only while ξ lies over the new sole
(LIPM: ξ̇ = ω (ξ − p), the ZMP p within the sole), and the flexible ankle does not bring the
ZMP to the sole's edge quickly: the share of the sole it can use in time is
``balance.hold_fraction`` f (0.5, as the step adaptation's ``adaptation_zmp_fraction``,
``control.balance.step_adaptation``).
A DCM behind the new ankle by more than f times the heel (the hinge-to-heel length h,
f h = 45 mm on this robot) would need the ZMP farther back than the ankle reaches: the robot
would roll back over the front heel, or, as measured, the load arrives on the front foot in one
jump (780–1500 N) with the lateral DCM 3–5 cm outward and the robot rolls over the sole's
outer edge (``params.balance``). The rear foot still carries the body then, so the lift-off
waits: the double support is extended, and the rest of the pattern is re-planned from the
shifted timing (``pattern.walking_pattern``'s per-step ``double_supports``).

Triggers, in a double support that ends in a lift-off (not the final one), x along the walk
(world), ξ the load's DCM (lasers where the gain set reads them):

1. behind the schedule, once per step from ``hold_start`` after the touchdown:
   ξ_x − ξ_x^plan < −f · h; the extension is the robot's lag, the time the plan's DCM (its
   mean speed v over this double support) takes to cover the error, −(ξ_x − ξ_x^plan) / v
   (times ``hold_lag_factor``, 1);
2. at the planned lift-off (its last control period): ξ_x − x_front < −f · h, x_front the
   front ankle as the encoders see it; the extension is ``hold_increment``, and the check
   comes again at the new lift-off.

The walker re-plans from the plan's own state at that instant (``WalkingPattern``'s
``split``: the rest of the double support is a new quintic from there, the later steps
move by the extension), so the COG reference stays C² and the slower schedule acts at once,
in y too (a re-plan whose jump went into the stabilizer's offset kept the old lateral
schedule for 0.5 s: measured, ``params.balance``).

Measured (gravity-aware, the stabilizer on, the 4-step walk): at the planned lift-off the
nominal walk has ξ_x − x_front = −6 … −19 mm (three lift-offs), a 10 N s backward push late in
single support −63 mm (and the front foot's DOB load estimate −40 N against 200–235 N
nominal: it carried nothing).

Bounds: each firing extends the double support by ``hold_increment`` (0.1 s: a quarter of the
nominal 0.4 s); a step's double support grows by at most ``max_hold`` (0.4 s: the nominal
double support doubled); the sum over a walk is at most the walker's standing time after
the pattern less 0.5 s (0.5 s with the default 1 s: the simulation and the walker's table do
not outlast the planned walk and its tail, and a 100-step walk at 1 ms delay must still end
at rest). Once the bound is reached the lift-off comes
whatever the DCM (the walker never stands still by choice).
"""

from __future__ import annotations


class LiftOffHold:
    """Decides, at a planned lift-off, whether the double support is extended.

    Args:
        heel: hinge-to-heel length h of the sole (design data) [m].
        fraction: f, the share of the heel the ankle can use in time.
        increment: extension per firing [s]. max_hold: largest extension of one step [s].
        lag_factor: extension per lag behind the schedule. budget: largest sum over the
            walk [s].
    """

    def __init__(self, heel: float, fraction: float, increment: float, max_hold: float,
                 lag_factor: float = 1.0, budget: float = float("inf")):
        self.margin = fraction * heel
        self.lag_factor = lag_factor
        #: the largest sum of the extensions over the walk [s]
        self.budget = budget
        self.increment = increment
        self.max_hold = max_hold
        #: per step: how long its double support was extended so far [s]
        self.held: dict[int, float] = {}
        #: steps whose lag behind the schedule was taken (:meth:`behind_schedule`)
        self.lagged: set[int] = set()

    def behind_schedule(self, step: int, dcm_error_x: float, dcm_speed: float) -> float:
        """The extension [s] of step ``step``'s double support when the load's DCM is behind
        the plan's (``dcm_error_x`` = ξ − ξ_ref < −f h [m]): the time the plan's DCM, moving
        at ``dcm_speed`` [m/s] through this double support, takes to cover the error — the
        robot's lag behind the schedule. Once per step; bounded by ``max_hold``."""
        if dcm_error_x >= -self.margin or step in self.lagged or dcm_speed <= 1e-3:
            return 0.0
        self.lagged.add(step)
        return self._take(step, -self.lag_factor * dcm_error_x / dcm_speed)

    def _take(self, step: int, want: float) -> float:
        done = self.held.get(step, 0.0)
        dt = min(want, self.max_hold - done, self.budget - sum(self.held.values()))
        if dt <= 1e-9:
            return 0.0
        self.held[step] = done + dt
        return dt

    def extension(self, step: int, dcm_x: float, front_x: float) -> float:
        """The extension [s] of step ``step``'s double support (0.0: lift off as planned),
        from the load's DCM x and the front ankle's x [m] (world, along the walk)."""
        if dcm_x - front_x >= -self.margin:
            return 0.0
        return self._take(step, self.increment)
