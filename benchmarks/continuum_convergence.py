"""Error against wall time of the continuum bed on the continuous case (Sousa & Azevedo test iii).

What it measures: the continuous case (feed, 1 s of vibration at the start of every 60 s) is run for
`--end` s (default 180 s, three vibration cycles) on two refinement series,

  * grid: nx = 25, 50, 100, 200 (ny = nx // 2, so elements are about square) at dt = 2.5 ms,
  * time step: dt = 10, 5, 2.5, 1.25 ms at nx = 100,

and each run is compared with a reference run, the finest of both (nx = 200, dt = 1.25 ms):

  * bed-mass error: max over the records (every 1 s) of |M - M_ref| / M_ref,
  * profile error: at t = 1, 61, 121, ... s (just after each vibration) and at the end, the bed
    thickness of the run, interpolated at the reference's element centres, minus the reference's,
    in the L2 norm relative to the reference's; the max over those times is reported.

The wall time is that of the `advance` calls only, after a warm-up run has compiled the kernels (or
loaded them from numba's cache). If the reference is estimated (from the nx = 200, dt = 2.5 ms run)
to overrun `--budget`, the script says so and takes the finest run it has as the reference.

Output: a markdown table (also written to docs/figures/continuum_convergence.md), the observed order
of convergence between successive refinements (log2 of the error ratio: both series halve h or dt)
and a figure docs/figures/continuum_convergence.png (errors against wall time, log-log).

Run:  python benchmarks/continuum_convergence.py [--end 180] [--budget 900]
      python benchmarks/continuum_convergence.py --quick     (a smoke run of about a minute)
"""
from __future__ import annotations

import argparse
import math
import re
import time
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import numpy as np

from coupled_grate.scene.build import build_bed
from coupled_grate.scene.load import load_scene_text

FIGURES = Path(__file__).resolve().parents[1] / "docs" / "figures"
VIBRATION_PERIOD = 60.0   # [s] of the continuous case
AFTER_VIBRATION = 1.0     # [s]: vibration is on for the first 1 s of each period
RECORD_INTERVAL = 1.0     # [s] between bed-mass records

FULL = dict(grid_nx=(25, 50, 100, 200), grid_dt=2.5e-3, step_nx=100,
            step_dt=(10e-3, 5e-3, 2.5e-3, 1.25e-3), reference=(200, 1.25e-3), end=180.0)
QUICK = dict(grid_nx=(25, 50), grid_dt=2.5e-3, step_nx=100, step_dt=(10e-3, 5e-3),
             reference=(100, 2.5e-3), end=65.0)


# ------------------------------------------------------------------------------------------ runs
@dataclass
class Run:
    """One simulation: its discretisation, wall time, records, and errors once compared."""
    nx: int
    dt: float
    wall: float = math.nan
    substeps_per_step: float = math.nan
    times: np.ndarray = None            # record times [s]
    mass: np.ndarray = None             # bed mass [kg] at `times`
    profiles: dict = field(default_factory=dict)   # profile time -> (x, thickness) [m]
    error: str | None = None            # the failure message of a run that failed
    mass_error: float = math.nan
    profile_error: float = math.nan

    @property
    def ny(self):
        return self.nx // 2

    @property
    def key(self):
        return (self.nx, round(self.dt * 1e6))


