"""Measures of a continuum bed's shape, for tests, benchmarks and users' scripts."""
from __future__ import annotations

import math

import numpy as np


def flank_angle(h, x, theta, lo=0.2, hi=0.8) -> float:
    """Angle [deg] to the horizontal of a line fitted to a heap's downstream flank.

    h [m]: bed thickness normal to the grate at the column centres x [m]; theta [rad]: grate angle.
    The flank is the part below the crest (the thickest column) whose thickness lies between lo and
    hi times the crest's: the rounded top and the toe are left out."""
    h = np.asarray(h)
    c = int(np.argmax(h))
    sel = np.zeros(h.shape, bool)
    sel[c:] = True
    sel &= (h >= lo * h[c]) & (h <= hi * h[c])
    if sel.sum() < 2:
        raise ValueError("the heap has no flank to fit (fewer than two columns between lo and hi)")
    slope = np.polyfit(np.asarray(x)[sel], h[sel], 1)[0]
    return math.degrees(theta - math.atan(slope))


def centre_of_mass(col_mass, x) -> float:
    """Position [m] along the grate of the bed's centre of mass (column masses col_mass at x)."""
    return float(np.sum(col_mass * x) / np.sum(col_mass))
