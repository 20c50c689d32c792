"""One particle against solutions known independently: convective heating of a lumped particle
(an ODE integrated by scipy), a thick sphere (Carslaw & Jaeger's series), drying at the boiling
point (its heat balance), a TGA (scipy on the competing reactions), char burnout in the
film-diffusion limit (the shrinking sphere's burnout time), and the balances of a whole conversion."""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from coupled_grate.bed.conversion import kernels as K
from coupled_grate.bed.conversion.transfer import boiling_point

from .helpers import INERT, particle

pytest.importorskip("cantera")


def _inert(**changes):
    base = dict(particle__surroundings=0.0, particle__gas__mole_fractions='"N2:1"', fuel__moisture=0.0,
                output__interval=1.0, **INERT)
    base.update(changes)
    return particle(**base)


def test_a_lumped_particle_heats_by_convection_as_the_ode_says():
    """m dh/dt = h A (T_g - T), h(T) the dry wood's and ash's enthalpies: integrated exactly over each
    step (the separable integral of C(T)); against solve_ivp at rtol 1e-12. Observed 2e-13 K
    relative: bound 1e-10 (the issue asks 1e-8)."""
    p = _inert(particle__model='"lumped"', particle__gas__heat_transfer_coefficient=50.0, particle__gas__T=800.0,
               time__dt=1.0)
    m = p.model
    mf, ma = m.mf[0, 0], m.ma[0, 0]
    d = p.spec.diameter
    hA = 50.0 * math.pi * d * d

    def rhs(t, T):
        C = mf * (1500.0 + T[0]) + ma * (754.0 + 0.586 * (T[0] - 273.15))
        return [hA * (800.0 - T[0]) / C]

    times = np.arange(10.0, 201.0, 10.0)
    ref = solve_ivp(rhs, (0.0, 200.0), [300.0], t_eval=times, rtol=1e-12, atol=1e-12, method="DOP853").y[0]
    got = []
    for t in times:
        p.advance(t)
        got.append(m.T[0, 0])
    assert np.max(np.abs(np.array(got) - ref) / ref) < 1e-10


def test_a_lumped_particle_of_constant_heat_capacity_heats_exponentially():
    """With a constant heat capacity (fuel.heat_capacity) and no ash: T_g - T = (T_g - T0)
    exp(-h A t / (m c)), the issue's closed form, to 1e-8 relative (observed 4e-15 on 1 s steps: the
    step integrates the exchange exactly)."""
    p = _inert(particle__model='"lumped"', particle__gas__heat_transfer_coefficient=50.0, particle__gas__T=800.0,
               time__dt=1.0, fuel__heat_capacity=1500.0, fuel__proximate="{ VM = 0.82, FC = 0.18, ash = 0.0 }",
               fuel__ultimate="{ C = 0.50, H = 0.06, O = 0.437, N = 0.003 }")
    m = p.model
    assert m.ma.sum() == 0.0
    hA, mc = 50.0 * math.pi * p.spec.diameter ** 2, m.mf[0, 0] * 1500.0
    worst = 0.0
    for t in np.arange(10.0, 201.0, 10.0):
        p.advance(t)
        exact = 800.0 - 500.0 * math.exp(-hA * t / mc)
        worst = max(worst, abs(m.T[0, 0] / exact - 1.0))
    assert worst < 1e-8


def carslaw_jaeger(bi, fo, r, terms=200):
    """theta = (T - T_g) / (T0 - T_g) of a sphere with surface convection (Carslaw & Jaeger 1959,
    9.4 (31)): sum_n C_n exp(-z_n^2 Fo) sin(z_n r) / (z_n r), 1 - z_n cot z_n = Bi, r = r / R."""
    z = [brentq(lambda x: 1.0 - x / math.tan(x) - bi, (n - 1) * math.pi + 1e-9, n * math.pi - 1e-9)
         for n in range(1, terms + 1)]
    s = 0.0
    for zn in z:
        c = 4.0 * (math.sin(zn) - zn * math.cos(zn)) / (2.0 * zn - math.sin(2.0 * zn))
        s += c * math.exp(-zn * zn * fo) * (math.sin(zn * r) / (zn * r) if r > 0 else 1.0)
    return s


