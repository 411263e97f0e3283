"""Analyses built on the stages: the comparison of methods and the bearing sweeps (data only)."""
