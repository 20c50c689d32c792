"""The DEM bed as a BedModel: a ParticleSystem built from the scene, fed, emptied, recorded.

The bed advances in chunks of whole steps between the feeder's insertion times (every
`feeder.interval`, counted in steps from t = 0) and the targets the Simulation asks for; after
each chunk the particles that left the domain are removed (and logged: id, birth, exit time,
mass) and the feeder inserts what is due. The chunk boundaries are the same in a run restarted
from a checkpoint, so a restart continues bit for bit in serial mode.
"""
from __future__ import annotations

import json

import numpy as np

from ...core.diagnostics import NumericalFailure
from .. import mixing
from .feed import Feeder
from .fill import bed_on_walls
from .materials import particle_mass, shortest_burning_contact_time
from .system import Material, ParticleSystem
from .walls import Wall

PARTICLE_FIELDS = ("position", "vx", "vy", "omega", "radius", "id", "birth")


def material(contact):
    """A contact Material from a ContactSection."""
    return Material(contact.stiffness, contact.restitution, contact.friction, kappa=contact.tangential_ratio,
                    gamma_t_ratio=contact.tangential_damping, k_t=contact.tangential_stiffness or None,
                    mu_r=contact.rolling_friction)


def container_walls(container):
    """Segments of the box: floor and both sides ('closed'), the floor only, or none."""
    L, H = container.length, container.height
    floor = Wall.segment((0.0, 0.0), (L, 0.0))
    sides = [Wall.segment((0.0, 0.0), (0.0, H)), Wall.segment((L, 0.0), (L, H))]
    return {"closed": [floor] + sides, "floor": [floor], "none": []}[container.walls]


def scene_wall(w):
    """A Wall from a WallSection (its law's parameters by name, walls.py)."""
    params = {"translate": dict(vx=w.velocity[0], vy=w.velocity[1]),
              "oscillate": dict(ax=w.amplitude[0], ay=w.amplitude[1], frequency=w.frequency, phase=w.phase),
              "stroke": dict(direction=tuple(w.direction), length=w.length, v_forward=w.v_forward,
                             v_return=w.v_return, dwell=w.dwell),
              "rotate": dict(px=w.pivot[0], py=w.pivot[1], omega=w.omega)}.get(w.law, {})
    if w.shape == "circle":
        return Wall.circle(tuple(w.points[:2]), w.points[2], w.law, **params)
    return Wall.segment(tuple(w.points[:2]), tuple(w.points[2:]), w.law, **params)


def size_classes(particles):
    """(diameters [m], number probabilities, masses [kg]) of the size distribution."""
    d = np.asarray(particles.diameters, float)
    m = np.array([particle_mass(particles, di) for di in d])
    f = np.asarray(particles.fractions, float)
    p = f / m if particles.fraction_basis == "mass" else f
    return d, p / p.sum(), m


def initial_particles(initial, particles, walls):
    """Centres and radii [m] of the initial bed: none, a lattice, or a bed laid on the walls;
    sizes drawn by number from the distribution."""
    if initial.shape == "empty":
        return np.zeros(0), np.zeros(0), np.zeros(0)
    rng = np.random.default_rng(initial.seed)
    d, p, _ = size_classes(particles)
    if initial.shape == "bed":
        def radii_of(n, g):
            return 0.5 * d[g.choice(len(d), size=n, p=p)]
        return bed_on_walls(walls, initial.region[0], initial.region[1], initial.thickness, radii_of, rng,
                            initial.follow)
    gx, gy = np.meshgrid(initial.origin[0] + initial.spacing * np.arange(initial.columns),
                         initial.origin[1] + initial.spacing * np.arange(initial.rows))
    n = gx.size
    r = 0.5 * d[rng.choice(len(d), size=n, p=p)]
    x = gx.ravel() + rng.uniform(-initial.jitter, initial.jitter, n)
    y = gy.ravel() + rng.uniform(-initial.jitter, initial.jitter, n)
    return x, y, r


def mixing_settings(section, particles, length):
    """(r_V, dx, x1, x2) [m] of the recorded mixing measures, defaults resolved."""
    d = max(particles.diameters)
    return (section.r_v or 1.5 * d, section.bin_width or 2.0 * d, section.x1, min(section.x2, length))


