"""The finite-volume operators of the SIMPLE flow (freeboard/finite_volume.py) against FiPy's own
terms and variables, which they reproduce: on a non-square grid and on gmsh triangles (distance
ratios other than 1/2, tangents not along the axes), with random fields, random fixed boundary
values on part of the boundary, faces without diffusion and cells without sink. Every result is
FiPy's to round-off (observed at most 1.5e-15 relative; held: 1e-12), except where FiPy's linear
solve stops early (next test)."""
import numpy as np
import pytest

fipy = pytest.importorskip("fipy")

from coupled_grate.freeboard.arrays import array  # noqa: E402
from coupled_grate.freeboard.finite_volume import FiniteVolume  # noqa: E402

ROUND_OFF = 1e-12


def meshes():
    yield "grid", fipy.Grid2D(nx=7, ny=5, dx=0.1, dy=0.2)
    try:
        from coupled_grate.freeboard.mesh import _gmsh_mesh
        yield "triangles", _gmsh_mesh([(0.0, 0.0), (1.0, 0.0), (1.3, 1.0), (0.0, 1.2)], 0.2)
    except ValueError:                                    # gmsh is an optional extra
        pass


def relative(a, b):
    return np.abs(np.asarray(a) - np.asarray(b)).max() / np.abs(np.asarray(b)).max()


def random_problem(mesh, rng):
    nf, n = mesh.numberOfFaces, mesh.numberOfCells
    exterior = array(mesh.exteriorFaces).astype(bool)
    fixed = (exterior & (rng.random(nf) < 0.6), rng.normal(size=nf))
    var = fipy.CellVariable(mesh=mesh, value=rng.normal(size=n))
    var.constrain(fipy.FaceVariable(mesh=mesh, value=fixed[1]), where=fixed[0])
    gamma = np.abs(rng.normal(size=nf)) * 0.1
    gamma[rng.random(nf) < 0.1] = 0.0                    # faces without diffusion: FiPy's upwind limit
    sink = np.abs(rng.normal(size=n))
    sink[rng.random(n) < 0.3] = 0.0
    return var, fixed, gamma, 3.0 * rng.normal(size=(2, nf)), sink, rng.normal(size=n)


@pytest.mark.parametrize("name, mesh", list(meshes()))
def test_face_values_gradients_and_divergence_are_fipys(name, mesh):
    from fipy.variables.faceGradVariable import _FaceGradVariable
    rng = np.random.default_rng(1)
    fv = FiniteVolume(mesh)
    var, fixed, _, flux, _, _ = random_problem(mesh, rng)
    phi = np.array(var.value)
    assert relative(fv.face_value(phi, fixed), var.arithmeticFaceValue.value) < ROUND_OFF
    assert relative(fv.gradient(phi, fixed), var.grad.value) < ROUND_OFF
    assert relative(fv.face_gradient(phi, fixed), _FaceGradVariable(var).value) < ROUND_OFF
    assert relative(fv.divergence(flux), fipy.FaceVariable(mesh=mesh, rank=1, value=flux).divergence.value) < ROUND_OFF


@pytest.mark.parametrize("name, mesh", list(meshes()))
def test_the_transport_equation_is_fipys_matrix_right_side_and_relaxed_solution(name, mesh):
    """DiffusionTerm(gamma) - PowerLawConvectionTerm(F) - ImplicitSourceTerm(sink) + source with
    fixed boundary values, swept with under-relaxation 0.7: the same matrix (its diagonal
    relaxed), right side and solution. FiPy's solver is told to solve exactly here (tolerance
    1e-14): by default it stops at a residual of 1e-5 of the right side (next test)."""
    rng = np.random.default_rng(2)
    fv = FiniteVolume(mesh)
    var, fixed, gamma, flux, sink, source = random_problem(mesh, rng)
    phi = np.array(var.value)
    eq = (fipy.DiffusionTerm(coeff=fipy.FaceVariable(mesh=mesh, value=gamma))
          - fipy.PowerLawConvectionTerm(coeff=fipy.FaceVariable(mesh=mesh, rank=1, value=flux))
          - fipy.ImplicitSourceTerm(coeff=fipy.CellVariable(mesh=mesh, value=sink))
          + fipy.CellVariable(mesh=mesh, value=source))
    eq.cacheMatrix()
    eq.cacheRHSvector()
    eq.sweep(var=var, underRelaxation=0.7, solver=fipy.LinearLUSolver(tolerance=1e-14))
    L, b = fv.equation(gamma, flux, sink, source, fixed)
    x, diag = fv.solve(L, b, phi, 0.7)
    relaxed = L.toarray()
    np.fill_diagonal(relaxed, diag)
    assert relative(relaxed, eq.matrix.matrix.toarray()) < ROUND_OFF
    assert relative(b + 0.3 * diag * phi, eq.RHSvector) < ROUND_OFF
    assert relative(x, var.value) < ROUND_OFF


