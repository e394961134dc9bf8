"""A closed-loop run advanced a period at a time, for a live viewer to watch and poke.

:class:`LiveSession` builds the run exactly as the batch scenarios do — the same
:func:`~flexbiped.sim.setup.build_rig`, walker (:class:`~flexbiped.control.walker.Walker`) or
reference, control period, calibration window, push schedule and fall checks as
``sim.walk.run_walk`` (``walk``, ``stand``) and ``sim.push.run_push`` (``push``) — and then
lets a viewer drive it in real time with :meth:`LiveSession.advance`. ``tests/test_view.py``
checks that, left alone, it produces the same true COG as ``run_walk``, period for period, to
the last bit. The viewer only watches; the
user may poke, and every poke is a switch on the world or the controller that a real operator
would have:

- a force on any body (the viewer's mouse drag, MuJoCo's ``xfrc_applied``), added to the
  scenario's own push;
- :meth:`push_now`: the scenario's push (``push.push_force`` for ``push.push_duration``) now;
- :meth:`set_gains`: switch the gain set (robust, paper, gravity-aware) between two periods;
- :meth:`set_laser`: kill or revive a laser (the ``out_of_range`` fault of ``sim.sensors``);
- :meth:`set_walking`: stop and start the walker's plan clock (:class:`WalkerClock`). A stop
  takes effect at the next period that is safe to hold — standing before the pattern, in
  double support (both feet down), or after it — and then holds that sample's positions with
  zero velocity and acceleration. A start continues the plan from rest only (``stand`` is the
  walk's rig with the clock stopped from its first period; starting it shifts the plan's time,
  the walk then runs as ``walk`` does after its calibration); a stop mid-walk is final until a
  reset (:attr:`WalkerClock.can_start` says why).

Live signals for plots (:meth:`LiveSession.trace`) are sampled every ``TRACE_STRIDE`` periods:
Δx_g estimated (eq. 4) and true, the encoder COG x_g and the true COG x [m].
"""

from __future__ import annotations

import dataclasses
from collections import deque
from dataclasses import dataclass

import numpy as np

from flexbiped.errors import ConfigError
from flexbiped.model.names import PELVIS
from flexbiped.params import GAIN_SETS, Config
from flexbiped.sim.setup import Rig, build_rig

#: Scenarios a live session can run.
SCENARIOS = ("stand", "push", "walk")
#: Plot samples: one every this many control periods (10 ms at 1 kHz).
TRACE_STRIDE = 10
#: Plot history kept [s].
TRACE_SECONDS = 10.0
#: Laser fault a "killed" laser shows (``sim.sensors.LASER_FAULTS``).
KILLED = "out_of_range"


