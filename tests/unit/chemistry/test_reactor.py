"""The stiff reactor against Cantera's IdealGasConstPressureReactor (CVODE at rtol 1e-12) with
the same mechanism: CO burnout, hydrocarbon ignition, conservation, and extreme states."""
import numpy as np
import pytest

from coupled_grate.chemistry.cantera_reactors import CanteraReactors
from coupled_grate.chemistry.gas import solution
from coupled_grate.chemistry.rates import CompiledMechanism
from coupled_grate.chemistry.reactor import StiffReactor

ct = pytest.importorskip("cantera")
P = 101325.0


def mechanism(name):
    return CompiledMechanism(solution(name))


def state(gas, T, X):
    gas.TPX = T, P, X
    return gas.Y.copy()


def reference(gas, T, Y, dt):
    return CanteraReactors(gas, rtol=1e-12, atol=1e-20).advance(np.array([T]), P, Y[None], dt)


def element_masses(gas, Y):
    W = gas.molecular_weights
    atoms = np.array([[gas.n_atoms(k, e) for e in range(gas.n_elements)] for k in range(gas.n_species)])
    return (Y / W) @ atoms * gas.atomic_weights


def enthalpy(gas, T, Y):
    gas.TPY = T, P, Y
    return gas.enthalpy_mass


@pytest.mark.parametrize("method", ["rodas3", "rodas4", "ros2"])
@pytest.mark.parametrize("T0, dt", [(1000.0, 0.01), (1300.0, 5e-4), (1600.0, 1e-4)])
def test_co_burnout_matches_cantera(T0, dt, method):
    """Howard's CO rate (Eq. 3-12) in flue gas, compared mid-burnout (dt chosen to leave 0.42, 0.49
    and 0.40 of the CO), where the two integrations differ measurably: burnt out (50 ms) they agree
    to round-off whatever the integration. With each method the mass fractions equal Cantera's to
    1e-8 (worst observed 3.0e-9, RODAS3 at 1000 K: 3.4x) and T to 1e-5 K (2.1e-6 K, ROS2 at
    1300 K: 4.7x); at 1000 K to 1e-3 K, for a constant 1e-4 K offset present from the first
    microseconds (T0 on the NASA7 polynomials' 1000 K break: 999 and 1001 K have none): 10x. Sum Y,
    each element's mass and the enthalpy kept to round-off."""
    m = mechanism("dissertation_global")
    gas = m.gas
    Y0 = state(gas, T0, "CO:0.03, O2:0.06, H2O:0.12, CO2:0.1, N2:0.69")
    Tc, Yc = reference(gas, T0, Y0, dt)
    co = gas.species_index("CO")
    assert 0.3 < Yc[0, co] / Y0[co] < 0.6                                  # mid-burnout
    T, Y = StiffReactor(m, rtol=1e-8, atol=1e-14, method=method).advance(np.array([T0]), P, Y0[None], dt)
    assert np.abs(Y - Yc).max() < 1e-8
    assert abs(T[0] - Tc[0]) < (1e-3 if T0 == 1000.0 else 1e-5)
    assert abs(Y.sum() - 1.0) < 1e-14
    assert np.abs(element_masses(gas, Y[0]) - element_masses(gas, Y0)).max() < 1e-14
    assert enthalpy(gas, T[0], Y[0]) == pytest.approx(enthalpy(gas, T0, Y0), abs=1e-12 * gas.cp_mass * T0)


def _crossing(t, T, level):
    i = np.flatnonzero(T >= level)[0]
    return t[i - 1] + (level - T[i - 1]) * (t[i] - t[i - 1]) / (T[i] - T[i - 1])


