"""Builds the robot with mujoco.MjSpec from RobotParams; exports MJCF."""
