"""Reciprocating bar grates as DEM walls: the reverse-acting (Martin) grate of the dissertation
(`seeds/001...`, sections 1-4-2 and 4-3, Table 4-5) and a forward-acting (Von Roll type) grate.

A staircase of bars on a grate line declining at `inclination` (26 deg): each bar's top face is
inclined at `face_angle` (13 deg) to the grate line ("positioned at an angle of 13 degrees from the
travelling bed"), rising towards its downstream end, where a vertical nose drops onto the next
bar's face. All faces are parallel, so a moving bar slides along its own face line under the nose
of the bar above, whose lower end stays on it: the staircase stays closed at every position of the
stroke. Each face runs on under the bar above by the stroke plus `hidden` [m], so nothing falls
through when a bar is drawn back. (Our reading of the roof-tile layout of the Martin grate; the
dissertation gives the angles, not a drawing.)

Moving bars reciprocate along their face by `stroke` (0.42 m) at their speed (Table 4-5: 0.011 m/s
for bars 2 and 4, 0.010 for 6-10, 0.005 for 12 and 14), a double stroke every 3600 / strokes per
hour seconds (12 per hour: 300 s), the rest of the period dwelling at each end. Reverse acting:
the forward stroke goes upstream, against the bed's travel; forward acting (section 1-4-3: "moving
bars reciprocate the same direction with the inlet flow ... push the waste from one bar step
downstream to the next"): downstream. The text says eight of the 15 bars move; Table 4-5 lists
seven (2, 4, ..., 14), which we take. The seeds give no geometry of a forward-acting grate; ours
is the same staircase driven forward.

Frame: x downstream, y up; the grate line starts at (x0, y0), where a back wall closes the feed end.
"""
from __future__ import annotations

import math

from ..dem.walls import Wall

TABLE_4_5_BARS = (2, 4, 6, 8, 10, 12, 14)
TABLE_4_5_SPEEDS = (0.011, 0.011, 0.010, 0.010, 0.010, 0.005, 0.005)     # m/s


def bar_grate(length=7.0, bars=15, inclination_deg=26.0, face_angle_deg=13.0, moving=TABLE_4_5_BARS,
              speeds=TABLE_4_5_SPEEDS, stroke=0.42, strokes_per_hour=12.0, sense="reverse", hidden=0.05,
              back_height=1.0, x0=0.0, y0=0.0):
    """(walls, noses): each bar's top face and nose (segments; the moving ones on the `stroke`
    law) and the back wall; noses = the top corner of each bar at rest [m]. `moving`: bar numbers
    (1 at the feed end) with their `speeds` [m/s]; sense 'reverse' (stroke upstream) or 'forward'.
    ValueError for a geometry or a schedule that cannot work."""
    if sense not in ("reverse", "forward"):
        raise ValueError(f"bar grate sense {sense!r}: allowed 'reverse', 'forward'")
    if bars < 1 or length <= 0.0:
        raise ValueError(f"bar grate: {bars} bars over {length} m: need bars >= 1 and length > 0")
    if not 0.0 < face_angle_deg < inclination_deg:
        raise ValueError(f"bar grate: face angle {face_angle_deg} deg must lie between 0 and the "
                         f"inclination {inclination_deg} deg (faces declining less than the grate)")
    if len(moving) != len(speeds) or any(not 1 <= b <= bars for b in moving):
        raise ValueError(f"bar grate: moving bars {list(moving)} need one speed each and numbers 1..{bars}")
    pitch = length / bars
    if stroke >= pitch:
        raise ValueError(f"bar grate: a stroke of {stroke} m on bars {pitch:.3g} m long would pull a bar "
                         "out from under the one above it (allowed stroke < length / bars)")
    period = 3600.0 / strokes_per_hour
    incl, face = math.radians(inclination_deg), math.radians(inclination_deg - face_angle_deg)
    e = (math.cos(incl), -math.sin(incl))               # the grate line, downstream
    f = (math.cos(face), -math.sin(face))               # every face, downstream
    starts = [(x0 + k * pitch * e[0], y0 + k * pitch * e[1]) for k in range(bars + 1)]
    walls = [Wall.segment((x0, y0 + back_height), (x0, y0))]
    noses = []
    speed_of = dict(zip(moving, speeds))
    for k in range(bars):
        (ax, ay), (bx, _) = starts[k], starts[k + 1]
        run = (bx - ax) / f[0]                          # face length from its start to the next bar
        top = (ax + run * f[0], ay + run * f[1])
        back = hidden + (stroke if k > 0 else 0.0)      # under the bar above
        face_start = (ax - back * f[0], ay - back * f[1])
        nose_foot = starts[k + 1]
        law, params = "fixed", {}
        if k + 1 in speed_of:
            v = speed_of[k + 1]
            dwell = 0.5 * (period - 2.0 * stroke / v)
            if dwell < 0.0:
                raise ValueError(f"bar grate: bar {k + 1} at {v} m/s needs {2 * stroke / v:.0f} s for a double "
                                 f"stroke of {stroke} m, longer than the period {period:.0f} s "
                                 f"({strokes_per_hour} per hour)")
            sign = -1.0 if sense == "reverse" else 1.0
            law, params = "stroke", dict(direction=(sign * f[0], sign * f[1]), length=stroke, v_forward=v,
                                         v_return=v, dwell=dwell)
        walls.append(Wall.segment(face_start, top, law, **params))
        walls.append(Wall.segment(top, nose_foot, law, **params))
        noses.append(top)
    return walls, noses