class WalkerClock:
    """Sits between the loop and the walk's :class:`~flexbiped.control.walker.Walker`: it
    passes every period straight through while the walk runs (the walk, bit for bit), and it
    can stop the plan's clock and start it again.

    A stop waits for a period that is safe to hold (the walker's sample in double support, or
    its plan time outside the moving part [t_start, t_end)), then hands the walker's
    controller that sample every period with zero velocity, acceleration, jerk and snap. A
    start continues the plan from rest only (:attr:`can_start`): the walker then sees the plan
    time τ = t − offset, offset chosen so that τ resumes at the walker's calibration end
    (the laser zero reference stays the one taken standing); ``stand`` is held from its first
    period.

    Args:
        walker: the walk's walker (built by ``build_rig`` as ``run_walk`` builds it).
        running: start with the clock running (``False``: held from the first period).
    """

    def __init__(self, walker, running: bool = True):
        self.walker = walker
        self.controller = walker.controller
        self.offset = 0.0
        self.stop_requested = not running
        self.tau = 0.0
        self._held: tuple[str, str, np.ndarray] | None = None

    @property
    def t_start(self) -> float:
        return self.walker.start

    @property
    def t_end(self) -> float:
        return self.walker.start + self.walker.pattern.duration

    @property
    def held(self) -> bool:
        """True while the clock stands still."""
        return self._held is not None

    @property
    def can_start(self) -> bool:
        """A held clock may restart only from rest: before the plan moves (or after it).

        Mid-walk the plan carries the COG's momentum (the LIPM's velocity at that row); a
        restart from a stop would ask for that velocity at once (measured on the fixed-pattern
        path: the gravity-aware walk, stopped in double support after 4 s and restarted 4 s
        later, fell 1.8 s after the restart), so a stop mid-walk is final until a reset.
        """
        return self._held is not None and self.tau < self.t_start

    def request(self, walking: bool, t: float) -> bool:
        """Ask the clock to run (``walking``) or to stop at the next safe period; t: now [s].
        Returns whether the request was taken (a restart needs :attr:`can_start`)."""
        if walking:
            self.stop_requested = False
            if self._held is not None:
                if not self.can_start:
                    return False
                dt = self.walker.dt
                resume = max(self.tau, self.walker.calibrate[1])
                self.offset = round((t - resume) / dt) * dt  # stay on the control grid
                self._held = None
        elif self._held is None:
            self.stop_requested = True
        return True

    def step(self, m):
        """One control period (``ClosedLoop`` calls it as it calls the walker)."""
        if self._held is not None:
            phase, support, row = self._held
            s = self.walker.sample
            s._buf[:] = row
            s.t, s.phase, s.support = m.t, phase, support
            return self.controller.step(m)
        mw = m if self.offset == 0.0 else dataclasses.replace(m, t=m.t - self.offset)
        cmd = self.walker.step(mw)
        self.tau = mw.t
        s = self.walker.sample
        if self.stop_requested and (s.phase == "double" or
                                    not self.t_start <= self.tau < self.t_end):
            self.stop_requested = False
            row = s._buf.copy()
            row[6:18] = 0.0  # velocities and accelerations of the swing foot and the COG
            row[21:25] = 0.0  # the COG's jerk and snap
            self._held = (s.phase, s.support, row)
        return cmd


@dataclass
class Status:
    """What the viewer shows of the run (SI units)."""

    t: float
    scenario: str
    controller: str
    walking: bool
    lasers_alive: tuple[bool, bool]
    laser_valid: bool
    fell: bool
    fall_reason: str | None
    dx_g_est: float
    x_com_true: float
    user_force: float  # |force| the user applies by dragging [N]
    push_force: float  # the scripted/button push this period, world x [N]


