"""The k-epsilon and k-omega SST models (freeboard/turbulence.py): decaying turbulence carried by a
uniform stream against each model's own analytic solution, the wall functions' shear against the
log law, the wall distance, and Driver & Seegmiller's backward-facing step (slow)."""
import numpy as np
import pytest

fipy = pytest.importorskip("fipy")

from coupled_grate.freeboard.turbulence import (C2, C_MU, E_LOG, KAPPA, SST_2, KEpsilon, KOmegaSST,  # noqa: E402
                                                wall_distance)


def decay(nx, U=10.0, L=1.0, k0=1e-2, eps0=0.1, model=KEpsilon):
    """k along a 1-D stream (nx cells) at its steady state, and the cells' x (KOmegaSST: omega0 =
    eps0 / (C_mu k0))."""
    mesh = fipy.Grid2D(nx=nx, ny=1, dx=L / nx, dy=0.1)
    left, right = np.asarray(mesh.facesLeft, bool), np.asarray(mesh.facesRight, bool)
    normals = np.asarray(mesh.faceNormals)
    second = eps0 if model is KEpsilon else eps0 / (C_MU * k0)
    turbulence = model(mesh, 1.5e-5, left, k0, second, np.zeros(mesh.numberOfFaces, bool))
    u, v = np.full(mesh.numberOfCells, U), np.zeros(mesh.numberOfCells)
    horizontal = np.abs(normals[0]) > 0.5
    velocity = np.where(horizontal, U, 0.0) * np.array([[1.0], [0.0]])
    out = np.where(right, U, 0.0) * np.array([[1.0], [0.0]])
    gradients = (np.zeros((2, mesh.numberOfCells)),) * 2        # a uniform stream: no shear
    for _ in range(300):
        before = turbulence.k
        turbulence.update(u, v, gradients, velocity, turbulence.fv.divergence(out))
        if np.abs(turbulence.k - before).max() < 1e-12 * k0:
            break
    return np.asarray(mesh.cellCenters)[0], turbulence.k, (U, k0, eps0)


def test_turbulence_carried_by_a_uniform_stream_decays_as_the_model_says():
    """No shear, so no production: U dk/dx = -eps, U deps/dx = -C2 eps^2 / k, whose solution is
    k = k0 (1 + t / tau)^-n, n = 1 / (C2 - 1), tau = n k0 / eps0, t = x / U (the decay exponent
    1.09 of grid turbulence the constant C2 = 1.92 was fitted to). The power-law scheme at these
    Peclet numbers is upwind, first order: the error halves with the cells (observed 1.8e-2, 9.5e-3,
    4.9e-3 relative at 25, 50, 100 cells, 2.5e-3 at 200; held: below 1 % at 100 and ratios of
    1.7-2.3)."""
    errors = []
    for nx in (25, 50, 100):
        x, k, (U, k0, eps0) = decay(nx)
        n = 1.0 / (C2 - 1.0)
        exact = k0 * (1.0 + x / U / (n * k0 / eps0)) ** -n
        errors.append(np.abs(k / exact - 1.0).max())
    assert errors[-1] < 1e-2
    assert 1.7 < errors[0] / errors[1] < 2.3 and 1.7 < errors[1] / errors[2] < 2.3


def test_sst_turbulence_carried_by_a_uniform_stream_decays_as_the_model_says():
    """k-omega SST with no wall (F1 = F2 = 0: the outer, k-epsilon-like set) and no shear:
    U dk/dx = -beta* k omega, U domega/dx = -beta2 omega^2, whose solution is omega = omega0 / (1 +
    beta2 omega0 t), k = k0 (1 + beta2 omega0 t)^(-beta* / beta2), t = x / U (the cross-diffusion
    term, 2 sigma_w2 grad k . grad omega / omega, is 1e-5 of beta2 omega^2 here): k-epsilon's decay
    law again, since the outer set is k-epsilon transformed (beta2 / beta* = 0.92 = C2 - 1). First
    order: observed 1.8e-2, 9.5e-3, 4.9e-3, 2.5e-3 at 25, 50, 100, 200 cells; held as there."""
    errors = []
    for nx in (25, 50, 100):
        x, k, (U, k0, eps0) = decay(nx, model=KOmegaSST)
        w0, b2 = eps0 / (C_MU * k0), SST_2["beta"]
        exact = k0 * (1.0 + b2 * w0 * x / U) ** (-C_MU / b2)
        errors.append(np.abs(k / exact - 1.0).max())
    assert errors[-1] < 1e-2
    assert 1.7 < errors[0] / errors[1] < 2.3 and 1.7 < errors[1] / errors[2] < 2.3


