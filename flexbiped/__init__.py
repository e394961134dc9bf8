"""flexbiped: laser-sensed vibration suppression for a biped with flexible ankles.

A reproduction of Oda & Ito, "Motion Stabilization using Laser Distance Sensor for Biped Robots
with Flexible Joint", on a MuJoCo robot. Data flows one way:
params -> model -> sim <-> control (Measurement/Command) -> log -> analysis -> report.
"""

__version__ = "0.1.0"
