"""Where a DEM grate's step goes: the engine's kernels timed one by one on a running grate bed, on
one thread and on two (issue 15: "whatever the profile says"; why two threads gain less than
the issue 3 note's 1.80).

    python benchmarks/dem_profile.py [SCENE] [STEPS]       # default roller_grate, 2000 steps

The scene's bed is built (settled) and run 1 s; then, per thread count: STEPS steps of the whole
loop (engine.run_steps through ParticleSystem.step) with its list builds counted, and each
kernel alone on the same state, repeated: the contact forces, the drift-kick integration, one
list build (cells and lists). ns per particle-step for each, its share of the loop, and each
kernel's two-thread speed-up. (Kernels called alone change the copy of the state they are given,
not the bed.)
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def best(f, repeat):
    """The fastest of `repeat` timings of f() [s] (a busy neighbour only slows some)."""
    out = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        out.append(time.perf_counter() - t0)
    return min(out)


def profile(system, steps, threads):
    import numba
    from coupled_grate.bed.dem import engine
    numba.set_num_threads(threads)
    s = system
    s.parallel = threads > 1
    n = s.n
    b0 = s.builds
    t0 = time.perf_counter()
    s.step(steps)
    loop = time.perf_counter() - t0
    builds = s.builds - b0
    c = {k: np.array(getattr(s, k)) for k in ("x", "y", "vx", "vy", "w", "fx", "fy", "tq", "pvx", "pvy", "pw_",
                                             "x_ref", "y_ref", "nxi", "ngam", "start", "nidx", "nkey",
                                             "head", "nxt", "old_start", "old_key", "old_xi")}
    room = len(c["nidx"]) if threads > 1 else 0
    log_j, log_f = np.zeros((threads, room), np.int64), np.zeros((threads, room, 3))

    def forces():
        if threads > 1:
            engine.forces_parallel(n, c["x"], c["y"], c["pvx"], c["pvy"], c["pw_"], s.r, c["start"], c["nidx"],
                                   c["nxi"], c["ngam"], s.walls, s.mat, s.dt, c["fx"], c["fy"], c["tq"], log_j, log_f)
        else:
            engine.forces_serial(n, c["x"], c["y"], c["pvx"], c["pvy"], c["pw_"], s.r, c["start"], c["nidx"],
                                 c["nxi"], c["ngam"], s.walls, s.mat, s.dt, c["fx"], c["fy"], c["tq"])

    lim = 0.25 * s.skin ** 2

    def advance():
        f = engine.advance_parallel if threads > 1 else engine.advance_serial
        f(n, True, c["x"], c["y"], c["vx"], c["vy"], c["w"], c["fx"], c["fy"], c["tq"], s.m, s.inertia, s.gx, s.gy,
          0.0, c["pvx"], c["pvy"], c["pw_"], c["x_ref"], c["y_ref"], lim, s.speed_limit)   # dt 0: the state stays

    def build():
        engine.build_cells(c["x"], c["y"], n, s.box[0], s.box[1], s.cell, s.ncx, s.ncy, c["head"], c["nxt"])
        engine.save_lists(n, c["start"], c["nkey"], c["nxi"], c["old_start"], c["old_key"], c["old_xi"])
        engine.build_lists(n, c["x"], c["y"], s.r, s.m, s.pid, c["head"], c["nxt"], s.box[0], s.box[1], s.cell, s.ncx,
                           s.ncy, s.walls, s.mat, s.skin, c["start"], c["nidx"], c["nkey"], c["nxi"], c["ngam"],
                           c["old_start"], c["old_key"], c["old_xi"], np.arange(n))
    forces(), advance(), build()                               # compiled (cached) before timing
    reps = 200
    t_f = best(lambda: [forces() for _ in range(reps)], 3) / reps
    t_a = best(lambda: [advance() for _ in range(reps)], 3) / reps
    t_b = best(lambda: [build() for _ in range(20)], 3) / 20
    return dict(threads=threads, n=n, loop=loop / steps, builds=builds / steps, forces=t_f, advance=t_a, build=t_b)


def main(name="roller_grate", steps=2000):
    from coupled_grate.scene.build import build_bed
    from tests.conftest import scene
    m = build_bed(scene(name))
    m.advance(1.0)
    rows = [profile(m.system, steps, k) for k in (1, 2)]
    n = rows[0]["n"]
    print(f"{name}: {n} particles, {steps} steps per thread count; ns per particle-step (share of the loop)")
    print(f"{'threads':>7s} {'loop':>8s} {'forces':>15s} {'integration':>15s} {'list builds':>22s} {'rest':>8s}")
    for r in rows:
        per = lambda t: t / r["n"] * 1e9                      # noqa: E731
        build = r["build"] * r["builds"]
        rest = r["loop"] - r["forces"] - r["advance"] - build
        print(f"{r['threads']:7d} {per(r['loop']):8.1f} {per(r['forces']):8.1f} ({r['forces'] / r['loop']:4.0%}) "
              f"{per(r['advance']):8.1f} ({r['advance'] / r['loop']:4.0%}) {per(build):8.1f} ({build / r['loop']:4.0%}, "
              f"every {1.0 / max(r['builds'], 1e-12):.0f} steps) {per(rest):8.1f}")
    a, b = rows
    print(f"two threads: loop {a['loop'] / b['loop']:.2f}x, forces {a['forces'] / b['forces']:.2f}x, integration "
          f"{a['advance'] / b['advance']:.2f}x, a list build {a['build'] / b['build']:.2f}x (serial code)")


if __name__ == "__main__":
    args = sys.argv[1:]
    main(args[0] if args else "roller_grate", int(args[1]) if len(args) > 1 else 2000)
