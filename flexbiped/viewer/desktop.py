"""The live run in MuJoCo's desktop viewer (``mujoco.viewer.launch_passive``).

The passive viewer renders the run's own ``MjData`` from its window thread; this loop (the
main thread) advances the driver to the wall clock, then ``sync()``s. The passive viewer does
not write the mouse drag (double-click a body, Ctrl + right-drag) into ``xfrc_applied`` itself
(checked: after ``sync`` it stays zero), so after each ``sync`` the loop turns the window's
perturbation state into forces with ``mjv_applyPerturbForce`` and hands them to the driver as
the user's force. (Run under Xvfb; the drag itself, which needs a mouse, is untested.)
Keys (the viewer passes unused ones to ``key_callback``):
``G`` next gain set, ``1``/``2`` kill or revive the left/right laser, ``W`` start/stop
walking, ``P`` push. Δx_g (estimate and truth, mm) is plotted in a figure overlay, and a status
line goes to stderr once a second of run time.
"""

from __future__ import annotations

import queue
import sys
import threading
import time
from collections.abc import Callable
from typing import Any

import mujoco
import numpy as np

from flexbiped.model.names import PELVIS

FRAME_PERIOD = 1.0 / 60.0  # [s]
KEYS = {ord("G"): "gains", ord("1"): "laser0", ord("2"): "laser1", ord("W"): "walk",
        ord("P"): "push"}


def _figure() -> Any:
    fig = mujoco.MjvFigure()
    mujoco.mjv_defaultFigure(fig)
    fig.title = "dx_g [mm]: estimate, true"
    fig.flg_legend = 1
    fig.linename[0] = "eq. 4"
    fig.linename[1] = "true"
    fig.figurergba[3] = 0.5
    return fig


def _fill(fig: Any, trace: dict) -> None:
    t = trace["t"]
    n = min(len(t), fig.linedata.shape[1] // 2)
    for line, key in enumerate(("dx_g_est", "dx_g_true")):
        y = trace[key][-n:] * 1e3
        fig.linepnt[line] = n
        fig.linedata[line, 0:2 * n:2] = t[-n:]
        fig.linedata[line, 1:2 * n:2] = y


def run_desktop(make_driver: Callable[[], Any], duration: float | None,
                log=sys.stderr) -> Any:
    """Show the run in a desktop window until it closes or ``duration`` [s] of run time has
    passed; returns the driver."""
    import mujoco.viewer

    d = make_driver()
    keys: queue.Queue[int] = queue.Queue()
    gains_cycle = None
    before = set(threading.enumerate())
    with mujoco.viewer.launch_passive(d.model, d.data, key_callback=keys.put) as v:
        pelvis = d.model.body(PELVIS).id
        v.cam.type = mujoco.mjtCamera.mjCAMERA_TRACKING
        v.cam.trackbodyid = pelvis
        v.cam.distance, v.cam.azimuth, v.cam.elevation = 2.6, 120.0, -12.0
        fig = _figure()
        anchor = (time.monotonic(), d.time)
        next_line = 0.0
        while v.is_running() and (duration is None or (d.time < duration - 1e-9
                                                       and not d.finished)):
            while not keys.empty():
                action = KEYS.get(keys.get())
                p = d.panel() if action else None
                if action == "gains":
                    names = p["gain_sets"]
                    gains_cycle = names[(names.index(p["status"]["controller"]) + 1)
                                        % len(names)]
                    d.control("gains", gains_cycle)
                elif action in ("laser0", "laser1"):
                    i = int(action[-1])
                    d.control("laser", (i, not p["status"]["lasers_alive"][i]))
                elif action == "walk":
                    d.control("walk", not p["status"]["walking"])
                elif action == "push":
                    d.control("push")
            now = time.monotonic()
            w0, t0 = anchor
            target = t0 + (now - w0)
            with v.lock():
                d.advance(target, 100)
                d.data.xfrc_applied[:] = 0.0
            if target - d.time > 0.1 or d.finished:
                anchor = (now, d.time)
            v.sync()
            with v.lock():  # the drag, as the window's perturbation state has it
                d.data.xfrc_applied[:] = 0.0
                mujoco.mjv_applyPerturbForce(d.model, d.data, v.perturb)
                d.set_user_force(np.array(d.data.xfrc_applied))
            tr = d.panel()["trace"]
            if len(tr["t"]) > 1:
                _fill(fig, {k: np.asarray(x) for k, x in tr.items()})
                vp = v.viewport
                if vp is not None:
                    w, h = vp.width // 3, vp.height // 4
                    v.set_figures((mujoco.MjrRect(vp.width - w, 0, w, h), fig))
            if log is not None and d.time >= next_line:
                print(f"flexbiped view: {d.status_line()}", file=log, flush=True)
                next_line = float("inf") if d.finished else np.floor(d.time) + 1.0
            time.sleep(max(0.0, FRAME_PERIOD - (time.monotonic() - now)))
    # Let the window thread leave its render loop before the interpreter exits: GLFW's
    # atexit terminate would otherwise wait on it forever (seen under Xvfb).
    for thread in set(threading.enumerate()) - before:
        thread.join(timeout=5.0)
    return d
