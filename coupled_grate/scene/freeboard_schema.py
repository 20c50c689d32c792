"""The scene schema of the freeboard (the gas space above the bed): `[freeboard]` and its tables.

Like `schema.py`: frozen dataclasses whose fields carry unit, range or choices and meaning; angles
in degrees (keys ending in `_deg`), everything else SI. Compositions are strings of mass or mole
fractions in Cantera's form ("O2:0.23, N2:0.77"), checked against the mechanism when the scene is
built (the mechanism's species are known only then).
"""
from __future__ import annotations

from dataclasses import dataclass

from ..chemistry.gas import NAMES as MECHANISM_NAMES
from .params import param, section

SIDES = ("left", "right", "bottom", "top")
WALL_SIDES = ("left", "right", "top")             # the bottom is the bed


@dataclass(frozen=True, kw_only=True)
class OutlineVertexSection:
    """A corner of the furnace outline above the grate (counter-clockwise from the ash end)."""
    x: float = param(unit="m", lo=-100.0, hi=200.0, doc="along the grate from its feed end")
    y: float = param(unit="m", lo=0.0, hi=200.0, lo_open=True, doc="above the grate")
    side: str = param(choices=WALL_SIDES, doc="the wall from this corner to the next (the last one's down to the feed end: left)")


@dataclass(frozen=True, kw_only=True)
class FurnaceSection:
    """The furnace: a rectangle along the grate (x) and up (y) in nx x ny cells, or an outline
    (throat, nose, inclined walls) meshed in triangles by gmsh."""
    length: float = param(unit="m", lo=0.0, hi=100.0, lo_open=True, doc="length along the grate (x)")
    height: float = param(0.0, unit="m", lo=0.0, hi=100.0,
                          doc="height above the bed (y) of the rectangle (with an outline: its top, from the outline)")
    depth: float = param(unit="m", lo=0.0, hi=100.0, lo_open=True,
                         doc="furnace width across the slice: turns per-metre rates into plant rates")
    nx: int = param(0, lo=0, hi=100_000, doc="cells along x (the rectangle)")
    ny: int = param(0, lo=0, hi=100_000, doc="cells along y (the rectangle)")
    outline: tuple[OutlineVertexSection, ...] = param(
        [], doc="[[freeboard.furnace.outline]]: the corners after the grate's ends (0, 0), (length, 0), "
                "counter-clockwise; the edge from (length, 0) to the first corner is the right wall (none: the rectangle)")
    cell_size: float = param(0.0, unit="m", lo=0.0, hi=100.0, doc="target cell edge of the outline's triangles")
    pressure: float = param(101325.0, unit="Pa", lo=1e3, hi=1e7, doc="furnace pressure")

    def _outline(self):
        """(points, edge sides) of the outline (freeboard/mesh.py's outline_points)."""
        from ..freeboard.mesh import outline_points
        return outline_points(self.length, [(v.x, v.y) for v in self.outline], [v.side for v in self.outline])

    def check(self, prefix="freeboard.furnace"):
        if self.outline:
            from ..freeboard.mesh import outline_problem, polygon_area
            points, edge_sides = self._outline()
            problem = outline_problem(points, edge_sides)
            if problem:
                yield f"{prefix}.outline", problem
            top = max(v.y for v in self.outline)
            if self.height and abs(self.height - top) > 1e-9 * top:
                yield f"{prefix}.height", f"= {self.height} differs from the outline's top {top}: leave it out or match it"
            if not 0.0 < self.cell_size:
                yield f"{prefix}.cell_size", "is 0 with an outline: give the triangles' edge length [m]"
            elif self.cell_size > 0.25 * min(self.length, top):
                yield f"{prefix}.cell_size", (f"= {self.cell_size}: allowed up to a quarter of the furnace's length "
                                              f"and height ({0.25 * min(self.length, top):.4g} m)")
            else:
                cells = 2.3 * abs(polygon_area(points)) / self.cell_size ** 2
                if cells > 2e6:         # gmsh makes about 2.3 triangles per cell_size^2 of area
                    yield f"{prefix}.cell_size", f"= {self.cell_size}: some {cells:.2g} triangles, allowed up to 2e6"
            for key in ("nx", "ny"):
                if getattr(self, key):
                    yield f"{prefix}.{key}", "is given with an outline, which is meshed by cell_size: leave it out"
            return
        if self.cell_size:
            yield f"{prefix}.cell_size", "is given without an outline: the rectangle is meshed by nx and ny"
        for key in ("height", "nx", "ny"):
            if getattr(self, key) <= 0:
                yield f"{prefix}.{key}", "must be > 0 for the rectangular furnace (or give an outline)"
        if self.height <= 0 or self.nx <= 0 or self.ny <= 0:
            return
        aspect = (self.length / self.nx) / (self.height / self.ny)
        if not 1e-3 <= aspect <= 1e3:
            yield f"{prefix}.nx", (f"cells of aspect ratio dx/dy = {aspect:.3g}: allowed 1e-3..1e3 (the transport "
                                   "and radiation lose accuracy and the linear solves their conditioning beyond)")

    def side_lengths(self):
        """{wall: its length [m]} (arc length along an outline's edges)."""
        if not self.outline:
            return {"top": self.length, "left": self.height, "right": self.height, "bottom": self.length}
        from ..freeboard.mesh import side_lengths
        return side_lengths(*self._outline())


