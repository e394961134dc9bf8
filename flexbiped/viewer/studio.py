"""The live run in MuJoCo Studio's web viewer (``mujoco.studio``, MuJoCo 4).

MuJoCo Studio splits a viewer into a *sim side* and a *viewer side* that talk by messages
(``mujoco.studio.messages``); both run in this process, the viewer in a daemon thread
(``mujoco.studio.launch_web.launch``). The web viewer serves one page and two WebSockets on
one port; the browser renders the scene with Filament/WebGL and the Studio UI (Dear ImGui),
whose frames are built here and streamed.

- :class:`DriverPlugin` (sim side) owns the run. Studio's own stepping plugin
  (``step_control.StepControl``) calls ``mj_step``; ours instead advances the driver
  (:class:`~flexbiped.viewer.session.LiveSession`: sensors → controller → motors → physics,
  the walk's own loop) to the wall clock, 1 ms sleeps between, as StepControl paces. It
  takes the viewer's mouse-drag forces (``PerturbSnapshot``: ``xfrc_applied``) as the user's
  push, honours Studio's pause, single step, speed and reset (a reset builds the run anew),
  and ignores state edits from the viewer (the controller must not see a teleported robot).
- :class:`PanelPlugin` (viewer side) draws a "flexbiped" window: gain-set radio buttons,
  laser kill switches, walk/stop and push buttons, and ImPlot plots of Δx_g (estimate and
  truth) and the COG (encoder x_g and true) over the last 10 s. It aims the camera at the
  walk (a visual centre and extent for the viewer's copy of the model).
- Once a second of run time the driver prints its :meth:`status_line` on stderr, so a script
  (and ``tests/test_view.py``) sees the simulation advance.
"""

from __future__ import annotations

import dataclasses
import sys
import time
from collections.abc import Callable
from typing import Any

import mujoco
import numpy as np
from mujoco.studio import messages, plugin, sim, viewer_protocol

#: Panel refresh sent to the viewer [Hz].
PANEL_RATE_HZ = 20.0
#: Most control periods run per sync, so a slow machine keeps the UI alive.
MAX_PERIODS_PER_SYNC = 100
#: The camera's look-at point [m] (ahead of the middle of the default 8-step walk, so that
#: the walk shows beside the panel on the right), the visual extent
#: [m] (the free camera stands 1.5 extents away) and (azimuth, elevation) [deg].
FRAME_CENTER = (1.5, 0.0, 0.45)
FRAME_EXTENT = 2.2
FRAME_VIEW = (90.0, -12.0)


@dataclasses.dataclass(frozen=True, eq=False)
class PanelSnapshot(messages.Snapshot):
    """Sim → viewer: what the panel shows (``LiveSession.panel()``)."""

    panel: dict


@dataclasses.dataclass(frozen=True)
class ControlEvent(messages.Event):
    """Viewer → sim: one operator switch (``LiveSession.control(action, value)``)."""

    action: str
    value: Any = None