def mixing_outputs(x, y, vx, vy, r, centres, classes, settings):
    """The recorded mixing measures of one state: p_x, p_y, p at the bin centres (Eq. 4-17 to
    4-19) and the class depths D^L of each size class over [x1, x2] (Eq. 4-27)."""
    r_v, dx, x1, x2 = settings
    px, py, p = mixing.mixing_parameters(x, y, vx, vy, r_v, centres, dx)
    depth = mixing.normalised_depth(x, y, dx)
    d = 2.0 * r
    dl = np.array([mixing.class_depth(depth, x, d, x1, x2, c * (1 - 1e-9), c * (1 + 1e-9)) for c in classes])
    return {"p_x": px, "p_y": py, "p": p, "class_depth": dl}


def settled(x, y, r, particles, pp, pw, box, walls, gravity, dt, duration, speed):
    """Positions and radii after `duration` [s] of settling on the walls held at their t = 0
    places with speeds capped at `speed` [m/s] (the preparation of an initial bed: a deposited bed
    that would collapse at free-fall speeds onto soft springs comes to rest gently); particles that
    leave the box are dropped."""
    still = [Wall(w.kind, w.geometry, "fixed") for w in walls]
    s = ParticleSystem(x, y, r, particles.density, pp=pp, pw=pw, box=box, walls=still, gravity=gravity, dt=dt,
                       shape=particles.shape, thickness=particles.thickness or None)
    s.speed_limit = speed
    s.step(int(round(duration / dt)))
    s.remove_outside()
    return s.x, s.y, s.r


