"""A sweep's results: a journal every case's outcome is appended to as it ends (one JSON line,
flushed to disk: a driver killed at any moment loses no finished case, and a line it was writing
when killed is recognised as torn and ignored), and the results table made from it, results.h5
and results.csv, each written to a temporary file and renamed over the last (a crash never
leaves a corrupt table)."""
from __future__ import annotations

import csv
import dataclasses
import json
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

JOURNAL, TABLE_H5, TABLE_CSV = "journal.jsonl", "results.h5", "results.csv"


class Journal:
    """The append-only record of finished cases in `folder`."""

    def __init__(self, folder):
        self.path = Path(folder) / JOURNAL

    def load(self) -> dict:
        """{case key: its latest record}; a torn last line is skipped with a notice."""
        records = {}
        if not self.path.exists():
            return records
        lines = self.path.read_text(encoding="utf-8").splitlines()
        for n, line in enumerate(lines):
            try:
                r = json.loads(line)
            except json.JSONDecodeError:
                if n == len(lines) - 1:
                    print(f"{self.path}: its last line was cut off (a driver stopped while writing it): "
                          "that case runs again", file=sys.stderr)
                    continue
                raise ValueError(f"{self.path}: line {n + 1} is not a record; the journal is damaged") from None
            records[r["key"]] = r
        return records

    def append(self, record: dict) -> None:
        line = json.dumps(record, allow_nan=True) + "\n"
        with open(self.path, "a", encoding="utf-8") as f:
            if f.tell() and not self._ends_with_newline():
                f.write("\n")                     # after a torn line: start a fresh one
            f.write(line)
            f.flush()
            os.fsync(f.fileno())

    def _ends_with_newline(self) -> bool:
        with open(self.path, "rb") as f:
            f.seek(-1, os.SEEK_END)
            return f.read(1) == b"\n"


def run_file(case) -> str:
    """Where a case's run file goes, relative to the sweep's folder: named by its place in the
    design and its key, so that an extended or reordered design never writes over another's."""
    return f"runs/case_{case.index:05d}_{case.key[:8]}.h5"


def record(case, outcome, run="") -> dict:
    """The journal's line for a case's outcome (run: its run file, relative to the folder)."""
    return {"key": case.key, "index": case.index, "values": case.values, "point": list(case.point),
            "status": outcome.status, "outputs": outcome.outputs, "error": outcome.error,
            "wall_time": outcome.wall_time, "worker": outcome.worker, "run": run,
            "finished": time.strftime("%Y-%m-%dT%H:%M:%S")}


@dataclasses.dataclass
class Table:
    """The results in design order: one row per case that has run. values[key] (list of scene
    values), points (cases, keys) the design's coordinates, outputs[name] (nan where the case
    failed), status, error, wall_time, worker, run (each case's run file, relative to the
    folder; "" for a function's case); analysis {output: {index: array}}."""
    keys: list
    outputs_names: list
    index: np.ndarray
    case_keys: list
    values: dict
    points: np.ndarray
    outputs: dict
    status: list
    error: list
    wall_time: np.ndarray
    worker: list
    run: list
    attrs: dict
    analysis: dict = dataclasses.field(default_factory=dict)

    def ok(self) -> np.ndarray:
        return np.array([s == "ok" for s in self.status], bool)


