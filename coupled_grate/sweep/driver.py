"""`coupled-grate sweep SWEEP.toml`: every case of a sweep run on a backend, resumably.

The folder (default: the sweep's name) holds runs/case_NNNNN_KEY.h5 (each case's run file, its
log beside it), journal.jsonl (every outcome as it ends), results.h5 / results.csv (the table) and,
for a Morris or Sobol design, the sensitivity indices in results.h5's /analysis. A rerun skips
the cases the journal has (failed or crashed ones too, unless `retry_failed`).
"""
from __future__ import annotations

import dataclasses
import sys
import time
from pathlib import Path

from .cases import make_cases, validate
from .evaluate import FunctionCase, SceneCase
from .results import Journal, record, run_file, table, write_tables

WRITE_EVERY = 2.0      # [s] at most this often the tables are rewritten while cases end (and at the end)
CASE_ROWS = 40         # a sweep of at most this many cases prints every case in its summary


class SweepStopped(Exception):
    """A sweep stopped by SIGTERM / SIGINT; `exit_code` 128 + the signal's number."""

    def __init__(self, signals, message):
        super().__init__(message)
        self.exit_code = signals.exit_code


@dataclasses.dataclass
class SweepRun:
    """What a sweep did: its folder, the table, the cases run now / skipped as done, and the
    analysis (sensitivity indices) when its design has one."""
    folder: Path
    table: object
    ran: int
    skipped: int
    seconds: float
    analysis: dict
    calibration: object = None


def backend_for(workers=None, scheduler=None, cluster=False, threads=1, host="127.0.0.1"):
    """The backend the command line's options name: --scheduler ADDRESS or --cluster (Dask),
    --workers 1 (serial), else a process pool of --workers (default 2)."""
    from .backends import Dask, Processes, Serial
    if scheduler or cluster:
        return Dask(scheduler=scheduler, workers=workers or 2, threads=threads, host=host)
    if workers == 1:
        return Serial()
    return Processes(workers=workers or 2, threads=threads)


def work_for(spec, function=None):
    """What a worker does with a case of `spec`: call `function` (or spec.function), else run the scene."""
    function = function if function is not None else (spec.function or None)
    return FunctionCase(function) if function is not None else SceneCase(spec.scene, spec.outputs, spec.threads)


def base_of(work) -> str | None:
    """What a function's cases vary, for their keys (None: the base scene's text)."""
    if isinstance(work, FunctionCase):
        name = work.name
        return f"function {name if isinstance(name, str) else name.__qualname__}"
    return None


