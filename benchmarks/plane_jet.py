"""A plane turbulent jet in a weak co-flow, by the SIMPLE flow (freeboard/navier_stokes.py) with
the standard k-epsilon model (freeboard/turbulence.py) or, when asked, k-omega SST: its spreading
rate S = dy_1/2/dx against the measured plane jet's, about 0.10-0.11 (Heskestad 1965, Bradbury
1965, Gutmark & Wygnanski 1976, the values Pope's Turbulent Flows, 2000, ch. 5 collects; the
exact figures were not confirmed from a source when this was written).

Domain (slot width b = 1, U0 = 1, Re = U0 b / nu = 10,000): x in [0, 70], y in [-200, 200]. The
slot |y| < b/2 of the left boundary brings a uniform U0 with 3 % intensity and eps of a length
scale 0.1 b; the rest of it the co-flow U_c (1 % intensity of U_c, nu_t / nu = 10). The solver
has no entrainment (pressure) boundary, so the co-flow supplies the entrained fluid: the sides
y = +-H move at (U_c, 0) (a slip-like far field, no wall functions), the outlet x = L takes
Patankar's outflow. H is 200 b, not 30-40: with H = 40 and U_c = 0.03 the co-flow (2 H U_c = 2.4
U0 b) could not feed the jet's entrainment (about 3 U0 b by x = 60 b), the outer stream reversed
from x ~ 30 b on and SIMPLE did not converge (change ~1e-2 after 1,200 iterations). Even so the
entrainment slows the outer stream beside the jet to u_e ~ 0.004-0.01 at U_c = 0.03 (0.033-0.039
at 0.06), so the excess velocity is taken over that local u_e (over U_c too, printed). k-epsilon
is under-relaxed by 0.3 (KEpsilon's default 0.6 left k and eps oscillating by factors of 2-100
per iteration at the jet's edge, a wave running down the shear layers, and the velocity change
stalled near 1e-2; with the turbulence frozen the flow converged to round-off).

Mesh (fipy.Grid2D): per half, ny/20 uniform cells across the slot, ny/10 growing to the side from
y = 20 b, the rest growing between; nx cells growing downstream from 16/nx; the first widths scale
with 1/n, so the meshes of a series refine one stretching. Start: the co-flow plus the jet's
similarity profile (sech^2, y_1/2 = 0.1 (x + 5 b), momentum conserving) with k, eps of a mixing
length, or (--start) a saved coarser solution interpolated, with its face velocities.

Measured: the half-width y_1/2(x) of the excess u - u_e (where it falls to half its centreline
value, linear between cells, the mean of both sides; profiles linear in x between columns;
u_e the mean u at y = +-4 y_1/2) at x/b = 20, 25, ..., 60; its least-squares slope is S. Also the
centreline decay (U0 / (u - u_e)_centre)^2 = K_u (x/b + c): its slope K_u. Observed (converged
to 1e-5): S = 0.0978, 0.1000, 0.1015 on 60 x 40, 80 x 60, 120 x 90 at U_c = 0.03; 0.0870, 0.0891,
0.0903 at U_c = 0.06.

    python benchmarks/plane_jet.py [NX NY] [--coflow 0.03] [--model k_epsilon|k_omega_sst]
        [--iterations N] [--tolerance 1e-5] [--length L] [--height H] [--velocity-relaxation 0.7]
        [--pressure-relaxation 0.3] [--turbulence-relaxation 0.3] [--start F.npz] [--save F.npz]

Prints per 100 iterations the velocity change, S and K_u, then the stations' profiles, S and K_u
over U_c too, and a final line with S against the measured 0.10-0.11, the iterations and the wall
time.
"""
import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from backward_step import stretched  # noqa: E402

RE = 10000.0                  # U0 b / nu
LENGTH, HEIGHT = 70.0, 200.0  # L / b, H / b
ZONE = 20.0                   # the jet's zone |y| < ZONE b, finer cells
TURBULENCE_RELAXATION = 0.3  # k-epsilon's under-relaxation (KEpsilon's default 0.6 oscillates here)
STATIONS = np.arange(20.0, 60.0 + 1e-9, 5.0)
MEASURED = (0.10, 0.11)       # plane-jet spreading rate, measured range
INTENSITY_JET, SCALE_JET = 0.03, 0.1     # slot: turbulence intensity, length scale / b
INTENSITY_COFLOW, RATIO_COFLOW = 0.01, 10.0   # co-flow: intensity (of U_c), nu_t / nu


