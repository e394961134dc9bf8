"""The degradation ladder: which sensing the controller trusts, and the safe stop.

Rungs, best first (``control.estimation.fusion`` provides what each needs):

==============  ======================================  ===============================
mode            estimate of Δθ, Δx_g and Δφ             terms of the law kept
==============  ======================================  ===============================
``two-lasers``  both beams (eqs. 1–4), gyro-smoothed    all: reaction force (21)–(22),
                                                        ankle-spring feed-forward,
                                                        pattern feed-forward, lateral
                                                        tilt (Δy_g from the laser roll)
``laser-imu``   one beam for the pitch; the roll from   all (the roll that one beam
                the gyro (bias learnt on two beams)     cannot give comes from the gyro)
``imu``         gyro integrated with the learnt bias,   all, while σ(Δx_g) ≤
                drift bounded by the accelerometer      ``SIGMA_MAX``; Δy_g from the
                                                        gyro roll
``encoders``    none measured: the belief's pendulum    the reaction force and the spring
                plant (``pendulum_model``) driven by    feed-forward on the prediction;
                the encoder COG and the commanded       Δy_g fades out (no roll) — and the
                acceleration, from the last trusted     **safe stop**. (A law that reads
                state                                   no deflection, robust, goes on.)
==============  ======================================  ===============================

A rung's sources count as alive for ``hold`` seconds after their last accepted reading, so a
laser that drops 30 % of its readings at random stays on its rung. The blend between rungs is
the controller's β (``laser_blend_time``): no step enters the COG reference.

Safe stop: once the ladder reaches ``encoders`` after the calibration (no deflection estimate
can be trusted), :attr:`Ladder.stop` latches: the walker finishes the current step, comes to
rest in double support and stands (``Walker`` re-plans the walk ending after that step). It
stays latched even if a sensor returns: a robot that lost every estimate once is stopped
for a human to look at, not walked on by choice. Why not the robust law for the last rung:
on this robot the robust set does not walk the paper's gait (it falls at 6.9 s of the 8-step
walk with every sensor healthy), so fading to it during a step is a fall; the belief's
prediction, started from the last trusted state, carries the ≈ 2 s of the stop (measured:
``--fault lasers@5 --fault imu@7`` stands at the end, its prediction off by up to ~16 mm).
"""

from __future__ import annotations

#: The modes, best first.
MODES: tuple[str, ...] = ("two-lasers", "laser-imu", "imu", "encoders")
#: Largest σ of the IMU-only Δx_g estimate the gravity-aware law still runs on [m].
SIGMA_MAX = 2e-3


def rung(n_lasers: int, gyro_alive: bool, sigma_dx: float) -> str:
    """The mode the sources support: beams alive (0–2), a gyro alive, σ(Δx_g) [m]."""
    if n_lasers >= 2:
        return "two-lasers"
    if gyro_alive and n_lasers == 1:
        return "laser-imu"
    if gyro_alive and sigma_dx <= SIGMA_MAX:
        return "imu"
    return "encoders"


class Ladder:
    """The current mode, its timeline and the safe-stop latch.

    Attributes:
        mode: the current mode (one of :data:`MODES`).
        timeline: [(t [s], mode)] at every change, from the first period.
        stop: the safe stop is requested (latched). stop_time: when [s] (None before).
    """

    def __init__(self) -> None:
        self.mode = ""
        self.timeline: list[tuple[float, str]] = []
        self.stop = False
        self.stop_time: float | None = None

    def update(self, t: float, n_lasers: int, gyro_alive: bool, sigma_dx: float,
               armed: bool) -> str:
        """One period; ``armed``: the calibration is over (before it, no stop)."""
        mode = rung(n_lasers, gyro_alive, sigma_dx)
        if mode != self.mode:
            self.mode = mode
            self.timeline.append((t, mode))
        if armed and mode == "encoders" and not self.stop:
            self.stop, self.stop_time = True, t
        return mode

    @property
    def trusted(self) -> bool:
        """The deflection estimate supports the gravity-aware law (any rung above encoders)."""
        return self.mode != "encoders"