def test_the_wall_distance_is_the_distance_to_the_nearest_wall_segment():
    """On a 0.3 x 0.5 m box with walls on all four sides every cell centre is min(x, W - x, y,
    H - y) from a wall (to round-off); with the floor's right half alone as the wall, a centre
    left of it is the distance to the segment's end point."""
    mesh = fipy.Grid2D(nx=6, ny=10, dx=0.05, dy=0.05)
    x, y = np.asarray(mesh.cellCenters)
    d = wall_distance(mesh, np.flatnonzero(np.asarray(mesh.exteriorFaces, bool)))
    assert np.abs(d - np.minimum.reduce([x, 0.3 - x, y, 0.5 - y])).max() < 1e-15
    fx = np.asarray(mesh.faceCenters)[0]
    d = wall_distance(mesh, np.flatnonzero(np.asarray(mesh.facesBottom, bool) & (fx > 0.15)))
    expected = np.where(x > 0.15, y, np.hypot(0.15 - x, y))
    assert np.abs(d - expected).max() < 1e-15


def test_the_wall_shear_follows_the_log_law_of_the_wall_cell():
    """In a wall cell at y_p with y* = C_mu^0.25 k^0.5 y_p / nu above 11.225 the wall shear is
    kappa C_mu^0.25 k^0.5 U_p / ln(E y*): for k in equilibrium with the log law (k = u_tau^2 /
    sqrt(C_mu)) and U_p = u_tau ln(E y+) / kappa it returns u_tau^2 (to round-off); below the
    sublayer it is nu U_p / y_p."""
    mesh = fipy.Grid2D(nx=1, ny=4, dx=1.0, dy=0.01)
    bottom = np.asarray(mesh.facesBottom, bool)
    nu, u_tau = 1.5e-5, 0.3
    t = KEpsilon(mesh, nu, np.zeros(mesh.numberOfFaces, bool), 1.0, 1.0, bottom)
    y_p = 0.005
    t.k[:] = u_tau ** 2 / np.sqrt(C_MU)
    U = u_tau * np.log(E_LOG * y_p * u_tau / nu) / KAPPA
    u, v = np.full(mesh.numberOfCells, U), np.zeros(mesh.numberOfCells)
    tau, U_p, _ = t._wall(u, v)
    assert tau[0] == pytest.approx(u_tau ** 2, rel=1e-12) and U_p[0] == pytest.approx(U, rel=1e-12)
    t.k[:] = 1e-8
    tau, _, _ = t._wall(u, v)
    assert tau[0] == pytest.approx(nu * U / y_p, rel=1e-12)


@pytest.mark.slow                   # 250 SIMPLE iterations on 3,840 cells, about 2 minutes
def test_the_backward_facing_step_reattaches_where_standard_k_epsilon_does():
    """Driver & Seegmiller's step (expansion 9/8, Re_h 37,500; measured x_r / h = 6.26 +- 0.10) by
    SIMPLE with the standard k-epsilon model and wall functions (benchmarks/backward_step.py):
    x_r / h = 5.10, 5.28, 5.35 on 60 x 36, 80 x 48, 120 x 72 cells, converging near 5.4: the
    model's known shortfall (the issue cites 5.2-5.6 for standard k-epsilon), 15 % short of the
    measurement. Held: the 80 x 48 value within 5 % of 5.4 and below the measurement's band."""
    import sys
    from pathlib import Path
    sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "benchmarks"))
    import backward_step
    mesh, flow, dx = backward_step.build(80, 48)
    flow.solve(tolerance=1e-5, max_iterations=1500)
    x_r = backward_step.reattachment(flow, dx)
    assert x_r == pytest.approx(5.4, rel=0.05) and x_r < 6.16


@pytest.mark.slow                   # 220 SIMPLE iterations on 3,840 cells, about 2 minutes
def test_the_backward_facing_step_reattaches_near_the_measurement_with_sst():
    """The same step with k-omega SST (Menter, Kuntz & Langtry 2003) and the same wall functions:
    x_r / h = 5.83, 6.04, 6.15 on 60 x 36, 80 x 48, 120 x 72 cells (k-epsilon: 5.10, 5.28, 5.35),
    the shear-stress limiter keeping the shear layer from over-mixing. Held: the 80 x 48 value
    within the issue's 10 % of the measured 6.26 and at least 0.5 h beyond k-epsilon's on that mesh."""
    import sys
    from pathlib import Path
    sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "benchmarks"))
    import backward_step
    mesh, flow, dx = backward_step.build(80, 48, "k_omega_sst")
    flow.solve(tolerance=1e-5, max_iterations=1500)
    x_r = backward_step.reattachment(flow, dx)
    assert abs(x_r / 6.26 - 1.0) < 0.10 and x_r > 5.28 + 0.5
