"""Analyses of run files (after the run): mixing and residence times."""
