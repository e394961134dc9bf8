"""Screenshot a live ``flexbiped view --web`` page with headless Chromium (software WebGL).

Usage (the viewer running on port P; writes docs/view_web.png)::

    flexbiped view --web --port 8080 --scenario walk --duration 30 &
    python docs/screenshot_web.py http://localhost:8080/ docs/view_web.png 7

Why not ``chromium --headless --screenshot --virtual-time-budget=…`` alone: with virtual time
the page renders the robot (the /state stream and WebGL run) but the Studio UI, which comes
over a second WebSocket (/ui) in real time, has not arrived when the budget is spent, so the
shot shows the scene without the panel. This script drives the same headless Chromium (same
flags) over the DevTools protocol instead: it opens the page, waits WAIT seconds of wall
clock, then captures it. Needs ``websockets`` (a dependency of ``mujoco-studio``).
"""

from __future__ import annotations

import asyncio
import base64
import contextlib
import json
import subprocess
import sys
import tempfile
import time
import urllib.request

import websockets

FLAGS = ("--headless", "--no-sandbox", "--use-gl=swiftshader", "--enable-unsafe-swiftshader",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--no-first-run", "--window-size=1280,720")


async def shoot(url: str, out: str, wait: float, port: int = 9333) -> None:
    """Open ``url``, wait ``wait`` [s] of real time, save a 1280×720 PNG to ``out``."""
    chrome = subprocess.Popen(["chromium", *FLAGS, f"--user-data-dir={tempfile.mkdtemp()}",
                               f"--remote-debugging-port={port}", "about:blank"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        ws_url = None
        for _ in range(100):
            try:
                tabs = json.load(urllib.request.urlopen(f"http://127.0.0.1:{port}/json"))
                ws_url = next(t["webSocketDebuggerUrl"] for t in tabs if t["type"] == "page")
                break
            except (OSError, StopIteration, ValueError):
                time.sleep(0.2)
        if ws_url is None:
            raise RuntimeError("headless Chromium did not open its DevTools port")
        async with websockets.connect(ws_url, max_size=50_000_000) as ws:
            ids = iter(range(1, 1_000_000))

            async def call(method: str, **params):
                i = next(ids)
                await ws.send(json.dumps({"id": i, "method": method, "params": params}))
                while True:
                    msg = json.loads(await ws.recv())
                    if msg.get("id") == i:
                        return msg

            await call("Emulation.setDeviceMetricsOverride", width=1280, height=720,
                       deviceScaleFactor=1, mobile=False)
            await call("Page.navigate", url=url)
            t_end = time.monotonic() + wait
            while time.monotonic() < t_end:  # drain events while the page runs
                with contextlib.suppress(TimeoutError):
                    await asyncio.wait_for(ws.recv(), timeout=0.5)
            shot = await call("Page.captureScreenshot", format="png")
            with open(out, "wb") as f:
                f.write(base64.b64decode(shot["result"]["data"]))
    finally:
        chrome.terminate()
        chrome.wait(10)


if __name__ == "__main__":
    asyncio.run(shoot(sys.argv[1], sys.argv[2], float(sys.argv[3]) if len(sys.argv) > 3
                      else 7.0))
