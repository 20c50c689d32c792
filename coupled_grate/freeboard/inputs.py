"""The freeboard's scene sections read against its mechanism and mesh: what the schema alone cannot
check. Built first by FreeboardModel and by `coupled-grate check`, so that both refuse the same
scenes with the same one-line SceneValueError (key path and what is allowed).

- the mechanism (embedded, gri30, or a Cantera YAML file) on the compiled path (global reactions),
  with H2O and CO2 where a WSGG fit needs them;
- compositions (chemistry/composition.py) against its species: bed segments (mass fractions),
  nozzles (mole fractions);
- the furnace mesh (mesh.py) and the faces of every opening (outlet, nozzles), none shared;
- an imported flow's samples (flow.read_flow_file), and a turbulent viscosity given twice (a
  field in the file and the constant key);
- the outlet's backflow composition.
"""
from __future__ import annotations

import numpy as np

from ..chemistry.composition import parse_composition
from ..core.diagnostics import SceneValueError
from ..coupling.exchange import BedToGas
from .mesh import FurnaceMesh, OutlineMesh


class FreeboardInputs:
    """furnace, segments, outlet, nozzles, gas, radiation: the scene's sections. Attributes: grid
    (FurnaceMesh or OutlineMesh), solution (Cantera), mech (CompiledMechanism), species, bed
    (BedToGas of the segments; None without: a coupled scene's bed gives it), outlet_faces, nozzles [(faces, mass flux per face [kg/(m2 s)], Y
    (K,), T [K])], samples (FlowSamples of an imported flow, or None), backflow ('outflow', or
    (Y (K,), T [K]) of the gas re-entering through the outlet)."""

    def __init__(self, *, furnace, segments, outlet, nozzles, gas, radiation, fuel=None):
        """fuel: a coupled scene's [fuel] section, whose volatile CmHn (composition, heating value)
        the freeboard's mechanism takes, as the bed's does, so that both carry one gas."""
        self.P = furnace.pressure
        self.solution, self.mech = mechanism(gas, radiation, fuel)
        self.species = list(self.solution.species_names)
        self.bed = bed_gas_of(segments, self.solution) if segments else None     # (coupled: the bed's gas)
        self.samples = None
        if gas.flow == "imported":
            from .flow import read_flow_file
            try:
                self.samples = read_flow_file(gas.flow_file)
            except ValueError as e:
                raise SceneValueError("freeboard.gas.flow_file", str(e)) from None
            if self.samples.nu_t and gas.turbulent_viscosity > 0.0:
                raise SceneValueError("freeboard.gas.turbulent_viscosity",
                                      f"= {gas.turbulent_viscosity:g} while {gas.flow_file} holds a nu_t field: the "
                                      "turbulent viscosity is given twice (set it to 0 to use the field)")
        self.backflow = "outflow"
        if outlet.backflow == "given":
            X = composition(outlet.backflow_mole_fractions, self.species, "freeboard.outlet.backflow_mole_fractions")
            self.solution.TPX = outlet.backflow_T, self.P, X
            self.backflow = (self.solution.Y.copy(), float(outlet.backflow_T))
        self.grid = furnace_mesh(furnace)
        self.outlet_faces = opening_faces(self.grid, outlet.side, outlet.start, outlet.end, "freeboard.outlet.end")
        self.nozzles = [self._nozzle(n, i) for i, n in enumerate(nozzles)]

    def _nozzle(self, n, i):
        """(face ids, mass flux into the gas per face [kg/(m2 s)], Y (K,), T [K]) of a nozzle: the
        opening's rate rho v cos(angle) width spread over the faces it covers, by overlap."""
        g, key = self.grid, f"freeboard.nozzles[{i}]"
        a, b = n.position - 0.5 * n.width, n.position + 0.5 * n.width
        share = g.overlap(n.side, [a, b])[0]
        faces = g.faces[n.side][share > 0.0]
        share = share[share > 0.0]
        if np.intersect1d(faces, self.outlet_faces).size:
            raise SceneValueError(f"{key}.position", f"= {n.position}: the opening on the {n.side} wall shares "
                                  "faces with the outlet (move it, or refine the mesh)")
        X = composition(n.mole_fractions, self.species, f"{key}.mole_fractions")
        self.solution.TPX = n.T, self.P, X
        rate = self.solution.density * n.velocity * np.cos(np.radians(n.angle_deg))      # kg/(m2 s) of opening
        return faces, rate * share / g.area[faces], self.solution.Y.copy(), float(n.T)


