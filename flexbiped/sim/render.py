"""Video clips of a run from MuJoCo's offscreen renderer, laser beams drawn in.

A :class:`ClipRecorder` is the ``observer(rig, k)`` of ``run_push`` / ``run_walk``: every
``stride`` control periods it renders the robot from a camera that tracks the pelvis from the
side (the robot walks to the right of the picture), adds each laser beam as a red capsule from
its site along the site's +z to the measured range (yellow to the full range when the beam
finds nothing), and streams the frame to an MP4 (H.264, yuv420p, plays in browsers; fast start:
the index at the front) or, if ffmpeg is unusable, a GIF; a poster frame (PNG) goes beside
it. Rendering only reads the state, so the run is the same with or without a clip.

:func:`~flexbiped.sim.gl_backend.select_gl_backend` must have run before ``mujoco`` was
imported.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from flexbiped.model.names import LASER_SITES, PELVIS
from flexbiped.sim.gl_backend import RenderUnavailableError

BEAM_RGBA = np.array([1.0, 0.0, 0.0, 1.0], dtype=np.float32)
NO_HIT_RGBA = np.array([1.0, 0.85, 0.0, 0.6], dtype=np.float32)
BEAM_RADIUS = 0.004  # [m]: thin, but visible at 640 px across ~2.5 m
MARK_RGBA = np.array([0.35, 0.35, 0.4, 1.0], dtype=np.float32)
MARK_SPACING = 0.25  # floor marks every step length [m]: the tracking camera shows progress
MARK_RANGE = (-1.0, 3.0)  # x extent of the floor marks [m]
FOLLOW = 0.25  # share of the way the camera's look-at point moves toward the pelvis per frame


class ClipRecorder:
    """Renders every ``stride``-th period of a run into a video file.

    The renderer is made at the first frame, for the rig's own model.

    Args:
        path: output file; ``.mp4`` (falls back to ``.gif`` beside it if ffmpeg fails).
        control_period: the run's period [s].
        fps: target frame rate [1/s]; the real rate is 1/(stride·period), played in real time.
        width, height: frame size [px] (at most the model's offscreen buffer, 1280×720).
        max_range: laser range drawn when a beam hits nothing [m].
        t_end: stop recording after this run time [s] (``None``: the whole run).
    """

    def __init__(self, path: str | Path, control_period: float,
                 fps: float = 30.0, width: int = 640, height: int = 360,
                 max_range: float = 0.75, t_end: float | None = None):
        self.stride = max(1, int(round(1.0 / (fps * control_period))))
        self.fps = 1.0 / (self.stride * control_period)
        self.dt = control_period
        self.max_range = max_range
        self.t_end = t_end
        self.frames = 0
        self.width, self.height = width, height
        self.renderer: mujoco.Renderer | None = None
        self.camera = mujoco.MjvCamera()
        self.camera.type = mujoco.mjtCamera.mjCAMERA_FREE
        self.camera.distance = 2.2
        self.camera.azimuth = 75.0  # from the side (a little ahead): world x runs left to right
        self.camera.elevation = -10.0
        self.option = mujoco.MjvOption()
        self._lookat: np.ndarray | None = None
        self._video = VideoFile(path, self.fps)
        self.path = self._video.path
        self.poster: Path | None = None

    def __call__(self, rig: Any, k: int) -> None:
        """The run's observer: render period ``k`` if it falls on the stride."""
        if k % self.stride or (self.t_end is not None and k * self.dt > self.t_end):
            return
        if self.renderer is None:
            self._start(rig.model)
        data = rig.data
        target = data.subtree_com[self._pelvis].copy()
        target[2] = 0.55
        # Smoothed tracking: the camera follows the robot without the sway of every step.
        self._lookat = target if self._lookat is None else \
            self._lookat + FOLLOW * (target - self._lookat)
        self.camera.lookat[:] = self._lookat
        self.renderer.update_scene(data, self.camera, self.option)
        self._brighten()
        self._add_floor_marks()
        self._add_beams(data)
        self._video.append(self.renderer.render())
        self.frames += 1

    def _start(self, model: mujoco.MjModel) -> None:
        try:
            self.renderer = mujoco.Renderer(model, self.height, self.width)
        except Exception as err:  # noqa: BLE001 - any GL failure means "cannot render here"
            raise RenderUnavailableError(f"cannot create the offscreen renderer: {err}") from None
        self._sites = [model.site(s).id for s in LASER_SITES]
        self._adr = [int(model.sensor_adr[model.sensor(s).id]) for s in LASER_SITES]
        self._pelvis = model.body(PELVIS).id

    def _brighten(self) -> None:
        """Raise the scene's lights (the model's headlight is dim); the model is untouched."""
        scene = self.renderer.scene
        for i in range(scene.nlight):
            scene.lights[i].ambient = np.maximum(scene.lights[i].ambient, 0.35)
            scene.lights[i].diffuse = np.maximum(scene.lights[i].diffuse, 0.6)

    def _add_floor_marks(self) -> None:
        """Thin dark lines across the floor every ``MARK_SPACING``: a plain floor under a
        tracking camera would hide that the robot moves."""
        scene = self.renderer.scene
        eye = np.eye(3).ravel()
        for x in np.arange(MARK_RANGE[0], MARK_RANGE[1] + 1e-9, MARK_SPACING):
            if scene.ngeom >= scene.maxgeom:
                return
            mujoco.mjv_initGeom(scene.geoms[scene.ngeom], mujoco.mjtGeom.mjGEOM_BOX,
                                np.array([0.004, 0.45, 0.0005]), np.array([x, 0.0, 0.0005]),
                                eye, MARK_RGBA)
            scene.ngeom += 1

    def _add_beams(self, data: mujoco.MjData) -> None:
        scene = self.renderer.scene
        for site, adr in zip(self._sites, self._adr, strict=True):
            if scene.ngeom >= scene.maxgeom:
                return
            start = data.site_xpos[site]
            axis = data.site_xmat[site].reshape(3, 3)[:, 2]
            dist = float(data.sensordata[adr])
            hit = dist >= 0.0
            end = start + axis * (dist if hit else self.max_range)
            geom = scene.geoms[scene.ngeom]
            mujoco.mjv_initGeom(geom, mujoco.mjtGeom.mjGEOM_CAPSULE, np.zeros(3), np.zeros(3),
                                np.zeros(9), BEAM_RGBA if hit else NO_HIT_RGBA)
            mujoco.mjv_connector(geom, mujoco.mjtGeom.mjGEOM_CAPSULE, BEAM_RADIUS, start, end)
            geom.emission = 0.6  # glow: the beam reads as light, not as a rod
            scene.ngeom += 1

    def close(self) -> Path:
        """Finish the file (and its poster frame, :attr:`poster`) and free the GL context;
        returns the video file written."""
        self.path, self.poster = self._video.close()
        if self.renderer is not None:
            self.renderer.close()
        return self.path


#: Where the poster frame is taken: this far into the clip [s] (or its last frame if shorter).
POSTER_AT = 1.0
#: ffmpeg options of the MP4: the ``moov`` atom (the index) moved to the front, so a browser
#: starts playing before the whole file has arrived ("fast start").
FASTSTART = ["-movflags", "+faststart"]


class VideoFile:
    """A video being written frame by frame, with a poster frame saved beside it.

    MP4 (H.264, yuv420p, fast start) through imageio-ffmpeg, else a GIF beside it. The poster
    is the frame ``POSTER_AT`` seconds in (the last one of a shorter clip), written as
    ``<name>.poster.png`` when the video is closed; the report's ``<video poster=…>`` shows it
    before playback.

    Args:
        path: the video file (``.mp4``, or ``.gif``). fps: frame rate [1/s].
    """

    def __init__(self, path: str | Path, fps: float):
        import imageio.v2 as imageio

        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.poster_index = int(round(POSTER_AT * fps))
        self.frames = 0
        self._poster: np.ndarray | None = None
        if self.path.suffix.lower() != ".gif":
            try:
                self._writer = imageio.get_writer(
                    self.path, fps=fps, codec="libx264", quality=7, pixelformat="yuv420p",
                    macro_block_size=8, ffmpeg_params=FASTSTART)
                return
            except Exception:  # noqa: BLE001 - no ffmpeg: fall back to a GIF
                self.path = self.path.with_suffix(".gif")
        self._writer = imageio.get_writer(self.path, mode="I", duration=1000.0 / fps, loop=0)

    @property
    def poster_path(self) -> Path:
        """The poster frame's PNG beside the video."""
        return self.path.with_suffix(".poster.png")

    def append(self, frame: np.ndarray) -> None:
        """Add one (H, W, 3) uint8 frame."""
        self._writer.append_data(frame)
        if self.frames <= self.poster_index:
            self._poster = np.array(frame, copy=True)
        self.frames += 1

    def close(self) -> tuple[Path, Path | None]:
        """Finish the file, write the poster; (video, poster or ``None`` without frames)."""
        import imageio.v2 as imageio

        self._writer.close()
        if self._poster is None:
            return self.path, None
        imageio.imwrite(self.poster_path, self._poster)
        return self.path, self.poster_path


def record_run(cfg: Any, scenario: str, controller: str, path: str | Path,
               progress: Any = None, seconds: float | None = None, width: int = 640,
               height: int = 360) -> tuple[dict, dict, dict]:
    """Run ``push`` or ``walk`` with a :class:`ClipRecorder` as its observer.

    Args:
        cfg: the run's Config. scenario: ``push`` or ``walk``. controller: gain-set name.
        path: video file (``.mp4``). progress: ``tick(fraction)`` or ``None``.
        seconds: record only the first ``seconds`` of the run [s] (``None``: all of it).
        width, height: frame size [px].

    Returns:
        (columns, summary, clip) with clip = ``{"file", "poster" (PNG or ``None``), "frames",
        "fps", "seconds" (recorded), "limit_s" (the ``seconds`` asked for), "width", "height",
        "backend"}``.
    """
    import os

    from flexbiped.sim.push import run_push
    from flexbiped.sim.walk import run_walk

    if scenario not in ("push", "walk"):
        raise ValueError(f"scenario {scenario!r} is not push or walk")
    rec = ClipRecorder(path, cfg.sim.control_period, width=width,
                       height=height, max_range=cfg.sensors.laser.range_max, t_end=seconds)
    try:
        run = run_push if scenario == "push" else run_walk
        out = run(cfg, controller, progress=progress, observer=rec)
    finally:
        written = rec.close()
    cols, summary = out[0], out[1]
    clip = {"file": str(written), "poster": str(rec.poster) if rec.poster else None,
            "frames": rec.frames, "fps": rec.fps,
            "seconds": rec.frames / rec.fps, "limit_s": seconds, "width": width, "height": height,
            "backend": os.environ.get("MUJOCO_GL", "")}
    return cols, summary, clip
