"""The freeboard model on the lab scene (coarse mesh): balances over the domain, the exit O2 of the
overall stoichiometry, the flux handed to the bed, and the extreme cases."""
import numpy as np
import pytest

from coupled_grate.coupling.exchange import BedToGas
from coupled_grate.freeboard.radiation import SIGMA

from .scenes import assert_restarts_bit_for_bit, lab_scene, model_of

pytest.importorskip("fipy")
pytest.importorskip("cantera")


@pytest.fixture(scope="module")
def steady_lab():
    model = model_of(lab_scene(10, 20, dt=0.1))
    model.solve_steady()
    return model


def o2_demand(model, species_flux):
    """kmol/s of O2 that burning the fuels (CO, CmHn) of a species mass flux out completely takes."""
    sol, W = model.solution, model.mech.W
    demand = 0.0
    for k, name in enumerate(model.species):
        c, h, o = (sol.n_atoms(name, e) if e in sol.element_names else 0 for e in ("C", "H", "O"))
        if name in ("CO", "CmHn"):
            demand += species_flux[k] / W[k] * (c + h / 4.0 - o / 2.0)
    return demand


def test_mass_elements_and_energy_balance_over_the_domain(steady_lab):
    """At the steady state (residual 1e-4 per residence time): the outflow carries the inflow's
    mass (to round-off: the flow is discretely divergence-free), every element (observed 2.7e-5:
    bound 3e-4) and the enthalpy less what radiation and the walls took (observed 1.1e-6: bound
    1e-5). What remains is the march's distance from the steady state, not a leak."""
    b = steady_lab.balance()
    assert abs(b["mass_residual"]) < 1e-12
    assert b["element_residual"] < 3e-4
    assert abs(b["energy_residual"]) < 1e-5
    assert b["heat_loss"] > 0.0


def test_exit_o2_is_what_the_overall_stoichiometry_leaves(steady_lab):
    """O2 out = O2 in - (the O2 demand of the fuels in - that of the fuels out), in kmol/s."""
    m = steady_lab
    (_, Y_in, _), (_, Y_out, _) = m.gas.inflow(), m.gas.outflow()
    k = m.species.index("O2")
    W = m.mech.W[k]
    expected = Y_in[k] / W - (o2_demand(m, Y_in) - o2_demand(m, Y_out))
    assert Y_out[k] / W == pytest.approx(expected, rel=1e-4)
    assert Y_out[m.species.index("CO")] < 0.05 * Y_in[m.species.index("CO")]


def test_the_flux_to_the_bed_is_the_radiation_onto_its_faces(steady_lab):
    """GasToBed per segment integrates to the bottom wall's net radiation (a conservative remap),
    and incident = absorbed / eps + sigma T_s^4 segment by segment for an isothermal segment."""
    m = steady_lab
    f = m.flux_to_bed()
    widths = np.diff(f.x_edges)
    assert (f.q_rad_net * widths).sum() == pytest.approx(m.balance()["radiated"]["bottom"], rel=1e-12)
    emitted = SIGMA * m.bed.T_surface ** 4
    assert np.allclose(f.q_rad_in, f.q_rad_net / m.bed_emissivity + emitted, rtol=1e-10)
    assert np.all(f.q_rad_in > 0.0) and np.all(f.T_gas_above > 300.0)


@pytest.mark.slow                   # a whole steady-state freeboard run
def test_apply_takes_a_new_bed_profile_and_reaches_its_steady_state(steady_lab):
    """The bed's gas doubled on the last segment: the flow is rebuilt, the state carried on, the
    new steady state balances again."""
    m = model_of(lab_scene(6, 12, dt=0.1))
    m.solve_steady()
    b = m.bed
    flux = b.mass_flux.copy()
    flux[-1] *= 2.0
    m.apply(BedToGas(b.x_edges, flux, b.species, b.Y, b.T_gas, b.T_surface))
    m.solve_steady()
    bal = m.balance()
    assert bal["mass_in"] == pytest.approx(m.flow.face_flux()[m.outlet_faces].sum(), rel=1e-12)
    assert bal["element_residual"] < 5e-4 and abs(bal["energy_residual"]) < 1e-3


def test_advance_reaches_its_target_time_exactly():
    m = model_of(lab_scene(6, 12, dt=0.04))
    m.advance(0.1)
    assert m.time == pytest.approx(0.1, abs=1e-15) and m.step == 3


