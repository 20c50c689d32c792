"""The scene schema of fuel conversion: [fuel] (what the fuel is and how it converts) and
[particle] (a single particle, or a TGA sample, in a given gas).

As schema.py: frozen dataclasses whose fields carry unit, range or choices and meaning; mass
fractions as fractions (not percent); SI otherwise, activation energies in kJ/mol as the
kinetic literature gives them.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..bed.conversion.kinetics import PYROLYSIS
from .params import param, section


@dataclass(frozen=True, kw_only=True)
class ProximateSection:
    """Proximate analysis on the dry basis (mass fractions summing to 1)."""
    VM: float = param(unit="-", lo=0.0, hi=1.0, doc="volatile matter")
    FC: float = param(unit="-", lo=0.0, hi=1.0, doc="fixed carbon (the char yield of the standard test)")
    ash: float = param(unit="-", lo=0.0, hi=1.0, lo_open=False, doc="ash")


@dataclass(frozen=True, kw_only=True)
class UltimateSection:
    """Ultimate analysis on the dry basis (mass fractions; with the proximate ash they sum to 1)."""
    C: float = param(unit="-", lo=0.0, hi=1.0, lo_open=True, doc="carbon")
    H: float = param(unit="-", lo=0.0, hi=0.2, doc="hydrogen")
    O: float = param(unit="-", lo=0.0, hi=1.0, doc="oxygen")
    N: float = param(0.0, unit="-", lo=0.0, hi=0.1, doc="nitrogen")
    S: float = param(0.0, unit="-", lo=0.0, hi=0.1, doc="sulfur (kept with the ash: no sulfur species in the gas)")


@dataclass(frozen=True, kw_only=True)
class PyrolysisSection:
    """Pyrolysis: competing first-order reactions fuel -> gas, tar, char (bed/conversion/kinetics.py)."""
    set: str = param("chan_1985", choices=("custom", *PYROLYSIS),
                     doc="a named kinetic set (with its citation in the registry), or 'custom' (give A and E)")
    A: tuple = param([], unit="1/s", doc="custom: pre-exponential factors of fuel -> gas, tar, char")
    E: tuple = param([], unit="kJ/mol", doc="custom: activation energies of fuel -> gas, tar, char")
    heat: float = param(150e3, unit="J/kg", lo=-2e6, hi=2e6,
                        doc="heat of pyrolysis per kg of organic fuel at the proximate char yield (> 0 endothermic; "
                            "150 kJ/kg as Grønli & Melaaen 2000 use with Chan's kinetics; measured 207-434, Van de Velden et al. 2010)")
    tar_residence_time: float = param(0.0, unit="s", lo=0.0, hi=100.0,
                                      doc="time the tar spends in the particle, cracking to gas and char on the way (0: none)")
    shrinkage: float = param(0.9, unit="-", lo=0.05, hi=1.0,
                             doc="volume the char and pores keep of the fuel pyrolysed (1: no shrinkage)")
    co_co2: float = param(2.0, unit="-", lo=0.01, hi=100.0,
                          doc="CO/CO2 of the volatiles by moles (their C, H and O shared by element balance)")

    def check(self, prefix="fuel.pyrolysis"):
        if self.set == "custom" and (len(self.A) != 3 or len(self.E) != 3):
            yield f"{prefix}.A", (f"set = 'custom' needs A and E with three values each (gas, tar, char), got "
                                  f"{len(self.A)} and {len(self.E)}")
        elif self.set != "custom" and (self.A or self.E):
            yield f"{prefix}.A", f"given with set = {self.set!r}, which has its own: remove A and E or set 'custom'"
        if any(a < 0.0 for a in self.A) or any(e < 0.0 for e in self.E):
            yield f"{prefix}.A", "pre-exponential factors and activation energies must be >= 0"


@dataclass(frozen=True, kw_only=True)
class CharSection:
    """Char burnout at the outer surface (dissertation Eq. 3-14 to 3-16)."""
    mode: str = param("shrinking", choices=("shrinking", "constant_size"),
                      doc="the particle shrinks as its char burns, or keeps its size with falling density")
    gasification: bool = param(False, doc="C + CO2 -> 2 CO besides the oxidation (Thunman et al. 2002's rate)")
    A: float = param(1.715, unit="m/(s K)", lo=0.0, doc="k_r = A T exp(-T_a / T) (Thunman et al. 2002: 1.715)")
    T_a: float = param(9000.0, unit="K", lo=0.0, doc="activation temperature of k_r (Thunman et al. 2002: 9000 K)")


@dataclass(frozen=True, kw_only=True)
class FuelSection:
    """The fuel: composition, heating value, particle properties and kinetics."""
    name: str = param("fuel", doc="what the fuel is")
    moisture: float = param(unit="-", lo=0.0, hi=0.9, doc="moisture, kg water per kg as received")
    proximate: ProximateSection = param(doc="[fuel.proximate]")
    ultimate: UltimateSection = param(doc="[fuel.ultimate]")
    lhv: float = param(0.0, unit="J/kg", lo=0.0, hi=5e7,
                       doc="lower heating value on the dry basis (0: Channiwala & Parikh's correlation)")
    density: float = param(unit="kg/m3", lo=50.0, hi=3000.0, doc="particle (apparent) density as received")
    ash_density: float = param(350.0, unit="kg/m3", lo=10.0, hi=2000.0,
                               doc="apparent density of a particle's ash residue (its porosity, against the minerals' "
                                   "2500, sets O2's diffusion through the ash layer)")
    conductivity: float = param(0.2, unit="W/(m K)", lo=0.01, hi=10.0, doc="conductivity of the dry organic fuel")
    heat_capacity: float = param(0.0, unit="J/(kg K)", lo=0.0, hi=1e4,
                                 doc="of the dry organic fuel, constant (0: dry wood's 1500 + T, Grønli 1996)")
    char_conductivity: float = param(0.1, unit="W/(m K)", lo=0.01, hi=10.0, doc="of the char (radiation across its pores added)")
    emissivity: float = param(0.9, unit="-", lo=0.0, hi=1.0, lo_open=True, doc="of the particle surface")
    pyrolysis: PyrolysisSection = section(PyrolysisSection)
    char: CharSection = section(CharSection)

    def check(self, prefix="fuel"):
        p, u = self.proximate, self.ultimate
        if abs(p.VM + p.FC + p.ash - 1.0) > 0.01:
            yield f"{prefix}.proximate", f"VM + FC + ash = {p.VM + p.FC + p.ash:.4g}: must be 1 on the dry basis (within 0.01)"
        total = u.C + u.H + u.O + u.N + u.S + p.ash
        if abs(total - 1.0) > 0.01:
            yield f"{prefix}.ultimate", (f"C + H + O + N + S + proximate ash = {total:.4g}: must be 1 on the dry basis "
                                         "(within 0.01)")
        yield from self.pyrolysis.check(f"{prefix}.pyrolysis")


@dataclass(frozen=True, kw_only=True)
class ParticleGasSection:
    """The gas around the particle."""
    T: float = param(unit="K", lo=250.0, hi=3500.0, doc="gas temperature")
    velocity: float = param(0.0, unit="m/s", lo=0.0, hi=100.0, doc="gas speed relative to the particle (Nu, Sh of Wakao & Kaguei)")
    heat_transfer_coefficient: float = param(0.0, unit="W/(m2 K)", lo=0.0, hi=1e5,
                                             doc="given convective coefficient (0: from the correlation)")
    mole_fractions: str = param("O2:0.21, N2:0.79", doc="composition (the mechanism's species)")
    pressure: float = param(101325.0, unit="Pa", lo=1e3, hi=1e7, doc="pressure")
    mechanism: str = param("dissertation_global", doc="gas mechanism whose species and thermo the gas has")


@dataclass(frozen=True, kw_only=True)
class TgaSection:
    """A thermogravimetric program: the sample's temperature rises at a given rate."""
    heating_rate: float = param(0.0, unit="K/min", lo=0.0, hi=1e4, doc="heating rate (0: no program)")
    start: float = param(300.0, unit="K", lo=250.0, hi=2000.0, doc="temperature at t = 0")


