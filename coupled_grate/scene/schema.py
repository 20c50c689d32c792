"""The scene schema: frozen dataclasses in SI units, one per TOML section.

Each field carries its unit, its allowed range or choices and a one-line description in its
metadata (`param`); `scene.load` validates a TOML file against these declarations, so the schema is
the single place where a key, its default and its limits are written. Angles are given in degrees in
the file (keys ending in `_deg`); every other quantity is SI.

Cross-field consistency (an initial bed longer than the grate, a feed point outside the domain...)
is checked by each section's `check()` method, which returns (key, message) pairs.
"""
from __future__ import annotations

import math
from dataclasses import MISSING, dataclass, field

REQUIRED = MISSING


def param(default=REQUIRED, *, unit: str = "", lo=None, hi=None, lo_open=False, hi_open=False,
          choices=None, doc: str = ""):
    """A scene key: default (REQUIRED if none), unit, closed/open range [lo, hi] or choices."""
    meta = dict(unit=unit, lo=lo, hi=hi, lo_open=lo_open, hi_open=hi_open, choices=choices, doc=doc)
    if isinstance(default, list):
        return field(default_factory=lambda d=tuple(default): d, metadata=meta)
    return field(default=default, metadata=meta)


def section(cls):
    """A sub-section that may be omitted (all its keys have defaults)."""
    return field(default_factory=cls, metadata=dict(doc=cls.__doc__.splitlines()[0]))


@dataclass(frozen=True)
class TimeSection:
    """Time stepping and the stop criterion."""
    dt: float = param(unit="s", lo=0.0, hi=1.0, lo_open=True, doc="time step of the bed model")
    end: float = param(unit="s", lo=0.0, hi=1e7, lo_open=True, doc="simulated time at which the run stops")

    def check(self):
        if self.end < self.dt:
            yield "time.end", f"= {self.end} is shorter than one step (time.dt = {self.dt})"


@dataclass(frozen=True)
class OutputSection:
    """What the run file records and how often."""
    interval: float = param(1.0, unit="s", lo=0.0, lo_open=True, doc="interval between recorded states")
    checkpoint_interval: float = param(60.0, unit="s", lo=0.0, lo_open=True,
                                       doc="interval between checkpoints")
    profile_times: tuple = param([], unit="s", doc="times of the bed-surface profiles drawn by `plot`")


@dataclass(frozen=True)
class VibrationSection:
    """Vibration of the grate: an eccentric switched on and off by a periodic schedule."""
    law: str = param("none", choices=("none", "eccentric"),
                     doc="'eccentric': a_v = r (2 pi f)^2 sin(2 pi f t') normal to the grate")
    radius: float = param(0.005, unit="m", lo=0.0, hi=0.1, doc="eccentric radius r")
    frequency: float = param(5.0, unit="1/s", lo=0.0, hi=100.0, lo_open=True,
                             doc="eccentric speed f (revolutions per second)")
    period: float = param(60.0, unit="s", lo=0.0, lo_open=True, doc="schedule period")
    on_time: float = param(1.0, unit="s", lo=0.0, lo_open=True, doc="vibration time in each period")
    start: float = param(0.0, unit="s", lo=0.0, doc="time at which the first period begins")
    cycles: int = param(0, lo=0, doc="number of periods with vibration (0: unlimited)")
    exit_ratio: float = param(1.0, unit="-", lo=0.0, hi=1.0,
                              doc="a_v at the grate's exit over a_v at its upper end (linear in between; 1: uniform)")

    def check(self):
        if self.law != "none" and self.on_time > self.period:
            yield "grate.vibration.on_time", (f"= {self.on_time} exceeds grate.vibration.period = "
                                              f"{self.period}: allowed 0 < on_time <= period")


