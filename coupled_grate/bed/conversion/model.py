"""ConversionModel: a population of converting particles on struct-of-arrays state, advanced by the
compiled step (kernels.py) in the environment each particle sees; both bed models and the single
particle scenes use it.

Built from the scene's [fuel] (scene/conversion_schema.py) and the gas mechanism (its species'
thermo, with the fuel's own CmHn: fuel.py): the fuel's parameters packed once into `par`. State
(n, S): mw, mf, mc, ma [kg], V [m3], T [K]; S = 1 for thermally thin particles. `env` (n, N_ENV)
holds each particle's surroundings, set by the caller (`set_gas`, or the bed's gas and heat
transfer); `advance(dt)` steps every particle and returns their exchange `out` (n, N_OUT); the
totals over the run (species released, heats received) are kept for the balances.
"""
from __future__ import annotations

import math

import numpy as np

from . import kernels as K
from .fuel import W, fuel as make_fuel, cmhn_lhv
from .kinetics import CHAR_GASIFICATION, CO_CO2_RATIO, TAR_CRACKING, pyrolysis_set
from .solid import SIGMA
from .transfer import boiling_point, film_groups

EXCHANGE_SPECIES = ("O2", "CO", "CO2", "H2O", "N2", "CmHn")     # kernels' order
ASH_SKELETAL_DENSITY = 2500.0       # kg/m3 of the ash's minerals (CaO, SiO2, K and Mg salts: 2.2-3.3 g/cm3)
RETRY_ABOVE = 1800.0                # K: char particles hotter are kept for a retry of their step (_substeps)
BIOT_THIN = 0.1                     # lumped below it (Incropera's criterion, L_c = d / 6): centre and surface
                                    # then within 7 % of the heating of the lumped T (test_particle.py)


def bed_shells(section, fuel, d):
    """The shells of a bed's particles ([bed.conversion] `section`, [fuel] `fuel`, mean diameter d
    [m]): 'auto' takes section.shells when Bi > BIOT_THIN at 1200 K with h = 20 W/(m2 K) plus
    radiation (a burning bed's conditions: Wakao & Kaguei at primary-air speeds gives 10-40), else 1."""
    if section.model == "lumped":
        return 1
    if section.model == "shells":
        return section.shells
    bi = (20.0 + 4.0 * fuel.emissivity * SIGMA * 1200.0 ** 3) * d / (6.0 * fuel.conductivity)
    return section.shells if bi > BIOT_THIN else 1


def h298(solution):
    """Molar enthalpies [J/kmol] at 298.15 K of the exchange species (the mechanism's thermo)."""
    import cantera as ct
    solution.TP = 298.15, ct.one_atm
    h = dict(zip(solution.species_names, solution.partial_molar_enthalpies))
    return {s: float(h[s]) for s in ("O2", "CO", "CO2", "H2O", "N2") if s in h}


def fuel_of(section, solution):
    """The Fuel (fuel.py) of a [fuel] section with the mechanism's formation enthalpies."""
    p, u = section.proximate, section.ultimate
    py = section.pyrolysis
    return make_fuel(section.moisture, {"VM": p.VM, "FC": p.FC, "ash": p.ash},
                     {"C": u.C, "H": u.H, "O": u.O, "N": u.N, "S": u.S}, section.lhv, py.co_co2, (2, 4),
                     py.heat, h298(solution))


def fuel_mechanism(section, mechanism="dissertation_global"):
    """(Solution with the fuel's CmHn, Fuel): CmHn's heating value set so that the fuel's heat of
    pyrolysis holds at its proximate char yield (fuel.py)."""
    from ...chemistry.gas import solution
    from ...chemistry.hydrocarbon import with_hydrocarbon
    base = solution(mechanism)
    f = fuel_of(section, base)
    m, n = f.cmhn
    return with_hydrocarbon(base, m, n, cmhn_lhv(f, h298(base))), f


