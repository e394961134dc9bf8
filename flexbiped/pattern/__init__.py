"""LIPM walking pattern (eqs. 30-31, Sec. IV-C, Fig. 8)."""
