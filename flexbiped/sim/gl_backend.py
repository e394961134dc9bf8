"""Choosing an OpenGL backend for MuJoCo's offscreen renderer before mujoco is imported.

MuJoCo picks its GL backend from ``MUJOCO_GL`` once, when ``mujoco`` is first imported, and a
broken driver can crash the process rather than raise. So each candidate backend is tried in a
throw-away subprocess (it makes a tiny context and renders one frame); the first that works is
written to ``MUJOCO_GL`` for this process and every process it starts.
"""

from __future__ import annotations

import os
import subprocess
import sys

from flexbiped.errors import FlexbipedError

#: Backends tried in order when ``MUJOCO_GL`` is unset: GPU/EGL first, then software OSMesa.
CANDIDATES: tuple[str, ...] = ("egl", "osmesa")

_PROBE = """
import mujoco
m = mujoco.MjModel.from_xml_string('<mujoco><worldbody><geom size="0.1"/></worldbody></mujoco>')
d = mujoco.MjData(m)
mujoco.mj_forward(m, d)
r = mujoco.Renderer(m, 32, 32)
r.update_scene(d)
r.render()
print("ok")
"""


class RenderUnavailableError(FlexbipedError):
    """No OpenGL context can be made for offscreen rendering on this machine."""


def _probe(backend: str, timeout: float = 60.0) -> str | None:
    """``None`` if ``backend`` renders a frame in a subprocess, else a short reason."""
    env = dict(os.environ, MUJOCO_GL=backend, PYOPENGL_PLATFORM=backend)
    try:
        res = subprocess.run([sys.executable, "-c", _PROBE], env=env, capture_output=True,
                             text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return f"timed out after {timeout:.0f} s"
    if res.returncode == 0 and res.stdout.strip().endswith("ok"):
        return None
    lines = [ln.strip() for ln in res.stderr.splitlines() if ln.strip()]
    return lines[-1][:160] if lines else f"exit status {res.returncode}"


_chosen: str | None = None


def select_gl_backend() -> str:
    """Find a working backend (``MUJOCO_GL`` if set, else egl then osmesa) and export it.

    Call it before ``mujoco`` is imported in this process; processes started afterwards
    inherit the choice.

    Returns:
        The backend name.

    Raises:
        RenderUnavailableError: none works; the message names each backend and why it failed.
    """
    global _chosen
    if _chosen is not None:
        return _chosen
    wanted = os.environ.get("MUJOCO_GL", "").strip().lower()
    reasons = []
    for backend in (wanted,) if wanted else CANDIDATES:
        why = _probe(backend)
        if why is None:
            os.environ["MUJOCO_GL"] = backend
            os.environ.setdefault("PYOPENGL_PLATFORM", backend)
            _chosen = backend
            return backend
        reasons.append(f"MUJOCO_GL={backend}: {why}")
    raise RenderUnavailableError("no OpenGL context for offscreen rendering ("
                            + "; ".join(reasons) + ")")