@pytest.mark.parametrize("name, T0, X, horizon", [
    ("jones_lindstedt", 1400.0, "CH4:1, O2:2, N2:7.52", 4e-3),
    ("dissertation_global", 1150.0, "CmHn:0.03, O2:0.12, H2O:0.05, N2:0.8", 2.0),
])
def test_ignition_delay_matches_cantera(name, T0, X, horizon):
    """Ignition delay: the time T rises 400 K above T0, interpolated between 400 records of both
    integrations at the same times; within 3e-8 (observed 3.1e-9: 10x). The final mass fractions
    within 5e-9 (observed 2.6e-10: 19x)."""
    m = mechanism(name)
    gas = m.gas
    Y0 = state(gas, T0, X)
    times = np.linspace(0.0, horizon, 401)
    ours, ref = [T0], [T0]
    reactor = StiffReactor(m, rtol=1e-8, atol=1e-14)
    T, Y = np.array([T0]), Y0[None]
    gas.TPY = T0, P, Y0
    r = ct.IdealGasConstPressureReactor(gas, clone=True)
    net = ct.ReactorNet([r])
    net.rtol, net.atol = 1e-12, 1e-20
    h = None
    for t0, t1 in zip(times[:-1], times[1:]):
        T, Y = reactor.advance(T, P, Y, t1 - t0, h=h)
        h = reactor.h
        net.advance(t1)
        ours.append(T[0])
        ref.append(r.T)
    delay, delay_ref = _crossing(times, np.array(ours), T0 + 400.0), _crossing(times, np.array(ref), T0 + 400.0)
    assert delay == pytest.approx(delay_ref, rel=3e-8, abs=0)
    assert np.abs(Y[0] - r.phase.Y).max() < 5e-9


def test_westbrook_dryer_burns_its_methane_out_through_the_singular_order():
    """CH4^-0.3: the bare rate is unbounded as CH4 -> 0 (CVODE stalls there); regularised, the
    reactor burns a stoichiometric CH4/air mixture at 1400 K to CH4 < 1e-10 in 5 ms, with enthalpy
    and elements kept."""
    m = mechanism("westbrook_dryer")
    gas = m.gas
    Y0 = state(gas, 1400.0, "CH4:1, O2:2, N2:7.52")
    T, Y = StiffReactor(m, rtol=1e-6, atol=1e-12).advance(np.array([1400.0]), P, Y0[None], 5e-3)
    assert Y[0, m.species.index("CH4")] < 1e-10 and Y.min() > -1e-12
    assert T[0] > 2900.0
    assert np.abs(element_masses(gas, Y[0]) - element_masses(gas, Y0)).max() < 1e-14
    assert enthalpy(gas, T[0], Y[0]) == pytest.approx(enthalpy(gas, 1400.0, Y0), abs=1e-12 * 1400.0 * gas.cp_mass)


@pytest.mark.parametrize("X, T0", [
    ("CO:0.03, O2:0.06, H2O:0.12, CO2:0.1, N2:0.69", 2500.0),     # hot
    ("CmHn:0.05, CO:0.05, H2O:0.1, N2:0.8", 1500.0),             # no O2: nothing burns
    ("CmHn:0.02, O2:0.98", 1300.0),                              # pure O2
    ("CmHn:1e-20, CO:1e-20, O2:0.21, H2O:0.01, N2:0.78", 1300.0),  # trace fuel
    ("N2:1", 1200.0),                                            # inert
])
def test_extreme_states_stay_finite_and_agree_with_cantera(X, T0):
    """After 50 ms Y and T equal Cantera's to 1e-13 and 3e-8 K (worst observed 7.5e-15 and 2.4e-9 K:
    13x and 12x)."""
    m = mechanism("dissertation_global")
    gas = m.gas
    Y0 = state(gas, T0, X)
    T, Y = StiffReactor(m, rtol=1e-8, atol=1e-14).advance(np.array([T0]), P, Y0[None], 0.05)
    Tc, Yc = reference(gas, T0, Y0, 0.05)
    assert np.all(np.isfinite(Y)) and np.isfinite(T[0])
    assert np.abs(Y - Yc).max() < 1e-13 and abs(T[0] - Tc[0]) < 3e-8
    assert Y.min() > -1e-14


