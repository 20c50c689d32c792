"""What a worker does with one case: run its scene to a run file and extract the outputs (or call
a Python function of the case's values, the API's way and the analytic check cases'), timed,
every Python error caught and returned as the case's error (its type and message). Picklable, so the same objects go to
the process pool and to Dask."""
from __future__ import annotations

import contextlib
import dataclasses
import time
from pathlib import Path


class Interrupted(Exception):
    """A case's run stopped by a signal (its number the argument): not a result; it runs again."""


@dataclasses.dataclass(frozen=True)
class Outcome:
    """A case's result: status "ok" | "failed" | "crashed" (or "interrupted": no result, the
    case is not recorded and runs again), outputs {name: float}, the error's
    last line (and traceback for a Python error), the case's wall time [s] and who ran it."""
    key: str
    status: str
    outputs: dict
    error: str = ""
    wall_time: float = 0.0
    worker: str = ""


def _set_threads(n):
    try:
        import numba
        numba.set_num_threads(max(1, min(int(n), numba.config.NUMBA_NUM_THREADS)))
    except ImportError:                 # pragma: no cover - numba is a dependency
        pass


@dataclasses.dataclass(frozen=True)
class SceneCase:
    """Run `scene` (resolve_scene's argument) with `changes` to `run_file`, its log beside it,
    and collect `outputs` from the run file."""
    scene: str
    outputs: tuple
    threads: int = 1

    def __call__(self, key, changes, values, run_file):
        from ..output.read import read_run
        from ..run import run_scene
        from .extract import extract
        _set_threads(self.threads)
        run_file = Path(run_file)
        with open(run_file.with_suffix(".log"), "w", encoding="utf-8") as log, \
                contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
            code = run_scene(self.scene, out=run_file, progress=False, changes=changes,
                             command=f"coupled-grate sweep (case {key})")
        if code != 0:                   # run_scene returns 128 + the signal's number when one stopped it
            raise Interrupted(code - 128)
        return extract(self.outputs, read_run(run_file))


@dataclasses.dataclass(frozen=True)
class FunctionCase:
    """Call FUNCTIONS[name](values) -> {output: value}, or `name` itself when it is a function
    (the API's: it must be importable where the case runs)."""
    name: str

    def __call__(self, key, changes, values, run_file):
        if not isinstance(self.name, str):
            return self.name(values)
        from .sensitivity import FUNCTIONS
        return FUNCTIONS[self.name](values)


def evaluate(work, key, changes, values, run_file, worker="") -> Outcome:
    """One case through `work` (SceneCase or FunctionCase), never raising for a Python error."""
    import os
    import socket
    worker = worker or f"{socket.gethostname()}:{os.getpid()}"
    t0 = time.perf_counter()
    try:
        outputs = work(key, changes, values, run_file)
        outputs = {k: float(v) for k, v in outputs.items()}
        return Outcome(key, "ok", outputs, "", time.perf_counter() - t0, worker)
    except Interrupted as e:                      # outputs {"signal": its number}
        return Outcome(key, "interrupted", {"signal": float(e.args[0])}, f"stopped by signal {e.args[0]}",
                       time.perf_counter() - t0, worker)
    except Exception as e:                        # the case failed; the sweep goes on (and says so)
        return Outcome(key, "failed", {}, f"{type(e).__name__}: {' '.join(str(e).split())}",
                       time.perf_counter() - t0, worker)
