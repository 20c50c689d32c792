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
import re
from dataclasses import dataclass

from .conversion_schema import BedConversionSection, FuelSection, ParticleSection
from .coupling_schema import CouplingSection
from .freeboard_schema import FreeboardSection
from .materials import MATERIAL_SETS
from .params import param, section


@dataclass(frozen=True, kw_only=True)
class TimeSection:
    """Time stepping and the stop criterion."""
    dt: float = param(0.0, unit="s", lo=0.0, hi=1.0,
                      doc="time step of the bed model (DEM: 0 = bed.dt_safety times the shortest contact time)")
    end: float = param(unit="s", lo=0.0, hi=1e7, lo_open=True, doc="simulated time at which the run stops")

    def check(self):
        if self.end < self.dt:
            yield "time.end", f"= {self.end} is shorter than one step (time.dt = {self.dt})"


@dataclass(frozen=True, kw_only=True)
class ContactSection:
    """Contact law of one kind of pair (dissertation Eq. 4-4 to 4-13; Table 4-3)."""
    stiffness: float = param(unit="N/m", lo=0.0, hi=1e12, lo_open=True, doc="normal spring k_n (Eq. 4-6)")
    restitution: float = param(unit="-", lo=0.0, hi=1.0, lo_open=True,
                               doc="normal restitution e_n; each pair's damping follows from it and the pair's mass (Eq. 4-12)")
    friction: float = param(unit="-", lo=0.0, hi=10.0, doc="Coulomb coefficient mu (Eq. 4-9)")
    tangential_ratio: float = param(2.0 / 7.0, unit="-", lo=0.0, hi=2.0,
                                    doc="kappa of Eq. 4-10: k_t = kappa k_n / (1 + (ln e_n / pi)^2)")
    tangential_stiffness: float = param(0.0, unit="N/m", lo=0.0, hi=1e12,
                                        doc="k_t given directly (0: from tangential_ratio by Eq. 4-10)")
    tangential_damping: float = param(0.0, unit="-", lo=0.0, hi=10.0,
                                      doc="tangential dashpot as a fraction of the pair's normal one")
    rolling_friction: float = param(0.0, unit="-", lo=0.0, hi=1.0,
                                    doc="rolling resistance mu_r (elastic-plastic spring; 0: none)")


@dataclass(frozen=True, kw_only=True)
class DemParticlesSection:
    """The DEM particles: density, size distribution, shape."""
    density: float = param(unit="kg/m3", lo=1.0, hi=20000.0, doc="particle density")
    diameters: tuple = param(unit="m", doc="diameters of the size classes")
    fractions: tuple = param(unit="-", doc="share of each size class (by fraction_basis)")
    fraction_basis: str = param("number", choices=("number", "mass"), doc="what the fractions count")
    shape: str = param("sphere", choices=("sphere", "disc"),
                       doc="mass and inertia of spheres moving in the plane, or of discs")
    thickness: float = param(0.0, unit="m", lo=0.0, doc="disc thickness (shape = 'disc')")

    def check(self, prefix="bed.particles"):
        if not self.diameters or len(self.fractions) != len(self.diameters):
            yield f"{prefix}.fractions", (f"has {len(self.fractions)} values for {len(self.diameters)} "
                                          "diameters: give one per diameter")
        elif min(self.diameters) <= 0.0 or min(self.fractions) < 0.0 or sum(self.fractions) <= 0.0:
            yield f"{prefix}.diameters", "diameters must be > 0 and fractions >= 0, not all zero"
        if self.shape == "disc" and self.thickness <= 0.0:
            yield f"{prefix}.thickness", "= 0: discs need a thickness > 0"


@dataclass(frozen=True, kw_only=True)
class ContainerSection:
    """The DEM domain: a box with a floor and side walls (grates come as walls of their own)."""
    length: float = param(unit="m", lo=0.0, hi=100.0, lo_open=True, doc="inner width of the box (x)")
    height: float = param(unit="m", lo=0.0, hi=100.0, lo_open=True,
                          doc="height of the domain (y); a particle above it or outside the box leaves")
    walls: str = param("closed", choices=("closed", "floor", "none"),
                       doc="floor and both sides, the floor only (particles leave over the sides), or no walls")