# ---------------------------------------------------------------------------------------------
# extreme cases: each stays stable (a steady state, balances) or stops with a clear message

def _steady(section):
    """The steady state of `section`, its balances checked: over the extreme cases below the worst
    observed are mass 2.2e-12 (100 x 2 cells), elements 5.3e-5 (the imported flow), energy 1.85e-4
    (imported; 1.3e-4 for S4 at kappa 1000), the lowest mass fraction -5.6e-14: bounds 1e-11, 5e-4,
    1e-3 and -1e-12."""
    m = model_of(section)
    m.solve_steady()
    b = m.balance()
    assert abs(b["mass_residual"]) < 1e-11 and b["element_residual"] < 5e-4 and abs(b["energy_residual"]) < 1e-3
    assert np.all(np.isfinite(m.gas.T)) and m.gas.Y.min() > -1e-12
    return m


def _all_segments(section, **values):
    import dataclasses
    return dataclasses.replace(section, segments=tuple(dataclasses.replace(s, **values) for s in section.segments))


def test_pure_air_neither_reacts_nor_heats():
    """No fuel: air from the bed at 600 K and the nozzles at 300 K; the walls at 800 K radiate
    into a gas with no CO2 or H2O (kappa 0 by WSGG: P1 gets its floor, the gas is transparent) and
    heat it by convection (wall functions): the gas stays between its coldest source and its
    hottest (300 K and the walls' 800 K), and with adiabatic walls between its inflow
    temperatures; CO2 stays 0."""
    import dataclasses
    s = _all_segments(lab_scene(6, 12, dt=0.1), mass_fractions="O2:0.233, N2:0.767", T=600.0)
    m = _steady(s)
    assert 299.0 < m.gas.T.min() and 601.0 < m.gas.T.max() < 801.0
    assert m.gas.Y[:, m.species.index("CO2")].max() == 0.0
    w = s.walls
    adiabatic = dataclasses.replace(w, **{k: dataclasses.replace(getattr(w, k), heat_transfer="adiabatic")
                                          for k in ("left", "right", "top")})
    m = _steady(dataclasses.replace(s, walls=adiabatic))
    assert 299.0 < m.gas.T.min() and m.gas.T.max() < 601.0


def test_fuel_rich_bed_gas_without_secondary_air_leaves_fuel_and_no_oxygen():
    """Pyrolysis gas with a little air, no nozzles: the O2 is used up, CO and CmHn leave, the
    exit O2 is what the stoichiometry leaves (zero)."""
    import dataclasses
    s = _all_segments(lab_scene(6, 12, dt=0.1), mass_fractions="CmHn:0.15, CO:0.2, CO2:0.1, H2O:0.15, O2:0.05, N2:0.35",
                      T=900.0)
    m = _steady(dataclasses.replace(s, nozzles=()))
    _, Y_out, _ = m.gas.outflow()
    assert Y_out[m.species.index("O2")] < 1e-12 * Y_out.sum()                 # observed 2e-29
    assert Y_out[m.species.index("CO")] > 0.1 * Y_out.sum()


def test_bed_gas_at_1800_K():
    """Bed gas at 1800 K burns with the secondary air to a flame hotter than it (observed 2865 K)."""
    s = _all_segments(lab_scene(6, 12, dt=0.1), T=1800.0)
    m = _steady(s)
    assert m.gas.T.max() > 2500.0


@pytest.mark.parametrize("method", ["P1", "S4"])
def test_a_very_high_absorption_coefficient(method):
    """kappa = 1000 /m (optical thickness 50 across a cell) in hot flue gas (1500 K from the bed, air
    from the nozzles; the lab scene's burning bed gas has no steady state at this kappa: a flame
    cell by the bed quenches by radiation and re-ignites, cycle after cycle): stable and balanced.
    Discrete ordinates give the bed the adjacent gas's black-body emission sigma T^4 (within 2 %:
    an optically thick gas). P1 does not: its wall exchange goes through half a cell of 25 optical
    depths by diffusion, (G_P - 4 sigma T_w^4) / (1/a + 3 kappa d), and the incident flux it
    implies stays far below the gas's emission (observed 0.06-0.38 of it, on the hottest segment
    even below the bed's own): P1 needs cells optically thin at the walls. Asserted as found."""
    import dataclasses
    from coupled_grate.scene.freeboard_schema import RadiationSection
    s = _all_segments(lab_scene(4, 8, dt=0.1), mass_fractions="CO2:0.2, H2O:0.1, N2:0.7", T=1500.0)
    m = _steady(dataclasses.replace(s, radiation=RadiationSection(method=method, absorption="constant", kappa=1000.0)))
    f = m.flux_to_bed()
    gas = SIGMA * f.T_gas_above ** 4
    if method == "S4":
        assert f.q_rad_in == pytest.approx(gas, rel=0.02)
    else:
        assert np.all(f.q_rad_in < 0.5 * gas)