@dataclass(frozen=True, kw_only=True)
class ParticleSection:
    """One particle (or a TGA sample) converting in a gas."""
    diameter: float = param(unit="m", lo=1e-5, hi=1.0, doc="initial diameter (equivalent sphere)")
    temperature: float = param(300.0, unit="K", lo=250.0, hi=2000.0, doc="initial temperature")
    model: str = param("auto", choices=("auto", "lumped", "shells"),
                       doc="thermally thin (one temperature), thick (radial shells), or by the Biot number (auto)")
    shells: int = param(10, lo=2, hi=200, doc="radial shells of a thick particle")
    surroundings: float = param(0.0, unit="K", lo=0.0, hi=3500.0,
                                doc="temperature of the surroundings it radiates with (0: no radiation)")
    gas: ParticleGasSection = param(doc="[particle.gas]")
    tga: TgaSection = section(TgaSection)


@dataclass(frozen=True, kw_only=True)
class AirZoneSection:
    """A primary-air zone under the grate (x from the previous zone's end)."""
    x_end: float = param(unit="m", lo=0.0, lo_open=True, doc="end of the zone along the grate")
    mass_flux: float = param(unit="kg/(m2 s)", lo=0.0, hi=10.0,
                             doc="air through the grate, per grate area (0: none; the bed's own gases still rise)")
    T: float = param(300.0, unit="K", lo=250.0, hi=1500.0, doc="its temperature")
    mole_fractions: str = param("O2:0.21, N2:0.79", doc="its composition (the mechanism's species)")