class CaseRunner:
    """Runs batches of a sweep's cases on a backend in `folder`: the cases its journal already
    has are skipped (failed ones too unless retry_failed), each outcome is journaled as it ends,
    and the table of every case it was given is rewritten as they end (at most every
    WRITE_EVERY s) and after each batch. `records`: {case key: its journal record}."""

    def __init__(self, spec, folder, backend, work, progress=True, base_text=None):
        self.spec, self.folder, self.backend, self.work, self.progress = spec, Path(folder), backend, work, progress
        self.base_text, self.signals = base_text, None
        (self.folder / "runs").mkdir(parents=True, exist_ok=True)
        self.journal = Journal(self.folder)
        self.records = self.journal.load()
        self.cases, self._known = [], set()

    def table(self):
        return table(self.spec, self.cases, self.records)

    @property
    def stopped(self) -> bool:
        """A signal stopped the last batch."""
        return self.signals is not None and self.signals.requested

    def _complete(self, done):
        """Outputs added to the sweep since a case ran are extracted from its run file, kept in
        runs/ (a new journal line); a case whose run file is gone runs again."""
        if not isinstance(self.work, SceneCase):
            return
        from ..output.read import read_run
        from .extract import DRIVER, extract
        wanted = [n for n in self.spec.outputs if n not in DRIVER]
        for r in done:
            missing = [n for n in wanted if n not in r["outputs"]]
            if r["status"] != "ok" or not missing:
                continue
            path = self.folder / r.get("run", "")
            try:
                r["outputs"].update(extract(missing, read_run(path)))
                self.journal.append(r)
            except Exception:                        # gone, or unreadable: the case runs again
                del self.records[r["key"]]

    def run(self, cases, retry_failed=False) -> int:
        """Run what of `cases` is not done; the number run."""
        for c in cases:
            if (c.index, c.key) not in self._known:         # a design may hold a point twice (Morris)
                self._known.add((c.index, c.key))
                self.cases.append(c)
        records, spec = self.records, self.spec
        self._complete([records[c.key] for c in {c.key: c for c in cases}.values() if c.key in records])
        todo = [c for c in {c.key: c for c in cases}.values()
                if c.key not in records or (retry_failed and records[c.key]["status"] != "ok")]
        scene = isinstance(self.work, SceneCase)
        tasks = [(c, (self.work, c.key, c.changes(spec), c.values, str(self.folder / run_file(c))))
                 for c in todo]
        state = {"running": 0, "done": 0, "failed": 0, "written": time.perf_counter()}
        bar = _bar(len(todo), 0, spec.name, self.progress)

        def started(case):
            state["running"] += 1
            _postfix(bar, state)

        def done(case, outcome):
            records[case.key] = r = record(case, outcome, run_file(case) if scene else "")
            self.journal.append(r)
            state["running"] -= 1
            state["done" if outcome.status == "ok" else "failed"] += 1
            if outcome.status != "ok":
                bar.write(f"case {case.index} {outcome.status}: {outcome.error}")
            bar.update(1)
            _postfix(bar, state)
            if time.perf_counter() - state["written"] > WRITE_EVERY:
                write_tables(self.folder, self.table())
                state["written"] = time.perf_counter()

        from ..core.interrupt import StopOnSignal
        try:
            with StopOnSignal("stopping the sweep: the cases running now run again next time") as signals:
                self.signals = signals
                if tasks:
                    self.backend.run(tasks, started, done, lambda: signals.requested)
        finally:
            bar.close()
            write_tables(self.folder, self.table())
        return len(todo)


def run_sweep(spec, *, folder=None, backend=None, retry_failed=False, progress=True, function=None,
              validate_scenes=True, out=sys.stdout) -> SweepRun:
    """Run the sweep `spec` (sweep.spec.SweepSpec). function: a callable or a registered name
    (sensitivity.FUNCTIONS) of the case's values to call instead of running the scene (the API's
    analytic cases). Raises SceneError for a bad case before anything runs."""
    from .sensitivity import analyse
    t0 = time.perf_counter()
    work = work_for(spec, function)
    backend = backend or backend_for()
    if spec.design == "calibration":
        return _run_calibration(spec, work, folder, backend, progress, validate_scenes, out, t0)
    cases = make_cases(spec, base_of(work))
    if isinstance(work, SceneCase) and validate_scenes:
        validate(spec, cases)
    runner = CaseRunner(spec, folder or spec.name, backend, work, progress)
    ran = runner.run(cases, retry_failed)
    t = runner.table()
    if runner.stopped:
        raise _stopped(runner, spec, sum(c.key in runner.records for c in cases), len(cases))
    t.analysis = analyse(spec, t) if len(t.index) == len(cases) else {}     # an interrupted sweep: none
    if t.analysis:
        write_tables(runner.folder, t)
    result = SweepRun(runner.folder, t, ran, len({c.key for c in cases}) - ran, time.perf_counter() - t0, t.analysis)
    if out is not None:
        print(summary(spec, result, backend), file=out)
    return result


def _stopped(runner, spec, done, total):
    return SweepStopped(runner.signals, f"{runner.folder}: sweep '{spec.name}' stopped by {runner.signals.name}: "
                                        f"{done} of {total} cases done and kept; run the same command again to go on")