@dataclass(frozen=True, kw_only=True)
class WallSection:
    """One wall of the DEM domain ([[bed.walls]]): a segment or a circle and its motion law."""
    shape: str = param("segment", choices=("segment", "circle"), doc="a line segment, or a circle (a roll)")
    points: tuple = param(unit="m", doc="segment: (x0, y0, x1, y1); circle: (x, y, radius), at t = 0")
    law: str = param("fixed", choices=("fixed", "translate", "oscillate", "stroke", "rotate"),
                     doc="motion law (bed/dem/walls.py)")
    velocity: tuple = param([0.0, 0.0], unit="m/s", doc="translate: (vx, vy)")
    amplitude: tuple = param([0.0, 0.0], unit="m", doc="oscillate: displacement amplitude (ax, ay)")
    frequency: float = param(0.0, unit="1/s", lo=0.0, doc="oscillate: frequency")
    phase: float = param(0.0, unit="rad", doc="oscillate: phase")
    direction: tuple = param([1.0, 0.0], unit="-", doc="stroke: direction of the forward stroke")
    length: float = param(0.0, unit="m", lo=0.0, doc="stroke: length")
    v_forward: float = param(0.0, unit="m/s", lo=0.0, doc="stroke: forward speed")
    v_return: float = param(0.0, unit="m/s", lo=0.0, doc="stroke: return speed")
    dwell: float = param(0.0, unit="s", lo=0.0, doc="stroke: rest at each end")
    pivot: tuple = param([0.0, 0.0], unit="m", doc="rotate: centre of rotation (px, py)")
    omega: float = param(0.0, unit="rad/s", doc="rotate: angular velocity (counter-clockwise > 0)")

    def check(self, key):
        n = {"segment": 4, "circle": 3}[self.shape]
        if len(self.points) != n:
            yield f"{key}.points", f"has {len(self.points)} values: a {self.shape} needs {n}"
        elif self.shape == "segment" and self.points[:2] == self.points[2:]:
            yield f"{key}.points", "the segment has no length"
        elif self.shape == "circle" and self.points[2] <= 0.0:
            yield f"{key}.points", f"circle radius {self.points[2]}: must be > 0"
        pairs = ("velocity", "amplitude", "direction", "pivot")
        for name in pairs:
            if len(getattr(self, name)) != 2:
                yield f"{key}.{name}", f"must have 2 components, got {len(getattr(self, name))}"
        if self.law == "oscillate" and self.frequency <= 0.0:
            yield f"{key}.frequency", "= 0: an oscillating wall needs a frequency > 0"
        if self.law == "stroke" and (self.length <= 0.0 or self.v_forward <= 0.0 or self.v_return <= 0.0):
            yield f"{key}.length", "a stroke needs length, v_forward and v_return > 0"


@dataclass(frozen=True, kw_only=True)
class RollerGrateSection:
    """The roller grate (Duesseldorf) of the dissertation's section 4-2 (bed/grates/roller.py)."""
    type: str = param("roller", choices=("roller",), doc="grate type")
    origin: tuple = param(unit="m", doc="centre of the first roll (x, y) in the domain")
    rolls: int = param(6, lo=1, hi=100, doc="number of rolls")
    radius: float = param(0.455, unit="m", lo=0.0, lo_open=True, doc="roll radius R")
    gap: float = param(0.227, unit="m", lo=0.0, lo_open=True, doc="gap b between neighbouring rolls")
    declination_deg: float = param(16.0, unit="deg", lo=0.0, hi=60.0, doc="declination of the roll line")
    last_declination_deg: float = param(8.0, unit="deg", lo=0.0, hi=60.0, doc="declination between the last two rolls")
    omega: float = param(0.02, unit="rad/s", lo=0.0, hi=10.0, doc="angular velocity of rolls 2.. (Table 4-1, read as rad/s)")
    first_omega: float = param(0.025, unit="rad/s", lo=0.0, hi=10.0, doc="angular velocity of roll 1 (Table 4-1)")
    bars: int = param(0, lo=0, hi=64, doc="radial bars on each roll (0: smooth rolls)")
    bar_height: float = param(0.0, unit="m", lo=0.0, doc="height of the bars")
    void_floor: bool = param(True, doc="close each gap with a level floor (the bed fills the voids)")
    void_depth: float = param(0.0, unit="m", lo=0.0, doc="depth of that floor below the downstream roll's top (0: the roll radius)")
    back_height: float = param(1.0, unit="m", lo=0.0, lo_open=True, doc="height of the back wall at the feed end")

    def build(self):
        from ..bed.grates.roller import roller_grate
        return roller_grate(self.rolls, self.radius, self.gap, self.declination_deg, self.last_declination_deg,
                            self.omega, self.first_omega, self.bars, self.bar_height, self.back_height,
                            self.void_floor, *self.origin, void_depth=self.void_depth or None)[0]


