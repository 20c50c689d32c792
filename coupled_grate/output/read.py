"""Reading run files back: times, tasks, grid and attributes as numpy arrays."""
from __future__ import annotations

from dataclasses import dataclass

import h5py
import numpy as np

from ..core.diagnostics import InputError


@dataclass
class Run:
    """A run file in memory: `time` [s], `iteration`, `tasks[name]` (time first), `grid`, `attrs`."""
    path: str
    time: np.ndarray
    iteration: np.ndarray
    tasks: dict
    grid: dict
    grid_attrs: dict
    attrs: dict
    particle_counts: np.ndarray | None = None
    logs: dict | None = None

    def at(self, name: str, t: float):
        """The record of task `name` nearest to time t."""
        return self.tasks[name][int(np.argmin(np.abs(self.time - t)))]

    @property
    def has_particles(self) -> bool:
        return self.particle_counts is not None

    def particles(self, k: int) -> dict:
        """The per-particle arrays of record k (DEM runs): position (n, 2), vx, vy, omega, radius,
        id, birth; read from the file on demand."""
        with h5py.File(self.path, "r") as f:
            g = f["particles"]
            a, n = int(g["start"][k]), int(g["count"][k])
            return {name: ds[a:a + n] for name, ds in g.items() if name not in ("start", "count")}


def read_run(path) -> Run:
    """Load a run file; InputError naming the file if it is not one."""
    try:
        with h5py.File(path, "r") as f:
            if "scales" not in f or "tasks" not in f:
                raise InputError(f"{path}: not a coupled_grate run file (no /scales or /tasks)")
            counts = f["particles/count"][:] if "particles" in f else None
            logs = {k: v[:] for k, v in f["logs"].items()} if "logs" in f else {}
            return Run(str(path), f["scales/time"][:], f["scales/iteration"][:],
                       {k: v[:] for k, v in f["tasks"].items()},
                       {k: v[:] for k, v in f["grid"].items()}, dict(f["grid"].attrs), dict(f.attrs),
                       counts, logs)
    except OSError as e:
        raise InputError(f"{path}: cannot read the run file: {e}") from None