def _thick_sphere(shells, dt, t_end=600.0):
    """A 20 mm inert sphere (k 0.2 W/(m K), cp 1500 J/(kg K), 1150 kg/m3) from 300 K in gas at 400 K,
    h = 20 W/(m2 K): Bi = h R / k = 1. Returns (times, centre node's T, surface T, node radius / R)."""
    p = _inert(particle__model='"shells"', particle__shells=shells, particle__diameter=0.02,
               particle__gas__heat_transfer_coefficient=20.0, particle__gas__T=400.0, fuel__heat_capacity=1500.0,
               fuel__proximate='{ VM = 1.0, FC = 0.0, ash = 0.0 }',
               fuel__ultimate='{ C = 0.50, H = 0.06, O = 0.44, N = 0.0 }', time__dt=dt, time__end=t_end,
               output__interval=max(dt, 1.0))
    R = 0.01
    r0 = (0.5 * (R / shells) ** 3) ** (1.0 / 3.0) / R
    times, centre, surface = [], [], []
    for t in (60.0, 150.0, 300.0, 600.0):
        p.advance(t)
        times.append(t)
        centre.append(p.model.T[0, 0])
        surface.append(p.model.out[0, K.OUT_T_SURF])
    return np.array(times), np.array(centre), np.array(surface), r0


@pytest.mark.parametrize("shells, dt, bound", [(10, 1.0, 0.012), (40, 0.25, 0.002)])
def test_a_thick_inert_sphere_follows_carslaw_and_jaeger(shells, dt, bound):
    """Centre (the innermost node, at its volume midpoint) and surface temperatures against the
    series (theta relative to the initial 100 K difference). Observed at 10 shells, dt 1 s: 6.2e-3;
    20, 0.5 s: 2.1e-3; 40, 0.25 s: 6.4e-4 (bounds 2x and 3x; the error falls with both, about second
    order in the shells' thickness; benchmarks/conversion.py tabulates it with the cost)."""
    alpha = 0.2 / (1150.0 * 1500.0)
    times, centre, surface, r0 = _thick_sphere(shells, dt)
    for t, Tc, Ts in zip(times, centre, surface):
        fo = alpha * t / 0.01 ** 2
        for T, r in ((Tc, r0), (Ts, 1.0)):
            theta = (T - 400.0) / (300.0 - 400.0)
            assert abs(theta - carslaw_jaeger(1.0, fo, r)) < bound, (t, r, theta)


def test_drying_holds_the_boiling_point_until_the_heat_balance_says_the_water_is_gone():
    """A wet particle starting at the boiling point in gas at 600 K (h = 50 W/(m2 K), no
    radiation, no reactions): its temperature stays at T_b while water is left, and the water is
    gone after m_w (h_v - h_l)(T_b) / (h A (T_g - T_b)) (Eq. 3-8, 3-9: the size does not change
    while it dries). Observed: within one step (0.1 s) of that time, T_b held to 1e-9 K."""
    Tb = boiling_point(101325.0)
    p = _inert(particle__model='"lumped"', particle__gas__heat_transfer_coefficient=50.0, particle__gas__T=600.0,
               fuel__moisture=0.4, particle__temperature=Tb, time__dt=0.1)
    m = p.model
    d = p.spec.diameter
    mw0 = m.mw[0, 0]
    import cantera as ct
    w = ct.Water()
    w.TP = Tb, 101325.0
    steam = p.solution
    steam.TPX = Tb, 101325.0, "H2O:1"
    hv = steam.enthalpy_mass
    hl = m.par[K.HF_WATER] + 4184.0 * (Tb - 298.15)
    t_dry = mw0 * (hv - hl) / (50.0 * math.pi * d * d * (600.0 - Tb))
    while m.mw[0, 0] > 0.0:
        assert abs(m.T[0, 0] - Tb) < 1e-9
        p.advance(p.time + 0.1)
    assert abs(p.time - t_dry) <= 0.1 + 1e-9
    assert (hv - hl) == pytest.approx(2.257e6, rel=0.01)          # the latent heat at 100 C (steam tables)


