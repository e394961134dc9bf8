"""State estimation beyond the paper's lasers: the IMU/laser/encoder fusion and the sensing
ladder (issue 14). One estimator per file, each with its model and noise in its docstring."""
