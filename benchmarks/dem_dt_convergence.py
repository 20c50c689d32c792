"""Error against run time of the DEM in its time step: one settling scene at dt = t_n/10 ... t_n/100.

Scene: 1,000 spheres (d = 10 mm, rho = 700 kg/m3) on a 100 x 10 lattice (spacing 12 mm, random
offsets up to 0.9 mm, the same seed for every run) falling into a 1.2 m wide bin, k_n = 1000 N/m,
e_n = 0.5, mu = 0.5, for 0.6 s. Reference: dt = t_n / 200. Errors: the settled bed height (mean of
the top 5 % of y + r at the end) and the kinetic-energy history (sampled every 5 ms; the max over
the samples of |KE - KE_ref| divided by the reference's peak). Settling is chaotic particle by
particle; these bulk measures converge. Wall time: the stepping only, after compilation.

    python benchmarks/dem_dt_convergence.py
"""
import time
from pathlib import Path

import numpy as np

from coupled_grate.bed.dem.system import Material, ParticleSystem

FIGURES = Path(__file__).resolve().parents[1] / "docs" / "figures"
T_END, SAMPLE = 0.6, 0.005


def build(safety):
    rng = np.random.default_rng(7)
    gx, gy = np.meshgrid(0.006 + 0.012 * np.arange(100), 0.102 + 0.012 * np.arange(10))
    x = gx.ravel() + rng.uniform(-0.0009, 0.0009, gx.size)
    y = gy.ravel() + rng.uniform(-0.0009, 0.0009, gy.size)
    mat = Material(1000.0, 0.5, 0.5, gamma_t_ratio=0.5)
    walls = [(0.0, 0.0, 1.2, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 0.5, 0.0, 0.0), (1.2, 0.0, 1.2, 0.5, 0.0, 0.0)]
    return ParticleSystem(x, y, 0.005, 700.0, pp=mat, pw=mat, box=(0.0, 0.0, 1.2, 0.5), walls=walls,
                          safety=safety)


def run(safety):
    s = build(safety)
    per = max(1, int(round(SAMPLE / s.dt)))
    ke, wall = [], 0.0
    while s.steps * s.dt < T_END - 1e-12:
        t0 = time.perf_counter()
        s.step(per)
        wall += time.perf_counter() - t0
        ke.append(s.kinetic_energy())
    top = np.sort(s.y + s.r)[-len(s.y) // 20:]
    times = np.arange(1, len(ke) + 1) * per * s.dt
    return dict(dt=s.dt, t_n=s.t_n, wall=wall, height=float(top.mean()), t=times, ke=np.array(ke))


def main():
    build(0.1).step(10)                                # compile (or load from cache)
    ref = run(0.005)
    rows = []
    for k in (10, 20, 50, 100):
        r = run(1.0 / k)
        ke_ref = np.interp(r["t"], ref["t"], ref["ke"])
        rows.append((k, r["dt"], r["wall"], abs(r["height"] - ref["height"]) / ref["height"],
                     np.max(np.abs(r["ke"] - ke_ref)) / ref["ke"].max()))
    lines = ["| dt | dt [s] | wall [s] | bed-height error | KE-history error |",
             "|---|---:|---:|---:|---:|"]
    lines += [f"| t_n/{k} | {dt:.3g} | {wall:.2f} | {eh:.2e} | {ek:.2e} |" for k, dt, wall, eh, ek in rows]
    lines.append(f"| t_n/200 (reference) | {ref['dt']:.3g} | {ref['wall']:.2f} | | |")
    print(f"t_n = {ref['t_n']:.4g} s; reference settled height {ref['height']:.5f} m")
    print("\n".join(lines))
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4))
    walls = [r[2] for r in rows]
    ax.loglog(walls, [r[3] for r in rows], "o-", label="settled bed height")
    ax.loglog(walls, [r[4] for r in rows], "s-", label="kinetic-energy history")
    for k, _, w, eh, _ in rows:
        ax.annotate(f"t_n/{k}", (w, eh), textcoords="offset points", xytext=(4, 4), fontsize=8)
    ax.set_xlabel("wall time [s]")
    ax.set_ylabel("relative error against t_n/200")
    ax.set_title("DEM settling: error against run time (dt sweep)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    FIGURES.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(FIGURES / "dem_dt_convergence.png", dpi=110)


if __name__ == "__main__":
    main()
