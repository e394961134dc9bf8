"""Watching a run live: the closed loop advanced in real time for MuJoCo's viewers.

``session`` (the run, period by period, with the operator's switches), ``replay`` (a recorded
run), ``studio`` (MuJoCo Studio's web viewer), ``desktop`` (``mujoco.viewer.launch_passive``).
Nothing here changes how a run is computed: ``flexbiped view`` shows the run ``walk`` computes.
"""