def test_a_one_second_step_over_microsecond_chemistry():
    """H2 oxidation (Jones-Lindstedt step 4) in a hot H2/O2/N2 mixture reacts in microseconds; one
    1 s split step lands on Cantera's end state: Y to 1e-14 and T to 2e-8 K (observed 9.2e-16 and
    1.7e-9 K: 11x and 12x)."""
    m = mechanism("jones_lindstedt")
    gas = m.gas
    Y0 = state(gas, 2000.0, "H2:0.1, O2:0.2, N2:0.7")
    T, Y = StiffReactor(m, rtol=1e-8, atol=1e-14).advance(np.array([2000.0]), P, Y0[None], 1.0)
    Tc, Yc = reference(gas, 2000.0, Y0, 1.0)
    assert np.abs(Y - Yc).max() < 1e-14 and abs(T[0] - Tc[0]) < 2e-8


def test_cells_integrate_independently_and_the_serial_result_is_repeatable():
    m = mechanism("dissertation_global")
    gas = m.gas
    Ys = np.array([state(gas, T, "CmHn:0.01, CO:0.02, O2:0.1, H2O:0.1, N2:0.77") for T in (1000.0, 1300.0, 1600.0)])
    T0 = np.array([1000.0, 1300.0, 1600.0])
    reactor = StiffReactor(m, rtol=1e-7, atol=1e-13)
    T, Y = reactor.advance(T0, P, Ys, 0.01)
    for i in range(3):
        Ti, Yi = reactor.advance(T0[i:i + 1], P, Ys[i:i + 1], 0.01)
        assert Ti[0] == T[i] and np.array_equal(Yi[0], Y[i])


def test_bad_states_are_refused_naming_the_cell():
    m = mechanism("dissertation_global")
    Y = np.zeros((2, m.gas.n_species))
    Y[:, m.species.index("N2")] = 1.0
    reactor = StiffReactor(m)
    with pytest.raises(ValueError, match="cell 1 has T = -5"):
        reactor.advance(np.array([1000.0, -5.0]), P, Y, 0.01)
    Y[0, 0] = -0.1
    with pytest.raises(ValueError, match="cell 0 has mass fractions"):
        reactor.advance(np.array([1000.0, 1000.0]), P, Y, 0.01)
    with pytest.raises(ValueError, match="allowed rodas3, rodas4, ros2"):
        StiffReactor(m, method="euler")


def test_a_step_the_tolerance_cannot_follow_stops_with_a_clear_message():
    """Methane's ignition at rtol 1e-10 takes 5,165 steps over 5 ms: with 50 allowed per interval
    it fails over dt and over its 16 sub-steps, and says so."""
    m = mechanism("westbrook_dryer")
    gas = m.gas
    Y0 = state(gas, 1400.0, "CH4:1, O2:2, N2:7.52")
    with pytest.raises(RuntimeError, match="cell 0 .* too many steps, over dt = 0.005 s and over 16 sub-steps"):
        StiffReactor(m, rtol=1e-10, atol=1e-16, max_steps=50).advance(np.array([1400.0]), P, Y0[None], 5e-3)


def test_cells_that_fail_over_dt_pass_in_sub_steps_and_agree_with_cvode():
    """Methane's ignition at rtol 1e-10 over 5 ms: over the whole interval the step collapses
    below 1e-14 of dt at the methane's depletion (Westbrook-Dryer's CH4^-0.3, where CVODE too
    shrinks its step to 1e-20 s), and with 2,000 steps allowed it runs out of steps; both pass in
    sub-steps (the reactor counts the cells it retried) and end where CVODE at rtol 1e-12 does
    (observed 5.7e-10 in T and 4.6e-10 in Y; bounds 1e-8, 5e-9)."""
    m = mechanism("westbrook_dryer")
    Y0 = state(m.gas, 1400.0, "CH4:1, O2:2, N2:7.52")
    T_ref, Y_ref = reference(m.gas, 1400.0, Y0, 5e-3)
    for max_steps, cells in ((100_000, 1), (2000, 2)):
        reactor = StiffReactor(m, rtol=1e-10, atol=1e-16, max_steps=max_steps)
        T, Y = reactor.advance(np.full(cells, 1400.0), P, np.tile(Y0, (cells, 1)), 5e-3)
        assert reactor.retried == cells
        assert np.allclose(T, T_ref[0], rtol=1e-8, atol=0.0) and np.abs(Y - Y_ref[0]).max() < 5e-9
        assert T[0] > 3000.0                                # it ignited


