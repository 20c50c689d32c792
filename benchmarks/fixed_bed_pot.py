"""The fixed-bed pot (scene fixed_bed_pot): its run time, its error against the conversion step, and
the ignition front's speed and the burning rate against the primary-air rate. Errors are against
the finest setting of the same study (the front's speed and the mass burnt by the end).

    python benchmarks/fixed_bed_pot.py time           # the embedded scene, 1,500 s: wall time, balances
    python benchmarks/fixed_bed_pot.py dt             # the step: 0.4, 0.2, 0.1, 0.05 s (table, figure)
    python benchmarks/fixed_bed_pot.py cells          # the gas cells' height: 20, 10, 5, 2.5 mm (table)
    python benchmarks/fixed_bed_pot.py air            # air 0.02 to 0.5 kg/(m2 s) (table, figure)
    python benchmarks/fixed_bed_pot.py air --quick    # a narrow, shorter pot (what tests/validation runs)
    python benchmarks/fixed_bed_pot.py grain          # coarse-grained: parcels of 2^3 and 3^3 pellets (table)

Front: the lowest particle at or above bed.conversion.front_temperature; its speed is the slope of
a least-squares line through its height from FIT_START to the end (the ignition's transient
before). Burning rate: the solid's mass loss over the same window per grate area [kg/(m2 s)].
Runs go two at a time (the machine's two cores), each in its own process.
"""
from __future__ import annotations

import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

FIT_START = 300.0                      # s: after the ignition's transient
AIR = (0.02, 0.05, 0.1, 0.2, 0.3, 0.5)
QUICK = dict(bed__container__length=0.1, bed__initial__columns=16, bed__initial__rows=30, time__end=900.0,
             **{"bed__conversion__air[0]__x_end": 0.1, "bed__conversion__flux[0]__x_end": 0.1})


def pot(air=0.1, dt=0.2, every=10.0, **changes):
    """Run fixed_bed_pot with primary air `air` [kg/(m2 s)] and conversion step dt [s]; returns
    (times, front height [m], solid mass [kg], T_max [K], wall [s], balance, grate area [m2])."""
    from coupled_grate.scene.build import build_bed
    from tests.conftest import scene
    changes = {"bed__conversion__dt": dt, **{"bed__conversion__air[0]__mass_flux": air}, **changes}
    sc = scene("fixed_bed_pot", **changes)
    t0 = time.perf_counter()
    m = build_bed(sc)
    rows = []
    while m.time < sc.time.end - 1e-9:
        m.advance(min(m.time + every, sc.time.end))
        o = m.burning.outputs()
        rows.append((m.time, o["front_height"], m.burning.holdings()[0], o["T_max"]))
    wall = time.perf_counter() - t0
    t, front, solid, T_max = (np.array(c) for c in zip(*rows))
    area = sc.bed.container.length * m.burning.depth
    return t, front, solid, T_max, wall, m.burning.balance(), area


def rates(t, front, solid, area):
    """(front speed [m/s] downwards, burning rate [kg/(m2 s)]) fitted over FIT_START..end."""
    w = (t >= FIT_START) & (front > 0.0)
    if w.sum() < 3:
        return 0.0, 0.0
    speed = -np.polyfit(t[w], front[w], 1)[0]
    burn = -np.polyfit(t[w], solid[w], 1)[0] / area
    return speed, burn


def run_time():
    t, front, solid, T_max, wall, b, area = pot()
    speed, burn = rates(t, front, solid, area)
    print(f"fixed_bed_pot: 2,016 particles, {t[-1]:.0f} s of conversion in {wall:.1f} s wall "
          f"(target < 300 s); front speed {speed * 1e3:.4f} mm/s, burning rate {burn:.4f} kg/(m2 s); "
          f"balances: mass {b['mass']:.1e}, energy {b['energy']:.1e}, elements {np.abs(b['elements']).max():.1e}")


def _one(args):
    air, dt, changes = args
    t, front, solid, T_max, wall, b, area = pot(air, dt, **changes)
    return air, dt, t, front, solid, T_max, wall, area


def dt_study(figure=True):
    from coupled_grate.plots.common import new_figure, save
    jobs = [(0.1, dt, {}) for dt in (0.4, 0.2, 0.1, 0.05)]
    with ProcessPoolExecutor(2) as pool:
        runs = list(pool.map(_one, jobs))
    ref = runs[-1]
    marks = (500.0, 1000.0, 1500.0)

    def burnt(run, when):                                  # g burnt by `when` [s]
        t, solid = run[2], run[4]
        return (solid[0] - np.interp(when, t, solid)) * 1e3
    print(f"{'dt [s]':>7s} {'front speed [mm/s]':>19s} "
          + " ".join(f"{f'burnt by {w:.0f} s [g]':>20s}" for w in marks)
          + f" {'speed error':>12s} {'burnt error':>12s} {'wall [s]':>9s}")
    ref_speed = rates(*(ref[i] for i in (2, 3, 4, 7)))[0]
    for run in runs:
        air, dt, t, front, solid, T_max, wall, area = run
        speed, _ = rates(t, front, solid, area)
        print(f"{dt:7.2g} {speed * 1e3:19.4f} " + " ".join(f"{burnt(run, w):20.2f}" for w in marks)
              + f" {abs(speed / ref_speed - 1):12.2e} {abs(burnt(run, marks[-1]) / burnt(ref, marks[-1]) - 1):12.2e}"
              + f" {wall:9.1f}")
    if figure:
        fig, (a1, a2) = new_figure(ncols=2, figsize=(11, 4.2))
        for air, dt, t, front, solid, T_max, wall, area in runs:
            lit = front > 0.0                                  # no front before ignition
            a1.plot(t[lit], front[lit] * 1e3, label=f"dt = {dt:g} s ({wall:.0f} s wall)")
            a2.plot(t, (solid[0] - solid) * 1e3, label=f"dt = {dt:g} s")
        a1.set_ylabel("ignition front height [mm]")
        a2.set_ylabel("solid burnt [g]")
        for a in (a1, a2):
            a.set_xlabel("time [s]")
            a.grid(True, alpha=0.3)
        a1.legend()
        fig.suptitle("Fixed-bed pot, air 0.1 kg/(m2 s): the front and the mass burnt against the conversion step")
        print(save(fig, ROOT / "docs" / "figures", "pot_front_dt.png"))