def parameters(section, f, pressure):
    """The packed constants `par` (kernels.py's indices) of a [fuel] section and its Fuel."""
    par = np.zeros(K.N_PAR)
    py = section.pyrolysis
    if py.set == "custom":
        A, E = tuple(py.A), tuple(e / 8.314462618e-3 for e in py.E)
    else:
        A, E = pyrolysis_set(py.set)
    par[[K.A_G, K.A_T, K.A_C]] = A
    par[[K.E_G, K.E_T, K.E_C]] = E
    (a_tg, a_tc), (e_tg, e_tc) = TAR_CRACKING.si()
    par[K.TAR_TAU], par[K.A_TG], par[K.E_TG], par[K.A_TC], par[K.E_TC] = py.tar_residence_time, a_tg, e_tg, a_tc, e_tc
    for idx, e in ((K.W_C, "C"), (K.W_H, "H"), (K.W_O, "O"), (K.W_N, "N")):
        par[idx] = f.organic[e]
    m, n = f.cmhn
    r = f.co_co2
    par[K.SPLIT:K.SPLIT + 9] = np.linalg.inv(np.array([[m, r + 1.0, 0.0], [n, 0.0, 2.0], [0.0, r + 2.0, 1.0]])).ravel()
    par[K.R_VOL], par[K.CM], par[K.CN] = r, m, n
    par[K.HF_ORG] = f.h_organic
    par[K.K_FUEL], par[K.K_CHAR], par[K.EPS] = section.conductivity, section.char_conductivity, section.emissivity
    par[K.RHO_ORG] = (1.0 - f.moisture) * (1.0 - f.ash) * section.density
    par[K.RHO_ASH], par[K.SHRINK] = section.ash_density, py.shrinkage
    porosity = max(0.0, 1.0 - section.ash_density / ASH_SKELETAL_DENSITY)
    par[K.ASH_DIFF] = porosity ** 2                               # D_eff = eps^2 D (tortuosity 1 / eps)
    par[K.CHAR_CONST] = 1.0 if section.char.mode == "constant_size" else 0.0
    par[K.KR_A], par[K.KR_B], par[K.KR_TA] = section.char.A, 1.0, section.char.T_a
    g = CHAR_GASIFICATION
    par[K.KG_A], par[K.KG_B], par[K.KG_TA] = g.A, g.b, g.T_a
    par[K.GASIFY] = 1.0 if section.char.gasification else 0.0
    par[K.RC_A], par[K.RC_TA] = CO_CO2_RATIO[0], CO_CO2_RATIO[1]
    par[K.T_BOIL] = boiling_point(pressure)
    par[K.CHAR_MAX] = f.char_max
    par[K.CP_ORG] = section.heat_capacity
    return par


def pyrolysis_cutoff(par, dt):
    """The temperature [K] below which every pyrolysis channel's k dt < exp(-36) (the fuel it would
    convert is below round-off): A exp(-E/RT) dt = exp(-36) solved for T per channel, the lowest."""
    cut = math.inf
    for a, e in ((par[K.A_G], par[K.E_G]), (par[K.A_T], par[K.E_T]), (par[K.A_C], par[K.E_C])):
        if a > 0.0:
            den = math.log(a * dt) + 36.0
            cut = min(cut, e / den if den > 0.0 else math.inf)
    return cut if math.isfinite(cut) else 1e30


