"""A coupled bed-furnace run from the Python API: the lab rig, its exchange in memory, and a
callback of our own beside the run file.

The embedded lab_pellet_grate_coupled with a coarser bed and furnace (a minute of wall time), its
CoupledModel built by the scene, and the time loop composed by hand: a Simulation that writes the
run file and calls `report` every coupling interval, printing what crossed between the bed and the
furnace and the furnace's exit. Everything `coupled-grate run` does is here but the command line.

    python examples/coupled_in_memory.py [OUT.h5]         # then: coupled-grate plot OUT.h5
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from coupled_grate.coupling.transport import MemoryTransport
from coupled_grate.output.runfile import RunFile
from coupled_grate.scene.build import build_coupled, build_simulation
from coupled_grate.scene.load import resolve_scene

CHANGES = {"bed.continuum.nx": 20, "bed.continuum.ny": 10, "freeboard.furnace.nx": 5, "freeboard.furnace.ny": 10,
           "freeboard.march.dt": 0.1, "coupling.segments": 5, "coupling.interval": 60.0, "coupling.ignition": 240.0,
           "coupling.steady_window": 0, "time.end": 600.0, "output.interval": 60.0}


def report(model):
    """Every interval: the bed's gas and the radiation onto it (per m of the furnace's depth and in
    total), the furnace's exit, the loop's last changes."""
    if not model.coupled:
        print(f"t = {model.time:5.0f} s: the igniter's flux, the furnace not yet solved")
        return
    w, depth = np.diff(model.segments), model.freeboard.depth
    gas, flux, ex = model.exchanged_gas(), model.flux, model.freeboard.exit_state()
    print(f"t = {model.time:5.0f} s: bed gas {gas.mass_flux @ w * depth * 1e3:6.2f} g/s at "
          f"{gas.T_gas @ (gas.mass_flux * w) / (gas.mass_flux @ w):5.0f} K, radiation onto the bed "
          f"{flux.q_rad_in @ w * depth / 1e3:5.2f} kW; exit {ex['T_mixing_cup']:6.1f} K, O2 "
          f"{100 * ex['X_dry'].get('O2', 0.0):5.2f} % dry; largest change {max(model.residual.values()):.2g}")


def main(out="lab_rig_in_memory.h5"):
    loaded = resolve_scene("lab_pellet_grate_coupled", CHANGES)
    model = build_coupled(loaded.scene, transport=MemoryTransport())
    writer = RunFile(Path(out), grid=model.grid_description(), attrs={"scene": loaded.text, "scene_path": loaded.path})
    sim = build_simulation(loaded.scene, model, writer=writer, callbacks=[(model.dt, report)])
    try:
        sim.run()
    finally:
        writer.close()
    b = model.coupled_balance()
    print(f"{out}: coupled balances over {b['time']:g} s: mass {b['mass']:.1e}, energy {b['energy']:.1e} of the "
          f"heating value, elements {max(abs(v) for v in b['elements'].values()):.1e}")


if __name__ == "__main__":
    main(*sys.argv[1:2])