class DemBed:
    """The soft-sphere DEM bed of the dissertation (section 4.1) in a box, with a feeder."""

    name = "dem"

    def __init__(self, *, dt, bed, fuel=None):
        """dt [s] (0: bed.dt_safety times the shortest contact time, Eq. 4-13); bed: DemBedSection;
        fuel: FuelSection of a bed with [bed.conversion] (burning.py)."""
        particles, pp, pw = bed.materials()
        self.spec, self.container = particles, bed.container
        c = bed.container
        self.box = (0.0, 0.0, c.length, c.height)
        cv = bed.conversion                          # a burning bed: its particles get lighter
        moving = cv is not None and cv.mechanics == "moving"
        self.dt = float(dt) if dt > 0.0 else bed.dt_safety * shortest_burning_contact_time(particles, pp, pw, cv)
        walls = container_walls(c) + [scene_wall(w) for w in bed.walls]
        if bed.grate is not None:
            walls += bed.grate.build()
        x, y, r = initial_particles(bed.initial, particles, walls)
        ini = bed.initial
        if ini.shape != "empty" and ini.settle > 0.0:
            try:
                x, y, r = settled(x, y, r, particles, material(pp), material(pw), self.box, walls,
                                  tuple(bed.gravity), self.dt, ini.settle, ini.settle_speed)
            except RuntimeError as e:
                raise NumericalFailure(f"DEM bed, preparing the initial bed: {e}") from None
        d_min = min(particles.diameters)
        f = bed.fluid
        fluid = (f.density, f.velocity[0], f.velocity[1], f.drag_coefficient) if f.density > 0.0 else None
        self.system = ParticleSystem(
            x, y, r, particles.density, pp=material(pp), pw=material(pw), box=self.box,
            walls=walls, gravity=tuple(bed.gravity), dt=self.dt, skin=bed.skin or 0.2 * d_min,
            parallel=bed.parallel, shape=particles.shape, thickness=particles.thickness or None, fluid=fluid)
        self.initial_mass = float(self.system.m.sum())
        fd = bed.feeder
        self.feeder = None
        if fd.slice_rate > 0.0:
            d, p, m = size_classes(particles)
            self.feeder = Feeder(fd.region, fd.slice_rate, d, p, particles.density, basis="number", seed=fd.seed,
                                 velocity=fd.speed, start=fd.start, stop=fd.stop, masses=m)
        self.feed_every = max(1, int(round(fd.interval / self.dt)))
        self.mixing = mixing_settings(bed.mixing, particles, c.length)
        bins = max(1, int(c.length / (2.0 * max(particles.diameters))))
        self.edges = np.linspace(0.0, c.length, bins + 1)      # the grid's bins along x [m]
        self.burning = None
        self.convert_every = 0                               # DEM steps per conversion step (moving beds)
        if cv is not None:
            from .burning import DemConversion
            self.burning = DemConversion(self.system, cv, fuel, self.box, d_fed=particles.diameters)
            self.initial_mass = self.burning.holdings()[0]
            if moving:
                self.convert_every = max(1, int(round(cv.dt / self.dt)))
            else:
                self.dt = cv.dt                              # frozen mechanics: the conversion's step

    # ---------------------------------------------------------------- time
    @property
    def frozen(self) -> bool:
        """A burning bed whose mechanics are frozen: its steps are the conversion's."""
        return self.burning is not None and not self.burning.moving

    @property
    def step(self) -> int:
        return self.burning.steps if self.frozen else self.system.steps

    @property
    def conversion_dt(self) -> float:
        """The conversion's step [s] (its gas changes only then); 0 for a bed without conversion."""
        if self.burning is None:
            return 0.0
        return self.dt if self.frozen else self.convert_every * self.dt

    @property
    def time(self) -> float:
        return self.step * self.dt if self.frozen else self.system.time

    def advance(self, t_target: float) -> None:
        """Advance to the step nearest t_target [s], feeding and removing between chunks, and
        converting every convert_every steps (a burning bed with frozen mechanics: conversion
        steps only)."""
        target = int(round(t_target / self.dt))
        if self.frozen:
            while self.burning.steps < target:
                self.burning.step(self.dt)
            return
        s = self.system
        every = [self.feed_every] + ([self.convert_every] if self.convert_every else [])
        while s.steps < target:
            chunk = min([target] + [(s.steps // e + 1) * e for e in every]) - s.steps
            try:
                s.step(chunk)
                s.remove_outside()
                if self.feeder is not None and s.steps % self.feed_every == 0:
                    self.feeder.feed(s)
                if self.convert_every and s.steps % self.convert_every == 0:
                    self.burning.step(self.convert_every * self.dt)
            except (RuntimeError, ValueError) as e:
                raise NumericalFailure(f"DEM bed: {e}") from None

    # ---------------------------------------------------------------- the exchange with the freeboard
    def sources(self):
        """The gas leaving the bed's top per segment (coupling.exchange.BedToGas: the gas columns
        of [bed.conversion]); a bed without conversion releases none."""
        if self.burning is None:
            raise ValueError("sources(): this DEM bed has no [bed.conversion]: it releases no gas")
        return self.burning.bed_to_gas()

    def apply(self, flux) -> None:
        """Take the furnace's radiation onto the bed (coupling.exchange.GasToBed) from now on."""
        if self.burning is None:
            raise ValueError("apply(): this DEM bed has no [bed.conversion]: it takes no heat")
        self.burning.apply(flux)

    # ---------------------------------------------------------------- diagnostics
    def balance(self, burning=None) -> dict:
        """Mass balance [kg]: `residual` = initial + fed - bed - out (round-off only); `burning`: the
        burning bed's balance() if at hand."""
        s = self.system
        if self.burning is not None:                          # the conversion's masses (not the mechanics' floor)
            b = burning if burning is not None else self.burning.balance()
            fed, bed = b["fed"], b["solid"]
            out = b["solid_out"] + float((self.burning.released() * self.burning.model.W6).sum())   # and as gas
        else:
            out = float(sum(o[3] for o in s.outflow))
            fed = self.feeder.fed if self.feeder is not None else 0.0
            bed = float(s.m.sum())
        return dict(initial=self.initial_mass, fed=fed, bed=bed, out=out,
                    residual=self.initial_mass + fed - bed - out)

    def contacts(self):
        """(owner, partner) index pairs of the particle contacts in overlap, and the overlaps [m]."""
        s = self.system
        c = s.start[s.n]
        owner = np.repeat(np.arange(s.n), np.diff(s.start[:s.n + 1]))
        j = s.nidx[:c]
        pair = j >= 0
        i, j = owner[pair], j[pair]
        delta = s.r[i] + s.r[j] - np.hypot(s.x[i] - s.x[j], s.y[i] - s.y[j])
        touch = delta > 0.0
        return i[touch], j[touch], delta[touch]

    def max_overlap(self, contacts=None) -> float:
        """The largest particle overlap relative to the smaller radius of its pair (`contacts`:
        those of `contacts()`, if already at hand)."""
        i, j, delta = self.contacts() if contacts is None else contacts
        if len(delta) == 0:
            return 0.0
        return float(np.max(delta / np.minimum(self.system.r[i], self.system.r[j])))

    def surface_height(self):
        """Height [m] of the highest particle top over each bin of the grid (0 where empty)."""
        s = self.system
        edges = self.edges
        h = np.zeros(len(edges) - 1)
        k = np.clip(np.searchsorted(edges, s.x, side="right") - 1, 0, len(h) - 1)
        np.maximum.at(h, k, s.y + s.r)
        return h

    def outputs(self) -> dict:
        """The fixed-size records of each output time (`/tasks/<name>`); the particles go to
        /particles (`particles()`)."""
        s = self.system
        burning = self.burning.balance() if self.burning is not None else None
        b = self.balance(burning)
        contacts = self.contacts()
        out = {"bed_mass": b["bed"], "fed_mass": b["fed"], "out_mass": b["out"], "particles": s.n,
               "kinetic_energy": s.kinetic_energy(), "max_overlap": self.max_overlap(contacts),
               "coordination": 2.0 * len(contacts[0]) / max(s.n, 1), "list_builds": s.builds,
               "surface_height": self.surface_height(),
               "walls": s.walls[:, :5].copy()}                   # kind, a (or centre), b (or radius, 0) [m]
        centres = 0.5 * (self.edges[1:] + self.edges[:-1])
        out.update(mixing_outputs(s.x, s.y, s.vx, s.vy, s.r, centres, self.spec.diameters, self.mixing))
        if self.burning is not None:
            out.update(self.burning.outputs(burning))
            out.update(self.burning.along(self.edges))
        return out

    def logs(self) -> dict:
        """Whole logs, replaced at each record (`/logs/<name>`): the outflow (id, birth, exit time,
        mass, radius) of every particle that left."""
        return {"outflow": np.array(self.system.outflow, float).reshape(-1, 5)}

    def particles(self) -> dict:
        """Per-particle arrays of this record: position (n, 2) [m], vx, vy [m/s], omega [rad/s],
        radius [m], id, birth [s]."""
        s = self.system
        out = {"position": np.column_stack([s.x, s.y]), "vx": s.vx.copy(), "vy": s.vy.copy(),
               "omega": s.w.copy(), "radius": s.r.copy(), "id": s.pid.copy(), "birth": s.birth.copy()}
        if self.burning is not None:
            out.update(self.burning.particles())
        return out

    def grid_description(self) -> dict:
        """Static description (`/grid`): bins along x of the surface height, the box, dt."""
        edges = self.edges
        grid = {"x": 0.5 * (edges[1:] + edges[:-1]), "x_edges": edges,
                "classes": np.asarray(self.spec.diameters, float),
                "attrs": dict(model=self.name, box=np.array(self.box), dt=self.dt, t_n=self.system.t_n,
                              mixing=np.array(self.mixing),
                              initial_mass=self.initial_mass,
                              feed_rate=self.feeder.rate if self.feeder is not None else 0.0)}
        if self.burning is not None:                          # the gas columns, the front's definition
            more = self.burning.grid_description()
            grid["attrs"].update(more.pop("attrs"))
            grid.update(more)
        return grid

    # ---------------------------------------------------------------- checkpoints
    def state(self) -> dict:
        """Everything needed to continue bit for bit: the particle system and the feeder."""
        st = {f"system/{k}": v for k, v in self.system.state().items()}
        st["initial_mass"] = np.float64(self.initial_mass)
        if self.burning is not None:
            st.update({f"burning/{k}": v for k, v in self.burning.state().items()})
        if self.feeder is not None:
            f = self.feeder.state()
            st["feeder"] = json.dumps(dict(rng=f["rng"], fed=f["fed"], next_size=f["next_size"]))
        return st

    def restore(self, st: dict) -> None:
        keys = {k.split("/", 1)[1]: v for k, v in st.items() if k.startswith("system/")}
        if not keys:
            raise ValueError("the checkpoint holds no DEM particle system")
        self.system.restore(keys)
        self.initial_mass = float(st["initial_mass"])
        if self.burning is not None:
            self.burning.restore({k.split("/", 1)[1]: v for k, v in st.items() if k.startswith("burning/")})
        if self.feeder is not None:
            if "feeder" not in st:
                raise ValueError("the scene has a feeder, the checkpoint none")
            f = json.loads(st["feeder"] if isinstance(st["feeder"], str) else st["feeder"].item())
            self.feeder.restore(f)