@pytest.mark.slow                   # whole steady-state freeboard runs
@pytest.mark.parametrize("nx, ny", [(100, 2), (2, 100)])
def test_cells_of_aspect_ratio_100(nx, ny):
    """Cells 100 times longer than high (and the reverse) on the lab furnace: stable and balanced."""
    _steady(lab_scene(nx, ny, dt=0.1))


def test_cells_beyond_aspect_ratio_1000_are_refused():
    from coupled_grate.scene.load import SceneError
    with pytest.raises(SceneError, match="aspect ratio"):
        lab_scene(2000, 1, dt=0.1)


def test_an_imported_flow_field_runs_the_lab_scene_and_balances(tmp_path):
    """The lab scene on a sampled mass flux with an eddy over the bed (flow = 'imported', rho_u and
    rho_v): projected to carry the inflows exactly, the transport reaches a steady state that
    balances as on the potential flow, and the eddy sends gas down somewhere (the potential flow
    does not)."""
    import dataclasses

    import h5py
    x, y = np.linspace(0.0, 0.5, 26), np.linspace(0.0, 1.0, 51)
    X, Y = np.meshgrid(x, y)
    eddy = np.abs(Y - 0.5) < 0.25
    u = np.where(eddy, -2.0 * np.sin(2 * np.pi * X) * np.cos(2 * np.pi * (Y - 0.5)), 0.0)
    v = 1.0 + np.where(eddy, 2.0 * np.cos(2 * np.pi * X) * np.sin(2 * np.pi * (Y - 0.5)), 0.0)
    path = tmp_path / "flow.h5"
    with h5py.File(path, "w") as f:                  # 0.45 kg/m3: about the inflows' mean density
        f["x"], f["y"], f["rho_u"], f["rho_v"] = x, y, 0.45 * u, 0.45 * v
    s = lab_scene(8, 16, dt=0.1)
    m = _steady(dataclasses.replace(s, gas=dataclasses.replace(s.gas, flow="imported", flow_file=str(path))))
    assert m.cell_velocity()[1].min() < 0.0


@pytest.mark.slow                   # a whole steady-state freeboard run
def test_the_navier_stokes_flow_runs_the_lab_scene_and_balances():
    """flow = 'navier_stokes': the secondary-air jets penetrate and the gas recirculates (it flows
    down somewhere); projected, the transport balances as on the potential flow."""
    import dataclasses
    s = lab_scene(10, 20, dt=0.1)
    m = _steady(dataclasses.replace(s, gas=dataclasses.replace(s.gas, flow="navier_stokes")))
    assert m.cell_velocity()[1].min() < 0.0


def test_cell_velocities_carry_the_mass_flux_through_a_row(tmp_path):
    """The cells' v times rho over the top row (above the nozzles) carries the whole inflow, on a
    projected field as on the potential flow (each velocity component from the faces normal to it)."""
    import dataclasses

    import h5py
    path = tmp_path / "updraft.h5"
    with h5py.File(path, "w") as f:
        f["x"], f["y"] = np.linspace(0, 0.5, 6), np.linspace(0, 1.0, 11)
        f["u"], f["v"] = np.zeros((11, 6)), np.ones((11, 6))
    s = lab_scene(6, 12, dt=0.1)
    for gas in (s.gas, dataclasses.replace(s.gas, flow="imported", flow_file=str(path))):
        m = model_of(dataclasses.replace(s, gas=gas))
        g = m.grid
        top = np.arange(g.n_cells - g.nx, g.n_cells)
        carried = (m.cell_velocity()[1] * m.gas.density())[top].sum() * g.dx
        assert carried == pytest.approx(m.gas.rate_in.sum(), rel=1e-10)


