"""Measures of DEM particle beds."""
from __future__ import annotations

import math

import numpy as np


def heap_angle(x, y, r, bin_width, lo=0.2, hi=0.8):
    """Repose angle [deg] of a heap: the surface height (highest y + r per bin of bin_width [m]),
    a line fitted to each flank where the height is between lo and hi of the peak's, and the mean
    of the two slopes' angles."""
    edges = np.arange(x.min() - bin_width, x.max() + 2 * bin_width, bin_width)
    k = np.digitize(x, edges) - 1
    top = np.full(len(edges) - 1, 0.0)
    np.maximum.at(top, k, y + r)
    centres = 0.5 * (edges[:-1] + edges[1:])
    peak = int(np.argmax(top))
    angles = []
    for side in (slice(0, peak + 1), slice(peak, len(top))):
        xs, hs = centres[side], top[side]
        sel = (hs >= lo * top[peak]) & (hs <= hi * top[peak])
        if sel.sum() >= 3:
            angles.append(abs(math.degrees(math.atan(np.polyfit(xs[sel], hs[sel], 1)[0]))))
    if not angles:
        raise ValueError("the heap has no flank to fit")
    return float(np.mean(angles))