@dataclass(frozen=True)
class GrateSection:
    """The grate: an inclined plate, fixed or vibrating."""
    length: float = param(unit="m", lo=0.0, hi=50.0, lo_open=True, doc="length along the grate")
    width: float = param(unit="m", lo=0.0, hi=50.0, lo_open=True, doc="width across the grate")
    inclination_deg: float = param(unit="deg", lo=0.0, hi=60.0, doc="angle of the grate with the horizontal")
    vibration: VibrationSection = section(VibrationSection)

    @property
    def inclination(self) -> float:
        """Grate angle with the horizontal [rad]."""
        return math.radians(self.inclination_deg)


@dataclass(frozen=True)
class PelletSection:
    """The fuel particles (pellets as equivalent spheres)."""
    diameter: float = param(unit="m", lo=1e-4, hi=0.5, doc="equivalent sphere diameter")
    density: float = param(unit="kg/m3", lo=10.0, hi=5000.0, doc="particle (apparent) density")
    bulk_density: float = param(unit="kg/m3", lo=10.0, hi=5000.0, doc="density of the packed bed")
    surface_friction: float = param(unit="-", lo=0.0, hi=5.0,
                                    doc="dynamic friction mu_d of a particle sliding on the bed (Eq. 3)")
    restitution: float = param(0.0, unit="-", lo=0.0, hi=1.0, hi_open=True,
                               doc="normal restitution of a particle hitting the bed surface")

    @property
    def mass(self) -> float:
        """Mass of one particle [kg]."""
        return self.density * math.pi * self.diameter ** 3 / 6.0

    def check(self):
        if self.bulk_density > self.density:
            yield "pellets.bulk_density", (f"= {self.bulk_density} exceeds pellets.density = "
                                           f"{self.density}: a packed bed is lighter than its particles")


@dataclass(frozen=True)
class FeedSection:
    """Overbed feeding: particles leave a feeder point with a given velocity."""
    rate: float = param(0.0, unit="kg/s", lo=0.0, hi=100.0, doc="mass feed rate (0: no feed)")
    x: float = param(0.03, unit="m", doc="feeder position along the grate, from its upper end")
    height: float = param(0.15, unit="m", doc="feeder height above the grate, normal to it")
    speed: float = param(0.5, unit="m/s", lo=0.0, hi=50.0, doc="speed of the particles leaving the feeder")
    direction_deg: float = param(0.0, unit="deg", lo=-180.0, hi=180.0,
                                 doc="direction of that velocity, from the horizontal (positive up, towards the grate's exit)")
    start: float = param(0.0, unit="s", lo=0.0, doc="feeding starts")
    stop: float = param(1e30, unit="s", lo=0.0, doc="feeding stops")


@dataclass(frozen=True)
class OverbedSection:
    """Gas seen by particles in flight (Eq. 2a, 2b)."""
    gas_density: float = param(1.2, unit="kg/m3", lo=0.0, hi=100.0, doc="rho_G")
    drag_coefficient: float = param(0.44, unit="-", lo=0.0, hi=100.0, doc="C_D")
    gas_velocity: tuple = param([0.0, 0.0], unit="m/s", doc="(horizontal, vertical) gas velocity u_G, v_G")

    def check(self):
        if len(self.gas_velocity) != 2:
            yield "overbed.gas_velocity", f"must have 2 components (horizontal, vertical), got {len(self.gas_velocity)}"


@dataclass(frozen=True)
class InitialBedSection:
    """The bed at t = 0: empty, a layer of uniform thickness, or a wedge."""
    shape: str = param("empty", choices=("empty", "layer", "wedge"), doc="shape of the initial bed")
    length: float = param(0.0, unit="m", lo=0.0, doc="length of the initial bed from the grate's upper end")
    thickness: float = param(0.0, unit="m", lo=0.0, doc="thickness of a 'layer' bed, normal to the grate")
    surface_angle_deg: float = param(0.0, unit="deg", lo=0.0, hi=89.0,
                                     doc="angle of a 'wedge' bed's surface with the horizontal")


