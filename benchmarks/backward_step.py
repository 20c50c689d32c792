"""The backward-facing step of Driver & Seegmiller (1985, AIAA J. 23:163): expansion ratio 9/8,
Re_h = U_ref h / nu = 37,500, measured reattachment x_r / h = 6.26 +- 0.10, by the SIMPLE flow
(freeboard/navier_stokes.py) with the standard k-epsilon model and wall functions
(freeboard/turbulence.py).

Domain (h = 1, U_ref = 1): x in [0, 30] from the step's edge, y in [0, 9]; the inflow over
y in [1, 9] at x = 0 with the measured boundary layer (delta = 1.5 h at x = -4 h, taken at the
edge) as a 1/7-power profile on both walls, k and eps of the mixing length min(kappa d, 0.09
delta) in equilibrium, a free stream of 1 % intensity with nu_t / nu = 10; the step's face, the
floor and the roof no-slip walls (wall functions), the outlet at x = 30 (Patankar's outflow).
Mesh: cells clustered at the step, the floor, the shear layer (y = 1) and the roof, stretched
downstream.

    python benchmarks/backward_step.py [NX NY] [--iterations N]

Prints per 100 iterations the velocity change and the reattachment point (where the floor
cells' u turns positive), then x_r / h against 6.26 and the wall time.
"""
import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

RE_H = 37500.0
DELTA = 1.5


def stretched(length, n, first):
    """n cell widths summing to length, the first `first`, growing geometrically."""
    lo, hi = 1.0 + 1e-9, 2.0
    for _ in range(200):
        r = 0.5 * (lo + hi)
        total = first * (r ** n - 1.0) / (r - 1.0)
        lo, hi = (r, hi) if total < length else (lo, r)
    return first * r ** np.arange(n) * length / (first * (r ** n - 1.0) / (r - 1.0))


def both_ends(length, n, first):
    half = stretched(0.5 * length, n // 2, first)
    return np.concatenate([half, half[::-1]])


def inflow_profile(d):
    """(U, k, eps) at distance d from the nearest wall of the inflow channel."""
    from coupled_grate.freeboard.turbulence import C_MU, KAPPA
    nu = 1.0 / RE_H
    U = np.where(d < DELTA, (np.maximum(d, 1e-12) / DELTA) ** (1.0 / 7.0), 1.0)
    dU = np.where(d < DELTA, U / (7.0 * np.maximum(d, 1e-12)), 0.0)
    ell = np.minimum(KAPPA * d, 0.09 * DELTA)
    k_fs = 1.5 * 0.01 ** 2
    k = np.maximum((ell ** 2 * dU) * dU / np.sqrt(C_MU), k_fs)
    eps = np.maximum(C_MU ** 0.75 * k ** 1.5 / np.maximum(ell, 1e-12), C_MU * k_fs ** 2 / (10.0 * nu))
    return U, k, eps


def build(nx, ny, model="k_epsilon"):
    import fipy

    from coupled_grate.freeboard.arrays import array
    from coupled_grate.freeboard.navier_stokes import NavierStokesFlow
    from coupled_grate.freeboard.turbulence import C_MU, KEpsilon, KOmegaSST
    dx = stretched(30.0, nx, 0.03)
    n_low = max(4, ny // 4)
    dy = np.concatenate([both_ends(1.0, n_low, 0.04), both_ends(8.0, ny - n_low, 0.04)])
    mesh = fipy.Grid2D(dx=dx, dy=dy)
    x, y = array(mesh.faceCenters)
    left, right = array(mesh.facesLeft).astype(bool), array(mesh.facesRight).astype(bool)
    inlet = left & (y > 1.0)
    d = np.minimum(y - 1.0, 9.0 - y)
    U, k, eps = inflow_profile(d)
    wall_velocity = np.zeros((2, mesh.numberOfFaces))
    wall_velocity[0, inlet] = U[inlet]
    walls = array(mesh.exteriorFaces).astype(bool) & ~inlet & ~right
    k_in, eps_in = np.where(inlet, k, 1.0), np.where(inlet, eps, 1.0)
    if model == "k_epsilon":
        turbulence = KEpsilon(mesh, 1.0 / RE_H, inlet, k_in, eps_in, walls)
    else:
        turbulence = KOmegaSST(mesh, 1.0 / RE_H, inlet, k_in, eps_in / (C_MU * k_in), walls)
    flow = NavierStokesFlow(mesh, 1.0 / RE_H, wall_velocity, inlet, outlet=right, turbulence=turbulence)
    xc, yc = array(mesh.cellCenters)                      # start: at rest, k and eps of the inflow's profile
    U0, k0, e0 = inflow_profile(np.minimum(np.abs(yc - 1.0), 9.0 - yc))
    turbulence.k[:] = k0
    if model == "k_epsilon":
        turbulence.eps[:] = e0
    else:
        turbulence.omega[:] = e0 / (C_MU * k0)
    return mesh, flow, dx


def reattachment(flow, dx):
    """x_r [h]: where the floor cells' u turns from negative to positive (linear between cells)."""
    nx = len(dx)
    xc = np.cumsum(dx) - 0.5 * dx
    u = flow.u[:nx]
    back = np.flatnonzero(u < 0.0)
    if not back.size:
        return 0.0
    i = back[-1]
    if i + 1 >= nx:
        return float("inf")
    return float(xc[i] + (xc[i + 1] - xc[i]) * (-u[i]) / (u[i + 1] - u[i]))


def main():
    p = argparse.ArgumentParser()
    p.add_argument("size", nargs="*", type=int, default=[80, 48])
    p.add_argument("--iterations", type=int, default=3000)
    p.add_argument("--tolerance", type=float, default=1e-5)
    p.add_argument("--model", choices=("k_epsilon", "k_omega_sst"), default="k_epsilon")
    a = p.parse_args()
    nx, ny = a.size
    mesh, flow, dx = build(nx, ny, a.model)
    t0 = time.perf_counter()

    def progress(k, change):
        if k % 100 == 0:
            print(f"  iteration {k}: change {change:.3g}, x_r {reattachment(flow, dx):.3f}, "
                  f"{time.perf_counter() - t0:.0f} s", flush=True)
    try:
        k, change = flow.solve(tolerance=a.tolerance, max_iterations=a.iterations, progress=progress)
        status = f"converged in {k} iterations (change {change:.2g})"
    except RuntimeError as e:
        status = str(e)
    x_r = reattachment(flow, dx)
    print(f"{a.model}, {nx} x {ny} cells: {status}; x_r / h = {x_r:.3f} (Driver & Seegmiller 6.26 +- 0.10: "
          f"{x_r / 6.26 - 1:+.1%}); {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