@dataclass(frozen=True, kw_only=True)
class FluxSegmentSection:
    """The radiation falling on the bed from above along the grate (x from the previous end)."""
    x_end: float = param(unit="m", lo=0.0, lo_open=True, doc="end of the segment along the grate")
    q: float = param(unit="W/m2", lo=0.0, hi=2e6, doc="incident radiative flux on the bed's surface")


@dataclass(frozen=True, kw_only=True)
class BedConversionSection:
    """Conversion of a DEM bed's particles ([fuel]): their heat transfer, the gas through the bed."""
    dt: float = param(unit="s", lo=0.0, hi=10.0, lo_open=True, doc="the conversion step")
    model: str = param("auto", choices=("auto", "lumped", "shells"),
                       doc="particles thermally thin, thick (radial shells), or by the Biot number at 1200 K (auto)")
    shells: int = param(10, lo=2, hi=100, doc="radial shells of a thick particle")
    temperature: float = param(300.0, unit="K", lo=250.0, hi=2000.0, doc="the particles' initial temperature")
    mechanics: str = param("frozen", choices=("frozen", "moving"),
                           doc="'frozen': the settled bed stays put while it converts (a fixed bed; particles shrink in "
                               "place); 'moving': the DEM runs, the conversion every dt (a grate)")
    mass_floor: float = param(0.1, unit="-", lo=0.0, hi=1.0, lo_open=True,
                              doc="'moving': a particle's mass in the mechanics never falls below this share of its "
                                  "initial mass (its contact time, and so the DEM's step, stays within "
                                  "1/sqrt(mass_floor) of the fresh fuel's); the conversion keeps the true mass")
    air: tuple[AirZoneSection, ...] = param(doc="[[bed.conversion.air]]: primary air zones along the grate")
    flux: tuple[FluxSegmentSection, ...] = param([], doc="[[bed.conversion.flux]]: radiation from above along the grate")
    columns: int = param(1, lo=1, hi=1000, doc="gas columns (the segments of the gas leaving the bed) along x")
    gas_cell: float = param(0.02, unit="m", lo=1e-4, hi=10.0, doc="height of the gas cells")
    depth: float = param(0.0, unit="m", lo=0.0, hi=100.0, doc="thickness of the slice (0: the mean particle diameter)")
    coarse_grain: float = param(1.0, unit="-", lo=1.0, hi=10.0,
                                doc="DEM beds: each DEM particle is a parcel of coarse_grain^3 particles of its diameter / "
                                    "coarse_grain, all in one state (the conversion's particles); 1: the particles themselves")
    wall_temperature: float = param(0.0, unit="K", lo=0.0, hi=3000.0,
                                    doc="walls the particles touch conduct to this temperature (0: adiabatic walls)")
    pressure: float = param(101325.0, unit="Pa", lo=1e3, hi=1e7, doc="pressure of the bed's gas")
    mechanism: str = param("dissertation_global", doc="gas mechanism (its species and thermo)")
    front_temperature: float = param(673.15, unit="K", lo=300.0, hi=2000.0,
                                     doc="the ignition front: the lowest particle whose hottest shell has passed this temperature")

    def check(self, length, prefix="bed.conversion"):
        for name, rows in (("air", self.air), ("flux", self.flux)):
            x = 0.0
            for i, z in enumerate(rows):
                if z.x_end <= x:
                    yield f"{prefix}.{name}[{i}].x_end", f"= {z.x_end}: must follow along x (previous end {x})"
                x = z.x_end
            if rows and x < length * (1.0 - 1e-9):
                yield f"{prefix}.{name}", f"end at x = {x}: they must cover the domain, 0 .. {length} m"
        if not self.air:
            yield f"{prefix}.air", "is empty: give at least one primary-air zone"