def mechanism(gas, radiation, fuel=None):
    """(Cantera Solution, CompiledMechanism) of freeboard.gas.mechanism (with the CmHn of `fuel`,
    a [fuel] section, if given: bed/conversion/model.fuel_mechanism); SceneValueError if it
    cannot be read, is not made of global reactions, or lacks the species radiation needs."""
    from ..chemistry.gas import MechanismError, solution
    from ..chemistry.rates import CompiledMechanism, UnsupportedMechanism
    key = "freeboard.gas.mechanism"
    try:
        if fuel is None:
            sol = solution(gas.mechanism)
        else:
            from ..bed.conversion.model import fuel_mechanism
            sol = fuel_mechanism(fuel, gas.mechanism)[0]
    except MechanismError as e:
        raise SceneValueError(key, str(e)) from None
    except ValueError as e:
        raise SceneValueError("fuel", str(e)) from None
    try:
        mech = CompiledMechanism(sol)
    except UnsupportedMechanism as e:
        raise SceneValueError(key, f"= {gas.mechanism!r}: {e} (the freeboard integrates its chemistry on the "
                                   "compiled path only: global schemes)") from None
    if radiation.method != "none" and radiation.absorption != "constant" and not {"H2O", "CO2"} <= set(sol.species_names):
        raise SceneValueError("freeboard.radiation.absorption",
                              f"= {radiation.absorption!r} needs H2O and CO2, which mechanism {gas.mechanism!r} "
                              "lacks: use absorption = 'constant' with kappa")
    return sol, mech


def composition(text, species, key):
    """{species: fraction} of a scene's composition string; SceneValueError naming `key`."""
    try:
        return parse_composition(text, species)
    except ValueError as e:
        raise SceneValueError(key, f"= {text!r}: {e}") from None


def bed_gas_of(segments, solution) -> BedToGas:
    """BedToGas of the scene's segments (each composition checked against the mechanism)."""
    edges, Y, species = [0.0], [], list(solution.species_names)
    for i, s in enumerate(segments):
        solution.TPY = s.T, solution.P, composition(s.mass_fractions, species, f"freeboard.segments[{i}].mass_fractions")
        edges.append(s.x_end)
        Y.append(solution.Y.copy())
    return BedToGas(np.array(edges), np.array([s.mass_flux for s in segments]), tuple(species),
                    np.array(Y), np.array([s.T for s in segments]), np.array([s.T_surface for s in segments]))


def furnace_mesh(furnace):
    """The rectangle (Grid2D) or the outline in gmsh triangles; SceneValueError if gmsh fails."""
    if not furnace.outline:
        return FurnaceMesh(furnace.length, furnace.height, furnace.nx, furnace.ny)
    try:
        return OutlineMesh(furnace.length, [(v.x, v.y) for v in furnace.outline],
                           [v.side for v in furnace.outline], furnace.cell_size)
    except ValueError as e:
        raise SceneValueError("freeboard.furnace.outline", str(e)) from None


def opening_faces(grid, side, a, b, key):
    """Faces of `side` whose centres lie in [a, b] [m along the side]; SceneValueError naming
    `key` if none (an opening narrower than a face)."""
    ids, centre = grid.faces[side], grid.centres_along(side)
    chosen = ids[(centre >= a) & (centre <= b)]
    if chosen.size == 0:
        raise SceneValueError(key, f"{a:g}..{b:g} m on the {side} wall covers no face centre (faces "
                                   f"{grid.span(side) / len(ids):.3g} m): widen it or refine the mesh")
    return chosen
