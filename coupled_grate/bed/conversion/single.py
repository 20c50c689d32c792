"""A single particle (or a TGA sample) converting in a given gas: the [particle] scene type, run in
time by Simulation like a bed (dt, step, time, advance, balance, outputs, grid, state/restore).

The gas around it is fixed (temperature, speed or a given heat-transfer coefficient, composition,
pressure; its properties at its own temperature); the particle radiates with surroundings at a
given temperature (0: not at all). A TGA sample follows the program T(t) = start + rate t: its
temperature is prescribed at each step's midpoint for the reactions and at its end for the
energy (the heat the program puts in is recorded), transfer limits ignored, as in a thermobalance.

Thermally thin or thick (ParticleSection.model): 'auto' takes shells when the Biot number of the
particle's heating, Bi = (h + 4 eps sigma T^3) d / (6 k) with T the hotter of the gas and the
surroundings, exceeds 0.1 (the lumped model's error is then above about 5 %: Incropera & DeWitt's
criterion for the characteristic length V / A = d / 6).
"""
from __future__ import annotations

import json

import numpy as np

from . import kernels as K
from .model import BIOT_THIN, EXCHANGE_SPECIES, ConversionModel, exchange_elements, fuel_mechanism
from .solid import SIGMA

FIELDS = ("mw", "mf", "mc", "ma", "V", "T", "released", "heat", "gas_enthalpy")


def biot_number(particle, fuel_section, h):
    """Bi of the particle's heating (module docstring); h [W/(m2 K)] its convective coefficient."""
    T = max(particle.gas.T, particle.surroundings)
    h_rad = 4.0 * fuel_section.emissivity * SIGMA * T ** 3 if particle.surroundings > 0.0 else 0.0
    return (h + h_rad) * particle.diameter / (6.0 * fuel_section.conductivity)


