"""The roller grate (Duesseldorf type) of the dissertation (`seeds/001...`, section 4-2, Table 4-1)
as DEM walls.

Rolls of radius R with gaps b between neighbours, their centres on a line declining at alpha
(the last pair at alpha_last: the dissertation's 16 and 8 deg), turning about their axes so that
their tops move downstream and carry the bed by friction, optionally by bars (radial ribs) on their
surface. Table 4-1 gives the rolls' "velocity (1/s)": 0.025 for roll 1 and 0.02 for rolls 2-6.
We read it as an angular velocity in rad/s: the top of a 0.455 m roll then moves at 11 and 9 mm/s,
so the bed crosses the 7 m grate in about ten minutes, the order of a waste-to-energy grate and of
the dissertation's 500 s to steady segregation; read as revolutions per second the rolls would
carry the bed across in under two minutes.

Frame: x downstream, y up; the first roll's centre at (x0, y0). A back wall closes the feed end
above the first roll (its top, up to `back_height`).

Below the gaps: the dissertation does not say what closes a gap of 0.227 m, wider than every
particle of Table 4-4, yet finds the bed's vortices "in the void spaces between the rolls". By
default (`void_floor`) a fixed, level segment closes each gap at the height of the downstream
roll's centre (from the upstream roll's surface at that height to the downstream roll's side), so
the voids above it fill with fuel instead of letting it fall through the grate. (A floor joining
the two centres would be a ramp of over 50 deg on a 16 deg grate, down which a filled void
avalanches.)
"""
from __future__ import annotations

import math

from ..dem.walls import Wall


def roll_centres(n, radius, gap, declination_deg, last_declination_deg, x0=0.0, y0=0.0):
    """Centres (x, y) [m] of n rolls: centre distance 2R + b along the declined line, the last
    step at the last declination."""
    step = 2.0 * radius + gap
    centres = [(x0, y0)]
    for k in range(1, n):
        a = math.radians(last_declination_deg if k == n - 1 else declination_deg)
        x, y = centres[-1]
        centres.append((x + step * math.cos(a), y - step * math.sin(a)))
    return centres


def roller_grate(n=6, radius=0.455, gap=0.227, declination_deg=16.0, last_declination_deg=8.0,
                 omega=0.02, first_omega=0.025, bars=0, bar_height=0.0, back_height=1.0, void_floor=True,
                 x0=0.0, y0=0.0, void_depth=None):
    """(walls, centres): circles turning at -omega [rad/s] about their centres (clockwise: the top
    moves downstream; roll 1 at -first_omega), `bars` radial ribs of `bar_height` [m] per roll
    turning with it, the back wall, and (void_floor) a level segment across each gap, `void_depth`
    [m] below the downstream roll's top (default R: at its centre height). ValueError for a
    geometry that cannot work."""
    if n < 1 or radius <= 0.0:
        raise ValueError(f"roller grate: {n} rolls of radius {radius} m: need n >= 1 and radius > 0")
    if gap <= 0.0:
        raise ValueError(f"roller grate: gap = {gap} m: neighbouring rolls would overlap (allowed gap > 0)")
    if bars and 2.0 * bar_height >= gap:
        raise ValueError(f"roller grate: bars of {bar_height} m on rolls {gap} m apart would collide "
                         f"(allowed bar_height < gap / 2 = {gap / 2:g} m)")
    centres = roll_centres(n, radius, gap, declination_deg, last_declination_deg, x0, y0)
    walls = [Wall.segment((x0 - radius, y0 + back_height), (x0 - radius, y0), "fixed")]
    for k, (cx, cy) in enumerate(centres):
        w = -(first_omega if k == 0 else omega)
        walls.append(Wall.circle((cx, cy), radius, "rotate", px=cx, py=cy, omega=w))
        for b in range(bars):
            a = 2.0 * math.pi * b / bars
            c, s = math.cos(a), math.sin(a)
            walls.append(Wall.segment((cx + radius * c, cy + radius * s),
                                      (cx + (radius + bar_height) * c, cy + (radius + bar_height) * s),
                                      "rotate", px=cx, py=cy, omega=w))
    if void_floor:
        depth = radius if void_depth is None else void_depth
        for (ax, ay), (bx, by) in zip(centres[:-1], centres[1:]):
            level = by + radius - depth                 # the floor's height
            up, down = level - ay, level - by           # relative to the two centres
            if not (abs(up) < radius and 0.0 < depth <= 2.0 * radius):
                raise ValueError(f"roller grate: a void floor {depth:.3g} m below the roll tops does not meet "
                                 f"the upper roll (centres {ay - by:.3g} m apart in height, radius {radius} m)")
            walls.append(Wall.segment((ax + math.sqrt(radius * radius - up * up), level),
                                      (bx - math.sqrt(radius * radius - down * down), level), "fixed"))
    return walls, centres
