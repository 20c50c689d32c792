"""SIMPLE (freeboard/navier_stokes.py) on the lid-driven square cavity against Ghia, Ghia & Shin
(1982), J. Comput. Phys. 48:387, Table I (u on the vertical centre line) and Table II (v on the
horizontal one). Their columns as several public codes carry them (they agree digit by digit);
Table II's point x = 0.9063 at Re 400 (-0.23827) is left out: copies disagree on it and it does
not fit its neighbours (a misprint, as others have noted)."""
import numpy as np
import pytest

from coupled_grate.freeboard.navier_stokes import NavierStokesFlow

fipy = pytest.importorskip("fipy")

Y = [0.9766, 0.9688, 0.9609, 0.9531, 0.8516, 0.7344, 0.6172, 0.5000, 0.4531, 0.2813, 0.1719, 0.1016,
     0.0703, 0.0625, 0.0547]
U = {100: [0.84123, 0.78871, 0.73722, 0.68717, 0.23151, 0.00332, -0.13641, -0.20581, -0.21090, -0.15662,
           -0.10150, -0.06434, -0.04775, -0.04192, -0.03717],
     400: [0.75837, 0.68439, 0.61756, 0.55892, 0.29093, 0.16256, 0.02135, -0.11477, -0.17119, -0.32726,
           -0.24299, -0.14612, -0.10338, -0.09266, -0.08186]}
X = [0.9688, 0.9609, 0.9531, 0.9453, 0.9063, 0.8594, 0.8047, 0.5000, 0.2344, 0.2266, 0.1563, 0.0938, 0.0781,
     0.0703, 0.0625]
V = {100: [-0.05906, -0.07391, -0.08864, -0.10313, -0.16914, -0.22445, -0.24533, 0.05454, 0.17527, 0.17507,
           0.16077, 0.12317, 0.10890, 0.10091, 0.09233],
     400: [-0.12146, -0.15663, -0.19254, -0.22847, None, -0.44993, -0.38598, 0.05186, 0.30174, 0.30203, 0.28124,
           0.22965, 0.20920, 0.19713, 0.18360]}