def test_nozzles_sharing_a_face_mix_by_mass():
    """A second nozzle (900 K) 0.01 m above the first on a 5-cell-wide mesh shares its face: the
    inflow enthalpy is the sum of the two jets' (it was the hot one's for the combined mass)."""
    import dataclasses
    s = lab_scene(5, 10, dt=0.1)
    first = s.nozzles[0]
    hot = dataclasses.replace(first, position=first.position + 0.01, T=900.0)
    m = model_of(dataclasses.replace(s, nozzles=(first, hot)))
    sol = m.solution
    expected = 0.0
    for n in (first, hot):
        sol.TPX = n.T, m.P, n.mole_fractions
        expected += sol.density * n.velocity * n.width * sol.enthalpy_mass
    faces = np.unique(np.concatenate([f for f, _, _, _ in m.nozzles]))
    inflow = np.isin(m.gas.faces_in, faces)
    got = (m.gas.rate_in[inflow] * m.gas.phi_in[inflow, -1]).sum()
    assert got == pytest.approx(expected, rel=1e-9)


@pytest.mark.slow                   # SIMPLE with k-epsilon and the steady freeboard together, about 1 min
def test_the_turbulent_flow_on_the_coarse_lab_mesh_recirculates_and_burns_out_more_co_than_the_potential_flow():
    """The lab scene (10 x 20) on the SIMPLE flow with k-epsilon on the gas's own density: the
    secondary-air jets penetrate and recirculate (gas flows down somewhere), nu_t varies cell by
    cell (the issue's imported RANS field had 6e-4 to 8e-3 m2/s), the balances close as on the
    potential flow, and on this mesh the jets' mixing burns out most of the CO the irrotational
    flow leaves (exit CO 2.8e-4 against 1.3e-3, observed; held: below 0.3 of it). A property of
    the coarse mesh, not of the furnace: at 20 x 40 and 40 x 80 the turbulent flow's exit CO is
    1.1 and 1.7 times the potential flow's (validation.md, neither mesh-converged)."""
    import dataclasses
    s = lab_scene(10, 20, dt=0.1)
    potential = _steady(s)
    gas = dataclasses.replace(s.gas, flow="navier_stokes", turbulence="k_epsilon", turbulent_viscosity=0.0,
                              flow_tolerance=1e-4)
    m = _steady(dataclasses.replace(s, gas=gas))
    assert m.cell_velocity()[1].min() < 0.0
    assert np.ndim(m.nu_t) == 1 and m.nu_t.max() > 5.0 * m.nu_t.min()
    assert m.exit_state()["Y"]["CO"] < 0.3 * potential.exit_state()["Y"]["CO"]


@pytest.mark.slow                   # the 50 x 100 lab freeboard with k-epsilon, about 3 min
def test_the_turbulent_lab_freeboard_at_50_x_100_reaches_a_coupled_steady_state():
    """The issue's 50 x 100 lab freeboard (k-epsilon on the gas's own density, S4 radiation, the
    flow and the gas iterated together) reaches its coupled steady state: the flow's change below
    flow_tolerance 1e-4 and the march's residual below its tolerance, with the balances closed.
    With the turbulence under-relaxed by 0.6, the default until 2026-12-22, it never did: the
    flow's change cycled between 1.5e-3 and 9e-3 over 1,250 steps, and SIMPLE alone on that
    state's frozen density cycled between 2.2e-4 and 5.9e-3. At 0.3, the default now, the same
    frozen SIMPLE fell to 7.9e-7 in 400 iterations, and this run took 730 steps and 656 SIMPLE
    iterations at 10 SIMPLE iterations per update (253 s), 340 and 721 at the default 30 (185 s
    beside another run): exit T 1226.2-1226.4 K, CO 4.39e-3, CmHn 8.84e-3. Held: steady within the
    scene's limits (march.max_steps 3,000), the balances within _steady's bounds, and an exit T
    between the 40 x 80 mesh's 1250.7 K and the potential flow's 1158.0 K at 50 x 100. The
    lowest mass fraction is -1.8e-11 here (observed; -5.6e-14 on the smaller meshes of _steady):
    the round-off of LU solves on 5,000 cells for mass fractions of order 1; held: -1e-10."""
    import dataclasses
    s = lab_scene(50, 100, dt=0.1)
    gas = dataclasses.replace(s.gas, flow="navier_stokes", turbulence="k_epsilon", turbulent_viscosity=0.0,
                              flow_tolerance=1e-4)
    m = model_of(dataclasses.replace(s, gas=gas))
    m.solve_steady()
    b = m.balance()
    assert abs(b["mass_residual"]) < 1e-11 and b["element_residual"] < 5e-4 and abs(b["energy_residual"]) < 1e-3
    assert np.all(np.isfinite(m.gas.T)) and m.gas.Y.min() > -1e-10
    assert m.flow_change < 1e-4 and m.residual < m.march.tolerance
    assert 1158.0 < m.exit_state()["T"] < 1250.7