def _run_calibration(spec, work, folder, backend, progress, validate_scenes, out, t0):
    """A calibration design: its cases are the fit's evaluations (calibrate.py)."""
    from ..scene.load import resolve_scene
    from .calibrate import calibrate, report
    from .cases import cases_to_check
    base_text = base_of(work) or resolve_scene(spec.scene).text
    if isinstance(work, SceneCase) and validate_scenes:
        validate(spec, cases_to_check(spec))
    runner = CaseRunner(spec, folder or spec.name, backend, work, progress, base_text)
    try:
        cal = calibrate(spec, runner)
    except KeyboardInterrupt:
        if runner.stopped:
            raise _stopped(runner, spec, len(runner.records), len(runner.cases)) from None
        raise
    t = runner.table()
    t.analysis = {"calibration": cal.arrays()}
    write_tables(runner.folder, t)
    result = SweepRun(runner.folder, t, len(runner.cases), 0, time.perf_counter() - t0, t.analysis)
    result.calibration = cal
    if out is not None:
        print(summary(spec, result, backend) + "\n" + report(spec, cal), file=out)
    return result


def _bar(total, initial, name, enabled):
    from tqdm import tqdm
    return tqdm(total=total, initial=initial, desc=name, unit="case", disable=not enabled, dynamic_ncols=True)


def _postfix(bar, state):
    bar.set_postfix_str(f"ok {state['done']}, failed {state['failed']}, running {state['running']}", refresh=False)


def _cell(v) -> str:
    return f"{v:.5g}" if isinstance(v, (float, int)) and not isinstance(v, bool) else str(v)


def summary(spec, result: SweepRun, backend) -> str:
    """The sweep's end: its cases and where they are, each output's range over the cases that
    ran, the failures by case, and the analysis."""
    import numpy as np
    t = result.table
    ok = t.ok()
    lines = [f"{result.folder}: sweep '{spec.name}' ({spec.design}, {len(spec.keys)} keys, "
             f"{t.attrs['cases']} cases): {int(ok.sum())} ok, {int((~ok).sum())} failed or crashed; "
             f"ran {result.ran} now on {backend.name}, {result.skipped} already done; {result.seconds:.1f} s",
             f"  results {result.folder / 'results.h5'} and results.csv"]
    width = max(len(n) for n in t.outputs_names) if t.outputs_names else 8
    if ok.any():
        lines.append(f"  {'output':{width}s}  {'min':>11s} {'median':>11s} {'max':>11s}")
        for n in t.outputs_names:
            v = t.outputs[n][ok]
            v = v[np.isfinite(v)]
            if len(v):
                lines.append(f"  {n:{width}s}  {v.min():11.5g} {np.median(v):11.5g} {v.max():11.5g}")
            else:
                lines.append(f"  {n:{width}s}  (no finite value)")
    if 0 < len(t.index) <= CASE_ROWS:                  # a small sweep: every case on its row
        names = t.keys + [n for n in t.outputs_names if n != "failed"]
        cells = [[str(t.index[i]), t.status[i]] + [_cell(t.values[k][i]) for k in t.keys]
                 + [_cell(t.outputs[n][i]) for n in names[len(t.keys):]] for i in range(len(t.index))]
        head = ["case", "status"] + [n.split(".")[-1] for n in names]
        widths = [max(len(h), *(len(c[j]) for c in cells)) for j, h in enumerate(head)]
        lines.append("  " + "  ".join(h.rjust(w) for h, w in zip(head, widths)))
        lines.extend("  " + "  ".join(c.rjust(w) for c, w in zip(row, widths)) for row in cells)
    for i in np.flatnonzero(~ok)[:20]:
        lines.append(f"  case {t.index[i]} {t.status[i]}: {t.error[i]}")
    if (~ok).sum() > 20:
        lines.append(f"  ... {(~ok).sum() - 20} more failures in results.csv")
    if result.analysis and result.calibration is None:
        from .sensitivity import report
        lines.append(report(spec, result.analysis))
    return "\n".join(lines)