@dataclass(frozen=True, kw_only=True)
class BarGrateSection:
    """A reciprocating bar grate (bed/grates/bars.py): the dissertation's reverse-acting grate by default."""
    type: str = param("reverse_acting", choices=("reverse_acting", "forward_acting"),
                      doc="stroke against the bed's travel (Martin) or with it (Von Roll type)")
    origin: tuple = param(unit="m", doc="feed end of the grate line (x, y) in the domain")
    length: float = param(7.0, unit="m", lo=0.0, lo_open=True, doc="grate length along its line")
    bars: int = param(15, lo=1, hi=200, doc="number of bars")
    inclination_deg: float = param(26.0, unit="deg", lo=0.0, hi=60.0, doc="inclination of the grate line")
    face_angle_deg: float = param(13.0, unit="deg", lo=0.0, hi=60.0, doc="angle of each bar's face to the grate line")
    moving: tuple = param([2, 4, 6, 8, 10, 12, 14], unit="-", doc="numbers of the moving bars (1 at the feed end; Table 4-5)")
    speeds: tuple = param([0.011, 0.011, 0.010, 0.010, 0.010, 0.005, 0.005], unit="m/s",
                          doc="stroke speed of each moving bar (Table 4-5)")
    stroke: float = param(0.42, unit="m", lo=0.0, lo_open=True, doc="stroke length")
    strokes_per_hour: float = param(12.0, unit="1/h", lo=0.0, lo_open=True, hi=3600.0, doc="double strokes per hour (10-50)")
    back_height: float = param(1.0, unit="m", lo=0.0, lo_open=True, doc="height of the back wall at the feed end")

    def build(self):
        from ..bed.grates.bars import bar_grate
        return bar_grate(self.length, self.bars, self.inclination_deg, self.face_angle_deg,
                         tuple(int(b) for b in self.moving), self.speeds, self.stroke, self.strokes_per_hour,
                         "reverse" if self.type == "reverse_acting" else "forward", back_height=self.back_height,
                         x0=self.origin[0], y0=self.origin[1])[0]


@dataclass(frozen=True, kw_only=True)
class VibratingGrateSection:
    """The lab rig's vibrating plate (Sousa & Azevedo) on the DEM (bed/grates/vibrating.py)."""
    type: str = param("vibrating", choices=("vibrating",), doc="grate type")
    origin: tuple = param(unit="m", doc="upper end of the plate (x, y) in the domain")
    length: float = param(0.5, unit="m", lo=0.0, lo_open=True, doc="plate length")
    inclination_deg: float = param(20.0, unit="deg", lo=0.0, hi=60.0, doc="plate inclination")
    radius: float = param(0.005, unit="m", lo=0.0, hi=0.1, doc="eccentric radius (0: a still plate)")
    frequency: float = param(5.0, unit="1/s", lo=0.0, lo_open=True, hi=100.0, doc="eccentric speed (rev/s)")
    period: float = param(60.0, unit="s", lo=0.0, lo_open=True, doc="schedule period")
    on_time: float = param(1.0, unit="s", lo=0.0, lo_open=True, doc="vibration time in each period")
    start: float = param(0.0, unit="s", lo=0.0, doc="time at which the first period begins")
    cycles: int = param(0, lo=0, doc="number of periods with vibration (0: unlimited)")
    back_height: float = param(0.3, unit="m", lo=0.0, lo_open=True, doc="height of the back wall")

    def build(self):
        from ..bed.grates.vibrating import vibrating_plate
        return vibrating_plate(self.length, self.inclination_deg, self.radius, self.frequency, self.period,
                               self.on_time, self.start, self.cycles, self.back_height, *self.origin)


