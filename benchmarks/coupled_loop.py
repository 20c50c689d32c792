"""The coupled loop's error against its cost: the coupling interval and the flux's relaxation.

    python benchmarks/coupled_loop.py sweep [T_END] [FIGURE]   # tiny lab rig, intervals x relaxations
    python benchmarks/coupled_loop.py one INTERVAL RELAX [T_END]  # one point of it (15 s: below)
    python benchmarks/coupled_loop.py lab RUN.h5 [RUN.h5 ...]  # the lab rig's runs: steady figures

The tiny rig is lab_pellet_grate_coupled with a 20 x 10 continuum bed, a 5 x 10 freeboard (march
dt 0.1 s, tolerance 1e-3) and five exchange segments, lagged, from a 240 s igniter (the default
scene's) to T_END
(default 2400 s). For each coupling interval (30, 60, 120, 240 s)
and flux relaxation (1, 0.5) it prints the means over the last 480 s (eight vibration cycles) of
what crosses between the two sides, the bed's gas mass flow and the radiation onto the bed, and of
the furnace's exit T and O2, with the wall time; errors against the reference (60 s, one whole
vibration cycle, unrelaxed). The figure plots each error against the wall time. (An interval
shorter than the grate's 60 s cycle lets the quasi-steady furnace follow the bed's pulses without
the inertia a real one has: docs/validation.md.)
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

TINY = dict(freeboard__furnace__nx=5, freeboard__furnace__ny=10, freeboard__march__dt=0.1,
            freeboard__march__tolerance=1e-3, bed__continuum__nx=20, bed__continuum__ny=10,
            coupling__segments=5, coupling__ignition=240.0, coupling__steady_window=0)
WINDOW = 480.0
INTERVALS = (30.0, 60.0, 120.0, 240.0)
REFERENCE = (60.0, 1.0)
FIGURES = ("gas [g/s]", "q onto bed [kW]", "exit T [K]", "exit O2 [% dry]")


def run(t_end, interval, relax):
    """(wall [s], means over the last WINDOW of the FIGURES, freeboard solves)."""
    from coupled_grate.scene.build import build_coupled
    from tests.conftest import scene
    m = build_coupled(scene("lab_pellet_grate_coupled", time__end=t_end, coupling__interval=interval,
                            coupling__relax_flux=relax, **TINY))
    depth = m.freeboard.depth
    rows, t0 = [], time.perf_counter()
    while m.time < t_end - 1e-9:
        m.advance(m.time + m.dt)
        if m.coupled and m.time > t_end - WINDOW + 1e-9:
            w = np.diff(m.segments)
            ex = m.freeboard.exit_state()
            rows.append((m.gas[:, 0].sum() * depth * 1e3, float(m.flux.q_rad_in @ w) * depth / 1e3,
                         ex["T_mixing_cup"], 100.0 * ex["X_dry"]["O2"]))
    return time.perf_counter() - t0, np.mean(rows, axis=0), m.exchanges


def sweep(t_end, figure):
    results = {}
    print(f"tiny lab rig, lagged, {t_end:g} s, means over the last {WINDOW:g} s")
    print(f"{'interval [s]':>12s} {'relax':>6s} " + " ".join(f"{f:>16s}" for f in FIGURES)
          + f" {'solves':>7s} {'wall [s]':>9s}")
    for interval in INTERVALS:
        for relax in (1.0, 0.5):
            wall, means, solves = run(t_end, interval, relax)
            results[(interval, relax)] = (wall, means)
            print(f"{interval:12g} {relax:6g} " + " ".join(f"{v:16.5g}" for v in means) + f" {solves:7d} {wall:9.1f}",
                  flush=True)
    ref = results[REFERENCE][1]
    print(f"\nerrors against interval {REFERENCE[0]:g} s unrelaxed (relative; exit T in K)")
    for (interval, relax), (wall, means) in results.items():
        err = np.abs(means - ref) / np.abs(ref)
        err[2] = abs(means[2] - ref[2])
        print(f"{interval:12g} {relax:6g} " + " ".join(f"{v:16.3g}" for v in err) + f" {wall:9.1f}")
    if figure:
        _figure(results, ref, figure)


def _figure(results, ref, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 4, figsize=(15, 3.8), layout="constrained")
    for k, (ax, name) in enumerate(zip(axes, FIGURES)):
        for relax, marker in ((1.0, "o"), (0.5, "s")):
            pts = [(w, abs(v[k] - ref[k]) / (1.0 if k == 2 else abs(ref[k])), i)
                   for (i, r), (w, v) in results.items() if r == relax and (i, r) != REFERENCE]
            if pts:
                w, e, i = zip(*pts)
                ax.loglog(w, np.maximum(e, 1e-6), marker + "-", label=f"relax_flux {relax:g}")
                for wi, ei, ii in zip(w, e, i):
                    ax.annotate(f"{ii:g} s", (wi, max(ei, 1e-6)), fontsize=7)
        ax.set_xlabel("wall time [s]")
        ax.set_ylabel(("error [K]" if k == 2 else "relative error") + f" of {name}")
        ax.legend(fontsize=7)
    fig.suptitle("Coupled tiny lab rig: the time-averaged exchange against the coupling interval and relaxation "
                 f"(reference: {REFERENCE[0]:g} s, unrelaxed)")
    fig.savefig(path, dpi=120)
    print(f"figure: {path}")


def lab(paths):
    """The steady figures of lab rig runs (their last steady_window intervals, from the run file)."""
    from coupled_grate.output.read import read_run
    for path in paths:
        r = read_run(path)
        t = r.tasks
        coupled = t["coupling/coupled"] > 0.5
        depth = float(r.grid_attrs["freeboard/depth"])
        xe = r.grid["exchange/x_edges"]
        last = np.flatnonzero(coupled)[-4:]
        gas = (t["exchange/mass_flux"][last] @ np.diff(xe)).mean() * depth * 1e3
        q = (t["exchange/q_rad_in"][last] @ np.diff(xe)).mean() * depth / 1e3
        T = t["freeboard/exit_T"][last][:, 1].mean()
        print(f"{path}: t = {r.time[-1]:g} s, last 4 records: gas {gas:.4g} g/s, q onto the bed {q:.4g} kW, "
              f"exit T {T:.1f} K, balance (mass, energy, elements, gas, radiation) {t['coupling/balance'][-1]}")


if __name__ == "__main__":
    if sys.argv[1] == "one":
        interval, relax = float(sys.argv[2]), float(sys.argv[3])
        wall, means, solves = run(float(sys.argv[4]) if len(sys.argv) > 4 else 2400.0, interval, relax)
        print(f"interval {interval:g} s, relax_flux {relax:g}: " + ", ".join(f"{f} {v:.5g}" for f, v in zip(FIGURES, means))
              + f"; {solves} solves, {wall:.1f} s wall")
    elif sys.argv[1] == "sweep":
        sweep(float(sys.argv[2]) if len(sys.argv) > 2 else 2400.0, sys.argv[3] if len(sys.argv) > 3 else None)
    else:
        lab(sys.argv[2:])