class DriverPlugin(plugin.SimPlugin):
    """Sim side: advances the driver in real time (see the module docstring).

    Args:
        make_driver: builds the run (called again on a reset).
        log: where status lines go (default stderr); ``None`` for none.
    """

    def __init__(self, make_driver: Callable[[], Any], log=sys.stderr):
        self.make_driver = make_driver
        self.driver = make_driver()
        self.log = log
        self.paused = False
        self.speed = 1.0
        self._anchor: tuple[float, float] | None = None  # (wall, run time) of real-time pacing
        self._next_panel = 0.0
        self._next_line = 0.0
        self.real_time_factor = float("nan")

    # -- stepping ----------------------------------------------------------------------
    @messages.handler
    def _on_step(self, event: messages.StepEvent) -> bool:
        d = self.driver
        now = time.monotonic()
        if self.paused or d.finished:
            self._anchor = None
        else:
            if self._anchor is None:
                self._anchor = (now, d.time)
            w0, t0 = self._anchor
            target = t0 + (now - w0) * self.speed
            d.advance(target, MAX_PERIODS_PER_SYNC)
            if now - w0 > 1.0:
                self.real_time_factor = (d.time - t0) / (now - w0)
            if target - d.time > 0.1:  # behind by more than 0.1 s: run slower than real time
                self._anchor = (now, d.time)
        time.sleep(0.001)  # StepControl's pacing: without it sync() spins at 100 % CPU
        return True

    @messages.handler
    def _on_post_step(self, event: messages.PostStepEvent) -> None:
        now = time.monotonic()
        d = self.driver
        if now >= self._next_panel:
            self._next_panel = now + 1.0 / PANEL_RATE_HZ
            self.handle.send_to_viewer(PanelSnapshot(panel=d.panel()))
        if self.log is not None and d.time >= self._next_line:
            print(f"flexbiped view: {d.status_line()}", file=self.log, flush=True)
            self._next_line = float("inf") if d.finished else np.floor(d.time) + 1.0

    # -- Studio's controls -------------------------------------------------------------
    @messages.handler
    def _on_perturb(self, snapshot: messages.PerturbSnapshot) -> bool:
        """The mouse drag: forces for the next periods (the scenario's push adds to them)."""
        m = self.driver.model
        if snapshot.state_sig == int(mujoco.mjtState.mjSTATE_XFRC_APPLIED) and \
                len(snapshot.state) == 6 * m.nbody:
            self.driver.set_user_force(np.asarray(snapshot.state).reshape(m.nbody, 6))
        return True

    @messages.handler
    def _on_state(self, event: messages.StateEvent) -> bool:
        return True  # no teleporting: the controller would not know

    @messages.handler
    def _on_step_control(self, event: messages.StepControlSnapshot) -> bool:
        self.paused = event.pause_state != sim.PauseState.UNPAUSED
        self.speed = max(0.0, float(event.speed)) / 100.0
        self._anchor = None
        return True

    @messages.handler
    def _on_single_step(self, event: messages.SingleStepEvent) -> bool:
        if self.paused:
            self.driver.advance(self.driver.time + 1e-12, 1)
        return True

    @messages.handler
    def _on_reset(self, event: messages.ResetEvent) -> bool:
        """Studio's reset: the run starts over (new robot, controller and sensors)."""
        self.driver = self.make_driver()
        self._anchor, self._next_line = None, 0.0  # a new run: new status lines
        self.handle.set_model(self.driver.model, data=self.driver.data)
        return True

    @messages.handler
    def _on_control(self, event: ControlEvent) -> bool:
        took = self.driver.control(event.action, event.value)
        if self.log is not None:
            print(f"flexbiped view: {event.action} {event.value!r}"
                  + ("" if took else " refused (see the panel)"), file=self.log, flush=True)
        return True