@dataclass(frozen=True)
class DemInitialSection:
    """The DEM bed at t = 0: empty, particles on a jittered square lattice, or a bed on the walls."""
    shape: str = param("empty", choices=("empty", "lattice", "bed"),
                       doc="initial particles ('bed': rows of `thickness` on the walls over x = region)")
    region: tuple = param([0.0, 0.0], unit="m", doc="'bed': from x0 to x1 along the domain")
    thickness: float = param(0.0, unit="m", lo=0.0, doc="'bed': height of the fill above the walls")
    follow: float = param(0.0, unit="m", lo=0.0,
                          doc="'bed': fill to thickness above the highest wall within +-follow (0: the wall under each particle)")
    settle: float = param(0.0, unit="s", lo=0.0,
                          doc="'bed' or 'lattice': preparation before t = 0: the particles settle on the walls held still, speeds capped at settle_speed")
    settle_speed: float = param(0.1, unit="m/s", lo=0.0, lo_open=True, doc="speed cap of the preparation")
    columns: int = param(1, lo=1, hi=100000, doc="lattice columns")
    rows: int = param(1, lo=1, hi=100000, doc="lattice rows")
    spacing: float = param(0.01, unit="m", lo=0.0, lo_open=True, doc="lattice spacing")
    origin: tuple = param([0.0, 0.0], unit="m", doc="centre of the first particle (x, y)")
    jitter: float = param(0.0, unit="m", lo=0.0, doc="uniform random offset of each centre, up to this in x and y")
    seed: int = param(0, lo=0, doc="random seed of sizes and offsets")


@dataclass(frozen=True, kw_only=True)
class FeederSection:
    """A DEM feeder: particles of the size distribution inserted at a mass rate into a region."""
    rate: float = param(0.0, unit="kg/s", lo=0.0, hi=1e4, doc="mass feed rate of the slice (0: none, or from plant_rate)")
    plant_rate: float = param(0.0, unit="kg/s", lo=0.0, hi=1e4,
                              doc="a plant's feed rate, scaled to the slice by volume: rate = plant_rate / plant_bulk_density x bulk_density x slice_thickness / plant_width")
    plant_bulk_density: float = param(173.2, unit="kg/m3", lo=1.0, doc="bulk density of the plant's fuel (MSW: 173.2, Tchobanoglous et al. 1993)")
    plant_width: float = param(1.0, unit="m", lo=0.0, lo_open=True, doc="width of the plant's grate")
    slice_thickness: float = param(0.0, unit="m", lo=0.0, doc="thickness of the simulated slice (for plant_rate)")
    bulk_density: float = param(0.0, unit="kg/m3", lo=0.0, doc="bulk density of the simulated bed (for plant_rate)")
    region: tuple = param([0.0, 0.0, 0.0, 0.0], unit="m", doc="insertion region (x0, y0, x1, y1)")
    speed: tuple = param([0.0, 0.0], unit="m/s", doc="velocity of the inserted particles (vx, vy)")
    interval: float = param(0.01, unit="s", lo=0.0, lo_open=True, doc="time between insertions")
    start: float = param(0.0, unit="s", lo=0.0, doc="feeding starts")
    stop: float = param(1e30, unit="s", lo=0.0, doc="feeding stops")
    seed: int = param(1, lo=0, doc="random seed of sizes and positions")

    @property
    def slice_rate(self) -> float:
        """The feed rate of the slice [kg/s]: `rate`, or the plant's by volume per width."""
        if self.plant_rate > 0.0:
            return self.plant_rate / self.plant_bulk_density * self.bulk_density * self.slice_thickness / self.plant_width
        return self.rate


@dataclass(frozen=True)
class MixingSection:
    """The mixing measures recorded at each output time (bed/mixing.py, Eq. 4-14 to 4-29)."""
    r_v: float = param(0.0, unit="m", lo=0.0, doc="radius r_V of the local mean velocity, Eq. 4-15 (0: 1.5 largest diameters)")
    bin_width: float = param(0.0, unit="m", lo=0.0, doc="window dx of Eq. 4-20 and 4-25 (0: two largest diameters)")
    x1: float = param(0.0, unit="m", lo=0.0, doc="start of the region of the class depths, Eq. 4-28")
    x2: float = param(1e30, unit="m", lo=0.0, doc="end of that region (beyond the domain: its end)")


