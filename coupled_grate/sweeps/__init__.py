"""Embedded sweep files (coupled-grate sweep NAME)."""