@dataclass(frozen=True, kw_only=True)
class BedSegmentSection:
    """One grate segment's gas leaving the bed surface (x from the previous segment's end)."""
    x_end: float = param(unit="m", lo=0.0, lo_open=True, doc="end of the segment along the grate")
    mass_flux: float = param(unit="kg/(m2 s)", lo=0.0, hi=100.0, doc="gas leaving the bed surface")
    T: float = param(unit="K", lo=250.0, hi=3500.0, doc="temperature of that gas")
    mass_fractions: str = param("N2:1", doc="its composition, mass fractions ('CO:0.1, O2:0.05, ...', normalised)")
    T_surface: float = param(unit="K", lo=250.0, hi=3500.0, doc="bed surface temperature (radiates into the freeboard)")


@dataclass(frozen=True, kw_only=True)
class WallSection:
    """A furnace wall: temperature, emissivity and convective heat transfer."""
    T: float = param(unit="K", lo=250.0, hi=3500.0, doc="wall temperature")
    emissivity: float = param(0.8, unit="-", lo=0.0, hi=1.0, lo_open=True, doc="gray diffuse emissivity")
    heat_transfer: str = param("wall_function", choices=("wall_function", "coefficient", "adiabatic"),
                               doc="convection into the wall, h (T_gas - T_wall) from the adjacent cells: h from the flow "
                                   "by the log-law wall functions (freeboard/wall_heat.py), the given "
                                   "heat_transfer_coefficient, or none ('adiabatic', radiation still exchanged)")
    heat_transfer_coefficient: float = param(0.0, unit="W/(m2 K)", lo=0.0, hi=1e4,
                                             doc="h with heat_transfer = 'coefficient'")

    def check(self, prefix):
        if self.heat_transfer == "coefficient" and self.heat_transfer_coefficient <= 0.0:
            yield f"{prefix}.heat_transfer_coefficient", "= 0 with heat_transfer = 'coefficient': give h > 0 (or 'adiabatic')"
        if self.heat_transfer != "coefficient" and self.heat_transfer_coefficient > 0.0:
            yield f"{prefix}.heat_transfer_coefficient", (f"= {self.heat_transfer_coefficient:g} is used only with "
                                                          f"heat_transfer = 'coefficient' (it is {self.heat_transfer!r})")


@dataclass(frozen=True, kw_only=True)
class WallsSection:
    """The furnace walls (the outlet and nozzles are openings in them; for radiation they keep
    their wall's temperature and emissivity)."""
    left: WallSection = param(doc="the wall above the feed end (x = 0)")
    right: WallSection = param(doc="the wall above the ash end (x = length)")
    top: WallSection = param(doc="the roof")
    bed_emissivity: float = param(0.9, unit="-", lo=0.0, hi=1.0, lo_open=True, doc="emissivity of the bed surface")


@dataclass(frozen=True, kw_only=True)
class NozzleSection:
    """A secondary (overfire) air nozzle: an opening in a wall blowing into the furnace."""
    side: str = param(choices=WALL_SIDES, doc="the wall it is in")
    position: float = param(unit="m", lo=0.0, doc="centre along the wall (y on left/right, x on top)")
    width: float = param(unit="m", lo=0.0, lo_open=True, doc="opening along the wall")
    velocity: float = param(unit="m/s", lo=0.0, hi=500.0, lo_open=True, doc="jet speed")
    angle_deg: float = param(0.0, unit="deg", lo=-89.0, hi=89.0,
                             doc="jet angle from the wall normal, positive towards +y (side walls) or +x (roof); the "
                                 "mass flux is rho v cos(angle), the tangential part enters navier_stokes only")
    T: float = param(300.0, unit="K", lo=250.0, hi=3500.0, doc="jet temperature")
    mole_fractions: str = param("O2:0.21, N2:0.79", doc="jet composition, mole fractions (default air)")


