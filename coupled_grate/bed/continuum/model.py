"""The continuum bed model of Sousa & Azevedo as a BedModel: state, advance, outputs, checkpoints."""
from __future__ import annotations

import math

import numpy as np

from ...core.diagnostics import NumericalFailure
from ..vibration import VibrationSchedule
from . import stepper
from .elements import fill_fractions
from .overbed import FREE

G = 9.81  # m/s2


class ContinuumBed:
    """Elements on an nx x ny grid over the grate plus the overbed particles feeding it.

    All quantities SI. The grid spans the grate length (x) and `height` normal to it (y); the slice
    is `width` wide, so masses are the real masses of the lab rig (Sousa & Azevedo: 0.15 m).
    """

    name = "continuum"

    def __init__(self, *, dt, grate, bed, pellets, feed, overbed, fuel=None):
        """dt [s]; the scene's typed sections: grate (GrateSection), bed (ContinuumBedSection),
        pellets (PelletSection), feed (FeedSection), overbed (OverbedSection); fuel (FuelSection)
        of a bed with [bed.conversion] (burning.py)."""
        self.dt = float(dt)
        self.nx, self.ny, self.height = bed.nx, bed.ny, bed.height
        self.length, self.width, self.theta = grate.length, grate.width, grate.inclination
        self.dx, self.dy = self.length / self.nx, self.height / self.ny
        v = grate.vibration
        self.vibration = VibrationSchedule(v.law, v.radius, v.frequency, v.period, v.on_time,
                                           v.start, v.cycles, v.exit_ratio)
        self.pellets, self.feed, self.overbed = pellets, feed, overbed
        self.mu, self.k_earth = bed.friction, bed.earth_pressure
        self.m_particle = pellets.mass
        self.step = 0
        ini = bed.initial
        self.col_mass = self._initial_columns(ini.shape, ini.length, ini.thickness,
                                              math.radians(ini.surface_angle_deg))
        faces, centres = (self.ny, self.nx + 1), (self.ny, self.nx)
        self.u, self.v = np.zeros(faces), np.zeros(centres)         # u on the element faces
        self.u_int, self.v_int = np.zeros(faces), np.zeros(centres)  # their time integrals [m]
        self._particles(64)
        self.counters = np.zeros(stepper.N_COUNTERS)
        self.next_release = np.zeros(1, np.int64)
        self.initial_mass = float(self.col_mass.sum())
        self.burning = None
        self.convert_every = 0                               # steps per conversion step
        self.fed_counted = 0.0                               # fed mass [kg] the conversion has counted
        if bed.conversion is not None:
            from .burning import ContinuumConversion
            self.burning = ContinuumConversion(self, bed.conversion, fuel)
            self.convert_every = max(1, int(round(bed.conversion.dt / self.dt)))
        self._no_contents = np.zeros((self.ny, self.nx, 0)), np.zeros(0), np.zeros(0)

    # ---------------------------------------------------------------- set-up
    def _initial_columns(self, shape, length=0.0, thickness=0.0, surface_angle=0.0):
        """Column masses [kg] of the initial bed: the exact integral of its thickness h(x)."""
        edges = np.linspace(0.0, self.length, self.nx + 1)
        a, b = edges[:-1], np.minimum(edges[1:], length)
        span = np.clip(b - a, 0.0, None)
        if shape == "empty":
            area = np.zeros(self.nx)
        elif shape == "layer":
            area = thickness * span
        else:  # wedge: h = h0 - x tan(alpha - theta), zero at x = length
            slope = math.tan(surface_angle - self.theta)
            h0 = length * slope
            area = (h0 * span - 0.5 * slope * (b ** 2 - a ** 2)) * (span > 0)
        return self.pellets.bulk_density * self.width * area

    def _particles(self, capacity):
        """(Re)allocate the overbed particle arrays with room for `capacity` particles."""
        old = getattr(self, "pstate", None)
        arrays = [np.zeros(capacity) for _ in range(5)] + [np.full(capacity, FREE, np.int64)]
        if old is not None:
            for new, cur in zip(arrays, self._particle_arrays()):
                new[:len(cur)] = cur
        self.px, self.py, self.pu, self.pv, self.ps, self.pstate = arrays

    def _particle_arrays(self):
        return [self.px, self.py, self.pu, self.pv, self.ps, self.pstate]

    def _feed_args(self):
        f = self.feed
        interval = self.m_particle / f.rate if f.rate > 0.0 else 0.0
        direction = math.radians(f.direction_deg)
        return (interval, f.start, f.stop, f.x, f.height,
                f.speed * math.cos(direction), f.speed * math.sin(direction))

    # ---------------------------------------------------------------- time
    @property
    def time(self) -> float:
        return self.step * self.dt

    @property
    def conversion_dt(self) -> float:
        """The conversion's step [s] (its gas changes only then); 0 for a bed without conversion."""
        return self.convert_every * self.dt

    def advance(self, t_target: float) -> None:
        """Advance to the step nearest t_target [s] (the clock is an integer step count)."""
        n = int(round(t_target / self.dt)) - self.step
        p, o = self.pellets, self.overbed
        b = self.burning
        contents = (b.Q, b.q_fresh, b.q_out) if b is not None else self._no_contents
        while n > 0:
            chunk = n if b is None else min(n, (self.step // self.convert_every + 1) * self.convert_every - self.step)
            status, done, i, j = stepper.advance(
                chunk, self.step, self.dt, self.col_mass, self.u, self.v, self.u_int, self.v_int,
                *self._particle_arrays(), self.counters, self.next_release, self.theta, self.length,
                self.width, self.dy, p.bulk_density, self.mu, self.k_earth, *self.vibration.args(),
                self.vibration.exit_ratio,
                p.diameter, self.m_particle, p.surface_friction, p.restitution,
                o.gas_density, o.drag_coefficient, o.gas_velocity[0], o.gas_velocity[1],
                *self._feed_args(), G, *contents)
            self.step += done
            n -= done
            if status == stepper.NEED_CAPACITY:
                self._particles(2 * len(self.pstate))
            elif status != stepper.OK:
                raise NumericalFailure(self._failure(status, i, j))
            if b is not None:
                b.count_fed((self.counters[stepper.FED] - self.fed_counted) / self.m_particle)
                self.fed_counted = float(self.counters[stepper.FED])
                if self.step % self.convert_every == 0:
                    self.col_mass[:] = b.step(self.convert_every * self.dt)   # (Q changes in place)

    def _failure(self, status, i, j):
        t = f"t = {self.time:.6g} s"
        column = f"column {j} (x = {(j + 0.5) * self.dx:.4g} m)"
        if status == stepper.GRID_FULL:
            return f"the bed reached the top of the grid in {column} at {t}: raise bed.height"
        if status == stepper.NEGATIVE_MASS:
            return (f"negative bed mass {self.col_mass[j]:.3e} kg in {column} at {t}: the step is too "
                    "coarse for the motion; lower time.dt")
        where = f"layer {i}, near x = {j * self.dx:.4g} m, at {t}"
        if status == stepper.NONFINITE:
            return f"non-finite solids velocity in {where}"
        return f"solids velocity above {stepper.U_DIVERGED} m/s (diverging) in {where}"

    # ---------------------------------------------------------------- the exchange with the freeboard
    def sources(self):
        """The gas leaving the bed's top per column (coupling.exchange.BedToGas); a bed without
        conversion releases none."""
        if self.burning is None:
            raise ValueError("sources(): this continuum bed has no [bed.conversion]: it releases no gas")
        return self.burning.bed_to_gas()

    def apply(self, flux) -> None:
        """Take the furnace's radiation onto the bed (coupling.exchange.GasToBed) from now on."""
        if self.burning is None:
            raise ValueError("apply(): this continuum bed has no [bed.conversion]: it takes no heat")
        self.burning.apply(flux)

    # ---------------------------------------------------------------- diagnostics
    def airborne(self) -> int:
        """Overbed particles in flight or sliding."""
        return int(np.count_nonzero(self.pstate != FREE))

    def balance(self) -> dict:
        """Mass balance [kg]: `residual` = initial + fed - bed - out - airborne (the packing's
        masses; a burning bed's: the true solid's, what left as gas counted out)."""
        c = self.counters
        if self.burning is not None:
            b = self.burning.balance()
            solid_in = self.burning.initial[0] + b["fed"]
            airborne = self.airborne() * self.burning.m_fresh
            bed = b["solid"] - airborne
            out = b["solid_out"] + b["gas_out"] - b["air_in"]
            return dict(initial=self.burning.initial[0], fed=b["fed"], bed=bed, out=out, out_bed=b["solid_out"],
                        out_particles=0.0, airborne=airborne, residual=solid_in - bed - airborne - out)
        airborne = float(self.airborne()) * self.m_particle
        bed = float(self.col_mass.sum())
        return dict(initial=self.initial_mass, fed=c[0], bed=bed, out=c[1] + c[2], out_bed=c[1],
                    out_particles=c[2], airborne=airborne,
                    residual=self.initial_mass + c[0] - bed - c[1] - c[2] - airborne)

    def surface_height(self):
        """Bed thickness normal to the grate per column [m]."""
        return self.col_mass / (self.pellets.bulk_density * self.dx * self.width)

    def fill(self):
        fill = np.empty((self.ny, self.nx))
        fill_fractions(self.col_mass, self.pellets.bulk_density * self.dx * self.dy * self.width, fill)
        return fill

    def outputs(self) -> dict:
        """The arrays recorded at each output time (`/tasks/<name>`, time first)."""
        b = self.balance()
        return {"surface_height": self.surface_height(), "column_mass": self.col_mass.copy(),
                "fill": self.fill(), "u": 0.5 * (self.u[:, 1:] + self.u[:, :-1]), "v": self.v.copy(),
                "u_integral": 0.5 * (self.u_int[:, 1:] + self.u_int[:, :-1]),
                "v_integral": self.v_int.copy(), "u_face": self.u.copy(),
                "bed_mass": b["bed"], "fed_mass": b["fed"], "out_mass": b["out"], "out_bed_mass": b["out_bed"],
                "out_particles_mass": b["out_particles"], "airborne_mass": b["airborne"],
                "vibration_acceleration": self.vibration.at(self.time),
                "substeps": self.counters[stepper.SUBSTEPS],
                "unsettled_solves": self.counters[stepper.UNSETTLED],
                **(self._burning_outputs() if self.burning is not None else {})}

    def _burning_outputs(self):
        out = self.burning.outputs()
        out.update(self.burning.along(np.linspace(0.0, self.length, self.nx + 1)))
        return out

    def grid_description(self) -> dict:
        """Static description of the discretisation (`/grid` of the run file)."""
        g = self._grid()
        if self.burning is not None:                          # the gas cells are the elements
            g["gas_x_edges"] = g["x_edges"].copy()
            g["gas_y_edges"] = np.arange(self.ny + 1) * self.dy
            g["attrs"].update(front_temperature=self.burning.section.front_temperature, depth=self.width)
        return g

    def _grid(self) -> dict:
        return {"x": (np.arange(self.nx) + 0.5) * self.dx, "y": (np.arange(self.ny) + 0.5) * self.dy,
                "x_edges": np.linspace(0.0, self.length, self.nx + 1),
                "attrs": dict(model=self.name, length=self.length, width=self.width,
                              inclination=self.theta, height=self.height, dt=self.dt,
                              initial_mass=self.initial_mass, particle_mass=self.m_particle,
                              feed_rate=self.feed.rate, **{f"vibration_{k}": v for k, v in zip(
                                  ("law", "radius", "frequency", "period", "on_time", "start", "cycles"),
                                  self.vibration.args())}, vibration_exit_ratio=self.vibration.exit_ratio)}

    # ---------------------------------------------------------------- checkpoints
    def state(self) -> dict:
        """Everything needed to continue bit for bit."""
        names = ("col_mass", "u", "v", "u_int", "v_int", "px", "py", "pu", "pv", "ps", "pstate",
                 "counters", "next_release")
        s = {k: getattr(self, k).copy() for k in names}
        s["step"] = np.int64(self.step)
        s["initial_mass"] = np.float64(self.initial_mass)
        if self.burning is not None:
            s["fed_counted"] = np.float64(self.fed_counted)
            s.update({f"burning/{k}": v for k, v in self.burning.state().items()})
        return s

    def restore(self, s: dict) -> None:
        shape = (self.ny, self.nx + 1)
        if s["u"].shape != shape:
            raise ValueError(f"checkpoint grid of {s['u'].shape[0]} x {s['u'].shape[1] - 1} elements "
                             f"does not match the scene's {self.ny} x {self.nx}")
        if (self.burning is not None) != any(k.startswith("burning/") for k in s):
            raise ValueError("the checkpoint is of a bed that " + ("does not convert" if self.burning is not None
                                                                   else "converts") + ", the scene's "
                             + ("converts" if self.burning is not None else "does not"))
        for k, v in s.items():
            if k == "step":
                self.step = int(v)
            elif k in ("initial_mass", "fed_counted"):
                setattr(self, k, float(v))
            elif not k.startswith("burning/"):
                setattr(self, k, np.array(v))
        if self.burning is not None:
            self.burning.restore({k.split("/", 1)[1]: v for k, v in s.items() if k.startswith("burning/")})