@dataclass(frozen=True)
class FluidSection:
    """A surrounding fluid: buoyancy and drag on every particle (dissertation section 4.1)."""
    density: float = param(0.0, unit="kg/m3", lo=0.0, hi=20000.0, doc="fluid density (0: none)")
    velocity: tuple = param([0.0, 0.0], unit="m/s", doc="fluid velocity (u, v)")
    drag_coefficient: float = param(0.44, unit="-", lo=0.0, hi=100.0, doc="C_D of F = 1/2 rho C_D pi r^2 |u - v| (u - v)")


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
    conversion: BedConversionSection | None = param(None, doc="[bed.conversion] (with a [fuel]): the elements' particles convert")


@dataclass(frozen=True, kw_only=True)
class DemBedSection:
    """The soft-sphere DEM bed of the dissertation (section 4.1): particles, contacts, walls."""
    model: str = param("dem", choices=("dem",), doc="bed model")
    material: str = param("custom", choices=("custom", *MATERIAL_SETS),
                          doc="a named material set (particles and contacts), or 'custom' (give the three tables)")
    particles: DemParticlesSection | None = param(None, doc="[bed.particles]")
    particle_particle: ContactSection | None = param(None, doc="[bed.particle_particle]")
    particle_wall: ContactSection | None = param(None, doc="[bed.particle_wall]")
    container: ContainerSection = param(doc="[bed.container]")
    dt_safety: float = param(0.02, unit="-", lo=0.0, hi=0.2, lo_open=True,
                             doc="dt as a fraction of the shortest contact time t_n (Eq. 4-13) when time.dt = 0")
    skin: float = param(0.0, unit="m", lo=0.0, doc="neighbour-list skin (0: 0.4 of the smallest radius)")
    parallel: bool = param(False, doc="threaded force loop (repeatable for a given thread count; serial mode is bit for bit)")
    gravity: tuple = param([0.0, -9.81], unit="m/s2", doc="gravity (gx, gy)")
    walls: tuple[WallSection, ...] = param([], doc="[[bed.walls]]: walls beside the container's")
    grate: RollerGrateSection | BarGrateSection | VibratingGrateSection | None = param(None, doc="[bed.grate]")
    initial: DemInitialSection = section(DemInitialSection)
    feeder: FeederSection = section(FeederSection)
    fluid: FluidSection = section(FluidSection)
    mixing: MixingSection = section(MixingSection)
    conversion: BedConversionSection | None = param(None, doc="[bed.conversion] (with a [fuel]): the particles convert")

    NAMED = ("particles", "particle_particle", "particle_wall")

    def materials(self):
        """(particles, particle_particle, particle_wall): the named set's sections (scene/materials.py),
        or the scene's own tables with material = 'custom'."""
        if self.material == "custom":
            return self.particles, self.particle_particle, self.particle_wall
        named = MATERIAL_SETS[self.material]
        return (DemParticlesSection(**named["particles"]), ContactSection(**named["particle_particle"]),
                ContactSection(**named["particle_wall"]))

    def check(self):
        for name in self.NAMED:
            given = getattr(self, name) is not None
            if self.material == "custom" and not given:
                yield f"bed.{name}", f"missing required table [bed.{name}] (bed.material = 'custom')"
            elif self.material != "custom" and given:
                yield f"bed.{name}", (f"given with bed.material = {self.material!r}, which sets it: remove "
                                      "the table, or set bed.material = 'custom'")
        if self.particles is not None:
            yield from self.particles.check()
        f, c = self.feeder, self.container
        if f.plant_rate > 0.0 and (f.rate > 0.0 or f.slice_thickness <= 0.0 or f.bulk_density <= 0.0):
            yield "bed.feeder.plant_rate", ("give either rate or plant_rate, and with plant_rate the "
                                            "slice_thickness and bulk_density (both > 0)")
        if f.slice_rate > 0.0:
            x0, y0, x1, y1 = (f.region + (0.0,) * 4)[:4]
            if len(f.region) != 4 or not (0.0 <= x0 < x1 <= c.length and 0.0 <= y0 < y1 <= c.height):
                yield "bed.feeder.region", (f"= {list(f.region)}: the feed region (x0, y0, x1, y1) must lie "
                                            f"inside the domain 0..{c.length} x 0..{c.height} m")
            elif self.particles is not None or self.material != "custom":
                yield from self._check_feeder_room(x1 - x0, y1 - y0)
            if f.stop <= f.start:
                yield "bed.feeder.stop", f"= {f.stop} must be later than bed.feeder.start = {f.start}"
        if len(self.gravity) != 2:
            yield "bed.gravity", f"must have 2 components (gx, gy), got {len(self.gravity)}"
        for k, wall in enumerate(self.walls):
            yield from wall.check(f"bed.walls[{k}]")
        yield from self._check_grate()
        yield from self._check_lattice()
        if self.conversion is not None:
            yield from self.conversion.check(self.container.length)
            yield from self._check_frozen()

    def _check_frozen(self):
        """'frozen' mechanics hold the settled bed still: nothing may move or arrive."""
        why = ("a [bed.grate]" if self.grate is not None else
               "a feeder" if self.feeder.slice_rate > 0.0 or self.feeder.plant_rate > 0.0 else
               "moving [[bed.walls]]" if any(w.law != "fixed" for w in self.walls) else None)
        if self.conversion.mechanics == "frozen" and why:
            yield "bed.conversion.mechanics", (f"= 'frozen' holds the settled bed still, but the scene has {why}: "
                                               "a fixed bed only; allowed for it: 'moving'")

    def _check_feeder_room(self, width, height):
        """The feed region holds the largest particle, and the particles due at each insertion
        (rate x interval over the mean mass) fit in it at the area fraction 0.5 that random
        insertion reaches with room to spare (it jams near 0.55): else the feeder falls behind
        its rate from the start."""
        from ..bed.dem.materials import particle_mass
        particles, f = self.materials()[0], self.feeder
        d = max(particles.diameters)
        if min(width, height) < d:
            yield "bed.feeder.region", (f"= {list(f.region)}: {width:.4g} x {height:.4g} m cannot hold the largest "
                                        f"particle ({d} m): enlarge it")
            return
        p = [fr / particle_mass(particles, di) if particles.fraction_basis == "mass" else fr
             for fr, di in zip(particles.fractions, particles.diameters)]
        if sum(p) <= 0.0:
            return
        mass = sum(pi * particle_mass(particles, di) for pi, di in zip(p, particles.diameters)) / sum(p)
        area = sum(pi * math.pi * di * di / 4.0 for pi, di in zip(p, particles.diameters)) / sum(p)
        due, room = f.slice_rate * f.interval / mass, max(1.0, 0.5 * width * height / area)   # one fits: checked above
        if due > room:
            yield "bed.feeder.interval", (f"= {f.interval}: {due:.3g} particles are due at each insertion "
                                          f"(rate x interval), the region holds about {room:.3g}: insert more often "
                                          "or enlarge bed.feeder.region")

    def _check_grate(self):
        """The grate's builder accepts it and its walls lie inside the domain."""
        if self.grate is None:
            return
        if len(self.grate.origin) != 2:
            yield "bed.grate.origin", f"must have 2 components (x, y), got {len(self.grate.origin)}"
            return
        try:
            walls = self.grate.build()
        except ValueError as e:
            yield "bed.grate", str(e)
            return
        c = self.container
        for w in walls:
            ax, ay, bx, by = w.geometry
            pts = [(ax, ay), (bx, by)] if w.kind == 0 else [(ax - bx, ay - bx), (ax + bx, ay + bx)]
            if any(not (0.0 <= px <= c.length and 0.0 <= py <= c.height) for px, py in pts):
                yield "bed.grate.origin", (f"the grate reaches ({min(p[0] for p in pts):.3g}..{max(p[0] for p in pts):.3g}, "
                                           f"{min(p[1] for p in pts):.3g}..{max(p[1] for p in pts):.3g}) m, outside the "
                                           f"domain 0..{c.length} x 0..{c.height} m: move its origin or enlarge [bed.container]")
                return

    def _check_lattice(self):
        """The initial lattice lies inside the box, and its particles cannot overlap."""
        ini, c = self.initial, self.container
        if ini.shape == "bed" and (len(ini.region) != 2 or not 0.0 <= ini.region[0] < ini.region[1] <= c.length
                                   or ini.thickness <= 0.0):
            yield "bed.initial.region", (f"= {list(ini.region)} with thickness {ini.thickness}: a bed needs "
                                         f"0 <= x0 < x1 <= {c.length} m and a thickness > 0")
        if ini.shape != "lattice":
            return
        particles = self.materials()[0]
        if particles is None or not particles.diameters or len(ini.origin) != 2:
            return
        d = max(particles.diameters)
        if ini.spacing < d + 2.0 * ini.jitter:
            yield "bed.initial.spacing", (f"= {ini.spacing} is less than the largest diameter {d} plus twice "
                                          f"the jitter {ini.jitter}: lattice particles would overlap")
        x0, y0 = ini.origin
        x1, y1 = x0 + (ini.columns - 1) * ini.spacing, y0 + (ini.rows - 1) * ini.spacing
        r = 0.5 * d + ini.jitter
        if x0 - r < 0.0 or y0 - r < 0.0 or x1 + r > c.length or y1 + r > c.height:
            yield "bed.initial.columns", (f"the lattice spans x {x0 - r:.4g}..{x1 + r:.4g} m, y {y0 - r:.4g}.."
                                          f"{y1 + r:.4g} m: outside the domain 0..{c.length} x 0..{c.height} m")