def spacing(nx, ny, length=LENGTH, height=HEIGHT, zone=ZONE):
    """dx, dy [b]: nx cells over [0, L] growing from 16 / nx; ny cells over [-H, H]: per half,
    ny / 20 (at least 2) uniform across the slot, ny / 10 (at least 4) growing from the slot's to the
    jet zone's edge y = zone, the rest growing from there to the side (each first width scales with
    1 / ny: the meshes of a series refine one stretching)."""
    dx = stretched(length, nx, 16.0 / nx)
    half_n = ny // 2
    n_core, n_far = max(2, ny // 20), max(4, ny // 10)
    core = np.full(n_core, 0.5 / n_core)
    mid = stretched(zone - 0.5, half_n - n_core - n_far, 0.5 / n_core)
    far = stretched(height - zone, n_far, mid[-1] * mid[-1] / mid[-2])
    half = np.concatenate([core, mid, far])
    return dx, np.concatenate([half[::-1], half])


def inflow(y, coflow, nu):
    """(U, k, eps) on the left boundary at heights y."""
    from coupled_grate.freeboard.turbulence import C_MU
    slot = np.abs(y) < 0.5
    k_jet = 1.5 * (INTENSITY_JET * 1.0) ** 2
    eps_jet = C_MU ** 0.75 * k_jet ** 1.5 / SCALE_JET
    k_cf = 1.5 * (INTENSITY_COFLOW * coflow) ** 2
    eps_cf = C_MU * k_cf ** 2 / (RATIO_COFLOW * nu)
    return np.where(slot, 1.0, coflow), np.where(slot, k_jet, k_cf), np.where(slot, eps_jet, eps_cf)


def initial(x, y, coflow, nu):
    """(u, k, eps): the co-flow plus the similarity jet; k = (0.2 u_s)^2 of its local excess speed
    u_s, nu_t = 0.03 u_s y_1/2 in the jet, the co-flow's k and eps outside."""
    from coupled_grate.freeboard.turbulence import C_MU
    half = 0.1 * (x + 5.0)
    u_s = np.minimum(np.sqrt(1.0 / (1.513 * half)), 1.0 - coflow)     # int u_s^2 sech^4 dy = U0^2 b
    shape = 1.0 / np.cosh(0.881 * y / half) ** 2
    _, k_cf, eps_cf = inflow(np.array([1.0]), coflow, nu)
    k = (0.2 * u_s) ** 2 * shape + k_cf[0]
    nu_t = 0.03 * u_s * half * shape + RATIO_COFLOW * nu
    return coflow + u_s * shape, k, np.maximum(C_MU * k ** 2 / nu_t, eps_cf[0])


def build(nx, ny, coflow=0.03, model="k_epsilon", length=LENGTH, height=HEIGHT, velocity_relaxation=0.7,
          pressure_relaxation=0.3, start=None, turbulence_relaxation=TURBULENCE_RELAXATION):
    """(mesh, flow, dx, dy) of the jet in co-flow U_c = coflow [U0] on nx x ny cells; start: None
    (the similarity jet) or a .npz written by --save (a coarser mesh's solution, interpolated)."""
    import fipy

    from coupled_grate.freeboard.arrays import array, face_mean
    from coupled_grate.freeboard.navier_stokes import NavierStokesFlow
    from coupled_grate.freeboard.turbulence import C_MU
    nu = 1.0 / RE
    dx, dy = spacing(nx, ny, length, height)
    mesh = fipy.Grid2D(dx=dx, dy=dy)
    mesh = mesh + ((0.0,), (-height,))
    x, y = array(mesh.faceCenters)
    left, right = array(mesh.facesLeft).astype(bool), array(mesh.facesRight).astype(bool)
    sides = array(mesh.facesTop).astype(bool) | array(mesh.facesBottom).astype(bool)
    U, k_in, eps_in = inflow(y, coflow, nu)
    wall_velocity = np.zeros((2, mesh.numberOfFaces))
    wall_velocity[0, left] = U[left]
    wall_velocity[0, sides] = coflow
    moving = left | sides
    no_walls = np.zeros(mesh.numberOfFaces, bool)
    extra = {} if turbulence_relaxation is None else {"relaxation": turbulence_relaxation}
    if model == "k_epsilon":
        from coupled_grate.freeboard.turbulence import KEpsilon
        turbulence = KEpsilon(mesh, nu, left, np.where(left, k_in, 1.0), np.where(left, eps_in, 1.0), no_walls, **extra)
    elif model == "k_omega_sst":                       # imported only when asked: it may not exist yet
        import inspect

        from coupled_grate.freeboard.turbulence import KOmegaSST
        omega_in = eps_in / (C_MU * k_in)
        if "relaxation" not in inspect.signature(KOmegaSST).parameters:
            extra = {}
        turbulence = KOmegaSST(mesh, nu, left, np.where(left, k_in, 1.0), np.where(left, omega_in, 1.0), no_walls,
                               **extra)
    else:
        raise ValueError(f"plane_jet: unknown model {model!r}")
    flow = NavierStokesFlow(mesh, nu, wall_velocity, moving, outlet=right, turbulence=turbulence,
                            velocity_relaxation=velocity_relaxation, pressure_relaxation=pressure_relaxation)
    xc, yc = array(mesh.cellCenters)
    if start is None:
        u0, k0, e0 = initial(xc, yc, coflow, nu)
        v0, p0 = np.zeros_like(u0), np.zeros_like(u0)
    else:
        u0, v0, p0, k0, e0 = interpolated(start, xc, yc)
    flow.u[:] = u0
    flow.v[:] = v0
    flow.p[:] = p0
    turbulence.k[:] = k0
    if hasattr(turbulence, "eps"):
        turbulence.eps[:] = e0
    elif hasattr(turbulence, "omega"):
        turbulence.omega[:] = e0 / (C_MU * k0)
    if start is not None:                # a converged field: convect with it from the first iteration
        face = np.vstack([face_mean(mesh, u0), face_mean(mesh, v0)])
        face[:, flow.closed] = wall_velocity[:, flow.closed]
        normals = array(mesh.faceNormals)
        flow.velocity[:] = face
        flow.out_flux[:] = np.where(right, np.maximum((face * normals).sum(axis=0), 0.0), 0.0) * normals
    return mesh, flow, dx, dy


def interpolated(path, x, y):
    """(u, v, p, k, eps) of a saved solution at the points x, y (linear; nearest beyond its cell
    centres)."""
    from scipy.interpolate import RegularGridInterpolator
    d = np.load(path)
    dx, dy = d["dx"], d["dy"]
    xs, ys = np.cumsum(dx) - 0.5 * dx, np.cumsum(dy) - 0.5 * dy - 0.5 * dy.sum()
    pts = np.column_stack([np.clip(y, ys[0], ys[-1]), np.clip(x, xs[0], xs[-1])])
    out = []
    for name in ("u", "v", "p", "k", "eps"):
        f = RegularGridInterpolator((ys, xs), np.asarray(d[name]).reshape(len(dy), len(dx)))
        out.append(f(pts))
    return out


def _crossing(y, excess, target):
    """y where excess first falls below target going outward along y (linear between cells)."""
    below = np.flatnonzero(excess < target)
    if not below.size or below[0] == 0:
        return np.nan
    i = below[0]
    return float(y[i - 1] + (y[i] - y[i - 1]) * (excess[i - 1] - target) / (excess[i - 1] - excess[i]))


def profiles(flow, dx, dy, coflow, stations=STATIONS, reference="outer"):
    """(y_1/2, centreline excess, outer speed) at the stations x [b]: u interpolated linearly in x
    between cell columns; the excess over the co-flow U_c (reference "coflow") or over the outer
    stream's local speed u_e(x) (reference "outer": the mean u at y = +-4 y_1/2, where a sech^2
    jet is at 0.4 % of its centre; three passes, the first over U_c); the centre the mean of the two
    cells beside y = 0; y_1/2 the mean of the upper and lower half's crossing of half the centre
    excess."""
    nx, ny = len(dx), len(dy)
    xc = np.cumsum(dx) - 0.5 * dx
    yc = np.cumsum(dy) - 0.5 * dy - 0.5 * dy.sum()
    u = flow.u.reshape(ny, nx)            # Grid2D: x fastest
    mid = ny // 2
    half, centre, outer = [], [], []
    for xs in stations:
        i = int(np.clip(np.searchsorted(xc, xs) - 1, 0, nx - 2))
        w = (xs - xc[i]) / (xc[i + 1] - xc[i])
        col = (1.0 - w) * u[:, i] + w * u[:, i + 1]
        ref, h = coflow, np.nan
        for n in range(3 if reference == "outer" else 1):
            if n:                                        # u_e at +-4 y_1/2 of the last pass
                ref = 0.5 * (np.interp(4.0 * h, yc, col) + np.interp(-4.0 * h, yc, col)) if np.isfinite(h) else ref
            ex = col - ref
            c = 0.5 * (ex[mid - 1] + ex[mid])
            up = _crossing(yc[mid:], ex[mid:], 0.5 * c)
            down = _crossing(-yc[:mid][::-1], ex[:mid][::-1], 0.5 * c)
            h = 0.5 * (up + down)
        half.append(h)
        centre.append(c)
        outer.append(ref)
    return np.array(half), np.array(centre), np.array(outer)


def spreading(flow, dx, dy, coflow, stations=STATIONS, reference="outer"):
    """(S, K_u, y_1/2, centre, outer): least-squares slopes of y_1/2 and of (U0 / centre excess)^2
    against x / b over the stations (profiles' reference)."""
    half, centre, outer = profiles(flow, dx, dy, coflow, stations, reference)
    if not np.all(np.isfinite(half)) or not np.all(centre > 0.0):
        return np.nan, np.nan, half, centre, outer
    S = np.polyfit(stations, half, 1)[0]
    K = np.polyfit(stations, (1.0 / centre) ** 2, 1)[0]
    return float(S), float(K), half, centre, outer


def main():
    p = argparse.ArgumentParser()
    p.add_argument("size", nargs="*", type=int, default=[80, 60])
    p.add_argument("--coflow", type=float, default=0.03, help="U_c / U0")
    p.add_argument("--model", choices=["k_epsilon", "k_omega_sst"], default="k_epsilon")
    p.add_argument("--iterations", type=int, default=3000)
    p.add_argument("--tolerance", type=float, default=1e-5)
    p.add_argument("--length", type=float, default=LENGTH)
    p.add_argument("--height", type=float, default=HEIGHT)
    p.add_argument("--velocity-relaxation", type=float, default=0.7)
    p.add_argument("--pressure-relaxation", type=float, default=0.3)
    p.add_argument("--turbulence-relaxation", type=float, default=TURBULENCE_RELAXATION)
    p.add_argument("--start", help="start from this --save file (a coarser mesh's solution)")
    p.add_argument("--save", help="write the final u, v, p, k, eps, nu_t and the spacing to this .npz")
    a = p.parse_args()
    nx, ny = a.size
    mesh, flow, dx, dy = build(nx, ny, a.coflow, a.model, a.length, a.height, a.velocity_relaxation,
                               a.pressure_relaxation, a.start, a.turbulence_relaxation)
    t0 = time.perf_counter()

    def progress(k, change):
        if k % 100 == 0:
            S, K = spreading(flow, dx, dy, a.coflow)[:2]
            print(f"  iteration {k}: change {change:.3g}, S {S:.4f}, K_u {K:.4f}, {time.perf_counter() - t0:.0f} s",
                  flush=True)
    k = a.iterations
    try:
        k, change = flow.solve(tolerance=a.tolerance, max_iterations=a.iterations, progress=progress)
        status = f"converged in {k} iterations (change {change:.2g})"
    except RuntimeError as e:
        status = str(e)
    wall = time.perf_counter() - t0
    S, K, half, centre, outer = spreading(flow, dx, dy, a.coflow)
    S_c, K_c, half_c, centre_c, _ = spreading(flow, dx, dy, a.coflow, reference="coflow")
    if a.save:
        from coupled_grate.freeboard.turbulence import C_MU
        t = flow.turbulence
        eps = t.eps if hasattr(t, "eps") else C_MU * t.k * t.omega
        np.savez(a.save, u=flow.u, v=flow.v, p=flow.p, k=t.k, eps=eps, nu_t=t.nu_t(),
                 dx=dx, dy=dy, coflow=a.coflow)
    print("  x/b   u_e     y_1/2  (u-u_e)_c (U0/(u-u_e)_c)^2 | over U_c: y_1/2  (u-U_c)_c")
    for xs, e, h, c, hc, cc in zip(STATIONS, outer, half, centre, half_c, centre_c):
        print(f"  {xs:4.0f}  {e:.4f}  {h:6.3f}  {c:8.4f}  {1.0 / c ** 2:8.3f}          | {hc:6.3f}  {cc:8.4f}")
    print(f"  over U_c instead of u_e: S = {S_c:.4f}, K_u = {K_c:.4f}")
    print(f"{nx} x {ny} cells, {a.model}, U_c / U0 = {a.coflow:g}: {status}; S = dy_1/2/dx = {S:.4f} over "
          f"x/b = {STATIONS[0]:.0f}-{STATIONS[-1]:.0f} (measured plane jet {MEASURED[0]:.2f}-{MEASURED[1]:.2f}: "
          f"{S / MEASURED[0] - 1:+.1%} / {S / MEASURED[1] - 1:+.1%}), K_u = {K:.4f}; {wall:.0f} s")

if __name__ == "__main__":
    main()
