"""The sweep driver's cost beside the runs it drives, and what a second worker gains.

    python benchmarks/sweep_overhead.py [CASES] [T_END]

CASES (default 16) short runs of sousa_continuous (T_END simulated seconds each, default 120:
about a second of wall time),
a grid over the bed's friction: first each case's run_scene called in this process one after
another (the runs themselves), then the same sweep through the driver on 1 worker process, on
2 worker processes and on a Dask LocalCluster of 2 workers, each into a fresh folder. Prints
the wall time of each, the driver's overhead per case beyond the runs (1 worker: its wall time
less the runs' sum, over the cases: worker start-up, imports and numba cache loading, journal
and tables included) and the speed-up of 2 workers against 1.
"""
from __future__ import annotations

import contextlib
import io
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def main(n=16, t_end=120.0):
    from coupled_grate.run import run_scene
    from coupled_grate.sweep import backend_for, parse_sweep, run_sweep
    from coupled_grate.sweep.cases import make_cases
    values = ", ".join(f"{0.3 + 0.3 * k / max(n - 1, 1):.4f}" for k in range(n))
    text = (f'[sweep]\nscene = "sousa_continuous"\ndesign = "grid"\noutputs = ["bed_mass", "wall_time"]\n'
            f'[set]\n"time.end" = {t_end}\n"output.profile_times" = [0.0]\n'
            f'[[vary]]\nkey = "bed.friction"\nvalues = [{values}]\n')
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        spec = parse_sweep(text, tmp / "bench.toml")
        cases = make_cases(spec)
        run_scene("sousa_continuous", out=tmp / "warm.h5", progress=False, changes={"time.end": "1.0"})  # caches
        t0 = time.perf_counter()
        for c in cases:
            with contextlib.redirect_stdout(io.StringIO()):
                run_scene(spec.scene, out=tmp / f"direct_{c.index}.h5", progress=False, changes=c.changes(spec))
        direct = time.perf_counter() - t0
        walls = {}
        from coupled_grate.sweep.backends import Processes
        for name, backend in (("1 worker process", Processes(workers=1)), ("2 worker processes", Processes(workers=2)),
                              ("Dask LocalCluster, 2 workers", backend_for(cluster=True, workers=2))):
            t0 = time.perf_counter()
            r = run_sweep(spec, folder=tmp / name.replace(" ", "_"), backend=backend, progress=False, out=None)
            walls[name] = time.perf_counter() - t0
            assert r.table.ok().all(), r.table.error
            if name == "1 worker process":
                inside = float(r.table.wall_time.sum())
    print(f"{n} cases of sousa_continuous, {t_end:g} s simulated each")
    print(f"  the runs one after another in this process: {direct:8.2f} s ({direct / n:.3f} s per case)")
    for name, w in walls.items():
        print(f"  through the driver, {name:30s} {w:8.2f} s")
    one = walls["1 worker process"]
    print(f"  driver overhead per case beyond the runs (1 worker): {(one - direct) / n:.3f} s "
          f"(beyond the runs as timed in the worker: {(one - inside) / n:.3f} s)")
    print(f"  2 worker processes against 1: {one / walls['2 worker processes']:.2f}x; "
          f"Dask's 2 workers against 1 process: {one / walls['Dask LocalCluster, 2 workers']:.2f}x")


if __name__ == "__main__":
    args = sys.argv[1:]
    main(int(args[0]) if args else 16, float(args[1]) if len(args) > 1 else 120.0)
