"""`coupled-grate run` on the bed default scene (sousa_continuous, the default until the coupled lab
rig took its place), end to end: where its wall time goes, and the run file's records written in
blocks against one record at a time (the old path) in the same sitting.

    python benchmarks/default_run.py

Prints: the CLI's wall time (a subprocess, second run: the numba caches warm, output to a file),
the import of the command line, and in one process the scene's run with records written one at
a time (output.runfile.BLOCK = 1) and in blocks (the default), each split into the model's
stepping and the writer's share; the run files are compared record by record.
"""
from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
SCENE = "sousa_continuous"


def cli_wall(out):
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "coupled_grate.cli", "run", SCENE, "--quiet", "--out", str(out)], check=True,
                   stdout=subprocess.DEVNULL)
    return time.perf_counter() - t0


def import_wall():
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", "import coupled_grate.cli"], check=True)
    return time.perf_counter() - t0


def in_process(out, block):
    """(wall, stepping, writing) [s] of run_scene with records in blocks of `block`."""
    from coupled_grate.output import runfile
    from coupled_grate.bed.continuum.model import ContinuumBed
    from coupled_grate.run import run_scene
    spent = {"advance": 0.0, "write": 0.0}
    inside = {"advance": 0, "write": 0}

    def timed(f, key):                                      # the outermost call only (record calls flush)
        def g(*a, **k):
            inside[key] += 1
            t1 = time.perf_counter()
            try:
                return f(*a, **k)
            finally:
                inside[key] -= 1
                if inside[key] == 0:
                    spent[key] += time.perf_counter() - t1
        return g
    saved = runfile.BLOCK, ContinuumBed.advance, runfile.RunFile.record, runfile.RunFile.flush
    runfile.BLOCK = block
    ContinuumBed.advance = timed(saved[1], "advance")
    runfile.RunFile.record = timed(saved[2], "write")
    runfile.RunFile.flush = timed(saved[3], "write")
    try:
        t0 = time.perf_counter()
        run_scene(SCENE, out=out, progress=False)
        return time.perf_counter() - t0, spent["advance"], spent["write"]
    finally:
        runfile.BLOCK, ContinuumBed.advance, runfile.RunFile.record, runfile.RunFile.flush = saved


def same_records(a, b):
    import h5py
    with h5py.File(a) as f, h5py.File(b) as g:
        return all(np.array_equal(f["tasks"][k][()], g["tasks"][k][()], equal_nan=True) for k in f["tasks"]) and \
            np.array_equal(f["scales/time"][()], g["scales/time"][()])


def main():
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        cli_wall(tmp / "warm.h5")
        cli = cli_wall(tmp / "cli.h5")
        imp = min(import_wall() for _ in range(3))
        in_process(tmp / "warm2.h5", 64)                      # numba caches loaded in this process
        old = in_process(tmp / "one.h5", 1)
        new = in_process(tmp / "block.h5", 64)
        same = same_records(tmp / "one.h5", tmp / "block.h5") and same_records(tmp / "one.h5", tmp / "cli.h5")
    print(f"scene {SCENE}: `coupled-grate run` end to end (second run, subprocess) {cli:.2f} s; "
          f"importing the command line {imp:.2f} s")
    print(f"{'in one process':>22s} {'wall [s]':>9s} {'stepping [s]':>13s} {'writing records [s]':>20s}")
    for label, (wall, step, write) in (("one record at a time", old), ("blocks of 64", new)):
        print(f"{label:>22s} {wall:9.2f} {step:13.2f} {write:20.2f}")
    print(f"writing: {old[2] / max(new[2], 1e-9):.1f} x faster in blocks; the run {old[0] / new[0]:.2f} x; records "
          f"{'identical' if same else 'DIFFERENT'} (blocks, one at a time, the CLI)")


if __name__ == "__main__":
    main()