class ConversionModel:
    """n particles of one fuel, each of initial diameter d (n,) [m] and temperature T0 [K], on S
    shells of equal thickness (S = 1: thermally thin). section: [fuel]; solution: the gas mechanism
    with the fuel's CmHn (fuel_mechanism); parallel: threads over particles."""

    def __init__(self, section, solution, fuel, diameters, T0, shells=1, pressure=101325.0, parallel=False):
        from ...chemistry.thermo import nasa_table
        self.section, self.solution, self.fuel = section, solution, fuel
        self.par = parameters(section, fuel, pressure)
        self.par[K.HF_WATER] = (h298(solution)["H2O"] - 44.0e6) / 18.015
        idx = [solution.species_index(s) for s in EXCHANGE_SPECIES]
        self.nasa6 = np.ascontiguousarray(nasa_table(solution)[idx])
        self.W6 = np.asarray(solution.molecular_weights, float)[idx]
        self.parallel = parallel
        self.S = int(shells)
        for name, value in self.fresh(diameters, T0).items():
            setattr(self, name, value)
        self.env = np.zeros((self.n, K.N_ENV))

    def fresh(self, diameters, T0) -> dict:
        """The state arrays (mw, mf, mc, ma, V, T, out, released, heat, gas_enthalpy) of new particles
        of the fuel, of diameters (k,) [m] at T0 [K]: shells of equal thickness, the fuel's
        moisture and ash, no char."""
        d = np.atleast_1d(np.asarray(diameters, float))
        n, S = d.size, self.S
        edges = np.linspace(0.0, 1.0, S + 1)                      # shells of equal thickness
        share = edges[1:] ** 3 - edges[:-1] ** 3                  # their volume fractions
        V = np.pi / 6.0 * d[:, None] ** 3 * share[None, :]
        mass = self.section.density * V
        dry = (1.0 - self.fuel.moisture) * mass
        ma = self.fuel.ash * dry
        return {"mw": self.fuel.moisture * mass, "mf": dry - ma, "mc": np.zeros((n, S)), "ma": ma, "V": V,
                "T": np.full((n, S), float(T0)), "out": np.zeros((n, K.N_OUT)),
                "released": np.zeros((n, K.N_SPECIES)),       # kmol per particle over the run (O2 < 0)
                "heat": np.zeros((n, 3)),                     # J received: convection, radiation, external
                "gas_enthalpy": np.zeros(n)}                  # J the exchanged species carried out

    @property
    def n(self):
        return self.mw.shape[0]

    # ---------------------------------------------------------------- environment
    def set_gas(self, T, Y, P, velocity=0.0, h=0.0, T_rad=0.0, q_ext=0.0, T_fixed=0.0, rows=slice(None)):
        """The gas around particles `rows`: T [K], mass fractions Y (K,) over the mechanism's species,
        P [Pa], relative speed [m/s], a given h [W/(m2 K)] (0: Wakao & Kaguei), the radiating
        surroundings T_rad [K] (0: none), external heat q_ext [W], a prescribed T (0: none).
        Gas properties at T (mixture-averaged, chemistry/properties.py)."""
        from ...chemistry.properties import Transport
        from ...chemistry.thermo import GAS_CONSTANT, mixture_thermo
        sol = self.solution
        Y = np.asarray(Y, float)
        Wm = np.asarray(sol.molecular_weights, float)
        X = Y / Wm
        X /= X.sum()
        if not hasattr(self, "_transport"):
            self._transport = Transport(sol)
        Xt = np.maximum(X, 1e-12)                           # a pure gas: its species' D from the trace partners
        mu, lam, D = self._transport.mixture(np.array([T]), np.array([P]), (Xt / Xt.sum())[None, :])
        cp, h_mix = np.empty(1), np.empty(1)
        from ...chemistry.thermo import nasa_table
        mixture_thermo(nasa_table(sol), Wm, np.array([float(T)]), Y[None, :].copy(), cp, h_mix)
        c_total = P / (GAS_CONSTANT * T)
        rho = c_total * float(X @ Wm)
        e = self.env[rows]
        k = {s: sol.species_index(s) for s in ("O2", "H2O", "CO2")}
        e[:, K.ENV_TG], e[:, K.ENV_U], e[:, K.ENV_RHO], e[:, K.ENV_MU] = T, velocity, rho, mu[0]
        e[:, K.ENV_K] = lam[0]
        e[:, K.ENV_DO2], e[:, K.ENV_DH2O], e[:, K.ENV_DCO2] = D[0, k["O2"]], D[0, k["H2O"]], D[0, k["CO2"]]
        groups = film_groups(rho, mu[0], lam[0], cp[0], D[0, k["O2"]], D[0, k["H2O"]], D[0, k["CO2"]])
        e[:, K.ENV_PR3], e[:, K.ENV_SC3_O2], e[:, K.ENV_SC3_H2O], e[:, K.ENV_SC3_CO2] = groups
        e[:, K.ENV_CO2_O2], e[:, K.ENV_C_H2O], e[:, K.ENV_C_CO2] = (c_total * X[k["O2"]], c_total * X[k["H2O"]],
                                                                   c_total * X[k["CO2"]])
        e[:, K.ENV_QEXT], e[:, K.ENV_TRAD], e[:, K.ENV_H], e[:, K.ENV_TFIX] = q_ext, T_rad, h, T_fixed
        e[:, K.ENV_FRAD] = 1.0
        self.env[rows] = e

    # ---------------------------------------------------------------- stepping
    def advance(self, dt):
        """Advance every particle dt [s]; returns out (n, N_OUT). NumericalFailure naming the first
        particle whose step failed (a non-finite temperature, one above T_MAX, a negative mass, a
        volatile split that does not fit the species)."""
        self.par[K.T_PYR] = pyrolysis_cutoff(self.par, dt)
        burning = np.flatnonzero((self.mc.sum(axis=1) > 0.0) & (self.T.max(axis=1) > RETRY_ABOVE))
                                                             # (what a retry may need; others fail as before)
        before = [a[burning].copy() for a in (self.mw, self.mf, self.mc, self.ma, self.V, self.T)]
        args = (float(dt), self.mw, self.mf, self.mc, self.ma, self.V, self.T, self.env, self.par, self.nasa6, self.out)
        if self.parallel:
            import numba
            K.advance_parallel(*args, 4 * numba.get_num_threads())
        else:
            K.advance_serial(*args)
        failed = np.isin(self.out[burning, K.OUT_STATUS], (K.TOO_HOT, K.NONFINITE))
        if failed.any():
            self._substeps(dt, burning[failed], [a[failed] for a in before])
        self.check(dt)
        self.released += self.out[:, K.OUT_KMOL:K.OUT_KMOL + K.N_SPECIES]
        self.heat += self.out[:, [K.OUT_Q_CONV, K.OUT_Q_RAD, K.OUT_Q_EXT]]
        self.gas_enthalpy += self.out[:, K.OUT_H_GAS]
        return self.out

    SUBSTEPS = (4, 16, 64, 256)

    def _substeps(self, dt, rows, before):
        """Step `rows` again from their state `before` in n equal sub-steps (the fewest of
        SUBSTEPS that succeed), their exchanges summed into out. A nearly burnt-out char particle
        (a milligram of char and ash at 3000 K) holds too little heat for its char's burning at
        the step's start and its cooling after it to balance within one step of the bed's length
        (its time constant is milliseconds): its own shorter steps do (tested)."""
        for n in self.SUBSTEPS:
            state = [a.copy() for a in before]
            env, out, total = self.env[rows].copy(), np.zeros((rows.size, K.N_OUT)), np.zeros((rows.size, K.N_OUT))
            self.par[K.T_PYR] = pyrolysis_cutoff(self.par, dt / n)
            ok = True
            for _ in range(n):
                K.advance_serial(dt / n, *state, env, self.par, self.nasa6, out)
                total[:, :K.OUT_T_SURF] += out[:, :K.OUT_T_SURF]
                if np.any(out[:, K.OUT_STATUS] != K.OK):
                    ok = False
                    break
            self.par[K.T_PYR] = pyrolysis_cutoff(self.par, dt)
            if ok:
                for a, s in zip((self.mw, self.mf, self.mc, self.ma, self.V, self.T), state):
                    a[rows] = s
                total[:, K.OUT_T_SURF:] = out[:, K.OUT_T_SURF:]
                self.out[rows] = total
                return

    def check(self, dt):
        """NumericalFailure naming the first particle whose step of dt [s] failed (out's status)."""
        from ...core.diagnostics import NumericalFailure
        bad = np.flatnonzero(self.out[:, K.OUT_STATUS] != K.OK)
        if not bad.size:
            return
        why = {K.NONFINITE: "a non-finite temperature", K.NEGATIVE: "a negative mass or volume",
               K.SPLIT_FAILED: "volatiles that CmHn, CO, CO2 and H2O cannot carry (lower pyrolysis.co_co2)",
               K.TOO_HOT: f"a temperature above {K.T_MAX:g} K, beyond its property fits"}
        i = int(bad[0])
        status = int(self.out[i, K.OUT_STATUS])
        hint = ("; its char burns faster than its surroundings take the heat (in hot or O2-rich gas nothing "
                "in the model, no dissociation nor gas flame, holds it back): less O2, cooler gas, or more "
                "cooling" if status == K.TOO_HOT else "")
        raise NumericalFailure(f"conversion: particle {i} ({bad.size} in all) reached {why[status]} in a step "
                               f"of {dt:g} s{hint}")

    # ---------------------------------------------------------------- what the particles are now
    def diameter(self):
        return (6.0 / math.pi * self.V.sum(axis=1)) ** (1.0 / 3.0)

    def _arrays(self, state):
        """The state arrays of `state` (a `fresh` dict) or, None, the model's own."""
        return state if state is not None else {k: getattr(self, k) for k in ("mw", "mf", "mc", "ma", "T")}

    def mass(self, state=None):
        """Solid mass [kg] per particle: moisture, fuel, char, ash (of `state`, else the model's)."""
        a = self._arrays(state)
        return (a["mw"] + a["mf"] + a["mc"] + a["ma"]).sum(axis=1)

    def enthalpy(self, state=None):
        """Enthalpy [J] per particle, formation enthalpies included."""
        a = self._arrays(state)
        H = np.zeros(a["mw"].shape[0])
        K.particle_enthalpies(*(np.ascontiguousarray(a[k]) for k in ("mw", "mf", "mc", "ma", "T")), self.par, H)
        return H

    def formation(self, state=None):
        """Formation enthalpy [J] per particle: its moisture's and organic fuel's (char and ash: 0,
        the reference); what the bed's reactions turn into heat is the fall of this and the gas's."""
        a = self._arrays(state)
        return a["mw"].sum(axis=1) * self.par[K.HF_WATER] + a["mf"].sum(axis=1) * self.par[K.HF_ORG]

    def elements(self, state=None):
        """kmol of C, H, O, N per particle in the solid (the organic's fractions, char as carbon,
        moisture as H2O)."""
        a = self._arrays(state)
        o = self.fuel.organic
        mf, mc, mw = a["mf"].sum(axis=1), a["mc"].sum(axis=1), a["mw"].sum(axis=1)
        return np.column_stack([mf * o["C"] / W["C"] + mc / W["C"], mf * o["H"] / W["H"] + 2.0 * mw / 18.015,
                                mf * o["O"] / W["O"] + mw / 18.015, mf * o["N"] / W["N"]])


def exchange_elements(kmol, cmhn=(2, 4)):
    """kmol of C, H, O, N in exchange species amounts (..., 6) in kernels' order (CmHn: (m, n))."""
    o2, co, co2, h2o, n2, hc = (kmol[..., k] for k in range(6))
    m, n = cmhn
    return np.stack([co + co2 + m * hc, 2.0 * h2o + n * hc, 2.0 * o2 + co + 2.0 * co2 + h2o, 2.0 * n2], axis=-1)
