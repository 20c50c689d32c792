"""Repose angle of a heap poured from a point source onto a flat floor, against the friction mu.

400 spheres (d = 5 and 7 mm, half of each by number, so that the plane packing cannot crystallise;
rho = 700 kg/m3, k_n = 1000 N/m, e_n = 0.3) fed at 0.05 kg/s from a 20 mm wide spout 0.15 m above
the floor, with rolling resistance mu_r = 0.1, then left to settle; the angle is fitted to both flanks
(`coupled_grate.bed.dem.measures.heap_angle`). Prints the table and draws
docs/figures/dem_repose.png.    python benchmarks/dem_repose.py
"""
from pathlib import Path

from coupled_grate.bed.dem.feed import Feeder
from coupled_grate.bed.dem.measures import heap_angle
from coupled_grate.bed.dem.system import Material, ParticleSystem
from coupled_grate.bed.dem.walls import Wall

FIGURES = Path(__file__).resolve().parents[1] / "docs" / "figures"
MU_R = 0.1   # rolling resistance: without it spheres roll off and the angle is set by rolling alone


def pour(mu, mu_r=0.0, n=400, seed=0):
    """The settled heap (a ParticleSystem) of n spheres poured with friction mu (walls the same)."""
    mat = Material(1000.0, 0.3, mu, mu_r=mu_r)
    floor = Wall.segment((-0.4, 0.0), (0.4, 0.0))
    s = ParticleSystem([], [], 0.003, 700.0, pp=mat, pw=mat, box=(-0.4, -0.05, 0.4, 0.3), walls=[floor],
                       dt=2.5e-5)
    f = Feeder((-0.01, 0.14, 0.01, 0.16), 0.05, [0.005, 0.007], [0.5, 0.5], 700.0, seed=seed)
    while s.next_id < n:
        s.step(200)
        f.feed(s)
        s.remove_outside()
    for _ in range(40):
        s.step(1000)
        s.remove_outside()
        if s.kinetic_energy() < 1e-7:
            break
    return s


def main():
    rows = []
    for mu in (0.05, 0.2, 0.5, 1.0):
        s = pour(mu, mu_r=MU_R)
        rows.append((mu, heap_angle(s.x, s.y, s.r, 0.007), s.n))
        print(f"mu = {mu:4.2f}: repose angle {rows[-1][1]:5.1f} deg ({s.n} spheres on the floor)")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.plot([r[0] for r in rows], [r[1] for r in rows], "o-")
    ax.set_xlabel("Coulomb friction mu")
    ax.set_ylabel("repose angle [deg]")
    ax.set_title("Heap poured on a flat floor (2-D, 400 spheres)")
    ax.grid(alpha=0.3)
    FIGURES.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(FIGURES / "dem_repose.png", dpi=110)


if __name__ == "__main__":
    main()
