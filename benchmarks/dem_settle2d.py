"""The 2-D settle scene of shared/benchmarks/lammps_settle2d, run by the project's DEM engine.

10,000 spheres (d = 0.01 m, rho = 700 kg/m3) on a 200 x 50 lattice (spacing 0.012 m, first centre
(0.006, 0.102) m, uniform random offsets up to 0.9 mm), closed box x in [0, 2.4] m over a floor
y = 0, k_n = 1000 N/m, k_t = 2/7 k_n, LAMMPS' mass-specific damping gamma_n = 1006.5857 1/s (e_n =
0.5 particle-particle; 0.366 on the walls, where LAMMPS' m_eff is the particle's mass), gamma_t =
gamma_n / 2, mu = 0.5, dt = 2.5e-5 s; phase 1: 20,000 steps (fall, impact, compaction), phase 2:
20,000 steps (the dense bed). Prints ns per particle-step per phase, serial and with `prange`.

    python benchmarks/dem_settle2d.py [--steps 20000] [--threads 1 2]
LAMMPS, same scene, one core (see shared/benchmarks/lammps_settle2d/README.md for the command).
"""
import argparse
import math
import time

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


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--steps", type=int, default=20000, help="steps per phase")
    p.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    args = p.parse_args()
    import numba
    for threads in args.threads:
        numba.set_num_threads(threads)
        s = build(parallel=threads > 1)
        s.step(10)                                   # compile (or load from cache)
        s = build(parallel=threads > 1)
        out = []
        for phase in (1, 2):
            t0 = time.perf_counter()
            s.step(args.steps)
            wall = time.perf_counter() - t0
            out.append(wall / (s.n * args.steps) * 1e9)
        contacts = 2 * np.count_nonzero((s.nkey[:s.start[s.n]] >= 0) & (s.nxi[:s.start[s.n], 0] != 0.0)) / s.n
        print(f"threads {threads}: phase 1 {out[0]:.1f} ns, phase 2 (dense) {out[1]:.1f} ns per particle-step; "
              f"max y {s.y.max():.4f} m, kinetic energy {s.kinetic_energy():.4g} J, "
              f"{contacts:.2f} sliding-or-sticking particle contacts per particle, {s.builds} list builds")


if __name__ == "__main__":
    main()