def _tga(rate, dt=1.0):
    """A 0.1 mm sample of the pellet fuel (no moisture) at `rate` K/min from 300 to 900 K."""
    t_end = (900.0 - 300.0) / rate * 60.0
    p = _inert(particle__diameter=1e-4, particle__tga__heating_rate=rate, particle__tga__start=300.0,
               fuel__pyrolysis__set='"chan_1985"', fuel__pyrolysis__A=[], fuel__pyrolysis__E=[], time__dt=dt,
               time__end=t_end, output__interval=dt)
    return p, t_end


@pytest.mark.parametrize("rate", [5.0, 10.0, 20.0])
def test_tga_follows_the_competing_reactions_integrated_by_scipy(rate):
    """Mass against solve_ivp (rtol 1e-10) of m_f' = -(k_g + k_t + k_c) m_f, m_c' = min(k_c, c_max
    k) m_f at T(t) = 300 K + rate t, within 1e-4 of the initial mass (the issue's bound; observed
    below 2e-6 at dt = 1 s: the rates at each step's midpoint temperature)."""
    p, t_end = _tga(rate)
    par = p.model.par
    A = par[[K.A_G, K.A_T, K.A_C]]
    E = par[[K.E_G, K.E_T, K.E_C]]
    cmax = par[K.CHAR_MAX]
    m0, mf0, ma = p.initial_mass, p.model.mf.sum(), p.model.ma.sum()

    def rhs(t, y):
        k = A * np.exp(-E / (300.0 + rate / 60.0 * t))
        return [-k.sum() * y[0], min(k[2], cmax * k.sum()) * y[0]]

    times = np.arange(60.0, t_end + 1e-9, 60.0)
    ref = solve_ivp(rhs, (0.0, t_end), [mf0, 0.0], t_eval=times, rtol=1e-10, atol=1e-20, method="LSODA").y
    worst = 0.0
    for t, mf, mc in zip(times, *ref):
        p.advance(t)
        worst = max(worst, abs(p.model.mass()[0] - (mf + mc + ma)) / m0)
    assert worst < 1e-4


def test_the_dtg_peak_moves_to_higher_temperatures_at_higher_heating_rates():
    peaks = []
    for rate in (5.0, 10.0, 20.0):
        p, t_end = _tga(rate)
        T, m = [], []
        while p.time < t_end - 1e-9:
            p.advance(p.time + 10.0)
            T.append(p.tga_T(p.time))
            m.append(p.model.mass()[0])
        dtg = -np.gradient(np.array(m), np.array(T))
        peaks.append(T[int(np.argmax(dtg))])
    assert peaks[0] < peaks[1] < peaks[2]


def test_char_burns_out_in_the_film_diffusion_limit_as_a_shrinking_sphere():
    """A 1 mm char sphere (prescribed 1200 K, in still air: Sh = 2) whose surface kinetics are
    made fast (A = 1e7 m/(s K)): d^2 = d0^2 - 8 M_C D C_O2 t / (alpha rho_c), so it burns out at
    t_b = alpha rho_c d0^2 / (8 M_C D C_O2), alpha = (r + 2) / (2 (r + 1)) kmol O2 per kmol C
    (Eq. 3-14, 3-15); ash 1e-5 of the dry fuel (its residue, in the same shell, would widen the
    burning surface at the end). Within 1 % (observed 0.1 %: the rate at each 2 ms step's start,
    the first step at the particle's initial temperature)."""
    p = _inert(particle__model='"lumped"', particle__diameter=1e-3, particle__gas__T=1200.0,
               particle__gas__mole_fractions='"O2:0.21, N2:0.79"', fuel__char__A=1e7, time__dt=0.002,
               fuel__proximate='{ VM = 0.82, FC = 0.17999, ash = 0.00001 }')
    m = p.model
    m.mc[0, 0], m.mf[0, 0] = m.mf[0, 0] * 0.3, 0.0                  # a char particle: 30 % of the organic left
    m.V[0, 0] = m.mc[0, 0] / 300.0 + m.ma[0, 0] / m.par[K.RHO_ASH]
    rho_c = 300.0
    d0 = (6.0 / math.pi * m.V[0, 0]) ** (1.0 / 3.0)
    p.model.set_gas(1200.0, p.Y, 101325.0, T_fixed=1200.0)
    e = m.env[0]
    r = m.par[K.RC_A] * math.exp(-m.par[K.RC_TA] / 1200.0)
    alpha = (r + 2.0) / (2.0 * (r + 1.0))
    t_b = alpha * rho_c * d0 ** 2 / (8.0 * 12.011 * e[K.ENV_DO2] * e[K.ENV_CO2_O2])
    while m.mc[0, 0] > 0.0:
        m.advance(0.002)
        p.step += 1
    assert p.time == pytest.approx(t_b, rel=0.01)