@dataclass(frozen=True, kw_only=True)
class OutletSection:
    """The flue gas outlet: an opening in a wall."""
    side: str = param("top", choices=WALL_SIDES, doc="the wall it is in")
    start: float = param(0.0, unit="m", lo=0.0, doc="where it begins along the wall")
    end: float = param(unit="m", lo=0.0, lo_open=True, doc="where it ends along the wall")
    backflow: str = param("outflow", choices=("outflow", "given"),
                          doc="what re-enters where the flow comes in through the outlet (an imported or solved field "
                              "over part of a roof outlet): 'outflow' the mixed gas leaving through the rest of the "
                              "outlet (the flue gas drawn back), 'given' backflow_T and backflow_mole_fractions")
    backflow_T: float = param(300.0, unit="K", lo=250.0, hi=3500.0, doc="temperature of re-entering gas (backflow = 'given')")
    backflow_mole_fractions: str = param("O2:0.21, N2:0.79",
                                         doc="composition of re-entering gas, mole fractions (backflow = 'given'; default air)")


@dataclass(frozen=True, kw_only=True)
class RadiationSection:
    """Radiation in the gas: the solver and the gray absorption coefficient."""
    method: str = param("P1", choices=("none", "P1", "S4", "S6", "S8"),
                        doc="P1 (cheap) or discrete ordinates S4/S6/S8; 'none': no radiation")
    absorption: str = param("bordbar2014", choices=("bordbar2014", "smith1982", "constant"),
                            doc="WSGG fit for the gray absorption coefficient, or a constant one")
    kappa: float = param(0.0, unit="1/m", lo=0.0, hi=1e4, doc="the constant absorption coefficient (absorption = 'constant')")

    def check(self, prefix="freeboard.radiation"):
        if self.method != "none" and self.absorption == "constant" and self.kappa <= 0.0:
            yield f"{prefix}.kappa", "= 0 with absorption = 'constant': give kappa > 0 or a WSGG fit"