def cavity_errors(n, Re):
    """Largest |u - Ghia| on x = 0.5 and |v - Ghia| on y = 0.5 for an n x n cavity at Re = U L / nu."""
    mesh = fipy.Grid2D(nx=n, ny=n, dx=1.0 / n, dy=1.0 / n)
    lid = np.asarray(mesh.facesTop, bool)
    wall = np.zeros((2, mesh.numberOfFaces))
    wall[0, lid] = 1.0
    flow = NavierStokesFlow(mesh, 1.0 / Re, wall, lid)
    flow.solve(tolerance=1e-6, max_iterations=8000)
    u, v = (c.reshape(n, n) for c in (flow.u, flow.v))
    centres = (np.arange(n) + 0.5) / n
    line = np.r_[0.0, centres, 1.0]
    u_mid = np.r_[0.0, 0.5 * (u[:, n // 2 - 1] + u[:, n // 2]), 1.0]
    v_mid = np.r_[0.0, 0.5 * (v[n // 2 - 1, :] + v[n // 2, :]), 0.0]
    eu = np.abs(np.interp(Y, line, u_mid) - U[Re]).max()
    keep = [i for i, g in enumerate(V[Re]) if g is not None]
    ev = np.abs(np.interp(np.take(X, keep), line, v_mid) - np.take(V[Re], keep).astype(float)).max()
    return eu, ev


def test_cavity_re_100_on_32_cells():
    """Observed on 32 x 32: u within 0.0065 and v within 0.0076 of Ghia's 129 x 129 values."""
    eu, ev = cavity_errors(32, 100)
    assert eu < 0.01 and ev < 0.01


@pytest.mark.slow
@pytest.mark.parametrize("Re, tol_u, tol_v", [(100, 0.005, 0.01), (400, 0.04, 0.04)])
def test_cavity_on_64_cells(Re, tol_u, tol_v):
    """64 x 64: Re 100 observed u within 0.0024 of Ghia (32 x 32: 0.0065), v within 0.0077
    (32 x 32: 0.0076: v does not improve, its error sits in the downflow by the right wall, x
    0.86-0.91; the Rhie-Chow interpolation with under-relaxed coefficients makes the converged
    state depend on the relaxation, a known inconsistency not removed here); Re 400 u within
    0.031, v 0.028 (32 x 32: 0.085, 0.083: the power-law scheme's numerical diffusion at cell
    Peclet 6, first order)."""
    eu, ev = cavity_errors(64, Re)
    assert eu < tol_u and ev < tol_v


def test_a_channel_develops_poiseuille_flow():
    """Plug inflow (1 m/s) into a 1 m wide channel 4 m long between no-slip walls, Re = 10, outlet
    on the far end (Patankar's outflow): past the entrance length (~0.05 Re W = 0.5 m) the profile
    is Poiseuille's, v = 6 U x (W - x) / W^2, peak 1.5 U. Observed on 16 x 64 cells: within 0.0059
    m/s (0.4 % of the peak) at 3 m; 58 iterations."""
    mesh = fipy.Grid2D(nx=16, ny=64, dx=1.0 / 16, dy=4.0 / 64)
    bottom, top = np.asarray(mesh.facesBottom, bool), np.asarray(mesh.facesTop, bool)
    wall = np.zeros((2, mesh.numberOfFaces))
    wall[1, bottom] = 1.0
    flow = NavierStokesFlow(mesh, 0.1, wall, bottom, outlet=top)
    flow.solve(tolerance=1e-7, max_iterations=4000)
    v = flow.v.reshape(64, 16)
    x = (np.arange(16) + 0.5) / 16
    row = int(3.0 / (4.0 / 64))
    assert np.abs(v[row] - 6.0 * x * (1.0 - x)).max() < 0.01 * 1.5


def test_a_channel_of_varying_density_develops_the_poiseuille_profile_its_mass_flux_sets():
    """A uniform mass flux of 1 kg/(m2 s) into the same channel with the density rising across it,
    rho = 1 + 3 x / W (so the inflow is fastest where the gas is light), constant viscosity 0.1
    Pa s: the developed profile is still parabolic (with v = v(x) the convection vanishes, mu v'' =
    dp/dy), and continuity fixes its size by mass, int rho v dx = 1 kg/(m s): v = 0.4 6 x (W - x),
    peak 0.6 m/s (the constant-density solver, carrying volume at the mean density, would peak at
    0.69). Observed at 3 m: within 0.0023 m/s (0.4 % of the peak), the row carrying 1 kg/(m s) to
    2.3e-8; 75 iterations."""
    mesh = fipy.Grid2D(nx=16, ny=64, dx=1.0 / 16, dy=4.0 / 64)
    bottom, top = np.asarray(mesh.facesBottom, bool), np.asarray(mesh.facesTop, bool)
    rho = 1.0 + 3.0 * np.asarray(mesh.cellCenters)[0]
    wall = np.zeros((2, mesh.numberOfFaces))
    wall[1, bottom] = 1.0 / (1.0 + 3.0 * np.asarray(mesh.faceCenters)[0][bottom])
    flow = NavierStokesFlow(mesh, 0.1, wall, bottom, outlet=top, density=rho, viscosity=0.1)
    flow.solve(tolerance=1e-7, max_iterations=4000)
    v = flow.v.reshape(64, 16)
    x = (np.arange(16) + 0.5) / 16
    row = int(3.0 / (4.0 / 64))
    assert np.abs(v[row] - 0.4 * 6.0 * x * (1.0 - x)).max() < 0.01 * 0.6
    assert (rho.reshape(64, 16)[row] * v[row]).mean() == pytest.approx(1.0, abs=1e-6)


def test_a_stably_stratified_gas_at_rest_stays_at_rest():
    """Buoyancy balanced face by face: a closed 1 m box of gas stratified as rho = 1.2 - 0.8 y +
    0.3 y^2 (12 x 12 cells, g = 9.81 m/s2 down, mu 1e-3 Pa s) is a hydrostatic state, and SIMPLE
    must keep it (the pressure builds up from 0 to balance it): observed at most 9e-8 m/s after 50
    iterations (held: 1e-6); the body force taken in the cells as rho_c g, unbalanced at the faces,
    ran the same box to 2 m/s."""
    n = 12
    mesh = fipy.Grid2D(nx=n, ny=n, dx=1.0 / n, dy=1.0 / n)
    y = np.asarray(mesh.cellCenters)[1]
    rho = 1.2 - 0.8 * y + 0.3 * y ** 2
    flow = NavierStokesFlow(mesh, 1e-3, np.zeros((2, mesh.numberOfFaces)), np.asarray(mesh.facesTop, bool),
                            density=rho, viscosity=1e-3, gravity=(0.0, -9.81))
    for _ in range(50):
        flow.iterate()
    assert max(np.abs(flow.u).max(), np.abs(flow.v).max()) < 1e-6


@pytest.mark.slow                   # gmsh and 100 SIMPLE iterations on 944 triangles
def test_on_triangles_the_stratified_gas_stays_nearly_at_rest():
    """The same stratified box in gmsh triangles of 0.05 m (944 cells): the face steps of the
    hydrostatic pressure do not sum to zero around every loop on a non-orthogonal mesh, so the
    balance is not exact: observed 6.6e-5 m/s after 100 iterations (held: 1e-3), against 0.14 m/s
    with the grid's weights (beta = (rho_f - rho_ref) g . n, d_f / 2) on the same triangles."""
    pytest.importorskip("gmsh")
    from coupled_grate.freeboard.mesh import _gmsh_mesh
    mesh = _gmsh_mesh([(0, 0), (1, 0), (1, 1), (0, 1)], 0.05)
    y = np.asarray(mesh.cellCenters)[1]
    top = np.asarray(mesh.exteriorFaces, bool) & (np.asarray(mesh.faceCenters)[1] > 1 - 1e-9)
    flow = NavierStokesFlow(mesh, 1e-3, np.zeros((2, mesh.numberOfFaces)), top, density=1.2 - 0.8 * y + 0.3 * y ** 2,
                            viscosity=1e-3, gravity=(0.0, -9.81))
    for _ in range(100):
        flow.iterate()
    assert max(np.abs(flow.u).max(), np.abs(flow.v).max()) < 1e-3


def test_gas_between_plates_of_different_density_rises_and_falls_as_the_analytic_profile():
    """Natural convection between two vertical walls 1 m apart in a closed 8 m tall box, the gas
    lighter toward the right, rho = 1 - 0.2 x (x from the middle, [kg/m3]), mu 0.1 Pa s: far from
    the ends the flow is developed, v = v(x), the convection vanishes and mu v'' = (rho - rho*) g
    with v = 0 at the walls and no net mass, int rho v dx = 0 (rho* fixed by it; with the Boussinesq
    int v dx = 0 it would be the mean density): v = s g (b^2 x - x^3) / (6 mu) + (1 - rho*) g
    (x^2 - b^2) / (2 mu), peak 0.16 m/s up on the light side. Observed at mid-height: within 2.8 %
    of the peak on 16 x 64 cells and 0.72 % on 32 x 64 (second order); held: 4 % on 16 x 64, and
    the row's net mass flux zero (2e-11 kg/(m s) observed)."""
    b, mu, s, g = 0.5, 0.1, 0.2, 9.81
    mesh = fipy.Grid2D(nx=16, ny=64, dx=2 * b / 16, dy=8.0 / 64)
    x = np.asarray(mesh.cellCenters)[0] - b
    rho = 1.0 - s * x
    flow = NavierStokesFlow(mesh, mu, np.zeros((2, mesh.numberOfFaces)), np.asarray(mesh.facesTop, bool),
                            density=rho, viscosity=mu, gravity=(0.0, -g))
    flow.solve(tolerance=1e-6, max_iterations=3000)
    v = flow.v.reshape(64, 16)[32]
    xc = x[:16]
    xs = np.linspace(-b, b, 20001)
    rising = lambda z: s * g / (6 * mu) * (b * b * z - z ** 3)            # noqa: E731  mu v'' = -s x g
    level = lambda z: g / (2 * mu) * (z * z - b * b)                      # noqa: E731  mu v'' = g
    c = -np.trapezoid((1.0 - s * xs) * rising(xs), xs) / np.trapezoid((1.0 - s * xs) * level(xs), xs)
    exact = rising(xc) + c * level(xc)
    assert np.abs(v - exact).max() < 0.04 * np.abs(exact).max()
    assert abs(((1.0 - s * xc) * v).sum() * 2 * b / 16) < 1e-8


def test_an_iteration_that_stops_approaching_its_tolerance_stops_with_the_change_it_reached():
    """The 8 x 8 cavity at Re 100 asked for a relative change of 1e-30, below the round-off floor
    its iteration reaches (about 1e-15): once the change has not halved over the window the solve
    stops, naming the change it stalls at, instead of running on to max_iterations; progress is
    told every iteration."""
    mesh = fipy.Grid2D(nx=8, ny=8, dx=1.0 / 8, dy=1.0 / 8)
    lid = np.asarray(mesh.facesTop, bool)
    wall = np.zeros((2, mesh.numberOfFaces))
    wall[0, lid] = 1.0
    flow = NavierStokesFlow(mesh, 1.0 / 100, wall, lid)
    seen = []
    with pytest.raises(RuntimeError, match=r"stalls after \d+ iterations: the relative velocity change stays at"):
        flow.solve(tolerance=1e-30, max_iterations=100_000, progress=lambda k, c: seen.append(k), window=50)
    assert 100 <= len(seen) < 100_000 and seen == list(range(1, len(seen) + 1))