def test_fipys_default_solve_leaves_a_residual_of_1e_5_of_the_right_side_where_this_one_solves():
    """Why a SIMPLE iteration here and FiPy's part at about 1e-5 once SIMPLE has nearly converged
    (the laminar lab freeboard: 1e-15 for 38 iterations, then 1e-5): FiPy's LinearLUSolver
    returns the old value untouched when its residual is below 1e-5 of the right side's norm
    (its default tolerance and 'RHS' criterion). A system whose old value is 1e-7 (relative) off
    its solution is left there by FiPy and solved to round-off here."""
    mesh = fipy.Grid2D(nx=6, ny=6)
    fv = FiniteVolume(mesh)
    fixed = (array(mesh.facesLeft).astype(bool), np.ones(mesh.numberOfFaces))
    L, b = fv.equation(1.0, None, np.ones(mesh.numberOfCells), np.ones(mesh.numberOfCells), fixed)
    exact = fv.solve(L, b, np.zeros(mesh.numberOfCells))[0]
    assert np.abs(L @ exact - b).max() < 1e-14 * np.abs(b).max()
    var = fipy.CellVariable(mesh=mesh, value=exact * (1.0 + 1e-7))
    var.constrain(1.0, where=mesh.facesLeft)
    (fipy.DiffusionTerm(1.0) - fipy.ImplicitSourceTerm(1.0) + 1.0).solve(var=var)
    assert relative(var.value, exact * (1.0 + 1e-7)) == 0.0


def test_the_gas_transport_matrix_is_fipys():
    """The freeboard gas's backward-Euler transport matrix (gas.py: transient, exponential-scheme
    convection on the lab scene's own mass flux, the outlet's outflow, diffusion by the harmonic
    mean of a cell field Gamma varying 100-fold) against FiPy's TransientTerm(rho) +
    ExponentialConvectionTerm(m) + ImplicitSourceTerm(outflow) == DiffusionTerm(Gamma's harmonic
    face value), which gas.py built until 2026-12-22: the same matrix to round-off."""
    pytest.importorskip("cantera")
    from .scenes import lab_scene, model_of
    gas = model_of(lab_scene(6, 12)).gas
    mesh, n = gas.mesh, gas.mesh.numberOfCells
    rng = np.random.default_rng(3)
    rho, gamma, dt = gas.density(), 10.0 ** rng.uniform(-6, -4, n), 0.1
    eq = (fipy.TransientTerm(coeff=fipy.CellVariable(mesh=mesh, value=rho))
          + fipy.ExponentialConvectionTerm(coeff=fipy.FaceVariable(mesh=mesh, rank=1, value=gas.mass_flux))
          + fipy.ImplicitSourceTerm(coeff=fipy.FaceVariable(mesh=mesh, rank=1, value=gas.out_flux).divergence)
          == fipy.DiffusionTerm(coeff=fipy.CellVariable(mesh=mesh, value=gamma).harmonicFaceValue))
    eq.cacheMatrix()
    eq.justResidualVector(var=fipy.CellVariable(mesh=mesh, value=0.0), dt=dt)
    assert np.abs(gas.out_flux).max() > 0.0 and np.abs(gas.mass_flux).max() > 0.0
    assert relative(gas.matrix(dt, rho, gamma).toarray(), eq.matrix.matrix.toarray()) < ROUND_OFF