class LiveSession:
    """One scenario's closed loop, advanced by the viewer (see the module docstring).

    Args:
        cfg: the run's parameters (``--config``, ``--belief``, fault and world options).
        scenario: ``stand``, ``push`` or ``walk``.
        controller: gain set name.
    """

    def __init__(self, cfg: Config, scenario: str, controller: str):
        if scenario not in SCENARIOS:
            raise ConfigError(f"--scenario {scenario!r} is not one of {', '.join(SCENARIOS)}")
        if controller not in GAIN_SETS:
            raise ConfigError(f"--controller {controller!r} is not one of "
                              f"{', '.join(GAIN_SETS)}")
        self.cfg, self.scenario, self.controller = cfg, scenario, controller
        self.dt = cfg.sim.control_period
        self.clock: WalkerClock | None = None
        if scenario == "push":
            from flexbiped.sim.stance import single_stance

            p = cfg.push
            q0, ref = single_stance(cfg)
            self.rig: Rig = build_rig(cfg, controller, ref, q0,
                                      calibrate=(0.3, max(0.4, p.settle_time - 0.3)))
            self._pushes = [(p.settle_time, p.settle_time + p.push_duration, p.push_force)]
            self._axis = 0
        else:
            from flexbiped.control.walker import Walker
            from flexbiped.sim.walk import SETTLE

            made = []

            def make(cfg_, gains, model):  # as run_walk builds its walker
                made.append(Walker(cfg_, gains, cfg_.gait, start=SETTLE, model=model))
                return made[0]

            self.rig = build_rig(cfg, controller, None, None, walker=make)
            self.clock = WalkerClock(made[0], running=scenario == "walk")
            self.rig.loop.controller = self.clock  # the loop now steps the walker through it
            w = cfg.walk
            self._pushes = ([(w.push_at, w.push_at + w.walk_push_duration, w.walk_push_force)]
                            if w.push_at >= 0 else [])
            self._axis = 0 if w.walk_push_direction == "x" else 1
        m = self.rig.model
        self.model, self.data = m, self.rig.data
        self._pelvis = m.body(PELVIS).id
        self.user_xfrc = np.zeros((m.nbody, 6))  # the viewer's drag forces [N, N m]
        self.k = 0
        self.fell, self.fall_time, self.fall_reason = False, None, None
        self.push_force = 0.0
        keep = int(TRACE_SECONDS / (TRACE_STRIDE * self.dt))
        self._trace = {name: deque(maxlen=keep) for name in
                       ("t", "dx_g_est", "dx_g_true", "x_g", "x_com_true")}

    # -- time --------------------------------------------------------------------------
    @property
    def time(self) -> float:
        """Run time: the start of the next period [s] (k·dt, as the run's CSV counts it)."""
        return self.k * self.dt

    def step(self) -> bool:
        """Run one control period as ``run_walk``/``run_push`` do; False once fallen."""
        if self.fell:
            return False
        rig, t = self.rig, self.time
        push = sum(f for t0, t1, f in self._pushes if t0 <= t < t1)
        self.push_force = push
        xfrc = self.data.xfrc_applied
        xfrc[:] = self.user_xfrc
        xfrc[self._pelvis, self._axis] += push
        rig.loop.step()
        self.k += 1
        if rig.loop.blown_up():
            return self._fall(t, "the physics blew up (MuJoCo reset the state)")
        rig.truth.update_contacts(self.data)
        if rig.truth.pelvis_height(self.data) < self.cfg.walk.fall_height:
            return self._fall(t, "pelvis below fall height")
        if rig.truth.other_contact:
            return self._fall(t, "a body other than the feet touched the floor")
        if (self.k - 1) % TRACE_STRIDE == 0:
            self._sample(t)
        return True

    def advance(self, t_target: float, max_periods: int = 200) -> int:
        """Run periods until the run time reaches ``t_target`` [s] (at most ``max_periods``,
        so that a slow machine keeps the viewer responsive); returns the periods run."""
        n = 0
        while self.time < t_target - 1e-9 and n < max_periods and self.step():
            n += 1
        return n

    def _fall(self, t: float, reason: str) -> bool:
        self.fell, self.fall_time, self.fall_reason = True, t, reason
        return False

    def _sample(self, t: float) -> None:
        c, tr = self.rig.controller, self._trace
        x_g = float(c.p_g[0] + c.origin[0])
        tr["t"].append(t)
        tr["dx_g_est"].append(float(c.dx_g))
        tr["dx_g_true"].append(self.rig.truth.cog_deviation(self.data, c.support,
                                                            float(c.p_g[0])))
        tr["x_g"].append(x_g)
        tr["x_com_true"].append(float(self.rig.truth.com(self.data)[0]))

    def trace(self) -> dict[str, np.ndarray]:
        """The plot history: ``t`` [s] and the signals named in the module docstring [m]."""
        return {k: np.array(v) for k, v in self._trace.items()}

    # -- the operator's switches ----------------------------------------------------
    def set_user_force(self, xfrc: np.ndarray) -> None:
        """The viewer's perturbation forces, (nbody, 6) world frame [N, N m]."""
        self.user_xfrc[:] = xfrc

    def push_now(self) -> None:
        """Apply the push scenario's force (``push.push_force``, ``push.push_duration``)."""
        p = self.cfg.push
        self._pushes.append((self.time, self.time + p.push_duration, p.push_force))

    def set_gains(self, name: str) -> None:
        """Switch the controller's gain set between two periods (same structure; the COG law
        reads its gains every period, the laser-trust blend β carries on)."""
        from flexbiped.control.gain_sets import gain_set

        if name not in GAIN_SETS:
            raise ConfigError(f"gain set {name!r} is not one of {', '.join(GAIN_SETS)}")
        c = self.rig.controller
        g = gain_set(name, self.cfg)
        c.gains = g
        c.feedforward = bool(self.cfg.controller.pattern_feedforward and g.K_r > 0)
        c._K_set = None  # the stacked gain vector is rebuilt next period
        self.controller = name

    def set_laser(self, index: int, alive: bool) -> None:
        """Kill (``alive=False``) or revive laser ``index`` (0 = left, 1 = right)."""
        self.rig.loop.sensors.laser.set_fault(index, None if alive else KILLED)

    def lasers_alive(self) -> tuple[bool, bool]:
        f = self.rig.loop.sensors.laser.faults
        return (f[0] is None, f[1] is None)

    def set_walking(self, walking: bool) -> bool:
        """Start or stop the pattern (walk and stand only; see the module docstring and
        :attr:`WalkerClock.can_start`); returns whether the switch was taken."""
        return self.clock is not None and self.clock.request(walking, self.time)

    @property
    def can_start(self) -> bool:
        """The pattern is held and may start (stand, or after the walk's end)."""
        return self.clock is not None and self.clock.can_start

    @property
    def walking(self) -> bool:
        return self.clock is not None and not self.clock.held and \
            not self.clock.stop_requested

    def status(self) -> Status:
        c = self.rig.controller
        return Status(
            t=self.time, scenario=self.scenario, controller=self.controller,
            walking=self.walking, lasers_alive=self.lasers_alive(),
            laser_valid=bool(c.laser_ok), fell=self.fell, fall_reason=self.fall_reason,
            dx_g_est=float(c.dx_g), x_com_true=float(self.rig.truth.com(self.data)[0]),
            user_force=float(np.linalg.norm(self.user_xfrc[:, :3], axis=1).max(initial=0.0)),
            push_force=self.push_force)

    # -- what a viewer driver calls (shared with ``viewer.replay.ReplaySession``) -------
    @property
    def finished(self) -> bool:
        """No more periods will run (the robot fell; a reset starts over)."""
        return self.fell

    def control(self, action: str, value: object = None) -> bool:
        """One operator switch by name (the viewer panel's buttons); returns if it took.

        ``gains`` (value: a gain-set name), ``laser`` (value: (index, alive)), ``walk``
        (value: bool), ``push``."""
        if action == "gains":
            self.set_gains(str(value))
            return True
        if action == "laser":
            index, alive = value  # type: ignore[misc]
            self.set_laser(int(index), bool(alive))
            return True
        if action == "walk":
            return self.set_walking(bool(value))
        if action == "push":
            self.push_now()
            return True
        raise ConfigError(f"unknown viewer action {action!r}")

    def status_line(self) -> str:
        """One line for stderr: run time, gain set, walking, lasers, the COG, a fall."""
        s = self.status()
        lasers = "".join("1" if a else "0" for a in s.lasers_alive)
        fall = f", FELL at {self.fall_time:.3f} s ({s.fall_reason})" if s.fell else ""
        return (f"t = {s.t:.2f} s, {s.scenario}, {s.controller}, walking={s.walking}, "
                f"lasers alive={lasers}, dx_g_est = {s.dx_g_est * 1e3:+.2f} mm, "
                f"x_com = {s.x_com_true:.3f} m{fall}")

    def panel(self) -> dict:
        """What the viewer's panel shows (plain data: it crosses a thread channel)."""
        from dataclasses import asdict

        return {"live": True, "status": asdict(self.status()), "can_start": self.can_start,
                "has_clock": self.clock is not None, "gain_sets": list(GAIN_SETS),
                "trace": {k: v.tolist() for k, v in self.trace().items()}}
