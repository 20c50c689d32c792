"""An initial bed laid on the walls by random sequential deposition over a stretch of the domain,
following the surface of whatever walls lie below (a grate's rolls, bars or plate), each particle
clear of every wall and of its neighbours. Such a bed is loose: the scene's preparation (`settle`, model.py) lets
it come to rest before t = 0.
"""
from __future__ import annotations

import numpy as np

from .walls import SEGMENT


def wall_top(walls, xs):
    """The highest point [m] of the walls (at t = 0) over each x of `xs` (-inf where none)."""
    top = np.full(len(xs), -np.inf)
    for w in walls:
        ax, ay, bx, by = w.geometry
        if w.kind == SEGMENT:
            if bx == ax:
                continue
            u = (xs - ax) / (bx - ax)
            inside = (u >= 0.0) & (u <= 1.0)
            top = np.where(inside, np.maximum(top, ay + u * (by - ay)), top)
        else:
            dx = xs - ax
            inside = np.abs(dx) <= bx
            top = np.where(inside, np.maximum(top, ay + np.sqrt(np.clip(bx * bx - dx * dx, 0.0, None))), top)
    return top


def clearance(walls, x, y):
    """Distance [m] from each point to the nearest wall surface."""
    d = np.full(len(x), np.inf)
    for w in walls:
        ax, ay, bx, by = w.geometry
        if w.kind == SEGMENT:
            ex, ey = bx - ax, by - ay
            u = np.clip(((x - ax) * ex + (y - ay) * ey) / (ex * ex + ey * ey), 0.0, 1.0)
            d = np.minimum(d, np.hypot(x - ax - u * ex, y - ay - u * ey))
        else:
            d = np.minimum(d, np.abs(np.hypot(x - ax, y - ay) - bx))
    return d


def resting_height(walls, x, r):
    """The height [m] at which a particle of radius r dropped at x first touches a wall (at t = 0;
    -inf where it would touch none): the wall's surface offset by r, and the ends of segments."""
    best = -np.inf
    for w in walls:
        ax, ay, bx, by = w.geometry
        if w.kind == SEGMENT:
            for ex, ey in ((ax, ay), (bx, by)):
                if abs(x - ex) <= r:
                    best = max(best, ey + np.sqrt(r * r - (x - ex) ** 2))
            dx, dy = bx - ax, by - ay
            length = np.hypot(dx, dy)
            nx, ny = -dy / length, dx / length
            if ny < 0.0:
                nx, ny = -nx, -ny                           # the upward normal
            if ny > 1e-9:
                sx0, sx1 = sorted((ax + r * nx, bx + r * nx))
                if sx0 <= x <= sx1:
                    u = (x - ax - r * nx) / dx
                    best = max(best, ay + r * ny + u * dy)
        elif abs(x - ax) <= bx + r:
            best = max(best, ay + np.sqrt((bx + r) ** 2 - (x - ax) ** 2))
    return best


def bed_on_walls(walls, x0, x1, thickness, radii_of, rng, follow=0.0, tries=500):
    """Centres and radii [m] of a bed over x0..x1 built by random sequential deposition: each
    particle (radius drawn by radii_of(1, rng)) is dropped at a random x and stops where it first
    touches a wall or a particle already placed, so the bed is dense and settles by millimetres
    instead of collapsing. Filling stops once `tries` drops in a row would rest above the level
    `thickness` [m] over the highest wall within +-follow [m] of them (0: the wall under them; a
    roll pitch: a level bed over the rolls that fills the voids between them)."""
    fine = np.arange(x0 - follow, x1 + follow + 1e-3, 1e-3)
    tops = wall_top(walls, fine)
    xs, ys, rs = [], [], []
    misses = 0
    while misses < tries:
        r = float(radii_of(1, rng)[0])
        x = rng.uniform(x0 + r, x1 - r)
        y = resting_height(walls, x, r)
        if xs:
            px, py, pr = np.array(xs), np.array(ys), np.array(rs)
            reach = r + pr
            near = np.abs(px - x) < reach
            if near.any():
                y = max(y, float(np.max(py[near] + np.sqrt(reach[near] ** 2 - (px[near] - x) ** 2))))
        near = np.abs(fine - x) <= follow + r
        level = float(np.max(tops[near])) + thickness if near.any() else -np.inf
        if not np.isfinite(y) or y + r > level:
            misses += 1
            continue
        misses = 0
        xs.append(x)
        ys.append(y + 1e-4)                             # 0.1 mm clear of what it rests on
        rs.append(r)
    x, y, r = np.array(xs), np.array(ys), np.array(rs)
    keep = clearance(walls, x, y) > r
    return x[keep], y[keep], r[keep]