class SingleParticle:
    """dt [s]; particle: ParticleSection; fuel: FuelSection."""

    name = "particle"

    def __init__(self, *, dt, particle, fuel):
        from ...chemistry.composition import parse_composition
        self.dt, self.spec, self.fuel_section = float(dt), particle, fuel
        g = particle.gas
        self.solution, self.fuel = fuel_mechanism(fuel, g.mechanism)
        sol = self.solution
        X = parse_composition(g.mole_fractions, sol.species_names)
        sol.TPX = g.T, g.pressure, X
        self.Y = sol.Y.copy()
        self.tga = particle.tga.heating_rate > 0.0
        probe = ConversionModel(fuel, sol, self.fuel, [particle.diameter], particle.temperature, 1, g.pressure)
        probe.set_gas(g.T, self.Y, g.pressure, velocity=g.velocity, h=g.heat_transfer_coefficient)
        e = probe.env[0]
        h = g.heat_transfer_coefficient or K.film_coefficients(
            particle.diameter, g.velocity, e[K.ENV_RHO], e[K.ENV_MU], e[K.ENV_K], e[K.ENV_PR3], e[K.ENV_SC3_O2],
            e[K.ENV_SC3_H2O], e[K.ENV_SC3_CO2], e[K.ENV_DO2], e[K.ENV_DH2O], e[K.ENV_DCO2])[0]
        self.biot = biot_number(particle, fuel, h)
        thick = particle.model == "shells" or (particle.model == "auto" and self.biot > BIOT_THIN and not self.tga)
        self.shells = particle.shells if thick else 1
        self.model = ConversionModel(fuel, sol, self.fuel, [particle.diameter], self.tga_T(0.0) if self.tga
                                     else particle.temperature, self.shells, g.pressure)
        self._set_gas(0.0)
        self.step = 0
        self.initial_mass = float(self.model.mass()[0])
        self.initial_enthalpy = float(self.model.enthalpy()[0])
        self.initial_elements = self.model.elements()[0].copy()
        self.last_rate = np.zeros(K.N_SPECIES)

    def tga_T(self, t):
        """The TGA program's temperature [K] at time t [s]."""
        return self.spec.tga.start + self.spec.tga.heating_rate / 60.0 * t

    def _set_gas(self, T_fixed):
        g = self.spec.gas
        self.model.set_gas(g.T, self.Y, g.pressure, velocity=g.velocity, h=g.heat_transfer_coefficient,
                           T_rad=self.spec.surroundings, T_fixed=T_fixed)

    # ---------------------------------------------------------------- time
    @property
    def time(self):
        return self.step * self.dt

    def advance(self, t_target):
        """Steps of dt to the step nearest t_target [s]."""
        m = self.model
        target = int(round(t_target / self.dt))
        while self.step < target:
            if self.tga:                                     # reactions at the step's midpoint temperature
                t0 = self.time
                H0 = m.enthalpy()[0]
                m.T[:] = self.tga_T(t0 + 0.5 * self.dt)
                m.heat[0, 2] += m.enthalpy()[0] - H0
                self._set_gas(self.tga_T(t0 + self.dt))
            out = m.advance(self.dt)
            self.last_rate = out[0, :K.N_SPECIES] / self.dt
            self.step += 1

    # ---------------------------------------------------------------- diagnostics
    def balance(self) -> dict:
        """Mass [kg]: initial solid + gas taken up (O2, CO2) = solid now + gas released."""
        m = self.model
        kmol = m.released[0]
        W = m.W6
        taken = float(-(np.minimum(kmol, 0.0) * W).sum())
        given = float((np.maximum(kmol, 0.0) * W).sum())
        bed = float(m.mass()[0])
        return dict(initial=self.initial_mass, fed=taken, bed=bed, out=given,
                    residual=self.initial_mass + taken - bed - given)

    def closure(self) -> dict:
        """Relative residuals of the particle's energy (of the fuel's heating value) and elements
        over the run so far."""
        m = self.model
        H = float(m.enthalpy()[0])
        energy = self.initial_enthalpy + m.heat[0].sum() - m.gas_enthalpy[0] - H
        elements = m.elements()[0] + exchange_elements(m.released[0], self.fuel.cmhn) - self.initial_elements
        scale = self.fuel.lhv_dry * self.initial_mass * (1.0 - self.fuel.moisture)
        return {"energy": energy / scale, "elements": elements / np.maximum(self.initial_elements, 1e-300)}

    def summary(self) -> str:
        """The run's end in one line: what is left, what left as gas, the balances."""
        m, b, c = self.model, self.balance(), self.closure()
        return (f"t = {self.time:g} s, particle {b['bed']:.4g} kg of {self.initial_mass:.4g} kg (moisture "
                f"{m.mw.sum():.3g}, fuel {m.mf.sum():.3g}, char {m.mc.sum():.3g}, ash {m.ma.sum():.3g} kg), gas released "
                f"{b['out']:.4g} kg, O2 and CO2 taken {b['fed']:.4g} kg; balances: mass {b['residual'] / b['initial']:.1e}, "
                f"energy {c['energy']:.1e}, elements {np.abs(c['elements']).max():.1e}")

    def outputs(self) -> dict:
        m = self.model
        W = m.W6
        out = {"moisture_mass": m.mw.sum(), "fuel_mass": m.mf.sum(), "char_mass": m.mc.sum(), "ash_mass": m.ma.sum(),
               "mass": m.mass()[0], "diameter": m.diameter()[0], "T_shells": m.T[0].copy(),
               "T_centre": m.T[0, 0], "T_surface": m.out[0, K.OUT_T_SURF] if self.step else m.T[0, -1],
               "released_mass": m.released[0] * W, "release_rate": self.last_rate * W, "heat_in": m.heat[0].copy()}
        if self.tga:
            out["T_program"] = self.tga_T(self.time)
        return out

    def grid_description(self) -> dict:
        r = (np.arange(self.shells) + 1.0) / self.shells * 0.5 * self.spec.diameter
        return {"x": r, "species": np.array(EXCHANGE_SPECIES, dtype="S8"),
                "attrs": dict(model=self.name, dt=self.dt, shells=self.shells, biot=self.biot,
                              tga_rate=self.spec.tga.heating_rate, initial_mass=self.initial_mass,
                              lhv_dry=self.fuel.lhv_dry, fuel=json.dumps(self.fuel.organic))}

    # ---------------------------------------------------------------- checkpoints
    def state(self) -> dict:
        st = {f"particle/{k}": getattr(self.model, k).copy() for k in FIELDS}
        st["step"] = np.int64(self.step)
        st["last_rate"] = self.last_rate.copy()
        return st

    def restore(self, st: dict) -> None:
        for k in FIELDS:
            key = f"particle/{k}"
            if key not in st or np.shape(st[key]) != getattr(self.model, k).shape:
                raise ValueError(f"the checkpoint's particle state {key!r} does not fit this scene")
            getattr(self.model, k)[...] = st[key]
        self.step = int(st["step"])
        self.last_rate = np.array(st["last_rate"])
        if self.tga:
            self._set_gas(self.tga_T(self.time))
