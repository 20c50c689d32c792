"""A grate scene on the DEM for its full time: wall time, ns per particle-step, and the mixing
figures of docs/validation.md (like the dissertation's Fig. 4-2 to 4-7).

    python benchmarks/grate_run.py [roller_grate|reverse_acting_grate|...] [--out DIR] [--figures-only RUN.h5]

Prints the wall time of the run (preparation of the initial bed included, and apart), the
particle-steps (particles of each record times the steps to the next) and ns per particle-step,
then the time-averaged mixing along the grate over the second half of the run, the class depths
at the end, and the residence times; writes docs/figures/<scene>_{particles,mixing,depths}.png.
"""
import argparse
import time
from pathlib import Path

import numpy as np

FIGURES = Path(__file__).resolve().parents[1] / "docs" / "figures"


def figures(run_path, name):
    from coupled_grate.analysis.mixing import report, run_mixing
    from coupled_grate.output.read import read_run
    from coupled_grate.plots.mixing import plot_class_depths, plot_mixing_along_grate
    from coupled_grate.plots.particles import plot_particle_snapshots
    run = read_run(run_path)
    res = run_mixing(run, t1=0.5 * float(run.time[-1]))
    print(report(res))
    inner = np.isfinite(res["P"])
    print(f"grate-averaged P^t = {np.mean(res['P'][inner]):.4g} m/s, M^t = {np.nanmean(res['M']):.4g}")
    from coupled_grate.bed.mixing import steady_time
    steady = steady_time(run.time, run.tasks["class_depth"])
    print("D^L steady (60 s running mean within 0.02 of the last 100 s) from t [s]: "
          + ", ".join(f"{d * 1e3:.1f} mm {s:.0f}" for d, s in zip(run.grid["classes"], steady)))
    FIGURES.mkdir(parents=True, exist_ok=True)
    for path in (plot_mixing_along_grate(run, FIGURES, res, f"{name}_mixing.png"),
                 plot_class_depths(run, FIGURES, f"{name}_depths.png")):
        print(path)
    snap = plot_particle_snapshots(run, FIGURES)
    snap.rename(FIGURES / f"{name}_particles.png")
    print(FIGURES / f"{name}_particles.png")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("scene", nargs="?", default="roller_grate")
    p.add_argument("--out", default=".")
    p.add_argument("--figures-only", help="an existing run file: draw its figures only")
    args = p.parse_args()
    name = Path(args.scene).stem
    if args.figures_only:
        figures(args.figures_only, name)
        return
    from coupled_grate.output.read import read_run
    from coupled_grate.run import run_scene
    from coupled_grate.scene.build import build_bed
    from coupled_grate.scene.load import resolve_scene
    t0 = time.perf_counter()
    build_bed(resolve_scene(args.scene).scene)
    prep = time.perf_counter() - t0
    out = Path(args.out) / f"{name}.h5"
    t0 = time.perf_counter()
    run_scene(args.scene, out=out, progress=False)
    wall = time.perf_counter() - t0
    run = read_run(out)
    steps = np.diff(run.iteration)
    particle_steps = float(np.sum(run.particle_counts[:-1] * steps))
    print(f"{name}: {run.time[-1]:.0f} s simulated in {wall:.0f} s of wall time ({prep:.0f} s of it preparing "
          f"the bed), {particle_steps:.3g} particle-steps, {(wall - prep) / particle_steps * 1e9:.1f} ns per "
          f"particle-step, {int(run.particle_counts.mean())} particles on average")
    figures(out, name)


if __name__ == "__main__":
    main()