@dataclass(frozen=True)
class SceneSection:
    """What the scene is."""
    name: str = param(doc="short name of the scene")
    description: str = param("", doc="what the scene shows")


@dataclass(frozen=True)
class Scene:
    """A whole scene; built into objects by `scene.build`."""
    scene: SceneSection
    time: TimeSection | None = None
    bed: ContinuumBedSection | DemBedSection | None = None
    freeboard: FreeboardSection | None = None
    coupling: CouplingSection | None = None
    grate: GrateSection | None = None
    pellets: PelletSection | None = None
    output: OutputSection = section(OutputSection)
    feed: FeedSection = section(FeedSection)
    overbed: OverbedSection = section(OverbedSection)
    fuel: FuelSection | None = None
    particle: ParticleSection | None = None

    def check(self):
        """Cross-section consistency: (key path, message) pairs, empty if consistent."""
        if not re.fullmatch(r"[A-Za-z0-9_.+-]{1,80}", self.scene.name) or self.scene.name.startswith("."):
            yield "scene.name", (f"= {self.scene.name!r}: a name of 1 to 80 letters, digits and _ . + - (it names "
                                 "the run's files), not starting with a dot")
            return
        if self.particle is not None:
            yield from self._check_particle()
            return
        if self.bed is None and self.freeboard is None:
            yield "bed", ("missing required table [bed], [freeboard] or [particle]: a scene runs a bed, a freeboard, "
                          "(coupled) both, or a single particle")
            return
        if self.freeboard is not None and self.bed is not None:
            yield from self._check_coupled()
            return
        if self.coupling is not None:
            yield "coupling", "[coupling] couples a [bed] with a [freeboard]: this scene has only one of them; remove it"
            return
        if self.freeboard is not None:
            yield from self.freeboard.check()
            return
        yield from self._check_bed()

    def _check_coupled(self):
        """A bed and a freeboard coupled: [coupling], a converting bed on the freeboard's mechanism."""
        if self.coupling is None:
            yield "coupling", ("missing required table [coupling]: a scene with both [bed] and [freeboard] is a "
                               "coupled run (its interval at least)")
            return
        if getattr(self.bed, "conversion", None) is None:
            yield "bed.conversion", "missing: a coupled bed must convert (it gives the freeboard its gas)"
            return
        if self.bed.conversion.mechanism != self.freeboard.gas.mechanism:
            yield "freeboard.gas.mechanism", (f"= {self.freeboard.gas.mechanism!r}, the bed's gas is of "
                                              f"bed.conversion.mechanism = {self.bed.conversion.mechanism!r}: "
                                              "a coupled scene needs one mechanism for both")
            return
        yield from self.freeboard.check(coupled=True)
        yield from self._check_bed()
        if self.time is not None:
            yield from self.coupling.check(self.time)

    def _check_bed(self):
        if self.time is None:
            yield "time", "missing required table [time]: a bed scene needs its time step and end"
            return
        yield from self.time.check()
        if self.output.interval < self.time.dt:
            yield "output.interval", f"= {self.output.interval} is shorter than time.dt = {self.time.dt}"
        if isinstance(self.bed, DemBedSection):
            yield from self.bed.check()
            yield from dem_time_step_check(self)
            if self.bed.conversion is not None:
                if self.fuel is None:
                    yield "fuel", "missing required table [fuel] (bed.conversion: the particles' fuel)"
                else:
                    yield from self.fuel.check()
            return
        for name in ("grate", "pellets"):
            if getattr(self, name) is None:
                yield name, f"missing required table [{name}] (bed.model = 'continuum')"
                return
        if self.time.dt <= 0.0:
            yield "time.dt", "= 0 (or missing): the continuum bed needs a time step time.dt > 0"
            return
        yield from self._check_continuum()

    def _check_particle(self):
        for name in ("bed", "freeboard", "coupling"):
            if getattr(self, name) is not None:
                yield name, f"a [particle] scene runs one particle in a given gas: remove [{name}]"
                return
        if self.fuel is None:
            yield "fuel", "missing required table [fuel] (the particle's fuel)"
            return
        if self.time is None or self.time.dt <= 0.0:
            yield "time.dt", "missing or 0: a particle scene needs its conversion step time.dt > 0"
            return
        yield from self.time.check()
        if self.output.interval < self.time.dt:
            yield "output.interval", f"= {self.output.interval} is shorter than time.dt = {self.time.dt}"
        yield from self.fuel.check()

    def _check_continuum(self):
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
        for sub in (g.vibration, self.pellets, self.overbed):
            yield from sub.check()
        if b.conversion is not None:
            yield from self._check_continuum_conversion()

    def _check_continuum_conversion(self):
        c = self.bed.conversion
        if self.fuel is None:
            yield "fuel", "missing required table [fuel] (bed.conversion: the particles' fuel)"
            return
        yield from self.fuel.check()
        yield from c.check(self.grate.length)
        if c.dt < self.time.dt:
            yield "bed.conversion.dt", f"= {c.dt} is shorter than time.dt = {self.time.dt}: allowed a whole number of steps"
        if c.model == "shells":
            yield "bed.conversion.model", ("= 'shells': the continuum bed's elements are mixtures of packets, their "
                                           "particle lumped (bed/continuum/burning.py); allowed: 'auto', 'lumped'")
        dem_only = {"mass_floor": 0.1, "columns": 1, "gas_cell": 0.02, "depth": 0.0, "coarse_grain": 1.0}   # (mechanics: it moves)
        for key, default in dem_only.items():
            if getattr(c, key) != default:
                yield f"bed.conversion.{key}", ("applies to the DEM only: the continuum bed's gas cells are its "
                                                "elements, its slice the grate's width, its mechanics its own; remove it")


def dem_time_step_check(scene):
    """time.dt of a DEM scene against the stability limit t_n / 5 of its stiffest, lightest pair
    (of a burning moving bed: at bed.conversion.mass_floor of the fresh mass)."""
    from ..bed.dem.materials import shortest_burning_contact_time
    if scene.time.dt <= 0.0:
        return
    t_n = shortest_burning_contact_time(*scene.bed.materials(), scene.bed.conversion)
    if scene.time.dt > 0.2 * t_n:
        light = " at bed.conversion.mass_floor of their mass" if scene.bed.conversion is not None and \
            scene.bed.conversion.mechanics == "moving" else ""
        yield "time.dt", (f"= {scene.time.dt:.3g} s exceeds the stability limit of the contacts{light}: allowed "
                          f"dt <= t_n / 5 = {0.2 * t_n:.3g} s (Eq. 4-13; 0 picks bed.dt_safety x t_n)")