def test_a_detailed_mechanism_runs_through_cantera_and_a_global_one_compiled():
    """GRI-Mech 3.0 takes Cantera's reactors (slowly); its CO burns in hot flue gas like the
    global schemes' does (within the factor the benchmark co_burnout.py reports)."""
    from coupled_grate.chemistry.gas import reactor_for
    assert isinstance(reactor_for("dissertation_global"), StiffReactor)
    detailed = reactor_for("gri30", rtol=1e-8, atol=1e-15)
    assert isinstance(detailed, CanteraReactors)
    gas = solution("gri30")
    Y0 = state(gas, 1500.0, "CO:0.03, O2:0.06, H2O:0.12, CO2:0.1, N2:0.69")
    T, Y = detailed.advance(np.array([1500.0, 1500.0]), P, np.array([Y0, Y0]), 0.01)
    co = gas.species_index("CO")
    assert np.all(Y[:, co] < 0.01 * Y0[co]) and np.all(T > 1500.0 + 200.0)
    assert np.abs(element_masses(gas, Y[0]) - element_masses(gas, Y0)).max() < 1e-12


def test_the_methods_have_their_orders():
    """Accepted steps per tolerance decade: the step is chosen from an embedded error estimate of
    order h^p (p the method's order, the estimate being the difference of the order-p solution and
    an order p - 1 one), so ten times tighter costs 10^(1/p) times the steps: 3.16 for ROS2, 2.15
    for RODAS3, 1.78 for RODAS4 (CO burnout at 1300 K over 20 ms, rtol 1e-5 to 1e-8; within 3 %:
    observed 0.22, 0.70 and 0.93 %, 3.2x the worst).
    A wrong coefficient drops a method's order and shows here."""
    m = mechanism("dissertation_global")
    Y0 = state(m.gas, 1300.0, "CO:0.03, O2:0.06, H2O:0.12, CO2:0.1, N2:0.69")
    for method, p in (("ros2", 2), ("rodas3", 3), ("rodas4", 4)):
        steps = []
        for rtol in (1e-5, 1e-8):
            reactor = StiffReactor(m, rtol=rtol, atol=1e-6 * rtol, method=method)
            reactor.advance(np.array([1300.0]), P, Y0[None], 0.02)
            steps.append(reactor.steps[0, 0])
        per_decade = (steps[1] / steps[0]) ** (1.0 / 3.0)
        assert per_decade == pytest.approx(10 ** (1.0 / p), rel=0.03), (method, steps)


def test_a_first_step_of_the_whole_interval_into_an_ignition():
    """Burning pyrolysis gas at 1448 K (a freeboard cell) started with a first step of the whole
    dt (as a caller reusing the last step asks): the first try gives a stage with T < 0. Such a
    try must be rejected as a whole; the reactor once broke out of the stages and judged the step by
    stale stages, accepted garbage and then failed ('step fell below 1e-14 of dt'). Now it ends on
    Cantera's state like a fresh start: T to 5e-6 K and Y to 5e-9 (observed 4.2e-7 K and 3.6e-10:
    12x and 14x)."""
    mech = mechanism("dissertation_global")
    gas = mech.gas
    X = {"O2": 0.0786449591, "H2O": 0.0818439057, "CO": 0.0548809247, "CO2": 0.1504968135,
         "N2": 0.5875729659, "CmHn": 0.0465604311}
    gas.TPY = 1448.31, P, X
    Y = gas.Y.copy()
    reactor = StiffReactor(mech, rtol=1e-8, atol=1e-12)
    T1, Y1 = reactor.advance(np.array([1448.31]), P, Y[None, :], 0.05, h=np.array([0.05]))
    T_ref, Y_ref = reference(gas, 1448.31, Y, 0.05)
    assert T1[0] == pytest.approx(T_ref[0], abs=5e-6)
    assert np.abs(Y1[0] - Y_ref[0]).max() < 5e-9
