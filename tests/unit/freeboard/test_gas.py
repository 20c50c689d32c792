"""The freeboard gas: species and enthalpy carried by the flow, diffusing and reacting by the split
chemistry step. A channel against Cantera's plug flow (slow), and element and energy balances."""
import numpy as np
import pytest

from coupled_grate.chemistry.gas import solution
from coupled_grate.chemistry.rates import CompiledMechanism
from coupled_grate.chemistry.reactor import StiffReactor
from coupled_grate.freeboard.flow import PotentialFlow
from coupled_grate.freeboard.gas import ReactingGas

fipy = pytest.importorskip("fipy")
ct = pytest.importorskip("cantera")
P = 101325.0


def channel_gas(nx, X, T_in, u_in=20.0, D=1e-6):
    gas = solution("dissertation_global")
    mech = CompiledMechanism(gas)
    gas.TPX = T_in, P, X
    Y_in, m_in = gas.Y.copy(), gas.density * u_in
    mesh = fipy.Grid2D(nx=nx, ny=1, dx=1.0 / nx, dy=1.0 / nx)
    flow = PotentialFlow(mesh, np.where(np.asarray(mesh.facesLeft, bool), m_in, 0.0), mesh.facesRight)
    inflow = np.where(np.asarray(mesh.facesLeft, bool), m_in, 0.0)
    model = ReactingGas(mesh, flow, inflow, Y_in, T_in, mesh.facesRight, P, mech,
                        StiffReactor(mech, rtol=1e-6, atol=1e-12), diffusion=D)
    return mesh, model, Y_in, m_in


def test_the_steady_channel_passes_every_element_and_its_enthalpy_through():
    """CO burning in flue gas from 1000 K: at the steady state each element's mass flux and the
    enthalpy flux leaving equal what enters to round-off (observed 2.4e-16 and 2.0e-16 of the
    inflow's: held at 3e-15, 12x and 15x), and T rises."""
    mesh, model, Y_in, m_in = channel_gas(20, "CO:0.03, O2:0.06, H2O:0.12, CO2:0.1, N2:0.69", 1000.0)
    model.steady(dt=(1.0 / 20) / 20.0, tolerance=1e-7)
    gas = model.mech.gas
    atoms = np.array([[gas.n_atoms(k, e) for e in range(gas.n_elements)] for k in range(gas.n_species)])
    elements = lambda species_flux: (species_flux / model.mech.W) @ atoms * gas.atomic_weights
    (m_in, Y_in_flux, H_in), (m_out, Y_out_flux, H_out) = model.inflow(), model.outflow()
    assert m_out == pytest.approx(m_in, rel=1e-12)
    assert np.abs(elements(Y_out_flux) - elements(Y_in_flux)).max() < 3e-15 * elements(Y_in_flux).max()
    assert H_out == pytest.approx(H_in, abs=3e-15 * abs(H_in))
    assert model.T[-1] > 1100.0


@pytest.mark.slow
def test_the_channel_converges_to_cantera_plug_flow_at_first_order():
    """Cantera's IdealGasConstPressureReactor followed in time, x(t) = int m / rho dt (the plug flow
    of the same mechanism, no diffusion): CO and T along the channel at 50 and 100 cells are off by
    10.8 % and 5.5 % of the inflow CO (24.8 and 12.6 K): first order, the upwind limit of the
    exponential scheme at this Peclet number (u dx / D = 2e4) and the split step."""
    X, T_in = "CO:0.03, O2:0.06, H2O:0.12, CO2:0.1, N2:0.69", 1000.0
    gas = solution("dissertation_global")
    gas.TPX = T_in, P, X
    k = gas.species_index("CO")
    _, _, Y_in, m_in = channel_gas(4, X, T_in)
    gas.TPY = T_in, P, Y_in
    r = ct.IdealGasConstPressureReactor(gas, clone=True)
    net = ct.ReactorNet([r])
    net.rtol, net.atol = 1e-10, 1e-20
    xs, co, Ts, x, t, u = [0.0], [Y_in[k]], [T_in], 0.0, 0.0, m_in / gas.density
    while x < 1.0:
        t_new = net.step()
        u_new = m_in / r.phase.density
        x += 0.5 * (u + u_new) * (t_new - t)
        t, u = t_new, u_new
        xs.append(x), co.append(r.phase.Y[k]), Ts.append(r.T)
    errors = []
    for nx in (50, 100):
        mesh, model, _, _ = channel_gas(nx, X, T_in)
        model.steady(dt=(1.0 / nx) / 20.0, tolerance=1e-6)
        xc = np.asarray(mesh.cellCenters)[0]
        errors.append((np.abs(model.Y[:, k] - np.interp(xc, xs, co)).max() / Y_in[k],
                       np.abs(model.T - np.interp(xc, xs, Ts)).max()))
    assert errors[1][0] < 0.06 and errors[1][1] < 15.0
    assert errors[0][0] / errors[1][0] == pytest.approx(2.0, rel=0.15)


def test_exit_o2_is_what_the_stoichiometry_leaves():
    """CO burnt out along the channel: the exit O2 mole flux is the inflow's less half the CO's
    (CO + 1/2 O2 -> CO2), to the CO left at the exit (observed 3.8e-15 relative: 5e-14, 13x); the
    CO left is 3.4e-8 of the inflow's (bound 5e-7, 15x)."""
    mesh, model, Y_in, m_in = channel_gas(20, "CO:0.03, O2:0.06, H2O:0.12, CO2:0.1, N2:0.69", 1300.0)
    model.steady(dt=(1.0 / 20) / 20.0, tolerance=1e-7)
    W = model.mech.W
    o2, co = model.mech.species.index("O2"), model.mech.species.index("CO")
    expected = Y_in[o2] / W[o2] - 0.5 * (Y_in[co] - model.Y[-1, co]) / W[co]          # kmol per kg of gas
    assert model.Y[-1, o2] / W[o2] == pytest.approx(expected, rel=5e-14, abs=0)
    assert model.Y[-1, co] < 5e-7 * Y_in[co]


