"""Parameter sweeps: grid specs, one run per point, local and Ray executors, heat maps.

``grid`` parses ``NAME=START:STOP:N`` specs into a Cartesian grid; ``run_one`` runs one point
(seeded from its parameter values, failures recorded); ``executors`` runs a list of points on
a local process pool or a Ray cluster; ``runner`` ties these together into rows for
``sweep.csv``; ``robustness`` runs the report's map, drawn by ``analysis.plot_sweep``.
"""
