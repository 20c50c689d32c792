"""The 2-D settle scene of shared/benchmarks/lammps_settle2d, run by the project's DEM engine.

10,000 spheres (d = 0.01 m, rho = 700 kg/m3) on a 200 x 50 lattice (spacing 0.012 m, first centre
(0.006, 0.102) m, uniform random offsets up to 0.9 mm), closed box x in [0, 2.4] m over a floor
y = 0, k_n = 1000 N/m, k_t = 2/7 k_n, LAMMPS' mass-specific damping gamma_n = 1006.5857 1/s (e_n =
0.5 particle-particle; 0.366 on the walls, where LAMMPS' m_eff is the particle's mass), gamma_t =
gamma_n / 2, mu = 0.5, dt = 2.5e-5 s; phase 1: 20,000 steps (fall, impact, compaction), phase 2:
20,000 steps (the dense bed). Prints ns per particle-step per phase, serial and with `prange`
(whole phase, and the median of its 2,000-step chunks, which shrugs off a busy neighbour), and,
given a LAMMPS binary, LAMMPS' on the same input on one core in the same sitting, and the ratios.

    python benchmarks/dem_settle2d.py [--steps 20000] [--threads 1 2] [--lammps PATH/lmp]
(`pip install "lammps[mpi]"` in a scratch venv gives a LAMMPS with the GRANULAR package.)
"""
import argparse
import math
import os
import re
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

GAMMA_N = 1006.5857          # 1/s, LAMMPS gran/hooke/history (mass-specific)
K_N = 1000.0


def lammps_restitution(m_eff):
    beta = GAMMA_N / 2.0
    omega = math.sqrt(K_N / m_eff - beta ** 2)
    return math.exp(-beta * math.pi / omega)


def build(parallel):
    from coupled_grate.bed.dem.system import Material, ParticleSystem
    rng = np.random.default_rng(4767548)
    gx, gy = np.meshgrid(0.006 + 0.012 * np.arange(200), 0.102 + 0.012 * np.arange(50))
    x = gx.ravel() + rng.uniform(-0.0009, 0.0009, gx.size)
    y = gy.ravel() + rng.uniform(-0.0009, 0.0009, gy.size)
    m = 700.0 * 4.0 / 3.0 * math.pi * 0.005 ** 3
    pp = Material(K_N, lammps_restitution(m / 2), 0.5, gamma_t_ratio=0.5, k_t=2.0 / 7.0 * K_N)
    pw = Material(K_N, lammps_restitution(m), 0.5, gamma_t_ratio=0.5, k_t=2.0 / 7.0 * K_N)
    walls = [(0.0, 0.0, 2.4, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0, 0.0, 0.0), (2.4, 0.0, 2.4, 1.0, 0.0, 0.0)]
    return ParticleSystem(x, y, 0.005, 700.0, pp=pp, pw=pw, box=(0.0, 0.0, 2.4, 1.0), walls=walls,
                          dt=2.5e-5, parallel=parallel)


LAMMPS_INPUT = Path(__file__).resolve().parents[2] / "shared" / "benchmarks" / "lammps_settle2d" / "in.settle2d"


def run_lammps(binary, steps, particles=10000):
    """ns per particle-step of LAMMPS' two phases (its "Loop time" lines), on core 0 alone."""
    with tempfile.TemporaryDirectory() as tmp:
        shutil.copy(LAMMPS_INPUT, tmp)
        env = dict(os.environ, OMP_NUM_THREADS="1")
        out = subprocess.run(["taskset", "-c", "0", binary, "-in", "in.settle2d", "-var", "nrun", str(steps)],
                             cwd=tmp, env=env, capture_output=True, text=True, check=True).stdout
    loops = [float(v) for v in re.findall(r"Loop time of ([0-9.eE+-]+)", out)]
    return [t / (particles * steps) * 1e9 for t in loops]


def phase(s, steps, chunk=2000):
    """(ns per particle-step over the phase, median over its chunks)."""
    times = []
    for _ in range(max(1, steps // chunk)):
        t0 = time.perf_counter()
        s.step(min(chunk, steps))
        times.append(time.perf_counter() - t0)
    per = float(np.sum(times)) / (s.n * steps) * 1e9
    return per, float(np.median(times)) / (s.n * min(chunk, steps)) * 1e9


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--steps", type=int, default=20000, help="steps per phase")
    p.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    p.add_argument("--lammps", help="a LAMMPS binary to run on the same input, for the ratio")
    args = p.parse_args()
    import numba
    results = {}
    for threads in args.threads:
        numba.set_num_threads(threads)
        s = build(parallel=threads > 1)
        s.step(10)                                   # compile (or load from cache)
        s = build(parallel=threads > 1)
        results[threads] = [phase(s, args.steps) for _ in (1, 2)]
        c = s.start[s.n]
        contacts = 2 * np.count_nonzero((s.nkey[:c] >= 0) & (s.nxi[:c, 0] != 0.0)) / s.n
        (p1, m1), (p2, m2) = results[threads]
        print(f"threads {threads}: phase 1 {p1:.1f} ns (chunk median {m1:.1f}), phase 2 (dense) {p2:.1f} ns "
              f"(chunk median {m2:.1f}) per particle-step; max y {s.y.max():.4f} m, kinetic energy "
              f"{s.kinetic_energy():.4g} J, {contacts:.2f} contacts per particle, {s.builds} list builds", flush=True)
    if 1 in results and 2 in results:
        print(f"speed-up on 2 threads: phase 1 {results[1][0][0] / results[2][0][0]:.2f}, "
              f"phase 2 {results[1][1][0] / results[2][1][0]:.2f} (chunk medians "
              f"{results[1][0][1] / results[2][0][1]:.2f}, {results[1][1][1] / results[2][1][1]:.2f})")
    if args.lammps:
        lmp = run_lammps(args.lammps, args.steps)
        print(f"LAMMPS, one core: phase 1 {lmp[0]:.1f} ns, phase 2 (dense) {lmp[1]:.1f} ns per particle-step")
        if 1 in results:
            print(f"LAMMPS / ours (serial): phase 1 {lmp[0] / results[1][0][0]:.2f}, "
                  f"phase 2 {lmp[1] / results[1][1][0]:.2f}")


if __name__ == "__main__":
    main()
