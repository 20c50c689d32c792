"""What `coupled-grate check` and `run` verify before anything runs, beyond the schema (load.py):
the size of the run against the machine's memory (resources.py), and for a freeboard its
mechanism, the compositions against the mechanism's species, the mesh with every opening, and an
imported flow's file (freeboard/inputs.py). Every problem is one SceneError naming the file and
the key; `run` calls this first, so a refused scene writes nothing.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..core.diagnostics import SceneValueError
from .load import LoadedScene, SceneError
from .resources import Estimate, estimate, too_big


@dataclass(frozen=True)
class Verified:
    """estimate: the run's size; freeboard: FreeboardInputs (the mesh and the interpreted
    boundaries, for the model to reuse), None for a bed."""
    estimate: Estimate
    freeboard: object = None


def verify(loaded: LoadedScene, memory_limit: float | None = None) -> Verified:
    """Verify a loaded scene (memory_limit [bytes]: the machine's by default); SceneError if the
    run cannot start."""
    scene = loaded.scene
    try:
        if scene.particle is not None:
            g = scene.particle.gas
            _verify_conversion(scene.fuel, g.mechanism, "particle.gas.mechanism",
                               [(g.mole_fractions, "particle.gas.mole_fractions")])
        elif scene.bed is not None and getattr(scene.bed, "conversion", None) is not None:
            c = scene.bed.conversion
            _verify_conversion(scene.fuel, c.mechanism, "bed.conversion.mechanism",
                               [(z.mole_fractions, f"bed.conversion.air[{i}].mole_fractions") for i, z in enumerate(c.air)])
        if scene.freeboard is None:
            est = estimate(scene)
            _refuse_if_too_big(est, memory_limit)
            return Verified(est)
        from ..freeboard.inputs import FreeboardInputs, mechanism
        f = scene.freeboard
        fuel = scene.fuel if scene.coupling is not None else None      # coupled: the bed's CmHn
        sol, _ = mechanism(f.gas, f.radiation, fuel)
        est = estimate(scene, sol.n_species)
        _refuse_if_too_big(est, memory_limit)
        inputs = FreeboardInputs(furnace=f.furnace, segments=f.segments, outlet=f.outlet, nozzles=f.nozzles,
                                 gas=f.gas, radiation=f.radiation, fuel=fuel)
        return Verified(est, inputs)
    except SceneValueError as e:
        raise SceneError(loaded.path, e.key, e.message) from None


def _verify_conversion(fuel, mechanism, key, compositions):
    """A converting scene's gas mechanism (named at `key`), its compositions ((text, key) pairs)
    over the mechanism's species, and the fuel against the mechanism (its CmHn)."""
    from ..bed.conversion.model import fuel_mechanism
    from ..chemistry.gas import MechanismError, solution
    from ..freeboard.inputs import composition
    try:
        sol = solution(mechanism)
    except MechanismError as e:
        raise SceneValueError(key, str(e)) from None
    missing = [s for s in ("O2", "CO", "CO2", "H2O", "N2", "CmHn") if s not in sol.species_names]
    if missing:
        raise SceneValueError(key, f"= {mechanism!r} lacks {', '.join(missing)}, which a converting particle "
                              "exchanges with its gas")
    for text, where in compositions:
        composition(text, sol.species_names, where)
    try:
        fuel_mechanism(fuel, mechanism)
    except ValueError as e:
        raise SceneValueError("fuel", str(e)) from None


def _refuse_if_too_big(est, limit):
    problem = too_big(est, limit)
    if problem is not None:
        raise SceneValueError(*problem)