@pytest.mark.slow                   # a whole steady-state freeboard run
def test_a_radiating_channel_loses_to_its_walls_what_its_enthalpy_flux_loses():
    """Inert hot gas (1500 K) through a 1 m x 0.2 m channel between cold black walls, gray kappa =
    1/m, P1 radiation as the heat source: at the steady state the enthalpy flux in minus the flux
    out equals the radiation the walls receive (energy conservation; every boundary flux is exact
    in this discretisation, so the closure is the steady-state tolerance's: observed 4.9e-9, held at
    5e-8, 10x), and the gas has cooled by more than 500 K (the exit mean is 948 K)."""
    from coupled_grate.freeboard.radiation import P1
    gas = solution("dissertation_global")
    mech = CompiledMechanism(gas)
    gas.TPX = 1500.0, P, "H2O:0.15, CO2:0.12, N2:0.73"
    Y_in, m_in = gas.Y.copy(), gas.density * 2.0
    nx, ny = 40, 8
    mesh = fipy.Grid2D(nx=nx, ny=ny, dx=1.0 / nx, dy=0.2 / ny)
    inflow = np.where(np.asarray(mesh.facesLeft, bool), m_in, 0.0)
    flow = PotentialFlow(mesh, inflow, mesh.facesRight)
    walls = {"bottom": (mesh.facesBottom, 300.0, 1.0), "top": (mesh.facesTop, 300.0, 1.0)}
    radiation = P1(mesh, walls)
    received = {}

    def radiative_source(T, Y):
        _, received["flux"], div_q = radiation.solve(1.0, T)
        return -div_q, 0.0

    model = ReactingGas(mesh, flow, inflow, Y_in, 1500.0, mesh.facesRight, P, mech, StiffReactor(mech),
                        diffusion=1e-5, heat_source=radiative_source)
    model.steady(dt=(1.0 / nx) / 2.0, tolerance=1e-8, max_steps=3000)
    area = np.asarray(mesh._faceAreas)
    enthalpy_lost = model.inflow()[2] - model.outflow()[2]
    to_walls = sum((received["flux"][w] * area[np.asarray(getattr(mesh, "faces" + w.capitalize()), bool)]).sum()
                   for w in walls)
    assert enthalpy_lost == pytest.approx(to_walls, rel=5e-8)
    assert model.T[model.cell_out].mean() < 1000.0


def test_one_factorisation_solves_each_species_as_fipy_solves_it_alone():
    """The transport step (FiPy's discretisation, factorised once, every species and h solved together,
    inflows as sources) equals FiPy solving one variable's equation with the same terms and the
    inflow as an explicit source (1e-10); the matrix keeps the M-matrix signs after Gamma changes
    (the equation is rebuilt per step: a kept one went positive off the diagonal)."""
    from fipy import (CellVariable, DiffusionTerm, ExponentialConvectionTerm, FaceVariable, ImplicitSourceTerm,
                      TransientTerm)
    gas = solution("dissertation_global")
    mech = CompiledMechanism(gas)
    gas.TPX = 900.0, P, "CO:0.05, O2:0.1, CO2:0.1, N2:0.75"
    mesh = fipy.Grid2D(nx=6, ny=5, dx=0.1, dy=0.1)
    bottom = np.asarray(mesh.facesBottom, bool)
    inflow = np.where(bottom, gas.density * np.linspace(0.5, 1.5, mesh.numberOfFaces), 0.0)
    flow = PotentialFlow(mesh, inflow, mesh.facesTop)
    model = ReactingGas(mesh, flow, inflow, gas.Y, 900.0, mesh.facesTop, P, mech, StiffReactor(mech),
                        diffusion=lambda T, Y, rho: 1e-3 * (T / 900.0) ** 2)
    rng = np.random.default_rng(1)
    model.T = 900.0 + 600.0 * rng.random(mesh.numberOfCells)          # a Gamma field that varies
    model.h = model._enthalpy(model.T, model.Y)
    Y_old, dt = model.Y.copy(), 0.01
    rho = model.density()
    gamma = model.diffusion(model.T, model.Y, rho)
    model._transport(dt)
    A = model.matrix(dt, rho, gamma).tocoo()
    assert A.data[A.row != A.col].max() <= 1e-15
    k = mech.species.index("CO")
    var = CellVariable(mesh=mesh, value=Y_old[:, k])
    source = CellVariable(mesh=mesh, value=model.source_in[:, k])
    out = FaceVariable(mesh=mesh, rank=1, value=model.out_flux)
    eq = (TransientTerm(coeff=CellVariable(mesh=mesh, value=rho))
          + ExponentialConvectionTerm(coeff=FaceVariable(mesh=mesh, rank=1, value=model.mass_flux))
          + ImplicitSourceTerm(coeff=out.divergence)
          == DiffusionTerm(coeff=CellVariable(mesh=mesh, value=gamma).harmonicFaceValue) + source)
    eq.solve(var=var, dt=dt)
    assert np.abs(np.asarray(var.value) - model.Y[:, k]).max() < 1e-10 * Y_old[:, k].max()