@dataclass(frozen=True, kw_only=True)  # kw_only: required `friction` follows defaulted keys
class ContinuumBedSection:
    """The continuum bed of Sousa & Azevedo: elements on a grid along and across the grate."""
    model: str = param("continuum", choices=("continuum",), doc="bed model")
    nx: int = param(50, lo=2, hi=5000, doc="elements along the grate")
    ny: int = param(20, lo=1, hi=2000, doc="elements normal to the grate")
    height: float = param(0.2, unit="m", lo=0.0, hi=20.0, lo_open=True,
                          doc="height of the grid normal to the grate")
    friction: float = param(unit="-", lo=0.0, hi=5.0, doc="friction coefficient mu of Eq. 6a, 6b")
    earth_pressure: float = param(0.5, unit="-", lo=0.0, hi=10.0,
                                  doc="K of the lithostatic pressure gradient kept from Eq. 4 (Jaky's 1 - sin 30 deg; 0: Eq. 5 as printed)")
    initial: InitialBedSection = section(InitialBedSection)


@dataclass(frozen=True)
class SceneSection:
    """What the scene is."""
    name: str = param(doc="short name of the scene")
    description: str = param("", doc="what the scene shows")


@dataclass(frozen=True)
class Scene:
    """A whole scene; built into objects by `scene.build`."""
    scene: SceneSection
    time: TimeSection
    grate: GrateSection
    pellets: PelletSection
    bed: ContinuumBedSection
    output: OutputSection = section(OutputSection)
    feed: FeedSection = section(FeedSection)
    overbed: OverbedSection = section(OverbedSection)

    def check(self):
        """Cross-section consistency: (key path, message) pairs, empty if consistent."""
        g, b, f, ini = self.grate, self.bed, self.feed, self.bed.initial
        dx = g.length / b.nx
        if ini.shape != "empty" and not 0.0 < ini.length <= g.length:
            yield "bed.initial.length", (f"= {ini.length} must be > 0 and not longer than the grate "
                                         f"(grate.length = {g.length})")
        if ini.shape == "layer" and not 0.0 < ini.thickness <= b.height:
            yield "bed.initial.thickness", f"= {ini.thickness}: allowed 0 < thickness <= bed.height = {b.height}"
        if ini.shape == "wedge":
            rel = ini.surface_angle_deg - g.inclination_deg
            if rel <= 0.0:
                yield "bed.initial.surface_angle_deg", (
                    f"= {ini.surface_angle_deg} must exceed grate.inclination_deg = {g.inclination_deg} "
                    "(a wedge thins towards the exit)")
            elif ini.length * math.tan(math.radians(rel)) > b.height:
                yield "bed.initial.surface_angle_deg", (
                    f"= {ini.surface_angle_deg}: the wedge is {ini.length * math.tan(math.radians(rel)):.3g} m "
                    f"thick at the inlet, more than bed.height = {b.height}")
        if f.rate > 0.0:
            if not 0.0 <= f.x <= g.length:
                yield "feed.x", f"= {f.x}: the feed point is outside the domain, allowed 0 <= x <= grate.length = {g.length}"
            if not 0.0 < f.height <= b.height:
                yield "feed.height", f"= {f.height}: the feed point is outside the domain, allowed 0 < height <= bed.height = {b.height}"
            if f.stop <= f.start:
                yield "feed.stop", f"= {f.stop} must be later than feed.start = {f.start}"
        if self.pellets.diameter > min(dx, b.height / b.ny) * 4:
            yield "pellets.diameter", (f"= {self.pellets.diameter} is more than 4 elements wide (element "
                                       f"{dx:.3g} x {b.height / b.ny:.3g} m): refine less or use the DEM")
        v = g.vibration
        if v.law != "none" and self.time.dt > 1.0 / (8.0 * v.frequency):
            yield "time.dt", (f"= {self.time.dt} resolves the vibration at {v.frequency} rps with fewer than "
                              f"8 steps per revolution: allowed dt <= {1.0 / (8.0 * v.frequency):.4g}")
        if self.output.interval < self.time.dt:
            yield "output.interval", f"= {self.output.interval} is shorter than time.dt = {self.time.dt}"
        for sub in (self.time, g.vibration, self.pellets, self.overbed):
            yield from sub.check()
