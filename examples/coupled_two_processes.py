"""A coupled run with the bed and the freeboard in two processes, exchanging files, as the
dissertation's DEM and Fluent did; then the same run in one process, to show that both give the
same furnace bit for bit.

This process runs the bed (the CoupledModel with `remote=True`); the freeboard runs in a second
process started here with the command a user would type on another machine sharing the folder,

    coupled-grate worker freeboard FOLDER

which reads FOLDER/job.h5 (the scene and the state to start from, written by `prepare`) and
answers each bed_to_gas.h5 with a gas_to_bed.h5 until FOLDER/stop appears. The scene is the
embedded lab_pellet_grate_coupled made coarse (about a minute of wall time in all).

    python examples/coupled_two_processes.py [FOLDER]
"""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np

from coupled_grate.coupling.transport import FileTransport
from coupled_grate.coupling.worker import STOP, prepare
from coupled_grate.scene.build import build_coupled
from coupled_grate.scene.load import resolve_scene

CHANGES = {"bed.continuum.nx": 20, "bed.continuum.ny": 10, "freeboard.furnace.nx": 5, "freeboard.furnace.ny": 10,
           "freeboard.march.dt": 0.1, "coupling.segments": 5, "coupling.interval": 60.0, "coupling.ignition": 240.0,
           "coupling.steady_window": 0, "time.end": 480.0, "coupling.transport": '"files"',
           "coupling.freeboard": '"external"'}


def exit_line(model):
    ex = model.synced_freeboard().exit_state()
    return f"exit {ex['T_mixing_cup']:.6f} K, O2 {100 * ex['X_dry'].get('O2', 0.0):.6f} % dry"


def main(folder="lab_rig.exchange"):
    loaded = resolve_scene("lab_pellet_grate_coupled", CHANGES)
    end = loaded.scene.time.end
    bed_side = build_coupled(loaded.scene, transport=FileTransport(folder, timeout=300.0), remote=True)
    prepare(folder, bed_side, loaded.text, loaded.path)
    worker = subprocess.Popen([sys.executable, "-m", "coupled_grate.cli", "worker", "freeboard", str(folder)])
    bed_side.alive = lambda: None if worker.poll() is None else f"the worker exited with code {worker.returncode}"
    try:
        bed_side.advance(end)
    finally:
        (Path(folder) / STOP).touch()             # the worker ends after its current answer
        worker.wait(timeout=60)
    print(f"two processes, {bed_side.exchanges} exchanges through {folder}: {exit_line(bed_side)}")

    one = build_coupled(loaded.scene)             # the same scene, the freeboard in this process, in memory
    one.advance(end)
    print(f"one process: {exit_line(one)}")
    same = all(np.array_equal(np.asarray(v), np.asarray(one.outputs()[k]), equal_nan=True)
               for k, v in bed_side.outputs().items())
    print("every record the same bit for bit" if same else "the records differ")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:2]))
