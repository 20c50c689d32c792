"""The burning lab grate on the continuum bed (lab_pellet_grate_burning, bed.model = continuum):
its cost, and its error against the conversion step and the element size.

    python benchmarks/continuum_burning.py [T_END]          # default 600 s: wall time, its parts
    python benchmarks/continuum_burning.py dt [T_END]       # bed.conversion.dt 0.4, 0.2, 0.1, 0.05
    python benchmarks/continuum_burning.py cells [T_END]    # elements 25 x 13, 50 x 25, 100 x 50

Wall times after the kernels are compiled (a first short run compiles them), in one process.
The fronts and the gas are means over the last quarter of the run (the fed bed's quasi-steady
part); errors against the finest setting.
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def run(t_end, **changes):
    """(wall [s], conversion wall [s], means over the last quarter, model)."""
    from coupled_grate.scene.build import build_bed
    from tests.conftest import scene
    m = build_bed(scene("lab_pellet_grate_burning", bed__model='"continuum"', time__end=t_end, **changes))
    b = m.burning
    spent = [0.0]
    step = b.step

    def timed_step(dt):
        t0 = time.perf_counter()
        try:
            return step(dt)
        finally:
            spent[0] += time.perf_counter() - t0
    b.step = timed_step
    keep = {"x_dried": [], "x_pyrolysed": [], "x_burnt": [], "gas_out": [], "T_gas": []}
    t0 = time.perf_counter()
    record = max(1.0, t_end / 200.0)
    for t in np.arange(record, t_end + 1e-9, record):
        m.advance(t)
        if t >= 0.75 * t_end:
            a = b.along(np.linspace(0.0, m.length, m.nx + 1))
            top = b.bed_to_gas()
            for k in ("x_dried", "x_pyrolysed", "x_burnt"):
                keep[k].append(a[k])
            keep["gas_out"].append(float(top.mass_flux @ np.diff(top.x_edges)) * m.width)
            keep["T_gas"].append(float(top.T_gas @ top.mass_flux / top.mass_flux.sum()))
    wall = time.perf_counter() - t0
    bal = b.balance()
    means = {k: float(np.mean(v)) for k, v in keep.items()}
    means["unburnt"] = bal["unburnt_out"]
    means["balance"] = max(abs(bal["mass"]), abs(bal["energy"]), float(np.abs(bal["elements"]).max()))
    return wall, spent[0], means, m


def header():
    print(f"{'case':>22s} {'wall [s]':>9s} {'conv [s]':>9s} {'x_dried':>8s} {'x_pyrol':>8s} {'x_burnt':>8s} "
          f"{'gas [g/s]':>9s} {'T_gas [K]':>9s} {'unburnt [g]':>11s} {'balance':>8s}")


def line(name, r):
    w, c, s, _ = r
    print(f"{name:>22s} {w:9.2f} {c:9.2f} {s['x_dried']:8.3f} {s['x_pyrolysed']:8.3f} {s['x_burnt']:8.3f} "
          f"{1e3 * s['gas_out']:9.3f} {s['T_gas']:9.1f} {1e3 * s['unburnt']:11.2f} {s['balance']:8.1e}")


def main(t_end=600.0):
    run(2.0)                                                 # compile
    r = run(t_end)
    m = r[3]
    header()
    line("lab grate, continuum", r)
    print(f"{m.nx} x {m.ny} elements, mechanics dt {m.dt} s, conversion dt {m.burning.section.dt} s: "
          f"{t_end:g} s simulated in {r[0]:.1f} s of wall time ({r[1]:.1f} s of it the conversion)")


def dt_study(t_end=600.0, steps=(0.4, 0.2, 0.1, 0.05)):
    run(2.0)
    header()
    rows = [(dt, run(t_end, bed__conversion__dt=dt)) for dt in steps]
    for dt, r in rows:
        line(f"conversion dt {dt:g} s", r)
    ref = rows[-1][1][2]
    for dt, r in rows[:-1]:
        s = r[2]
        print(f"dt {dt:g} s against {steps[-1]:g} s: x_pyrolysed {s['x_pyrolysed'] - ref['x_pyrolysed']:+.3f} m, "
              f"x_burnt {s['x_burnt'] - ref['x_burnt']:+.3f} m, gas {100 * (s['gas_out'] / ref['gas_out'] - 1):+.1f} %, "
              f"T_gas {s['T_gas'] - ref['T_gas']:+.0f} K, wall x{r[0] / rows[-1][1][0]:.2f}")


def cells_study(t_end=600.0, grids=((25, 13), (50, 25), (100, 50))):
    run(2.0)
    header()
    rows = []
    for nx, ny in grids:
        rows.append(((nx, ny), run(t_end, bed__continuum__nx=nx, bed__continuum__ny=ny)))
        line(f"{nx} x {ny} elements", rows[-1][1])
    ref = rows[-1][1][2]
    for (nx, ny), r in rows[:-1]:
        s = r[2]
        print(f"{nx} x {ny} against {grids[-1][0]} x {grids[-1][1]}: x_pyrolysed {s['x_pyrolysed'] - ref['x_pyrolysed']:+.3f} m, "
              f"x_burnt {s['x_burnt'] - ref['x_burnt']:+.3f} m, gas {100 * (s['gas_out'] / ref['gas_out'] - 1):+.1f} %, "
              f"T_gas {s['T_gas'] - ref['T_gas']:+.0f} K, wall x{r[0] / rows[-1][1][0]:.2f}")


if __name__ == "__main__":
    args = sys.argv[1:]
    if args and args[0] == "dt":
        dt_study(*(float(a) for a in args[1:2]))
    elif args and args[0] == "cells":
        cells_study(*(float(a) for a in args[1:2]))
    else:
        main(*(float(a) for a in args[:1]))
