"""Reading run files back: times, tasks, grid and attributes as numpy arrays."""
from __future__ import annotations

from dataclasses import dataclass

import h5py
import numpy as np

from ..core.diagnostics import InputError


def _arrays(group) -> dict:
    """{path: array} of every dataset under `group` (a coupled run's "bed/T", "freeboard/T")."""
    out = {}
    group.visititems(lambda name, obj: out.update({name: obj[()]}) if isinstance(obj, h5py.Dataset) else None)
    return out


@dataclass
class Run:
    """A run file in memory: `time` [s], `iteration`, `tasks[name]` (time first; a coupled run's
    parts as "bed/<name>", "freeboard/<name>", "exchange/<name>", "coupling/<name>"), `grid`
    (likewise "bed/x"...), `grid_attrs` (a part's as "bed/<attr>"), `attrs`."""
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

    def part(self, name: str) -> "Run":
        """A coupled run's part ("bed", "freeboard") as a run of its own: its tasks, grid and grid
        attributes without the prefix; the times, attributes and particles shared."""
        cut = lambda d: {k[len(name) + 1:]: v for k, v in d.items() if k.startswith(name + "/")}   # noqa: E731
        return Run(self.path, self.time, self.iteration, cut(self.tasks), cut(self.grid), cut(self.grid_attrs),
                   self.attrs, self.particle_counts, self.logs)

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
            grid_attrs = dict(f["grid"].attrs)
            f["grid"].visititems(lambda name, obj: grid_attrs.update(
                {f"{name}/{a}": v for a, v in obj.attrs.items()}) if isinstance(obj, h5py.Group) else None)
            return Run(str(path), f["scales/time"][:], f["scales/iteration"][:], _arrays(f["tasks"]),
                       _arrays(f["grid"]), grid_attrs, dict(f.attrs), counts, logs)
    except OSError as e:
        raise InputError(f"{path}: cannot read the run file: {e}") from None
