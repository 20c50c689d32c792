"""Wall time of the continuum bed on the continuous case (Sousa & Azevedo test iii), 600 s simulated.

Target (issue 2): under 10 s of wall time after compilation on a 2-core workstation. The kernels are
compiled (or loaded from numba's cache) by a short warm-up run first; the timed run covers only
`advance`, no output. Run:  python benchmarks/continuum_performance.py [--end 600] [--repeat 3]
"""
import argparse
import time
from importlib import resources

from coupled_grate.scene.build import build_bed
from coupled_grate.scene.load import load_scene_text


def continuous_case():
    text = (resources.files("coupled_grate") / "scenes" / "sousa_continuous.toml").read_text()
    return load_scene_text(text, "sousa_continuous").scene


def timed_run(scene, end):
    model = build_bed(scene)
    t0 = time.perf_counter()
    model.advance(end)
    return time.perf_counter() - t0, model


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--end", type=float, default=600.0, help="simulated time [s]")
    p.add_argument("--repeat", type=int, default=3, help="timed runs (the best is reported)")
    args = p.parse_args()
    scene = continuous_case()
    t0 = time.perf_counter()
    build_bed(scene).advance(0.05)
    print(f"warm-up (compile or load from cache): {time.perf_counter() - t0:.2f} s")
    walls = []
    for _ in range(args.repeat):
        wall, model = timed_run(scene, args.end)
        walls.append(wall)
    best = min(walls)
    steps = model.step
    b = model.balance()
    print(f"grid {model.nx} x {model.ny}, dt {model.dt * 1e3:g} ms, {steps} steps, "
          f"{int(model.counters[3])} sub-steps, {args.end:g} s simulated")
    print(f"wall time: best {best:.2f} s of {', '.join(f'{w:.2f}' for w in walls)} s")
    print(f"  {best / steps * 1e6:.1f} us per step, {args.end / best:.0f} x faster than real time")
    print(f"  target 10 s for 600 s: ratio {best / 10.0 * 600.0 / args.end:.2f} of the budget")
    print(f"bed {b['bed']:.4f} kg, fed {b['fed']:.4f} kg, out {b['out_bed'] + b['out_particles']:.4f} kg, "
          f"residual {b['residual']:.2e} kg")


if __name__ == "__main__":
    main()