class PanelPlugin(plugin.ViewerPlugin):
    """Viewer side: the flexbiped window and the camera (see the module docstring)."""

    def __init__(self, title: str = "flexbiped"):
        self.title = title
        self.panel: dict | None = None

    @messages.handler
    def _on_panel(self, snapshot: PanelSnapshot) -> bool:
        self.panel = snapshot.panel
        return True

    @messages.handler  # USER priority: before Studio's App and WebViewer see the model
    def _on_post_model(self, event: messages.PostModelEvent) -> None:
        self._frame(self.viewer.model)

    def _frame(self, model: mujoco.MjModel) -> None:
        """Aim the default free camera (which Studio's App and the browser both use) at the
        walk: the viewer's own model copy gets a visual centre and extent (the floor is
        hundreds of metres long, so MuJoCo's own extent would frame the floor, not the
        robot). Only the viewer's copy changes: the simulated model is untouched."""
        model.stat.center[:] = FRAME_CENTER
        model.stat.extent = FRAME_EXTENT
        model.vis.global_.azimuth, model.vis.global_.elevation = FRAME_VIEW

    def _send(self, action: str, value: Any = None) -> None:
        self.viewer.send_to_sim(ControlEvent(action=action, value=value))

    @messages.handler
    def _on_build_gui(self, event: messages.BuildGuiEvent) -> None:
        from mujoco.studio.dear_imgui import dear_imgui as imgui

        p = self.panel
        width = imgui.GetIO().DisplaySize.x
        imgui.SetNextWindowPos(imgui.Vec2(max(12.0, width - 450.0), 40),
                               int(imgui.Cond.Once))
        imgui.SetNextWindowSize(imgui.Vec2(430, 560), int(imgui.Cond.Once))
        imgui.Begin(self.title)
        if p is None:
            imgui.Text("waiting for the simulation ...")
            imgui.End()
            return
        s = p["status"]
        if p.get("live"):
            self._controls(imgui, p, s)
        else:
            imgui.Text(f"replay of {p.get('source', '')}")
            imgui.Text(f"t = {s['t']:.2f} of {p.get('t_end', 0.0):.2f} s")
        self._plots(p["trace"])
        imgui.End()

    def _controls(self, imgui, p: dict, s: dict) -> None:
        imgui.Text(f"t = {s['t']:.2f} s   {s['scenario']}   x_com = {s['x_com_true']:.3f} m")
        if s["fell"]:
            imgui.TextColored(imgui.Vec4(1.0, 0.3, 0.3, 1.0),
                              f"FELL: {s['fall_reason']} (Reset restarts)")
        imgui.Text(f"dx_g (eq. 4) = {s['dx_g_est'] * 1e3:+.2f} mm   lasers valid: "
                   f"{'yes' if s['laser_valid'] else 'no'}")
        imgui.Text(f"drag force {s['user_force']:.0f} N, push {s['push_force']:+.0f} N "
                   "(drag: double-click the robot, Ctrl+right-drag)")
        imgui.Separator()
        imgui.Text("gain set")
        for name in p["gain_sets"]:
            imgui.SameLine()
            if imgui.RadioButton(name, s["controller"] == name) and s["controller"] != name:
                self._send("gains", name)
        for i, side in enumerate(("left", "right")):
            if i:
                imgui.SameLine()
            changed, alive = imgui.Checkbox(f"laser {side}", bool(s["lasers_alive"][i]))
            if changed:
                self._send("laser", (i, alive))
        if p["has_clock"]:
            if s["walking"]:
                if imgui.Button("stop walking"):
                    self._send("walk", False)
            else:
                imgui.BeginDisabled(not p["can_start"])
                if imgui.Button("start walking"):
                    self._send("walk", True)
                imgui.EndDisabled()
                if not p["can_start"]:
                    imgui.SetItemTooltip("a stop mid-walk is final until Reset")
            imgui.SameLine()
        if imgui.Button("push"):
            self._send("push")
        imgui.Separator()

    def _plots(self, tr: dict) -> None:
        from mujoco.studio.dear_imgui import dear_imgui as imgui
        from mujoco.studio.implot import implot

        t = tr.get("t", [])
        if len(t) < 2:
            return
        for title, names, scale in (
                ("Δx_g [mm]", (("dx_g_est", "estimate (eq. 4)"), ("dx_g_true", "true")), 1e3),
                ("COG x [m]", (("x_g", "x_g (encoders)"), ("x_com_true", "true")), 1.0)):
            if implot.BeginPlot(title, imgui.Vec2(-1, 200)):
                implot.SetupAxes("t [s]", "", int(implot.AxisFlags.AutoFit),
                                 int(implot.AxisFlags.AutoFit))
                for key, label in names:
                    ys = tr.get(key, [])
                    if len(ys) == len(t):
                        implot.PlotLine(label, t, [y * scale for y in ys])
                implot.EndPlot()


def serve_web(make_driver: Callable[[], Any], port: int, duration: float | None,
              log=sys.stderr) -> Any:
    """Serve the run on http://localhost:PORT/ until ``duration`` seconds of run time
    (``None``: until Ctrl+C); returns the last driver.

    Raises:
        OSError: the port is taken (Studio binds it first, so this is immediate).
    """
    from mujoco.studio import app as studio_app
    from mujoco.studio import launch_web

    driver_plugin = DriverPlugin(make_driver, log)
    config = viewer_protocol.ViewerConfig(gfx="web", http_port=port, title="flexbiped view")
    app = studio_app.App(studio_app.Config(show_options=False, show_inspector=False))
    plugins = [app, PanelPlugin(), driver_plugin]
    with launch_web.launch(config, plugins=plugins) as handle:
        d = driver_plugin.driver
        handle.set_model(d.model, data=d.data)
        try:
            while handle.is_running():
                d = driver_plugin.driver
                if duration is not None and (d.time >= duration - 1e-9 or d.finished):
                    break
                handle.sync()
        except KeyboardInterrupt:
            pass
    return driver_plugin.driver