def table(spec, cases, records) -> Table:
    """The table of `cases` (design order) that have a record."""
    rows = [(c, records[c.key]) for c in cases if c.key in records]
    outs = list(spec.outputs)
    nan = float("nan")

    def output(r, name):
        if name == "failed":
            return float(r["status"] != "ok")
        if r["status"] != "ok":
            return nan
        return r["wall_time"] if name == "wall_time" else r["outputs"].get(name, nan)

    return Table(keys=spec.keys, outputs_names=outs, index=np.array([c.index for c, _ in rows], int),
                 case_keys=[c.key for c, _ in rows], values={k: [c.values[k] for c, _ in rows] for k in spec.keys},
                 points=np.array([c.point for c, _ in rows], float).reshape(len(rows), len(spec.keys)),
                 outputs={n: np.array([output(r, n) for _, r in rows], float) for n in outs},
                 status=[r["status"] for _, r in rows], error=[r["error"] for _, r in rows],
                 wall_time=np.array([r["wall_time"] for _, r in rows], float), worker=[r["worker"] for _, r in rows],
                 run=[r.get("run", "") for _, r in rows],
                 attrs={"kind": "sweep", "name": spec.name, "design": spec.design, "scene": spec.scene,
                        "sweep": spec.text, "sweep_path": spec.path, "cases": len(cases)})


def _is_number(values) -> bool:
    return all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values)


def write_tables(folder, t: Table) -> tuple[Path, Path]:
    """results.h5 and results.csv in `folder`, each replaced atomically."""
    import h5py
    folder = Path(folder)
    h5, tmp = folder / TABLE_H5, folder / (TABLE_H5 + ".tmp")
    text = h5py.string_dtype()
    with h5py.File(tmp, "w") as f:
        f.attrs.update({k: v for k, v in t.attrs.items()})
        f.attrs["keys"], f.attrs["outputs"] = json.dumps(t.keys), json.dumps(t.outputs_names)
        f["index"], f["points"], f["wall_time"] = t.index, t.points, t.wall_time
        for name, data in (("key", t.case_keys), ("status", t.status), ("error", t.error), ("worker", t.worker),
                           ("run", t.run)):
            f.create_dataset(name, data=np.array(data, dtype=object), dtype=text)
        g = f.create_group("inputs")
        for k in t.keys:
            v = t.values[k]
            if _is_number(v):
                g[k] = np.array(v, float)
            else:
                g.create_dataset(k, data=np.array([json.dumps(x) if not isinstance(x, str) else x for x in v],
                                                  dtype=object), dtype=text)
        g = f.create_group("outputs")
        for n in t.outputs_names:
            g[n] = t.outputs[n]
        a = f.create_group("analysis")
        for n, indices in t.analysis.items():
            sub = a.create_group(n)
            for k, v in indices.items():
                sub[k] = v
    os.replace(tmp, h5)
    path, tmp = folder / TABLE_CSV, folder / (TABLE_CSV + ".tmp")
    with open(tmp, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["case", "status"] + t.keys + t.outputs_names + ["wall_time", "run", "error"])
        for i in range(len(t.index)):
            outs = ["" if math.isnan(t.outputs[n][i]) else repr(float(t.outputs[n][i])) for n in t.outputs_names]
            w.writerow([int(t.index[i]), t.status[i]] + [t.values[k][i] for k in t.keys] + outs
                       + [f"{t.wall_time[i]:.3f}", t.run[i], t.error[i]])
    os.replace(tmp, path)
    return h5, path


def read_table(path) -> Table:
    """A results.h5 back as a Table."""
    import h5py
    with h5py.File(path, "r") as f:
        if f.attrs.get("kind") != "sweep":
            raise ValueError(f"{path}: not a sweep's results table")
        keys, outs = json.loads(f.attrs["keys"]), json.loads(f.attrs["outputs"])
        s = lambda name: [x.decode() if isinstance(x, bytes) else x for x in f[name][()]]   # noqa: E731
        values = {}
        for k in keys:
            d = f["inputs"][k][()]
            values[k] = [x.decode() if isinstance(x, bytes) else x for x in d] if d.dtype.kind == "O" else list(d)
        analysis = {n: {k: v[()] for k, v in g.items()} for n, g in f["analysis"].items()}
        return Table(keys, outs, f["index"][()], s("key"), values, f["points"][()],
                     {n: f["outputs"][n][()] for n in outs}, s("status"), s("error"), f["wall_time"][()],
                     s("worker"), s("run"), dict(f.attrs), analysis)
