"""Scene -> objects, in one place: each constructor receives only its own typed sections."""
from __future__ import annotations

from .schema import DemBedSection, Scene


def build_bed(scene: Scene):
    """The model a scene runs in time: the DEM or the continuum bed, or a single particle."""
    if scene.particle is not None:
        from ..bed.conversion.single import SingleParticle
        return SingleParticle(dt=scene.time.dt, particle=scene.particle, fuel=scene.fuel)
    if isinstance(scene.bed, DemBedSection):
        from ..bed.dem.model import DemBed  # imported here: a scene loads only what it uses
        return DemBed(dt=scene.time.dt, bed=scene.bed, fuel=scene.fuel)
    from ..bed.continuum.model import ContinuumBed
    return ContinuumBed(dt=scene.time.dt, grate=scene.grate, bed=scene.bed, pellets=scene.pellets,
                        feed=scene.feed, overbed=scene.overbed, fuel=scene.fuel)


def build_freeboard(scene: Scene, inputs=None, flow_progress=None, bed_gas=None):
    """The freeboard model of a scene's [freeboard] (imports FiPy and Cantera: only such scenes do),
    on `inputs` (scene.verify's FreeboardInputs) if given; flow_progress(iteration, change) is told
    each iteration of a solved flow; bed_gas: the BedToGas in place of [[freeboard.segments]] (a
    coupled scene's). SceneValueError (key, message) when a composition, the mechanism or an
    opening does not fit."""
    from ..freeboard.model import FreeboardModel
    f = scene.freeboard
    return FreeboardModel(furnace=f.furnace, segments=f.segments, walls=f.walls, outlet=f.outlet,
                          nozzles=f.nozzles, gas=f.gas, radiation=f.radiation, march=f.march, inputs=inputs,
                          flow_progress=flow_progress, bed_gas=bed_gas)


def build_coupled(scene: Scene, inputs=None, *, transport=None, flow_progress=None, solved=None, remote=False):
    """The CoupledModel of a scene with [bed], [freeboard] and [coupling]: the bed; the exchange's
    segments (coupling.segments equal ones over the furnace's bed, or the bed's gas columns laid
    onto it); the freeboard, on the mechanism with the fuel's CmHn as the bed's, started on the
    bed's gas as it is; the transport (in memory unless given). inputs: scene.verify's
    FreeboardInputs; solved(model): told after each freeboard solve; remote: a worker solves the
    freeboard (CoupledModel's remote)."""
    import numpy as np

    from ..coupling.loop import CoupledModel
    from ..coupling.remap import Stretch, remap_bed_gas
    from ..coupling.transport import MemoryTransport
    from ..freeboard.gas import enthalpy, temperature
    from ..freeboard.inputs import FreeboardInputs
    c, f = scene.coupling, scene.freeboard
    if inputs is None:
        inputs = FreeboardInputs(furnace=f.furnace, segments=f.segments, outlet=f.outlet, nozzles=f.nozzles,
                                 gas=f.gas, radiation=f.radiation, fuel=scene.fuel)
    bed = build_bed(scene)
    gas = bed.sources()
    stretch = Stretch(float(gas.x_edges[0]), float(gas.x_edges[-1]), f.furnace.length)
    up = stretch.to_freeboard(gas)
    segments = np.linspace(0.0, f.furnace.length, c.segments + 1) if c.segments else up.x_edges
    mech = inputs.mech
    first = remap_bed_gas(up, segments, lambda T, Y: enthalpy(mech, T, Y), lambda h, Y, T: temperature(mech, h, Y, T))
    freeboard = build_freeboard(scene, inputs, flow_progress, bed_gas=first)
    return CoupledModel(bed, freeboard, transport if transport is not None else MemoryTransport(), segments=segments,
                        stretch=stretch, interval=c.interval, scheme=c.scheme, ignition=c.ignition,
                        relax_flux=c.relax_flux, relax_gas=c.relax_gas, tolerance=c.tolerance,
                        max_iterations=c.max_iterations, steady_window=c.steady_window,
                        steady_tolerance=c.steady_tolerance, diverged_factor=c.diverged_factor, solved=solved,
                        remote=remote)


def build_simulation(scene: Scene, model, *, writer=None, checkpointer=None, progress=None, stop_requested=None,
                     finished=None, callbacks=()):
    """The time loop for `model` with the scene's stop time and output schedules."""
    from ..core.simulation import Simulation
    o = scene.output
    return Simulation(model, end=scene.time.end, output_interval=o.interval,
                      checkpoint_interval=o.checkpoint_interval, writer=writer,
                      checkpointer=checkpointer, progress=progress, stop_requested=stop_requested,
                      finished=finished, callbacks=callbacks)