def cell_study():
    """The gas cells' height: each cell is well mixed, so the front steps down a cell at a time."""
    cells = (0.02, 0.01, 0.005, 0.0025)
    jobs = [(0.1, 0.2, {"bed__conversion__gas_cell": h}) for h in cells]
    with ProcessPoolExecutor(2) as pool:
        runs = list(pool.map(_one, jobs))
    print(f"{'gas cell [mm]':>13s} {'front speed [mm/s]':>19s} {'burning rate [kg/(m2 s)]':>25s} "
          f"{'burnt by 1500 s [g]':>20s} {'wall [s]':>9s}")
    for h, (air, dt, t, front, solid, T_max, wall, area) in zip(cells, runs):
        speed, burn = rates(t, front, solid, area)
        print(f"{h * 1e3:13.3g} {speed * 1e3:19.4f} {burn:25.4f} {(solid[0] - solid[-1]) * 1e3:20.2f} {wall:9.1f}")


def coarse(g):
    """fixed_bed_pot's changes for parcels of g^3 pellets (bed.conversion.coarse_grain): the same bed
    height in a lattice of 48 / g x 42 / g parcels of g times the pellets' 6 mm, stiffness times g
    (the same resting overlap fraction under the same bed), the slice g times deeper."""
    return {"bed__initial__columns": 48 // g, "bed__initial__rows": 42 // g, "bed__initial__spacing": 0.00624 * g,
            "bed__initial__origin": [0.00315 * g, 0.00315 * g], "bed__initial__jitter": 1e-4 * g,
            "bed__particles__diameters": [0.006 * g], "bed__particle_particle__stiffness": 5000.0 * g,
            "bed__particle_wall__stiffness": 5000.0 * g, "bed__conversion__coarse_grain": float(g)}


def grain_study():
    """The coarse-graining against the pellets themselves: front speed, burning rate, what burnt."""
    grains = (1, 2, 3)
    jobs = [(0.1, 0.2, coarse(g) if g > 1 else {}) for g in grains]
    with ProcessPoolExecutor(2) as pool:
        runs = list(pool.map(_one, jobs))
    ref = rates(*(runs[0][i] for i in (2, 3, 4, 7)))
    print(f"{'coarse_grain':>12s} {'DEM particles':>13s} {'front speed [mm/s]':>19s} {'burning rate [kg/(m2 s)]':>25s} "
          f"{'burnt per area by 1500 s [kg/m2]':>33s} {'speed error':>12s} {'rate error':>11s} {'wall [s]':>9s}")
    for g, (air, dt, t, front, solid, T_max, wall, area) in zip(grains, runs):
        speed, burn = rates(t, front, solid, area)
        print(f"{g:12d} {2016 // g ** 2:13d} {speed * 1e3:19.4f} {burn:25.4f} {(solid[0] - solid[-1]) / area:33.3f} "
              f"{speed / ref[0] - 1:12.2e} {burn / ref[1] - 1:11.2e} {wall:9.1f}")


def air_sweep(quick=False, figure=True):
    changes = QUICK if quick else {}
    jobs = [(air, 0.2, changes) for air in AIR]
    with ProcessPoolExecutor(2) as pool:
        runs = list(pool.map(_one, jobs))
    print(f"{'air [kg/(m2 s)]':>15s} {'front speed [mm/s]':>19s} {'burning rate [kg/(m2 s)]':>25s} "
          f"{'T_max mean [K]':>15s} {'wall [s]':>9s}")
    table = []
    for air, dt, t, front, solid, T_max, wall, area in runs:
        speed, burn = rates(t, front, solid, area)
        table.append((air, speed, burn, float(T_max[t >= FIT_START].mean())))
        print(f"{air:15.3g} {speed * 1e3:19.4f} {burn:25.4f} {table[-1][3]:15.0f} {wall:9.1f}")
    if figure:
        from coupled_grate.plots.common import new_figure, save
        fig, (a1, a2) = new_figure(ncols=2, figsize=(10, 4))
        air = [x[0] for x in table]
        a1.plot(air, [x[1] * 1e3 for x in table], "o-")
        a1.set_xlabel("primary air [kg/(m2 s)]")
        a1.set_ylabel("ignition front speed [mm/s]")
        a2.plot(air, [x[2] for x in table], "s-", color="C1")
        a2.set_xlabel("primary air [kg/(m2 s)]")
        a2.set_ylabel("burning rate [kg/(m2 s)]")
        for a in (a1, a2):
            a.grid(True, alpha=0.3)
        fig.suptitle("Fixed-bed pot of 6 mm pellets (" + ("narrow, 900 s" if quick else "fixed_bed_pot") + ")")
        print(save(fig, ROOT / "docs" / "figures", "pot_air_sweep_quick.png" if quick else "pot_air_sweep.png"))
    return table


if __name__ == "__main__":
    what = sys.argv[1] if len(sys.argv) > 1 else "time"
    {"time": run_time, "dt": dt_study, "cells": cell_study, "grain": grain_study,
     "air": lambda: air_sweep("--quick" in sys.argv)}[what]()
