"""Particle conversion: error against run time of the thick-particle heat solve, and the cost of the
conversion step for a population.

    python benchmarks/conversion.py thick        # Carslaw & Jaeger against shells x dt (table, figure)
    python benchmarks/conversion.py step         # 10,000 particles x 10 shells: ms per step, 1 and 2 threads
    python benchmarks/conversion.py tga          # TGA mass error against the step

`thick`: a 20 mm inert sphere (Bi = 1, the test of tests/unit/bed/conversion/test_particle.py) to
600 s; the worst error in theta of the centre node and the surface over four times, and the wall
time of the run. `step`: a pellet population in hot air mid-way through its conversion (drying,
pyrolysis and char burning in the shells at once), the mean wall time of a step after compiling.
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def thick(figure=True):
    from tests.unit.bed.conversion.test_particle import _thick_sphere, carslaw_jaeger
    alpha = 0.2 / (1150.0 * 1500.0)
    print(f"{'shells':>6s} {'dt [s]':>7s} {'error':>9s} {'wall [s]':>9s}")
    rows = []
    _thick_sphere(5, 1.0, t_end=1.0)                        # compile (or load) the kernels first
    for shells in (5, 10, 20, 40, 80):
        for dt in (1.0, 0.25, 0.05):
            t0 = time.perf_counter()
            times, centre, surface, r0 = _thick_sphere(shells, dt)
            wall = time.perf_counter() - t0
            err = max(abs((T - 400.0) / -100.0 - carslaw_jaeger(1.0, alpha * t / 1e-4, r))
                      for t, Tc, Ts in zip(times, centre, surface) for T, r in ((Tc, r0), (Ts, 1.0)))
            rows.append((shells, dt, err, wall))
            print(f"{shells:6d} {dt:7.2g} {err:9.2e} {wall:9.3f}", flush=True)
    if figure:
        from coupled_grate.plots.common import new_figure, save
        fig, ax = new_figure(figsize=(7, 4.5))
        for dt in (1.0, 0.25, 0.05):
            r = [x for x in rows if x[1] == dt]
            ax.loglog([x[3] for x in r], [x[2] for x in r], "o-", label=f"dt = {dt:g} s")
            for x in r:
                ax.annotate(f"{x[0]}", (x[3], x[2]), fontsize=8, xytext=(3, 3), textcoords="offset points")
        ax.set_xlabel("wall time of the 600 s run [s]")
        ax.set_ylabel("max |theta - Carslaw & Jaeger|")
        ax.set_title("Thick sphere, Bi = 1: error against cost (labels: shells)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
        print(save(fig, ROOT / "docs" / "figures", "conversion_thick_sphere.png"))


def step(n=10_000, shells=10):
    import numba
    from tests.unit.bed.conversion.helpers import particle
    from coupled_grate.bed.conversion.model import RETRY_ABOVE, ConversionModel
    p = particle()
    proto = ConversionModel(p.fuel_section, p.solution, p.fuel, np.full(n, 0.006), 300.0, shells)
    proto.set_gas(1200.0, p.Y, 101325.0, velocity=1.0, T_rad=1200.0)
    rng = np.random.default_rng(1)
    for k in range(400):                                   # a population mid-way: each its own history
        proto.env[:, 0] = 1200.0 - 600.0 * rng.random(n) * (k < 200)
        proto.advance(0.02)
    print(f"{n} particles x {shells} shells, a step of 0.02 s after 8 s of conversion "
          f"(moisture {proto.mw.sum() / n:.2g}, fuel {proto.mf.sum() / n:.2g}, char {proto.mc.sum() / n:.2g} kg per particle)")
    for threads, parallel in ((1, False), (2, True)):
        numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))
        proto.parallel = parallel
        state = [a.copy() for a in (proto.mw, proto.mf, proto.mc, proto.ma, proto.V, proto.T)]
        proto.advance(0.02)
        t0 = time.perf_counter()
        reps = 20
        for _ in range(reps):
            proto.mw[...], proto.mf[...], proto.mc[...], proto.ma[...], proto.V[...], proto.T[...] = state
            proto.advance(0.02)
        wall = (time.perf_counter() - t0) / reps
        print(f"  {'threaded' if parallel else 'serial'} on {threads} thread(s): {wall * 1e3:.2f} ms per step "
              f"({wall / (n * shells) * 1e9:.0f} ns per shell)")
    t0 = time.perf_counter()                                # what the retry keeps (ConversionModel._substeps)
    for _ in range(20):
        hot = np.flatnonzero((proto.mc.sum(axis=1) > 0.0) & (proto.T.max(axis=1) > RETRY_ABOVE))
        [a[hot].copy() for a in (proto.mw, proto.mf, proto.mc, proto.ma, proto.V, proto.T)]
    print(f"  of each step, keeping the hot char particles' states for a retry ({hot.size} of {n}): "
          f"{(time.perf_counter() - t0) / 20 * 1e3:.2f} ms")


def tga():
    from tests.unit.bed.conversion.test_particle import _tga
    from scipy.integrate import solve_ivp
    from coupled_grate.bed.conversion import kernels as K
    print(f"{'dt [s]':>7s} {'max |m - m_ref| / m0':>22s} {'wall [s]':>9s}")
    for dt in (1.0, 0.5, 0.2, 0.05):
        p, t_end = _tga(10.0, dt)
        par = p.model.par
        A, E, cmax = par[[K.A_G, K.A_T, K.A_C]], par[[K.E_G, K.E_T, K.E_C]], par[K.CHAR_MAX]
        mf0, ma, m0 = p.model.mf.sum(), p.model.ma.sum(), p.initial_mass

        def rhs(t, y):
            k = A * np.exp(-E / (300.0 + 10.0 / 60.0 * t))
            return [-k.sum() * y[0], min(k[2], cmax * k.sum()) * y[0]]
        times = np.arange(60.0, t_end + 1e-9, 60.0)
        ref = solve_ivp(rhs, (0.0, t_end), [mf0, 0.0], t_eval=times, rtol=1e-10, atol=1e-20, method="LSODA").y
        t0 = time.perf_counter()
        worst = 0.0
        for t, mf, mc in zip(times, *ref):
            p.advance(t)
            worst = max(worst, abs(p.model.mass()[0] - mf - mc - ma) / m0)
        print(f"{dt:7.2g} {worst:22.2e} {time.perf_counter() - t0:9.3f}")


if __name__ == "__main__":
    {"thick": thick, "step": step, "tga": tga}[sys.argv[1] if len(sys.argv) > 1 else "thick"]()