@pytest.mark.slow                   # a steady run with buoyancy, about 90 s
def test_the_buoyant_lab_freeboard_settles_with_the_density_relaxed_by_a_tenth():
    """k-epsilon with buoyancy on the 10 x 20 lab freeboard, flow and gas together: at the default
    flow_relaxation 0.5 the flow's change cycles between 0.50 and 0.54 with a period of 100 steps
    for ever (observed to step 2,750), though SIMPLE alone on a frozen density converges to 1e-11
    (the cycle is the density's feedback through the gas, not the flow). With the density moved a
    tenth of the way at each update it settles (observed: 1,380 steps, 1,273 SIMPLE iterations,
    91 s; exit T 1531.5 K against 1416.6 K without buoyancy). Held: steady, the balances closed."""
    import dataclasses
    s = lab_scene(10, 20, dt=0.1)
    gas = dataclasses.replace(s.gas, flow="navier_stokes", turbulence="k_epsilon", turbulent_viscosity=0.0,
                              flow_tolerance=1e-4, buoyancy=True, flow_relaxation=0.1)
    m = _steady(dataclasses.replace(s, gas=gas))
    assert m.flow_change < 1e-4 and m.residual < m.march.tolerance


@pytest.mark.slow                   # two and a half steady runs with SIMPLE re-solves, about 90 s
def test_the_simple_flow_takes_the_gas_density_and_restarts_bit_for_bit():
    """flow = 'navier_stokes' with a variable density (6 x 12, laminar nu + the scene's constant
    nu_t): every inflow face blows at its own density (the 300 K secondary air's normal velocity
    times the air's density is the face's mass flux, to round-off: a cold jet carries its own
    momentum), the cells' density, which starts at the inflows' mean (0.36-0.86 kg/m3 against the
    gas's 0.16-1.03 once it burns), ends within 1.7 % of the gas's when the fluxes change by less
    than flow_tolerance 1e-3 (held: 3 %), the balances close as on the potential flow; and a run stopped after its
    first re-solve of the flow, restored into a fresh model (SIMPLE's fields and the turbulence's in
    the state), ends bit for bit like the uninterrupted one."""
    import dataclasses

    from coupled_grate.freeboard.arrays import array
    s = lab_scene(6, 12, dt=0.1)
    s = dataclasses.replace(s, gas=dataclasses.replace(s.gas, flow="navier_stokes", flow_tolerance=1e-3))
    whole = _steady(s)
    ns = whole.navier_stokes
    normals = array(ns.mesh.faceNormals)
    faces = np.unique(np.concatenate([f for f, _, _, _ in whole.nozzles]))
    sol = whole.solution
    sol.TPX = 300.0, whole.P, whole.nozzle_sections[0].mole_fractions
    m_in = whole._inflow_state[0]
    blown = -(array(ns.velocity)[:, faces] * normals[:, faces]).sum(axis=0)
    assert np.abs(blown * sol.density / m_in[faces] - 1.0).max() < 1e-12
    carried = -(array(ns.flux)[:, faces] * normals[:, faces]).sum(axis=0)
    assert np.abs(carried / m_in[faces] - 1.0).max() < 1e-12
    assert np.abs(ns.rho / whole.gas.density() - 1.0).max() < 0.03
    assert_restarts_bit_for_bit(s, whole, lambda part: np.isfinite(part.flow_change))


def _simple_lab(nx, ny, **gas):
    """The lab scene on an nx x ny mesh with the SIMPLE flow (laminar nu + the scene's nu_t)."""
    import dataclasses
    s = lab_scene(nx, ny, dt=0.1)
    return dataclasses.replace(s, gas=dataclasses.replace(s.gas, flow="navier_stokes", flow_tolerance=1e-3, **gas))


