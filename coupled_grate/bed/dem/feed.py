"""A DEM feeder: particles of a size distribution inserted at a mass rate into a region, without
overlaps.

The feeder keeps the fed mass at the rate: at each call it inserts as many particles as the mass
due allows (drawing each size from the distribution, by number or by mass fractions), each at a
random position in its region that overlaps no particle already there. When the region is full it
inserts what fits and carries the rest over (`deficit`), so a blocked feeder never overlaps
particles. Its random generator is seeded, so a run is repeatable.
"""
from __future__ import annotations

import numpy as np


class Feeder:
    """region (x0, y0, x1, y1) [m]; rate [kg/s] from `start` to `stop` [s]; diameters [m] with
    fractions by "number" or "mass"; density rho [kg/m3] (spheres; `masses` [kg] per class for
    other shapes); velocity (vx, vy) [m/s] of the inserted particles; seed of the random
    generator; tries per particle."""

    def __init__(self, region, rate, diameters, fractions, rho, basis="number", seed=0, tries=50,
                 velocity=(0.0, 0.0), start=0.0, stop=np.inf, masses=None):
        fractions = np.asarray(fractions, float)
        if basis not in ("number", "mass"):
            raise ValueError(f"fraction basis {basis!r}: allowed 'number', 'mass'")
        if len(fractions) != len(diameters) or np.any(fractions < 0) or fractions.sum() <= 0:
            raise ValueError("fractions: one non-negative value per diameter, not all zero")
        d = np.asarray(diameters, float)
        mass = rho * np.pi * d ** 3 / 6.0 if masses is None else np.asarray(masses, float)
        p = fractions / mass if basis == "mass" else fractions   # number fractions either way
        self.region, self.rate, self.d, self.p = region, float(rate), d, p / p.sum()
        self.mass_of = mass
        self.rng = np.random.default_rng(seed)
        self.tries = tries
        self.velocity, self.start, self.stop = tuple(velocity), float(start), float(stop)
        self.fed = 0.0
        self.next_size = self._draw()

    def state(self) -> dict:
        """The feeder's part of a checkpoint: its random generator, the mass fed, the next size."""
        return dict(rng=self.rng.bit_generator.state, fed=self.fed, next_size=self.next_size)

    def restore(self, st: dict) -> None:
        self.rng.bit_generator.state = st["rng"]
        self.fed, self.next_size = float(st["fed"]), int(st["next_size"])

    def _draw(self):
        return int(self.rng.choice(len(self.d), p=self.p))

    @property
    def deficit(self):
        """Mass [kg] the feeder is behind its rate at its last call (a blocked region)."""
        return self._deficit if hasattr(self, "_deficit") else 0.0

    def feed(self, system):
        """Insert into `system` what is due at its current time; returns the mass inserted [kg]."""
        due = self.rate * max(0.0, min(system.time, self.stop) - self.start) - self.fed
        xs, ys, rs = [], [], []
        inserted = 0.0
        x0, y0, x1, y1 = self.region
        while due >= self.mass_of[self.next_size]:
            r = 0.5 * self.d[self.next_size]
            spot = self._place(system, xs, ys, rs, r, x0, y0, x1, y1)
            if spot is None:
                break
            xs.append(spot[0])
            ys.append(spot[1])
            rs.append(r)
            due -= self.mass_of[self.next_size]
            inserted += self.mass_of[self.next_size]
            self.next_size = self._draw()
        self.fed += inserted
        self._deficit = max(0.0, due - self.mass_of[self.next_size])
        if xs:
            system.insert(xs, ys, rs, *self.velocity)
        return float(inserted)

    def _place(self, system, xs, ys, rs, r, x0, y0, x1, y1):
        """A random spot in the region clear of every particle (existing and just placed)."""
        near = ((system.x > x0 - 2 * r - system.r) & (system.x < x1 + 2 * r + system.r)
                & (system.y > y0 - 2 * r - system.r) & (system.y < y1 + 2 * r + system.r))
        ox = np.concatenate([system.x[near], xs])
        oy = np.concatenate([system.y[near], ys])
        orad = np.concatenate([system.r[near], rs])
        for _ in range(self.tries):
            px = self.rng.uniform(x0 + r, x1 - r)
            py = self.rng.uniform(y0 + r, y1 - r)
            if not np.any((ox - px) ** 2 + (oy - py) ** 2 < (orad + r) ** 2):
                return px, py
        return None