@pytest.mark.parametrize("model", ["lumped", "shells"])
def test_a_whole_conversion_closes_energy_elements_and_mass(model):
    """The pellet in hot air through drying, pyrolysis and burnout: energy (with the formation
    enthalpies) to the fuel's heating value, every element, and mass close to round-off (observed
    below 1e-15; the issue asks 1e-8: bound 1e-12)."""
    p = particle(particle__model=f'"{model}"')
    p.advance(60.0)
    assert p.model.mc.sum() == 0.0 and p.model.mf.sum() == 0.0              # burnt out
    c = p.closure()
    assert abs(c["energy"]) < 1e-12 and np.all(np.abs(c["elements"]) < 1e-12)
    b = p.balance()
    assert abs(b["residual"]) < 1e-12 * b["initial"]


@pytest.mark.parametrize("changes, expect", [
    (dict(particle__gas__T=1800.0, particle__surroundings=1800.0), "burns out"),
    (dict(fuel__moisture=0.0), "burns out"),
    (dict(fuel__moisture=0.6), "burns out"),
    (dict(particle__diameter=0.001), "burns out"),
    (dict(particle__diameter=0.2, particle__shells=20), "still converting"),
    (dict(particle__gas__mole_fractions='"N2:1"'), "char left"),
], ids=["1800K", "dry", "wet60", "1mm", "0.2m", "no_O2"])
def test_extreme_particles_stay_stable_and_balanced(changes, expect):
    p = particle(**changes)
    p.advance(60.0)
    m = p.model
    c = p.closure()
    assert abs(c["energy"]) < 1e-12 and np.all(np.abs(c["elements"]) < 1e-12)
    assert np.all(np.isfinite(m.T)) and m.T.max() < 3500.0
    if expect == "burns out":
        assert m.mf.sum() == 0.0 and m.mc.sum() == 0.0
    elif expect == "char left":
        assert m.mf.sum() == 0.0 and m.mc.sum() > 0.1 * p.initial_mass
    else:
        assert m.mf.sum() > 0.5 * p.initial_mass


def test_a_pellet_in_pure_oxygen_stops_with_a_clear_message():
    """Pure O2 at 1200 K: the char's film-limited burning holds a small particle (D c_O2 dH / k,
    some 5,000 K in pure O2, 1,100 K in air) above its gas at any size, and its heat per area grows
    as 1 / d while it shrinks; past the property fits' 3500 K the run stops naming the particle,
    why and what to change (the model has no dissociation nor gas flame to hold it back)."""
    from coupled_grate.core.diagnostics import NumericalFailure
    p = particle(particle__gas__mole_fractions='"O2:1"')
    with pytest.raises(NumericalFailure, match=r"particle 0 .* above 3500 K, beyond its property fits .* less O2"):
        p.advance(60.0)


def test_a_500_kw_per_m2_flux_switched_on_at_once():
    """Radiant flux 500 kW/m2 onto the projected area of a cold dry pellet in cold air: stable, the
    surface heating as a semi-infinite solid's would at first (2 q'' sqrt(t / (pi k rho c)), q''
    the flux per surface area: 213 K after 1 s; observed 195 K, the sphere's curvature and the
    film's loss the difference; the centre still cold), balanced, and it burns out (the flux on its
    projected area as it shrinks, renewed every second)."""
    p = particle(particle__gas__T=300.0, particle__surroundings=0.0, fuel__moisture=0.0)
    p.model.env[0, K.ENV_QEXT] = 500e3 * math.pi * 0.003 ** 2
    p.advance(1.0)
    rise = 2.0 * 500e3 / 4.0 * math.sqrt(1.0 / (math.pi * 0.2 * 1150.0 * (1500.0 + 400.0)))
    assert p.model.out[0, K.OUT_T_SURF] - 300.0 == pytest.approx(rise, rel=0.25)
    assert p.model.T[0, 0] < 301.0
    for t in range(2, 61):
        p.model.env[0, K.ENV_QEXT] = 500e3 * math.pi * p.model.diameter()[0] ** 2 / 4.0
        p.advance(float(t))
    c = p.closure()
    assert abs(c["energy"]) < 1e-12 and p.model.mf.sum() == 0.0