@pytest.mark.slow                   # the nested scheme's steady run, about 40 s
def test_the_flow_and_the_gas_solved_together_reach_the_nested_schemes_steady_state():
    """The two schemes solve the same discrete equations (the flow on the gas's density, the gas
    on the flow) and differ only in the path: the flow, its density and the gas iterated together
    (10 SIMPLE iterations every 10 march steps) end where the nested scheme (each solved to its
    tolerance at every update) ends, within what the tolerances (1e-3 in the flow, 1e-4 in the
    march's residual, the largest change of any Y per residence time) leave: on 6 x 12 the exit T
    differs by 0.06 K and the exit mass fractions by at most 6.9e-6 (O2; CO 3.9e-8, 9e-4 of
    itself), held: 0.5 K and 2e-5; the nested scheme took 575 march steps and 112 SIMPLE
    iterations, this one 120 and 100."""
    together = _steady(_simple_lab(6, 12, flow_iterations_per_update=10, march_steps_per_update=10))
    nested = _steady(_simple_lab(6, 12, flow_iterations_per_update=0))
    a, b = together.exit_state(), nested.exit_state()
    assert abs(a["T"] - b["T"]) < 0.5
    for name, y in b["Y"].items():
        assert abs(a["Y"][name] - y) < 2e-5, name
    assert together.flow_change < 1e-3 and together.residual < together.march.tolerance


def test_the_flow_and_the_gas_solved_together_restart_bit_for_bit_inside_a_cycle_and_at_its_end():
    """A run whose flow and gas are iterated together (5 SIMPLE iterations every 4 march steps),
    stopped in the middle of a cycle's march (step 6) or at its end before the flow's update (step
    8), restored into a fresh model and continued, ends like the uninterrupted run: the cycle's
    place follows from the step count and the flow's fields are in the state."""
    s = _simple_lab(6, 12, flow_iterations_per_update=5, march_steps_per_update=4)
    whole = _steady(s)
    assert whole.step > 8
    for stop in (6, 8):
        assert_restarts_bit_for_bit(s, whole, lambda part, stop=stop: part.step >= stop)


def test_a_flow_not_steady_with_the_gas_within_flow_max_iterations_stops_clearly():
    """With 12 SIMPLE iterations allowed in all (5 at the start and at each update), the run stops
    at the third cycle's end (15 spent, step 12) with a message naming the SIMPLE iterations spent, the flow's change and the march's residual,
    not with a field taken as converged."""
    m = model_of(_simple_lab(6, 12, flow_iterations_per_update=5, march_steps_per_update=4, flow_max_iterations=12))
    with pytest.raises(RuntimeError, match=r"not steady together with the gas after 15 SIMPLE iterations "
                                           r"\(flow_max_iterations\): the flow still changes by"):
        m.solve_steady()
    assert m.step == 12


def test_a_new_bed_gas_starts_the_simple_flow_warm_and_ends_where_a_cold_start_ends():
    """The coupled loop's case: a steady run on the SIMPLE flow (6 x 12) takes a bed gas 10 % richer
    in mass flux through the same faces; from the flow, density and gas as they are it reaches
    the steady state a fresh model of that bed gas reaches, within the tolerances (flow 1e-3,
    march 1e-4): the exit T 0.06 K apart, the mass fractions at most 8.4e-6 (O2; CmHn 2.5e-6),
    held as in the test above, 0.5 K and 2e-5, in 32 SIMPLE iterations and 50 march steps against
    the cold start's 101 and 120 (held: fewer)."""
    import dataclasses

    from coupled_grate.freeboard.model import FreeboardModel
    s = _simple_lab(6, 12, flow_iterations_per_update=10, march_steps_per_update=10)
    warm = _steady(s)
    richer = dataclasses.replace(warm.bed, mass_flux=1.1 * warm.bed.mass_flux)
    its, steps = warm.flow_iterations, warm.step
    warm.apply(richer)
    warm.solve_steady()
    cold = FreeboardModel(furnace=s.furnace, segments=s.segments, walls=s.walls, outlet=s.outlet, nozzles=s.nozzles,
                          gas=s.gas, radiation=s.radiation, march=s.march, bed_gas=richer)
    cold.solve_steady()
    a, b = warm.exit_state(), cold.exit_state()
    assert a["mass_flow"] == pytest.approx(b["mass_flow"], rel=1e-12)
    assert abs(a["T"] - b["T"]) < 0.5
    for name, y in b["Y"].items():
        assert abs(a["Y"][name] - y) < 2e-5, name
    assert warm.flow_iterations - its < cold.flow_iterations and warm.step - steps < cold.step
