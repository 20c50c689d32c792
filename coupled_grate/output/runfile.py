"""The HDF5 run file: /scales/time and /scales/iteration, /tasks/<name> with time first, /grid.

Layout (h5py): root attributes `scene` (the TOML text), `scene_path`, `version`, `command`;
/grid holds the static discretisation (its attributes: geometry, dt, ...); each task dataset has its
first dimension attached to /scales/time as an HDF5 dimension scale.

A model with `particles()` (the DEM) also fills /particles: each per-particle array concatenated
over the records, with /particles/start and /particles/count (one entry per record, on the time
scale) telling which rows belong to a record; `<run>.xdmf` beside the run file describes them for
ParaView (output/xdmf.py).

Crash safety: records are appended to `<run>.h5.partial`; the run file itself only ever appears by
`os.replace` of a complete copy (at each checkpoint, on failure, at the end), so a reader never sees
half a file and a crash never leaves a corrupt one.

Records are kept in memory and written in blocks (BLOCK records, or BLOCK_BYTES of them, and before
every publish and close): one HDF5 write per dataset per block instead of per record (a record of
the default scene's twenty small datasets cost 3 ms in h5py's per-call overhead, 4 of its 10 s).
The run file appears only at a publish, which writes the block first, so nothing a reader sees
changes.
"""
from __future__ import annotations

import os
import shutil
from pathlib import Path

import h5py
import numpy as np

from ..core.diagnostics import InputError
from .xdmf import write_fields_xdmf, write_particles_xdmf


BLOCK = 64                      # records kept in memory before they are written
BLOCK_BYTES = 64 * 2 ** 20      # or this much of them