@dataclass(frozen=True, kw_only=True)
class GasModelSection:
    """Gas chemistry and transport."""
    mechanism: str = param("dissertation_global", path=True, names=MECHANISM_NAMES,
                           doc="mechanism name (chemistry/mechanisms, or gri30) or a Cantera YAML file (relative to the scene's folder)")
    flow: str = param("potential", choices=("potential", "imported", "navier_stokes"),
                      doc="velocity field: 'potential' (irrotational), 'imported' (flow_file's samples) or "
                          "'navier_stokes' (steady SIMPLE, nu laminar + turbulent_viscosity); each carries the "
                          "inflows exactly to the outlet")
    flow_tolerance: float = param(1e-5, unit="-", lo=1e-12, hi=1e-1,
                                  doc="navier_stokes: SIMPLE stops when no cell velocity changes by this x the top speed; "
                                      "imported velocities: the fluxes are re-projected from the gas's density until no "
                                      "face flux changes by more than this x the largest")
    turbulence: str = param("none", choices=("none", "k_epsilon", "k_omega_sst"),
                            doc="navier_stokes: 'k_epsilon' (standard, Launder & Spalding) or 'k_omega_sst' (Menter "
                                "2003, better where the flow separates), both with wall functions "
                                "(freeboard/turbulence.py); species and enthalpy diffuse by its nu_t cell by cell; "
                                "'none': the constant turbulent_viscosity")
    inflow_turbulence_intensity: float = param(0.05, unit="-", lo=1e-4, hi=1.0,
                                               doc="k_epsilon, k_omega_sst: turbulence intensity of every inflow, "
                                                   "k = 1.5 (I v)^2")
    inflow_length_scale: float = param(0.01, unit="m", lo=1e-5, hi=10.0, lo_open=True,
                                       doc="k_epsilon, k_omega_sst: the inflows' turbulent length scale, eps = C_mu^0.75 k^1.5 / l, "
                                           "omega = eps / (C_mu k) (about 0.07 of an opening's width)")
    turbulence_relaxation: float = param(0.3, unit="-", lo=0.01, hi=1.0,
                                         doc="k_epsilon, k_omega_sst: under-relaxation of k and the second variable "
                                             "in each SIMPLE iteration (0.6 cycled without converging on the lab "
                                             "freeboard at 50 x 100 and at a plane jet's edge; 0.3 converges: "
                                             "validation.md)")
    flow_max_iterations: int = param(5000, lo=1, hi=10_000_000,
                                     doc="navier_stokes: SIMPLE iterations after which it stops with an error (it also "
                                         "stops, naming the change reached, when the change has not halved in 1,000)")
    flow_relaxation: float = param(0.5, unit="-", lo=0.01, hi=1.0,
                                   doc="imported velocities and navier_stokes: the share of the way the flow's density moves "
                                       "to the gas's own at each re-projection or re-solve (1: plain substitution, which can "
                                       "swing between two states)")
    flow_iterations_per_update: int = param(
        30, lo=0, hi=10_000_000,
        doc="navier_stokes, steady runs: the flow, its density and the gas converge together, each cycle "
            "march_steps_per_update steps of the march, then the density moved by flow_relaxation and this many "
            "SIMPLE iterations (fewer when the change falls below flow_tolerance), until the march's residual, "
            "SIMPLE's change and the fluxes' change are all below their tolerances; 0: the nested scheme, the march "
            "to its steady state and SIMPLE to flow_tolerance at every update (several times dearer: validation.md); "
            "30 halves the march steps at 50 x 100 against 10 (validation.md)")
    march_steps_per_update: int = param(10, lo=1, hi=10_000_000,
                                        doc="navier_stokes, steady runs: march steps between two updates of the flow "
                                            "(flow_iterations_per_update > 0)")
    buoyancy: bool = param(False, doc="navier_stokes: the buoyancy (rho - rho_mean) g of the gas's density, g = 9.81 m/s2 "
                                      "down the furnace's height (balanced face by face: a stratified gas at rest stays "
                                      "at rest); off by default: with it the lab freeboard's flow and gas cycle at the "
                                      "default flow_relaxation 0.5 and settle together at 0.1 (validation.md)")
    flow_file: str = param("", path=True,
                           doc="HDF5 file of the samples (flow = 'imported'; relative to the scene's folder): on a grid "
                               "x (nx,), y (ny,) [m] with fields (ny, nx), or scattered points (N, 2) [m] with fields "
                               "(N,); the velocity u, v [m/s] (times the gas's own density) or the mass flux rho_u, "
                               "rho_v [kg/(m2 s)]; optionally nu_t [m2/s], the turbulent viscosity cell by cell")
    turbulent_viscosity: float = param(0.0, unit="m2/s", lo=0.0, hi=100.0,
                                       doc="effective turbulent kinematic viscosity nu_t added to the laminar diffusion "
                                           "(one value; a flow file's nu_t field instead varies it cell by cell)")
    turbulent_schmidt: float = param(0.7, unit="-", lo=0.01, hi=10.0, doc="Sc_t: species diffusivity nu_t / Sc_t")
    turbulent_prandtl: float = param(0.7, unit="-", lo=0.01, hi=10.0,
                                     doc="Pr_t: enthalpy diffusivity nu_t / Pr_t (0.7 = Sc_t's default: a turbulent "
                                         "Lewis number of 1; CFD codes often take 0.85-0.9)")
    rtol: float = param(1e-6, unit="-", lo=1e-12, hi=1e-2, doc="relative tolerance of the stiff reactor")

    def check(self, prefix="freeboard.gas"):
        if self.turbulence != "none" and self.flow != "navier_stokes":
            yield f"{prefix}.turbulence", f"= {self.turbulence!r} needs flow = 'navier_stokes' (it is {self.flow!r})"
        if self.turbulence != "none" and self.turbulent_viscosity > 0.0:
            yield f"{prefix}.turbulent_viscosity", (f"= {self.turbulent_viscosity:g} with turbulence = "
                                                    f"{self.turbulence!r}: the model gives nu_t; set it to 0")
        if self.flow == "imported" and not self.flow_file:
            yield f"{prefix}.flow_file", "is empty with flow = 'imported': name the HDF5 file of the velocity samples"
    atol: float = param(1e-10, unit="-", lo=1e-20, hi=1e-4,
                        doc="absolute tolerance of the stiff reactor (mass fractions; 1e-12 doubles the cost for < 1e-7 in Y)")


