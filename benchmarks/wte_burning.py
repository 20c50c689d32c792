"""The plant-deep burning WtE grates (roller_grate_burning, reverse_acting_grate_burning): what a
run costs, and how far it is from the bed's steady state.

    python benchmarks/wte_burning.py [SECONDS] [SCENE ...]     # default 4 s of each, both scenes

For each scene: the settled bed (particles, its largest overlap as a share of the smaller radius
of its pair - the stiffness's purpose), then SECONDS of the burning run after
compilation: wall time, DEM steps, ns per particle-step, the conversion's share of the wall time;
and from those the wall time of the scene's 600 s and of a steady state, estimated as three
residence times of the bed's mass at the feed rate (fed = out within 5 % over 100 s needs the
bed's contents renewed: the residence time is the least such a run takes).
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def measure(name, seconds):
    from coupled_grate.scene.build import build_bed
    from tests.conftest import scene
    t0 = time.perf_counter()
    m = build_bed(scene(name, time__end=seconds))
    built = time.perf_counter() - t0
    s = m.system
    overlap = m.max_overlap()                               # of the smaller radius of each pair
    n0, mass0 = s.n, m.burning.holdings()[0]
    conv = [0.0]
    step = m.burning.step

    def timed(dt):
        t1 = time.perf_counter()
        try:
            return step(dt)
        finally:
            conv[0] += time.perf_counter() - t1
    m.burning.step = timed
    m.advance(0.5)                                          # compile the burning step's kernels
    conv[0] = 0.0
    steps0, work, t0 = s.steps, 0.0, time.perf_counter()
    t = m.time
    while t < 0.5 + seconds - 1e-9:
        t = min(t + 0.5, 0.5 + seconds)
        before = s.steps
        m.advance(t)
        work += s.n * (s.steps - before)
    wall = time.perf_counter() - t0
    rate = m.feeder.rate if m.feeder is not None else 0.0
    residence = mass0 / rate if rate > 0.0 else float("inf")
    per_second = wall / seconds
    return dict(name=name, n=n0, n_end=s.n, dt=m.dt, built=built, overlap=overlap, mass=mass0, rate=rate,
                wall=wall, steps=s.steps - steps0, ns=wall / work * 1e9, conv=conv[0] / wall, residence=residence,
                run600=600.0 * per_second, steady=3.0 * residence * per_second)


def main(seconds=4.0, names=("reverse_acting_grate_burning", "roller_grate_burning")):
    import numba
    print(f"threads {numba.get_num_threads()}; {seconds:g} s of burning after the settled bed and 0.5 s of compiling")
    print(f"{'scene':>30s} {'particles':>9s} {'dt [s]':>8s} {'overlap/r':>13s} {'wall [s]':>8s} {'ns/p-step':>9s} "
          f"{'conv share':>10s} {'600 s [h]':>9s} {'residence [s]':>13s} {'steady [h]':>10s}")
    for name in names:
        r = measure(name, seconds)
        print(f"{r['name']:>30s} {r['n']:9d} {r['dt']:8.2g} {r['overlap']:13.3f} {r['wall']:8.1f} {r['ns']:9.1f} "
              f"{r['conv']:10.3f} {r['run600'] / 3600:9.1f} {r['residence']:13.0f} {r['steady'] / 3600:10.1f}")
        print(f"{'':>30s} bed {r['mass']:.1f} kg in the slice, fed {r['rate'] * 1e3:.1f} g/s; settling took "
              f"{r['built']:.0f} s; {r['n_end']} particles at the end")


if __name__ == "__main__":
    args = sys.argv[1:]
    seconds = float(args[0]) if args else 4.0
    main(seconds, tuple(args[1:]) or ("reverse_acting_grate_burning", "roller_grate_burning"))