class RunFile:
    """Append-only writer of one run's records; `publish()` makes what is written visible."""

    def __init__(self, path, *, grid: dict, attrs: dict, resume_time: float | None = None):
        """Start `path`, or (resume_time given, `path` existing) continue it after that time.
        InputError if the file cannot be written or belongs to another grid."""
        self.path = Path(path)
        self.pending, self.pending_bytes, self.latest_logs = [], 0, None
        self.work = self.path.with_name(self.path.name + ".partial")
        self.xdmf = self.path.with_suffix(".xdmf")
        if self.path.is_dir() or not self.path.parent.is_dir():
            raise InputError(f"{self.path}: cannot write the run file here (no such folder, or a folder)")
        try:
            if resume_time is not None and self.path.exists():
                shutil.copyfile(self.path, self.work)
                self.h5 = h5py.File(self.work, "a")
                self._check_grid(grid)
                self._truncate_after(resume_time)
                for k, v in attrs.items():
                    self.h5.attrs[k] = v
            else:
                self.h5 = h5py.File(self.work, "w")
                self._start(grid, attrs)
        except (OSError, KeyError, InputError) as e:
            if getattr(self, "h5", None) is not None:
                self.h5.close()
            self.work.unlink(missing_ok=True)
            if isinstance(e, InputError):
                raise
            raise InputError(f"{self.path}: cannot continue this run file: {e}") from None

    def _check_grid(self, grid):
        for name, new in _leaves(grid):
            if name.split("/")[-1] != "x":
                continue
            old = self.h5[f"grid/{name}"][:] if f"grid/{name}" in self.h5 else np.zeros(0)
            if old.shape != new.shape or not np.array_equal(old, new):
                raise InputError(f"{self.path}: the run file holds another grid ({old.size} columns in grid/{name}, "
                                 f"the scene has {new.size}); choose another --out")

    def _start(self, grid, attrs):
        for k, v in attrs.items():
            self.h5.attrs[k] = v
        _write_group(self.h5.create_group("grid"), grid)
        s = self.h5.create_group("scales")
        for name, dtype in (("time", "f8"), ("iteration", "i8")):
            s.create_dataset(name, shape=(0,), maxshape=(None,), dtype=dtype)
        s["time"].make_scale("time")
        self.h5.create_group("tasks")

    def _truncate_after(self, t):
        self._cut(int(np.searchsorted(self.h5["scales/time"][:], t + 1e-12, side="right")))

    def _cut(self, n):
        """Keep the first n records of every dataset (and of the particles their rows)."""
        for ds in list(self.h5["scales"].values()) + datasets(self.h5["tasks"]):
            if ds.shape[0] > n:
                ds.resize(n, axis=0)
        if "particles" in self.h5:
            g = self.h5["particles"]
            for name in ("start", "count"):
                g[name].resize(min(n, g[name].shape[0]), axis=0)
            rows = int(g["start"][-1] + g["count"][-1]) if g["start"].shape[0] else 0
            for name, ds in g.items():
                if name not in ("start", "count") and ds.shape[0] > rows:
                    ds.resize(rows, axis=0)

    def has_records(self) -> bool:
        return self.h5["scales/time"].shape[0] > 0 or bool(self.pending)

    def record(self, model) -> None:
        """Keep the model's outputs at its current time (copies: the model goes on changing its
        arrays) for the next block."""
        rec = {"tasks": {name: np.array(value, dtype=float) for name, value in model.outputs().items()},
               "particles": ({name: np.array(v) for name, v in model.particles().items()}
                             if hasattr(model, "particles") else None),
               "iteration": int(model.step), "time": float(model.time)}
        if hasattr(model, "logs"):
            self.latest_logs = {name: np.array(v) for name, v in model.logs().items()}
        self.pending.append(rec)
        self.pending_bytes += sum(v.nbytes for v in rec["tasks"].values()) + sum(
            v.nbytes for v in (rec["particles"] or {}).values())
        if len(self.pending) >= BLOCK or self.pending_bytes >= BLOCK_BYTES:
            self.flush()

    def flush(self) -> None:
        """Write the records kept so far, a block per dataset (the tasks and particles first, the
        time scales last, so that an interrupted block is cut off by `_consistent`)."""
        if not self.pending:
            return
        recs, n, k = self.pending, self.h5["scales/time"].shape[0], len(self.pending)
        if recs[0]["particles"] is not None:
            self._write_particles([r["particles"] for r in recs], n)
        if self.latest_logs is not None:
            logs = self.h5.require_group("logs")
            for name, value in self.latest_logs.items():
                if name in logs:
                    del logs[name]
                logs[name] = value
        tasks = self.h5["tasks"]
        for name, value in recs[0]["tasks"].items():
            if name not in tasks:
                ds = tasks.create_dataset(name, shape=(0,) + value.shape, maxshape=(None,) + value.shape,
                                          dtype="f8", chunks=(max(1, 4096 // max(1, value.size)),) + value.shape)
                ds.dims[0].attach_scale(self.h5["scales/time"])
            ds = tasks[name]
            ds.resize(n + k, axis=0)
            ds[n:n + k] = np.stack([r["tasks"][name] for r in recs])
        for name in ("iteration", "time"):
            ds = self.h5["scales"][name]
            ds.resize(n + k, axis=0)
            ds[n:n + k] = np.array([r[name] for r in recs])
        self.pending, self.pending_bytes = [], 0

    def _write_particles(self, records, n: int) -> None:
        """Append the per-particle arrays of consecutive records to /particles (rows first,
        start/count last)."""
        g = self.h5.require_group("particles")
        if "start" not in g:
            for name in ("start", "count"):
                g.create_dataset(name, shape=(0,), maxshape=(None,), dtype="i8").dims[0].attach_scale(
                    self.h5["scales/time"])
        rows = int(g["start"][n - 1] + g["count"][n - 1]) if n else 0
        counts = np.array([len(next(iter(r.values()))) if r else 0 for r in records], np.int64)
        for name, value in records[0].items():
            if name not in g:
                g.create_dataset(name, shape=(0,) + value.shape[1:], maxshape=(None,) + value.shape[1:],
                                 dtype=value.dtype, chunks=(4096,) + value.shape[1:])
            total = int(counts.sum())
            g[name].resize(rows + total, axis=0)
            g[name][rows:rows + total] = np.concatenate([r[name] for r in records])
        for name, value in (("start", rows + np.cumsum(counts) - counts), ("count", counts)):
            g[name].resize(n + len(records), axis=0)
            g[name][n:n + len(records)] = value

    def _consistent(self):
        """Cut every dataset to the records that are complete (as many as /scales/time holds)."""
        self._cut(self.h5["scales/time"].shape[0])

    def publish(self) -> None:
        """Make the records so far the run file, atomically."""
        self.flush()
        self._consistent()
        self.h5.flush()
        write_particles_xdmf(self.h5, self.path.name, self.xdmf)
        write_fields_xdmf(self.h5, self.path.name, self.xdmf)
        self.h5.close()
        tmp = self.path.with_name(self.path.name + ".tmp")
        shutil.copyfile(self.work, tmp)
        os.replace(tmp, self.path)
        self.h5 = h5py.File(self.work, "a")

    def close(self) -> None:
        """Finish: the work file becomes the run file."""
        self.flush()
        self._consistent()
        write_particles_xdmf(self.h5, self.path.name, self.xdmf)
        write_fields_xdmf(self.h5, self.path.name, self.xdmf)
        self.h5.close()
        os.replace(self.work, self.path)


def _write_group(group, content: dict) -> None:
    """A grid description into `group`: arrays as datasets, "attrs" as attributes, dicts as
    sub-groups (a coupled run's /grid/bed, /grid/freeboard)."""
    for k, v in content.items():
        if k == "attrs":
            for a, b in v.items():
                group.attrs[a] = b
        elif isinstance(v, dict):
            _write_group(group.create_group(k), v)
        else:
            group[k] = v


def _leaves(content: dict, prefix=""):
    """(path, array) of every array in a nested grid description."""
    for k, v in content.items():
        if k == "attrs":
            continue
        if isinstance(v, dict):
            yield from _leaves(v, f"{prefix}{k}/")
        else:
            yield f"{prefix}{k}", np.asarray(v)


def datasets(group) -> list:
    """Every dataset under an HDF5 group, sub-groups included (a coupled run's tasks/bed/...)."""
    found = []
    group.visititems(lambda name, obj: found.append(obj) if isinstance(obj, h5py.Dataset) else None)
    return found