@dataclass(frozen=True, kw_only=True)
class MarchSection:
    """The pseudo-transient march to the steady state (or the transient run's step)."""
    dt: float = param(unit="s", lo=0.0, hi=100.0, lo_open=True, doc="(pseudo-)time step")
    tolerance: float = param(1e-5, unit="-", lo=1e-14, hi=1.0,
                             doc="steady when no Y nor T / max T changes faster than this per residence time")
    max_steps: int = param(2000, lo=1, hi=10_000_000, doc="steps after which a march that is not steady stops with an error")
    checkpoint_interval: float = param(60.0, unit="s", lo=0.0, lo_open=True, hi=1e6,
                                       doc="wall-clock time between checkpoints of a run (and one when it stops or fails: "
                                           "`coupled-grate run --restart` continues it bit for bit)")


@dataclass(frozen=True, kw_only=True)
class FreeboardSection:
    """The freeboard: gas energy and species above the bed, radiation onto it."""
    furnace: FurnaceSection = param(doc="geometry and mesh")
    segments: tuple[BedSegmentSection, ...] = param([], doc="the bed's gas along the grate, segment by segment "
                                                       "(required alone; a coupled scene's bed gives it)")
    walls: WallsSection = param(doc="walls")
    outlet: OutletSection = param(doc="the outlet")
    nozzles: tuple[NozzleSection, ...] = param([], doc="secondary air nozzles")
    gas: GasModelSection = section(GasModelSection)
    radiation: RadiationSection = section(RadiationSection)
    march: MarchSection = param(doc="pseudo-transient march")

    def check(self, prefix="freeboard", coupled=False):
        """(key, message) pairs; coupled: the bed gives the gas, [[freeboard.segments]] must be absent."""
        f = self.furnace
        yield from f.check()
        yield from self.radiation.check()
        yield from self.gas.check()
        for side in WALL_SIDES:
            yield from getattr(self.walls, side).check(f"{prefix}.walls.{side}")
        if f.outline and self.radiation.method not in ("none", "P1"):
            yield f"{prefix}.radiation.method", (f"= {self.radiation.method!r}: the discrete ordinates sweep the "
                                                 "rectangular grid; with an outline use 'P1' (or 'none')")
        if f.outline and self.gas.flow == "navier_stokes" and self.gas.buoyancy:
            yield f"{prefix}.gas.buoyancy", ("= true with an outline: the buoyancy is balanced exactly on the "
                                             "rectangular grid only (on gmsh triangles a stratified gas at rest "
                                             "diverged on a coarse mesh); set it false")
        if coupled and self.segments:
            yield f"{prefix}.segments", ("given in a coupled scene, whose bed gives the gas along the grate: remove "
                                         "[[freeboard.segments]] (coupling.segments sets the exchange's layout)")
        if not coupled:
            yield from self._check_segments(prefix)
        span = f.side_lengths()
        o = self.outlet
        if not o.start < o.end <= span[o.side]:
            yield f"{prefix}.outlet.end", f"= {o.end}: allowed start = {o.start} < end <= {span[o.side]} (the {o.side} wall)"
        for i, n in enumerate(self.nozzles):
            a, b = n.position - n.width / 2, n.position + n.width / 2
            if a < 0.0 or b > span[n.side]:
                yield f"{prefix}.nozzles[{i}].position", (f"= {n.position}: the opening {a:.4g}..{b:.4g} m is off the "
                                                          f"{n.side} wall (0..{span[n.side]} m)")
            elif n.side == o.side and a < o.end and b > o.start:
                yield f"{prefix}.nozzles[{i}].position", f"= {n.position}: the opening overlaps the outlet"

    def _check_segments(self, prefix):
        f, x = self.furnace, 0.0
        for i, s in enumerate(self.segments):
            if s.x_end <= x:
                yield f"{prefix}.segments[{i}].x_end", f"= {s.x_end}: segments must follow along x (previous end {x})"
            x = s.x_end
        if not self.segments or abs(x - f.length) > 1e-9 * f.length:
            yield f"{prefix}.segments", (f"end at x = {x}: they must cover the bed, 0 .. furnace.length = {f.length}")
        if sum(s.mass_flux for s in self.segments) <= 0.0 and not self.nozzles:
            yield f"{prefix}.segments", "no gas enters the furnace (every mass_flux is 0 and there are no nozzles)"
