"""Clips play in a browser at once: fast-start MP4 (``moov`` before ``mdat``) and a poster.

``sim.render.VideoFile`` is what ``ClipRecorder`` streams its frames to; here it gets
synthetic frames (no GL needed), and the MP4's top-level boxes are read as ISO/IEC 14496-12
defines them: a 4-byte big-endian size (1: a 64-bit size follows the type), a 4-byte type.
"""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("imageio_ffmpeg")


def _top_level_boxes(path: Path) -> list[str]:
    data = path.read_bytes()
    boxes, i = [], 0
    while i + 8 <= len(data):
        size, kind = struct.unpack(">I4s", data[i:i + 8])
        if size == 1:
            size = struct.unpack(">Q", data[i + 8:i + 16])[0]
        elif size == 0:
            size = len(data) - i
        boxes.append(kind.decode("latin-1"))
        i += size
    return boxes


def test_mp4_is_fast_start_with_a_poster(tmp_path):
    import imageio.v2 as imageio

    from flexbiped.sim.render import POSTER_AT, VideoFile

    fps = 30.0
    video = VideoFile(tmp_path / "clip.mp4", fps)
    frames = [np.full((64, 96, 3), 4 * k, np.uint8) for k in range(45)]  # 1.5 s, brightening
    for f in frames:
        video.append(f)
    path, poster = video.close()
    assert path.suffix == ".mp4" and poster == tmp_path / "clip.poster.png"
    boxes = _top_level_boxes(path)
    assert "moov" in boxes and "mdat" in boxes
    assert boxes.index("moov") < boxes.index("mdat"), boxes  # the index first: fast start
    img = imageio.imread(poster)
    assert img.shape == (64, 96, 3)
    k = int(round(POSTER_AT * fps))  # the frame 1 s in
    assert int(img.mean()) == 4 * k


def test_short_clip_poster_is_its_last_frame_and_empty_clip_has_none(tmp_path):
    import imageio.v2 as imageio

    from flexbiped.sim.render import VideoFile

    video = VideoFile(tmp_path / "short.mp4", 30.0)
    for k in range(10):
        video.append(np.full((32, 32, 3), 10 * k, np.uint8))
    _, poster = video.close()
    assert int(imageio.imread(poster).mean()) == 90
    empty = VideoFile(tmp_path / "empty.gif", 30.0)
    assert empty.close() == (tmp_path / "empty.gif", None)
