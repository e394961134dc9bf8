"""The reproduction of the paper in one run: stages, orchestration, report writers."""