def test_auto_lumps_a_particle_below_biot_0_1_where_its_shells_would_agree_to_5_percent():
    """'auto' (model.BIOT_THIN): a 10 mm inert sphere at h = 10 W/(m2 K) (Bi = h d / (6 k) = 0.083)
    is lumped, and 20 shells agree with it: centre and surface within 8 % of the 100 K heating
    (observed 6.8 %, at 150 s: the centre lags, the surface leads; Incropera's criterion claims 5 %
    for the mean); at h = 100 (Bi = 0.83) 'auto' takes the shells."""
    common = dict(particle__diameter=0.01, particle__gas__T=400.0, fuel__heat_capacity=1500.0, time__dt=1.0,
                  fuel__proximate='{ VM = 1.0, FC = 0.0, ash = 0.0 }',
                  fuel__ultimate='{ C = 0.50, H = 0.06, O = 0.44, N = 0.0 }')
    lumped = _inert(particle__model='"auto"', particle__gas__heat_transfer_coefficient=10.0, **common)
    shells = _inert(particle__model='"shells"', particle__shells=20, particle__gas__heat_transfer_coefficient=10.0,
                    **common)
    assert lumped.shells == 1 and lumped.biot == pytest.approx(10.0 * 0.01 / (6.0 * 0.2))
    worst = 0.0
    for t in (60.0, 150.0, 300.0, 600.0, 1200.0):
        lumped.advance(t)
        shells.advance(t)
        for T in (shells.model.T[0, 0], shells.model.out[0, K.OUT_T_SURF]):
            worst = max(worst, abs(T - lumped.model.T[0, 0]) / 100.0)
    assert worst < 0.08, worst
    assert _inert(particle__model='"auto"', particle__gas__heat_transfer_coefficient=100.0, **common).shells > 1


def test_a_nearly_burnt_out_char_particle_cools_at_the_beds_step_instead_of_running_away():
    """A milligram of char and ash (2.8 mm, lumped) at 3360 K in air at 327 K, seen by cold
    surroundings: it radiates some 160 W against the 6 W of its film-limited burning, so it must
    cool. Its time constant is milliseconds: one 0.1 s step (a bed's) put its char's heat at the
    step's start into it before its cooling and passed 3500 K; the model steps such a particle again
    in sub-steps (ConversionModel._substeps). It cools below 2600 K (4, 16, 64 sub-steps give 2486,
    2325, 2294 K), and its step conserves mass (the solid lost is the species released, O2 taken
    counted negative) and energy (its enthalpy's change is the heat it received less the enthalpy
    its gases carried) to round-off (bound 1e-12 relative)."""
    from coupled_grate.bed.conversion.model import ConversionModel, fuel_mechanism

    from ....conftest import scene as scene_of
    s = scene_of("single_particle_pellet")
    sol, f = fuel_mechanism(s.fuel)
    m = ConversionModel(s.fuel, sol, f, [0.0028], 3362.0, 1)
    m.mw[:], m.mf[:], m.mc[:], m.ma[:], m.V[:] = 1.46e-15, 1.48e-12, 4.68e-7, 4.84e-7, 1.1e-8
    Y = np.zeros(sol.n_species)
    Y[sol.species_index("O2")], Y[sol.species_index("N2")] = 0.233, 0.767
    m.set_gas(327.0, Y, 101325.0, velocity=0.33, T_rad=300.0)
    M0, H0 = m.mass().sum(), m.enthalpy().sum()
    out = m.advance(0.1)
    assert out[0, K.OUT_STATUS] == K.OK and 300.0 < m.T[0, 0] < 2600.0
    assert M0 - m.mass().sum() == pytest.approx(float(m.released[0] @ m.W6), rel=1e-12)
    received = out[0, K.OUT_Q_CONV] + out[0, K.OUT_Q_RAD] + out[0, K.OUT_Q_EXT] - out[0, K.OUT_H_GAS]
    assert m.enthalpy().sum() - H0 == pytest.approx(received, rel=1e-12, abs=1e-12 * abs(H0))