def scene_text(nx: int, dt: float, end: float) -> str:
    """The continuous case's TOML with the grid, time step and end time replaced."""
    text = (resources.files("coupled_grate") / "scenes" / "sousa_continuous.toml").read_text()
    for key, value in (("dt", repr(dt)), ("end", repr(float(end))), ("nx", str(nx)), ("ny", str(nx // 2))):
        text, n = re.subn(rf"^{key} = .*$", f"{key} = {value}", text, flags=re.M)
        assert n == 1, f"key {key} found {n} times in the scene"
    return text


def build(nx: int, dt: float, end: float):
    return build_bed(load_scene_text(scene_text(nx, dt, end), f"convergence nx {nx} dt {dt:g}").scene)


def record_times(end: float) -> np.ndarray:
    return np.arange(RECORD_INTERVAL, end + 1e-9, RECORD_INTERVAL)


def profile_times(end: float) -> list[float]:
    """Just after each vibration (1, 61, 121, ... s) and the end."""
    times = list(np.arange(AFTER_VIBRATION, end + 1e-9, VIBRATION_PERIOD))
    if not times or end - times[-1] > 1e-9:
        times.append(end)
    return [float(t) for t in times]


def simulate(run: Run, end: float) -> Run:
    """Advance `run` to `end`, timing the advance calls only; a failure is kept as its message."""
    model = build(run.nx, run.dt, end)
    times, shots = record_times(end), set(profile_times(end))
    x = (np.arange(model.nx) + 0.5) * model.dx
    mass, wall = [], 0.0
    try:
        for t in times:
            t0 = time.perf_counter()
            model.advance(t)
            wall += time.perf_counter() - t0
            mass.append(model.balance()["bed"])
            if float(t) in shots:
                run.profiles[float(t)] = (x, model.surface_height().copy())
    except Exception as exc:  # a NumericalFailure or any other: report it, go on with the others
        run.error = f"{type(exc).__name__}: {exc}"
    run.wall, run.times, run.mass = wall, times[:len(mass)], np.array(mass)
    run.substeps_per_step = model.counters[3] / max(model.step, 1)
    return run


# ------------------------------------------------------------------------------------------ errors
def mass_error(run: Run, ref: Run) -> float:
    """max over the records of |M - M_ref| / M_ref."""
    return float(np.max(np.abs(run.mass - ref.mass) / ref.mass))


def profile_error(run: Run, ref: Run) -> float:
    """max over the profile times of ||h - h_ref||_2 / ||h_ref||_2 at the reference's centres."""
    errors = []
    for t, (x_ref, h_ref) in ref.profiles.items():
        x, h = run.profiles[t]
        errors.append(np.linalg.norm(np.interp(x_ref, x, h) - h_ref) / np.linalg.norm(h_ref))
    return float(max(errors))


def compare(runs, ref: Run) -> None:
    for run in runs:
        if run.error is None and len(run.mass) == len(ref.mass):
            run.mass_error, run.profile_error = mass_error(run, ref), profile_error(run, ref)


def orders(series: list[Run], attr: str) -> list[float]:
    """log2 of the ratio of successive errors (each refinement halves dx or dt)."""
    out = []
    for coarse, fine in zip(series, series[1:]):
        a, b = getattr(coarse, attr), getattr(fine, attr)
        out.append(math.log2(a / b) if a > 0 and b > 0 else math.nan)
    return out


# ------------------------------------------------------------------------------------------ report
def fmt(value: float, spec: str) -> str:
    return "-" if not math.isfinite(value) else format(value, spec)


def table(rows: list[tuple[str, Run]]) -> str:
    lines = ["| series | nx | ny | dt [ms] | sub-steps per step | wall [s] | bed-mass error | profile error |",
             "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for label, r in rows:
        if r.error is not None:
            tail = f"failed at t = {r.times[-1] if len(r.times) else 0:g} s: {r.error}"
            lines.append(f"| {label} | {r.nx} | {r.ny} | {r.dt * 1e3:g} | {fmt(r.substeps_per_step, '.2f')} "
                         f"| {fmt(r.wall, '.2f')} | {tail} | |")
            continue
        lines.append(f"| {label} | {r.nx} | {r.ny} | {r.dt * 1e3:g} | {r.substeps_per_step:.2f} "
                     f"| {r.wall:.2f} | {fmt(r.mass_error, '.3e')} | {fmt(r.profile_error, '.3e')} |")
    return "\n".join(lines)


def order_lines(name: str, series: list[Run], step_label) -> list[str]:
    mass, prof = orders(series, "mass_error"), orders(series, "profile_error")
    lines = [f"Observed order, {name} (log2 of successive error ratios):", ""]
    for (c, f), om, op in zip(zip(series, series[1:]), mass, prof):
        lines.append(f"- {step_label(c)} -> {step_label(f)}: bed mass {fmt(om, '.2f')}, "
                     f"profile {fmt(op, '.2f')}")
    return lines + [""]


def plain_ticks(ax, ticker) -> None:
    """Tick labels as plain numbers (0.02, not 2 x 10^-2), minor ticks labelled at 2-5 x 10^k."""
    def minor(v, _):
        return f"{v:g}" if f"{v:.0e}"[0] in "2345" else ""
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_formatter(ticker.FuncFormatter(lambda v, _: f"{v:g}"))
        axis.set_minor_formatter(ticker.FuncFormatter(minor))


def figure(grid: list[Run], steps: list[Run], grid_dt: float, step_nx: int, ref: Run, path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib import ticker

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), constrained_layout=True)
    panels = (("mass_error", "bed-mass error  max |M - M_ref| / M_ref"),
              ("profile_error", "profile error  max ||h - h_ref|| / ||h_ref||"))
    series = ((grid, f"grid, dt = {grid_dt * 1e3:g} ms", "o-", lambda r: f"nx {r.nx}", (5, 5)),
              (steps, f"time step, nx = {step_nx}", "s--", lambda r: f"{r.dt * 1e3:g} ms", (5, -12)))
    for ax, (attr, title) in zip(axes, panels):
        for runs, label, style, tag, (dx, dy) in series:   # labels of the two series on either side
            ok = [r for r in runs if getattr(r, attr) > 0]   # drops failures (nan) and the reference (0)
            if not ok:
                continue
            w, e = [r.wall for r in ok], [getattr(r, attr) for r in ok]
            line, = ax.loglog(w, e, style, label=label)
            for i, (r, wi, ei) in enumerate(zip(ok, w, e)):   # staggered: close points stay readable
                offset = (dx, dy + math.copysign(9, dy) * (i % 2))
                ax.annotate(tag(r), (wi, ei), textcoords="offset points", xytext=offset, fontsize=8,
                            color=line.get_color())
        plain_ticks(ax, ticker)
        ax.margins(0.12)                     # room for the labels of the end points
        ax.set_xlabel("wall time [s]")
        ax.set_ylabel("relative error")
        ax.set_title(title, fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"Continuum bed, continuous case, {ref.times[-1]:g} s simulated: error against the "
                 f"reference nx = {ref.nx}, dt = {ref.dt * 1e3:g} ms ({ref.wall:.1f} s wall)", fontsize=10)
    fig.savefig(path, dpi=130)
    plt.close(fig)


# ------------------------------------------------------------------------------------------ main
def warm_up() -> None:
    t0 = time.perf_counter()
    build(25, 0.01, 1.0).advance(0.05)
    print(f"warm-up (compile or load from cache): {time.perf_counter() - t0:.2f} s", flush=True)


def run_all(cfg: dict, end: float, budget: float, notes: list[str]):
    """The grid and time-step series, then the reference if it fits the budget."""
    done: dict = {}
    start = time.perf_counter()

    def get(nx, dt):
        key = Run(nx, dt).key
        if key not in done:
            done[key] = simulate(Run(nx, dt), end)
            r = done[key]
            status = "ok" if r.error is None else f"FAILED: {r.error}"
            print(f"  nx {nx:4d} dt {dt * 1e3:5.3g} ms: {r.wall:7.2f} s wall, "
                  f"{r.substeps_per_step:.2f} sub-steps per step, {status}", flush=True)
        return done[key]

    grid = [get(nx, cfg["grid_dt"]) for nx in cfg["grid_nx"]]
    steps = [get(cfg["step_nx"], dt) for dt in cfg["step_dt"]]
    ref_nx, ref_dt = cfg["reference"]
    ref = Run(ref_nx, ref_dt)
    if ref.key not in done:
        base = max((r for r in done.values() if r.nx == ref_nx and r.error is None),
                   key=lambda r: r.dt, default=None)  # e.g. nx = 200, dt = 2.5 ms
        estimate = base.wall * base.dt / ref_dt if base else 0.0
        elapsed = time.perf_counter() - start
        if elapsed + estimate > budget:
            notes.append(f"The reference nx = {ref_nx}, dt = {ref_dt * 1e3:g} ms would take about "
                         f"{estimate:.0f} s (from the nx = {base.nx}, dt = {base.dt * 1e3:g} ms run), "
                         f"beyond the budget of {budget:.0f} s ({elapsed:.0f} s spent): "
                         f"the finest run done is the reference instead.")
            print(notes[-1], flush=True)
        else:
            get(ref_nx, ref_dt)
    if ref.key in done and done[ref.key].error is None:
        ref = done[ref.key]
    else:
        ok = [r for r in done.values() if r.error is None]
        ref = max(ok, key=lambda r: (r.nx, -r.dt))
        if ref.key != Run(ref_nx, ref_dt).key and not notes:
            notes.append(f"The reference nx = {ref_nx}, dt = {ref_dt * 1e3:g} ms failed: "
                         f"nx = {ref.nx}, dt = {ref.dt * 1e3:g} ms is the reference instead.")
    return grid, steps, ref


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--end", type=float, default=None, help="simulated time [s] (default 180, quick 65)")
    p.add_argument("--quick", action="store_true",
                   help="smoke run: nx 25, 50 and dt 10, 5 ms, 65 s, reference nx 100 dt 2.5 ms")
    p.add_argument("--budget", type=float, default=900.0,
                   help="wall time [s] the runs may take; the reference is skipped if it would overrun")
    p.add_argument("--out", type=Path, default=FIGURES, help="folder of the table and figure")
    args = p.parse_args()
    cfg = QUICK if args.quick else FULL
    end = args.end if args.end is not None else cfg["end"]

    warm_up()
    notes: list[str] = []
    grid, steps, ref = run_all(cfg, end, args.budget, notes)
    compare(grid + steps + [ref], ref)

    rows = ([(f"grid (dt {cfg['grid_dt'] * 1e3:g} ms)", r) for r in grid]
            + [(f"dt (nx {cfg['step_nx']})", r) for r in steps]
            + [("reference", ref)])
    text = [f"# Continuum bed: error against wall time ({'quick' if args.quick else 'full'} set)", "",
            f"Continuous case (sousa_continuous), {end:g} s simulated; bed mass recorded every "
            f"{RECORD_INTERVAL:g} s, profiles at t = {', '.join(f'{t:g}' for t in profile_times(end))} s. "
            f"Errors relative to the reference nx = {ref.nx}, dt = {ref.dt * 1e3:g} ms. Wall time: the "
            f"`advance` calls only, after compilation. Produced by `python benchmarks/continuum_convergence.py"
            f"{' --quick' if args.quick else ''}{f' --end {end:g}' if args.end is not None else ''}`.", "",
            table(rows), ""]
    text += order_lines(f"grid at dt = {cfg['grid_dt'] * 1e3:g} ms", grid, lambda r: f"nx {r.nx}")
    text += order_lines(f"time step at nx = {cfg['step_nx']}", steps, lambda r: f"{r.dt * 1e3:g} ms")
    text += [f"Note: {n}" for n in notes]
    report = "\n".join(text).rstrip() + "\n"
    print()
    print(report)

    args.out.mkdir(parents=True, exist_ok=True)
    stem = "continuum_convergence" + ("_quick" if args.quick else "")
    (args.out / f"{stem}.md").write_text(report)
    figure(grid, steps, cfg["grid_dt"], cfg["step_nx"], ref, args.out / f"{stem}.png")
    print(f"wrote {args.out / (stem + '.md')} and {args.out / (stem + '.png')}")


if __name__ == "__main__":
    main()
