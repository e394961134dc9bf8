"""Linear model of Fig. 6, ZMP estimation, identification, metrics, figures, report."""
