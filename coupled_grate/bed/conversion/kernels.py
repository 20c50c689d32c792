"""The conversion step of a population of particles, compiled: every particle advances dt in its
environment, independently (serial, or threaded over particles: the same bits either way).

State (struct of arrays, (n, S): S radial shells, S = 1 a thermally thin particle): masses of
moisture mw, organic fuel mf, char mc, ash ma [kg], shell volume V [m3], temperature T [K]. The
enthalpy of a shell is that of its contents with their formation enthalpies (solid.py), so every
heat of reaction follows from the energy balance.

One step, by operator splitting (each part conserves mass, elements and energy exactly):
1. char at its front (dissertation Eq. 3-14 to 3-16), at the step's start state (the state
   o2_conductances gives the bed's gas, so the char takes exactly the O2 the gas counted): O2 at
   G C_O2, 1/G the film over the particle's surface, the ash layer between the surface and the
   front (the outer surface of the outermost shell with char) and the reaction k_r = A T exp(-T_a/T)
   over the front in series; the products CO/CO2 = 2500 exp(-6240/T) (Arthur 1951), so
   alpha = (r + 2) / (2 (r + 1)) kmol O2 per kmol C; CO2 gasification C + CO2 -> 2 CO likewise
   (optional); the shell shrinks with its char (shrinking sphere) or keeps its volume while the
   char burns (constant size);
2. pyrolysis in each shell at its temperature: competing first-order reactions integrated exactly
   over the step, m_f(t + dt) = m_f exp(-(k_g + k_t + k_c) dt), the consumed mass shared k_i / sum;
   tar on its way out cracks for its residence time tau (tar -> gas, tar -> char); char is carbon,
   and where the kinetics ask for more char than the carbon the volatiles' hydrogen and oxygen
   leave (fuel.py's char_max: at low temperatures, where the char channel dominates and its
   "char" is partly pyrolysed wood) the excess leaves as volatiles; the volatiles' elements (the
   organic's less the char's carbon) leave as CmHn, CO, CO2, H2O, N2 (fuel.py's split, one 3 x 3
   inverse) at the shell's temperature; the shell shrinks by (1 - s) of the consumed fuel's
   volume (s: the pyrolysis shrinkage factor);
3. evaporation below the boiling point at the surface (Eq. 3-7): A h_m (C_sat(T) - C_H2O), from
   the outer shell (inner shells dry by boiling: their vapour below it is taken to stay in the pores);
4. heat: conduction between shells (spherical shell conductances) and the surface exchange
   h A (T_g - T_s) + eps sigma A (T_rad^4 - T_s^4) + q_ext (radiation linearised about the last
   surface temperature), by backward Euler on the tridiagonal system of the shells' temperatures,
   the reactions' heat a source in it (for S = 1: the temperature after the reactions, then the
   exact integral of the linear exchange over the particle's C(T)); the fluxes at that solution
   update each shell's enthalpy exactly, and T follows from the enthalpy by Newton;
5. boiling (Eq. 3-8, 3-9 as an enthalpy method): a wet shell whose enthalpy passes that of its
   contents at the boiling point evaporates the excess as vapour at T_boil and stays there.
Released species (O2 negative: consumed) and heats are summed per particle in `out`.

The helpers are inlined and index the (n, S) arrays by particle, and each block of particles has
its own scratch rows: a view made per particle costs reference counting that took most of the
step's time (measured: 270 ns of 900 per particle before any physics).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from ...chemistry.thermo import GAS_CONSTANT
from ..continuum.thomas import solve_tridiagonal
from .solid import SIGMA, shell_conductivity, shell_enthalpy, shell_temperature
from .transfer import film_coefficients, saturation_concentration

# species of the exchange with the gas, in this order (nasa6, W6)
O2, CO, CO2, H2O, N2, CMHN = range(6)
N_SPECIES = 6

# par: the model's constants
(A_G, A_T, A_C, E_G, E_T, E_C, TAR_TAU, A_TG, E_TG, A_TC, E_TC, W_C, W_H, W_O, W_N) = range(15)
SPLIT = 15                           # 9 entries: the inverse of fuel.py's 3 x 3 element matrix (z, x, w)
(R_VOL, CM, CN, HF_WATER, HF_ORG, K_FUEL, K_CHAR, EPS, RHO_ORG, RHO_ASH, SHRINK, CHAR_CONST,
 KR_A, KR_B, KR_TA, KG_A, KG_B, KG_TA, GASIFY, RC_A, RC_TA, T_BOIL, CHAR_MAX, CP_ORG, T_PYR, ASH_DIFF) = range(24, 50)
N_PAR = 50                          # T_PYR: below it every pyrolysis rate x dt < exp(-36) (set per step);
                                    # ASH_DIFF: D_eff / D of a gas in the ash layer

# env (n, N_ENV): the particle's surroundings
(ENV_TG, ENV_U, ENV_RHO, ENV_MU, ENV_K, ENV_PR3, ENV_DO2, ENV_DH2O, ENV_DCO2, ENV_CO2_O2, ENV_C_H2O,
 ENV_C_CO2, ENV_QEXT, ENV_TRAD, ENV_H, ENV_TFIX, ENV_SC3_O2, ENV_SC3_H2O, ENV_SC3_CO2, ENV_FRAD) = range(20)
N_ENV = 20                           # PR3, SC3_*: Pr^(1/3) and Sc^(1/3) (transfer.film_groups); FRAD: the
                                     # share of the surface that radiates with T_rad (a bed's top particle: 1/2);
                                     # H: a given h (> 0), else the film's (Wakao & Kaguei)

# out (n, N_OUT): per particle and step
OUT_KMOL = 0                         # 6 entries: kmol released per species (O2 < 0)
OUT_GAS, OUT_TAR, OUT_Q_CONV, OUT_Q_RAD, OUT_Q_EXT, OUT_H_GAS, OUT_T_SURF, OUT_STATUS = range(6, 14)
N_OUT = 14
OK, NONFINITE, NEGATIVE, SPLIT_FAILED, TOO_HOT = 0, 1, 2, 3, 4
T_MAX = 3500.0                       # K: the top of the property fits (solid.py's, the species' NASA7)
N_WORK = 9


@njit(cache=True, inline="always")
def _species_h(nasa6, T, k):
    """Molar enthalpy [J/kmol] of exchange species k at T (NASA7, thermo.py's polynomial)."""
    o = 1 if T > nasa6[k, 0] else 8
    return GAS_CONSTANT * (T * (nasa6[k, o] + T * (nasa6[k, o + 1] / 2.0 + T * (nasa6[k, o + 2] / 3.0 + T * (
        nasa6[k, o + 3] / 4.0 + T * nasa6[k, o + 4] / 5.0)))) + nasa6[k, o + 5])


@njit(cache=True, inline="always")
def _release_volatiles(i, dm_org, dm_char, T, par, nasa6, out):
    """Release the volatiles of dm_org [kg] of organic that left dm_char [kg] of char: adds their
    kmol to out[i, :6]; returns their enthalpy [J] at T, or NaN when the split goes negative."""
    C = (dm_org * par[W_C] - dm_char) / 12.011
    H = dm_org * par[W_H] / 1.008
    O = dm_org * par[W_O] / 15.999
    z = par[SPLIT] * C + par[SPLIT + 1] * H + par[SPLIT + 2] * O
    x = par[SPLIT + 3] * C + par[SPLIT + 4] * H + par[SPLIT + 5] * O
    w = par[SPLIT + 6] * C + par[SPLIT + 7] * H + par[SPLIT + 8] * O
    scale = 1e-12 * (C + H + O)
    if z < -scale or x < -scale or w < -scale:
        return math.nan
    z, x, w = max(z, 0.0), max(x, 0.0), max(w, 0.0)
    v = 0.5 * dm_org * par[W_N] / 14.007
    out[i, CMHN] += z
    out[i, CO] += par[R_VOL] * x
    out[i, CO2] += x
    out[i, H2O] += w
    out[i, N2] += v
    return (z * _species_h(nasa6, T, CMHN) + par[R_VOL] * x * _species_h(nasa6, T, CO)
            + x * _species_h(nasa6, T, CO2) + w * _species_h(nasa6, T, H2O) + v * _species_h(nasa6, T, N2))


@njit(cache=True, inline="always")
def _pyrolysis(i, S, mf, mc, V, T, H, dt, par, nasa6, out):
    """Step 2 for particle i; returns the tar released [kg] (the gas is out's diagnostic). Fuel
    that would be left at round-off (1e-14 of the shell's fuel and char) is taken whole, so an
    exponential tail never runs into denormal numbers."""
    tar_out = 0.0
    for s in range(S):
        Ts = T[i, s]
        if mf[i, s] <= 0.0 or Ts < par[T_PYR]:
            continue
        inv = 1.0 / Ts
        kg = par[A_G] * math.exp(-par[E_G] * inv)
        kt = par[A_T] * math.exp(-par[E_T] * inv)
        kc = par[A_C] * math.exp(-par[E_C] * inv)
        k = kg + kt + kc
        if k * dt < 1e-300:
            continue
        m = mf[i, s]
        left = m * math.exp(-k * dt)
        dm = m if left < 1e-14 * (m + mc[i, s]) else m * -math.expm1(-k * dt)   # round-off left: all
        gas, tar, char = dm * kg / k, dm * kt / k, dm * kc / k
        if par[TAR_TAU] > 0.0 and tar > 0.0:
            k2g = par[A_TG] * math.exp(-par[E_TG] * inv)
            k2c = par[A_TC] * math.exp(-par[E_TC] * inv)
            k2 = k2g + k2c
            cracked = tar * -math.expm1(-k2 * par[TAR_TAU])
            tar -= cracked
            gas += cracked * k2g / k2
            char += cracked * k2c / k2
        if char > par[CHAR_MAX] * dm:                        # more char than carbon the volatiles leave:
            gas += char - par[CHAR_MAX] * dm                 # its hydrogen and oxygen leave with them
            char = par[CHAR_MAX] * dm
        h = _release_volatiles(i, dm, char, Ts, par, nasa6, out)
        if not h == h:
            out[i, OUT_STATUS] = SPLIT_FAILED
            return tar_out
        mf[i, s] = m - dm
        mc[i, s] += char
        H[s] -= h
        out[i, OUT_H_GAS] += h
        V[i, s] -= (1.0 - par[SHRINK]) * dm / par[RHO_ORG]
        out[i, OUT_GAS] += gas
        tar_out += tar
    return tar_out


@njit(cache=True, inline="always")
def _char_front(i, S, mc, V):
    """(k, r_c, r_s): the outermost shell with char (k = -1 if the particle holds none), the
    radius of its outer surface (the char front) and the particle's [m]."""
    k = S - 1
    while k >= 0 and mc[i, k] <= 0.0:
        k -= 1
    inside = 0.0
    total = 0.0
    for s in range(S):
        total += V[i, s]
        if s <= k:
            inside += V[i, s]
    return k, np.cbrt(3.0 * inside / (4.0 * math.pi)), np.cbrt(3.0 * total / (4.0 * math.pi))


@njit(cache=True, inline="always")
def _surface_reaction(r_c, r_s, k_rate, h_m, D, par):
    """G [m3/s]: a gas's uptake by the char front is G C (C its concentration in the gas), the
    film over the particle's surface, the ash layer between it and the front (the shrinking core:
    (r_s - r_c) / (4 pi D_eff r_s r_c), D_eff = ASH_DIFF D) and the reaction over the front's area
    (rate constant k_rate [m/s]) in series (Eq. 3-16 with the ash layer's resistance)."""
    R = 1.0 / (h_m * 4.0 * math.pi * r_s * r_s) + 1.0 / (k_rate * 4.0 * math.pi * r_c * r_c)
    if r_s > r_c:
        R += (r_s - r_c) / (4.0 * math.pi * par[ASH_DIFF] * D * r_s * r_c)
    return 1.0 / R


@njit(cache=True, inline="always")
def _o2_conductance(r_c, r_s, T_c, h_o2, D_o2, par):
    """(G [m3/s], alpha [kmol O2 per kmol C]): the char's O2 uptake is G C_O2 (_surface_reaction
    with k_r at the front's temperature T_c; alpha from Eq. 3-14, 3-15)."""
    kr = par[KR_A] * T_c ** par[KR_B] * math.exp(-par[KR_TA] / T_c)
    r = par[RC_A] * math.exp(-par[RC_TA] / T_c)
    return _surface_reaction(r_c, r_s, kr, h_o2, D_o2, par), (r + 2.0) / (2.0 * (r + 1.0))


@njit(cache=True, inline="always")
def _diameter(i, S, V):
    """Particle i's diameter [m], from its shells' volumes."""
    total = 0.0
    for s in range(S):
        total += V[i, s]
    return np.cbrt(6.0 * total / math.pi)


@njit(cache=True, inline="always")
def _films(i, d, env):
    """(h [W/(m2 K)], h_m of O2, H2O, CO2 [m/s]) of particle i of diameter d [m] in its environment
    (Wakao & Kaguei; a given h > 0 in env replaces the first)."""
    h, hm_o2, hm_h2o, hm_co2 = film_coefficients(
        d, env[i, ENV_U], env[i, ENV_RHO], env[i, ENV_MU], env[i, ENV_K], env[i, ENV_PR3], env[i, ENV_SC3_O2],
        env[i, ENV_SC3_H2O], env[i, ENV_SC3_CO2], env[i, ENV_DO2], env[i, ENV_DH2O], env[i, ENV_DCO2])
    return (env[i, ENV_H] if env[i, ENV_H] > 0.0 else h), hm_o2, hm_h2o, hm_co2


@njit(cache=True)
def o2_conductances(mc, V, T, env, par, out):
    """Each particle's char O2 uptake G [m3/s] and alpha into out (n, 2), at its state and
    environment (the bed's gas solves its O2 with them: the char takes no more than the gas has)."""
    n, S = mc.shape
    for i in range(n):
        k, r_c, r_s = _char_front(i, S, mc, V)
        out[i, 0], out[i, 1] = 0.0, 0.5
        if k < 0:
            continue
        hm_o2 = _films(i, _diameter(i, S, V), env)[1]              # as the particle's step takes it
        out[i, 0], out[i, 1] = _o2_conductance(r_c, r_s, T[i, k], hm_o2, env[i, ENV_DO2], par)


@njit(cache=True)
def h2o_conductances(mw, V, T, env, par, dt, out):
    """Each particle's Eq. 3-7 evaporation conductance A h_m [m3/s] and C_sat [kmol/m3] at its
    outer shell into out (n, 2): the bed's gas solves its vapour with them (evaporating into the gas
    it saturates, not into the gas of the last step); 0 for a dry or boiling outer shell. A shell
    that would dry within dt [s] even into dry gas has its conductance cut to what it holds
    (m_w / (18 C_sat dt)): the gas then counts no more vapour from it than it gives (the step
    evaporates min(A h_m (C_sat - C) dt, m_w / 18)), and no particle condenses more than the gas
    carries."""
    n, S = mw.shape
    for i in range(n):
        out[i, 0], out[i, 1] = 0.0, 0.0
        if mw[i, S - 1] <= 0.0 or T[i, S - 1] >= par[T_BOIL]:
            continue
        d = _diameter(i, S, V)
        hm = _films(i, d, env)[2]
        c_sat = saturation_concentration(T[i, S - 1])
        out[i, 0] = min(math.pi * d * d * hm, mw[i, S - 1] / (18.015 * c_sat * dt))
        out[i, 1] = c_sat


@njit(cache=True)
def particle_enthalpies(mw, mf, mc, ma, T, par, out):
    """Each particle's enthalpy [J] into out (n,): its shells' (formation enthalpies included)."""
    n, S = T.shape
    hw, ho, cp = par[HF_WATER], par[HF_ORG], par[CP_ORG]
    for i in range(n):
        H = 0.0
        for s in range(S):
            H += shell_enthalpy(mw[i, s], mf[i, s], mc[i, s], ma[i, s], T[i, s], hw, ho, cp)[0]
        out[i] = H


@njit(cache=True, inline="always")
def _outer_layer(i, S, mw, mf, mc, ma, T, par):
    """(k, C): the particle's outer layer, shells k..S-1, the fewest from the surface that hold 1/S
    of its heat capacity, and their capacity C [J/K] (the outer shell alone while it holds its
    share; with a burnt-out shell of ash outside, the shells under it that its implicit conduction
    ties to it)."""
    hw, ho, cp = par[HF_WATER], par[HF_ORG], par[CP_ORG]
    total = 0.0
    for s in range(S):
        total += shell_enthalpy(mw[i, s], mf[i, s], mc[i, s], ma[i, s], T[i, s], hw, ho, cp)[1]
    C = 0.0
    k = S - 1
    while k >= 0:
        C += shell_enthalpy(mw[i, k], mf[i, k], mc[i, k], ma[i, k], T[i, k], hw, ho, cp)[1]
        if C >= total / S:
            break
        k -= 1
    return max(k, 0), C


@njit(cache=True)
def outer_shell(mw, mf, mc, ma, T, par, k_out, C_out):
    """Each particle's surface as its neighbours see it: the outer shell's conductivity k_out
    [W/(m K)], and the heat capacity C_out [J/K] of its outer layer (_outer_layer)."""
    n, S = T.shape
    for i in range(n):
        s = S - 1
        k_out[i] = shell_conductivity(mw[i, s], mf[i, s], mc[i, s], ma[i, s], T[i, s], par[K_FUEL], par[K_CHAR])
        C_out[i] = _outer_layer(i, S, mw, mf, mc, ma, T, par)[1]


@njit(cache=True)
def take_heat(mw, mf, mc, ma, V, T, par, dq, out):
    """Give each particle's outer layer (_outer_layer) dq [J] more, shared by its shells' heat
    capacities (the bed gas's response to the step: bedgas.py), their temperatures from their
    enthalpies; the convection and the surface temperature in out follow. A wet shell taken past
    the boiling point boils the excess at the next step (step 5)."""
    n, S = T.shape
    hw, ho, cp = par[HF_WATER], par[HF_ORG], par[CP_ORG]
    for i in range(n):
        if dq[i] == 0.0:
            continue
        k, C = _outer_layer(i, S, mw, mf, mc, ma, T, par)
        T_old = T[i, S - 1]
        for s in range(k, S):
            H, c = shell_enthalpy(mw[i, s], mf[i, s], mc[i, s], ma[i, s], T[i, s], hw, ho, cp)
            T[i, s] = shell_temperature(H + dq[i] * c / C, mw[i, s], mf[i, s], mc[i, s], ma[i, s], T[i, s], hw, ho, cp)
        out[i, OUT_T_SURF] += T[i, S - 1] - T_old
        out[i, OUT_Q_CONV] += dq[i]
        _check(i, S, mw, mf, mc, V, T, out)


@njit(cache=True)
def film_heat(V, env, out):
    """Each particle's convective conductance h A [W/K] into out (n,): Wakao & Kaguei at its
    diameter in its environment (or the environment's given h)."""
    n, S = V.shape
    for i in range(n):
        d = _diameter(i, S, V)
        out[i] = _films(i, d, env)[0] * math.pi * d * d


@njit(cache=True, inline="always")
def _char_surface(i, S, mf, mc, ma, V, T, H, h_o2, h_co2, D_o2, D_co2, C_o2, C_co2, dt, par, nasa6, out):
    """Step 1 for particle i: the char front is the outer surface of the outermost shell with char,
    under the ash layer of the shells burnt out around it (_surface_reaction), at that shell's
    temperature; the film coefficients are the particle's."""
    k, r_c, r_s = _char_front(i, S, mc, V)
    if k < 0:
        return
    T_c = T[i, k]
    g_o2, alpha = _o2_conductance(r_c, r_s, T_c, h_o2, D_o2, par)
    n_o2 = g_o2 * C_o2 * dt if C_o2 > 0.0 else 0.0
    n_co2 = 0.0
    if par[GASIFY] > 0.0 and C_co2 > 0.0:
        kg = par[KG_A] * T_c ** par[KG_B] * math.exp(-par[KG_TA] / T_c)
        n_co2 = _surface_reaction(r_c, r_s, kg, h_co2, D_co2, par) * C_co2 * dt
    n_c = n_o2 / alpha + n_co2                               # kmol C
    if n_c <= 0.0:
        return
    have = mc[i, k] / 12.011
    if n_c > have:                                           # the char runs out within the step
        n_o2 *= have / n_c
        n_co2 *= have / n_c
        n_c = have
    co = 2.0 * (1.0 - alpha) * n_o2 / alpha + 2.0 * n_co2
    co2 = (2.0 * alpha - 1.0) * n_o2 / alpha - n_co2
    T_s = T[i, S - 1]                                          # they cross the surface at its temperature
    dH = (co * _species_h(nasa6, T_s, CO) + co2 * _species_h(nasa6, T_s, CO2)
          - n_o2 * _species_h(nasa6, T_s, O2))               # products out less the O2 (CO2) in
    H[k] -= dH
    out[i, OUT_H_GAS] += dH
    out[i, O2] -= n_o2
    out[i, CO] += co
    out[i, CO2] += co2
    dm = n_c * 12.011
    if par[CHAR_CONST] == 0.0:                                # shrinking sphere: the char's volume goes
        rest = V[i, k] - mf[i, k] / par[RHO_ORG] - ma[i, k] / par[RHO_ASH]
        if rest > 0.0:
            V[i, k] -= rest * dm / mc[i, k]
    mc[i, k] -= dm
    if mc[i, k] <= 1e-14 * (mc[i, k] + dm):                   # round-off of the last bit of char
        mc[i, k] = 0.0
    if mc[i, k] == 0.0 and mf[i, k] == 0.0:                   # the shell's ash: at the ash density
        V[i, k] = ma[i, k] / par[RHO_ASH]


@njit(cache=True, inline="always")
def _geometry(i, S, V, radius, node):
    """Outer radii of particle i's shells and the radius of each shell's volume midpoint [m]."""
    inner3 = 0.0
    total = 0.0
    for s in range(S):
        total += V[i, s]
        outer3 = 3.0 * total / (4.0 * math.pi)
        node[s] = np.cbrt(0.5 * (inner3 + outer3))
        radius[s] = np.cbrt(outer3)
        inner3 = outer3


@njit(cache=True, inline="always")
def _lumped_exchange(mw, mf, mc, ma, T0, b, T_eq, dt, cp_org):
    """T [K] after dt [s] of a lumped particle exchanging b (T_eq - T) [W] with its heat capacity
    C(T) = c0 + c1 T + c2 T^2 (solid.py's, exactly): the separable integral
        -[d0 ln(u1/u0) + d1 (u1 - u0) + d2 (u1^2 - u0^2) / 2] = b dt,   u = T_eq - T,
    C written about T_eq as d0 + d1 u + d2 u^2, solved for u1 by Newton."""
    c0 = mw * 4184.0 + mf * (cp_org if cp_org > 0.0 else 1500.0) + mc * 420.0 + ma * (754.0 - 0.586 * 273.15)
    c1 = (0.0 if cp_org > 0.0 else mf) + mc * 2.09 + ma * 0.586
    c2 = mc * 6.85e-4
    u0 = T_eq - T0
    if u0 == 0.0 or b <= 0.0:
        return T0
    d0 = c0 + T_eq * (c1 + c2 * T_eq)
    d1 = -(c1 + 2.0 * c2 * T_eq)
    d2 = c2
    u = u0 * math.exp(-b * dt / (c0 + T0 * (c1 + c2 * T0)))
    for _ in range(60):
        F = d0 * math.log(u / u0) + d1 * (u - u0) + 0.5 * d2 * (u * u - u0 * u0) + b * dt
        dF = d0 / u + d1 + d2 * u
        step = F / dF
        new = u - step
        if new / u0 <= 0.0:                                  # stay on u0's side of T_eq
            new = 0.5 * u
        u = new
        if abs(step) <= 1e-15 * abs(u0):
            break
    return T_eq - u


@njit(cache=True, inline="always")
def _lumped_heat(mw, mf, mc, ma, T0, a0, b, dt, cp_org, hw, ho):
    """The heat [J] a lumped particle at T0 [K] receives over dt [s] from an exchange a0 - b (T - T0)
    [W]: exactly over its C(T) (_lumped_exchange), or, where b dt / C < 1e-6 (no film, no
    radiation: a nearly constant flux), a0 dt (1 - b dt / 2C) (the series' error below 1e-12)."""
    H0, C0 = shell_enthalpy(mw, mf, mc, ma, T0, hw, ho, cp_org)
    x = b * dt / C0
    if x < 1e-6:
        return a0 * dt * (1.0 - 0.5 * x)
    T1 = _lumped_exchange(mw, mf, mc, ma, T0, b, T0 + a0 / b, dt, cp_org)
    return shell_enthalpy(mw, mf, mc, ma, T1, hw, ho, cp_org)[0] - H0


@njit(cache=True)
def advance_block(first, last, dt, mw, mf, mc, ma, V, T, env, par, nasa6, out):
    """Particles first..last-1 one step each (steps 1-5 of the module docstring), filling out[i].
    One call for the whole block: a per-particle call cost more than its physics (numba's entry
    into a long function, measured at 250 ns)."""
    S = mw.shape[1]
    w = np.empty((N_WORK, S))
    H, C, radius, node, lo, di, up, rhs, gc = w[0], w[1], w[2], w[3], w[4], w[5], w[6], w[7], w[8]
    for i in range(first, last):
        for k in range(N_OUT):
            out[i, k] = 0.0
        hw, ho, cp = par[HF_WATER], par[HF_ORG], par[CP_ORG]
        for s in range(S):
            H[s] = shell_enthalpy(mw[i, s], mf[i, s], mc[i, s], ma[i, s], T[i, s], hw, ho, cp)[0]
        d = _diameter(i, S, V)
        area = math.pi * d * d
        h, hm_o2, hm_h2o, hm_co2 = _films(i, d, env)
        # 1-3: reactions at the step's start temperatures; the char first, on the start state that
        # o2_conductances gave the bed's gas (so it takes exactly the O2 the gas counted)
        _char_surface(i, S, mf, mc, ma, V, T, H, hm_o2, hm_co2, env[i, ENV_DO2], env[i, ENV_DCO2], env[i, ENV_CO2_O2],
                      env[i, ENV_C_CO2], dt, par, nasa6, out)
        out[i, OUT_TAR] = _pyrolysis(i, S, mf, mc, V, T, H, dt, par, nasa6, out)
        if out[i, OUT_STATUS] != OK:
            continue
        k = S - 1                                                # Eq. 3-7: the outer shell's moisture only
        if mw[i, k] > 0.0 and T[i, k] < par[T_BOIL]:
            n = area * hm_h2o * (saturation_concentration(T[i, k]) - env[i, ENV_C_H2O]) * dt
            n = min(n, mw[i, k] / 18.015)
            if n != 0.0:
                mw[i, k] -= n * 18.015
                if mw[i, k] < 1e-14 * (mw[i, k] + n * 18.015):
                    mw[i, k] = 0.0
                hv = n * _species_h(nasa6, T[i, k], H2O)
                H[k] -= hv
                out[i, OUT_H_GAS] += hv
                out[i, H2O] += n
        if S == 1:                                               # the reactions' heat, at constant enthalpy
            T[i, 0] = shell_temperature(H[0], mw[i, 0], mf[i, 0], mc[i, 0], ma[i, 0], T[i, 0], hw, ho, cp)
        _geometry(i, S, V, radius, node)
        d = 2.0 * radius[S - 1]
        area = math.pi * d * d
        # 4: heat
        if env[i, ENV_TFIX] > 0.0:                                    # a prescribed temperature (TGA)
            for s in range(S):
                Hs = shell_enthalpy(mw[i, s], mf[i, s], mc[i, s], ma[i, s], env[i, ENV_TFIX], hw, ho, cp)[0]
                out[i, OUT_Q_EXT] += Hs - H[s]
                H[s] = Hs
                T[i, s] = env[i, ENV_TFIX]
            out[i, OUT_T_SURF] = env[i, ENV_TFIX]
            _check(i, S, mw, mf, mc, V, T, out)
            continue
        Tb = par[T_BOIL]
        T_surf = T[i, S - 1]
        if mw[i, S - 1] > 0.0 and T_surf > Tb:                  # a wet outer shell past boiling (an enthalpy
            T_surf = Tb                                          # taken in after its step) is held at T_b below
        eps = par[EPS] if env[i, ENV_TRAD] > 0.0 else 0.0
        hA, esA = h * area, eps * SIGMA * area * env[i, ENV_FRAD]
        Tr2, Ts2 = env[i, ENV_TRAD] * env[i, ENV_TRAD], T_surf * T_surf
        a0 = hA * (env[i, ENV_TG] - T_surf) + esA * (Tr2 * Tr2 - Ts2 * Ts2) + env[i, ENV_QEXT]
        b = hA + 4.0 * esA * Ts2 * T_surf
        if S == 1:
            boiling = mw[i, 0] > 0.0 and T[i, 0] >= Tb * (1.0 - 1e-12)
            a_b = a0 - b * (Tb - T_surf)                         # the exchange at T_b
            if boiling and a_b > 0.0:                            # at T_b while it boils (Eq. 3-8, 3-9)
                hv = _species_h(nasa6, Tb, H2O) / 18.015
                need = mw[i, 0] * (hv - (hw + 4184.0 * (Tb - 298.15)))
                q = a_b * dt
                if q > need:                                     # dry within the step: then it heats
                    q = need + _lumped_heat(0.0, mf[i, 0], mc[i, 0], ma[i, 0], Tb, a_b, b, dt - need / a_b, cp, hw, ho)
            else:
                q = _lumped_heat(mw[i, 0], mf[i, 0], mc[i, 0], ma[i, 0], T_surf, a0, b, dt, cp, hw, ho)
            rhs[0] = q
            out[i, OUT_T_SURF] = math.nan                               # = T, set below
        else:
            for s in range(S):                                   # the reactions' heat a source of the solve
                h_old, C[s] = shell_enthalpy(mw[i, s], mf[i, s], mc[i, s], ma[i, s], T[i, s], hw, ho, cp)
                lo[s] = 0.0
                up[s] = 0.0
                di[s] = C[s] / dt
                rhs[s] = (C[s] * T[i, s] + H[s] - h_old) / dt
            for s in range(S):                                   # conductivities, into gc for now
                gc[s] = shell_conductivity(mw[i, s], mf[i, s], mc[i, s], ma[i, s], T[i, s], par[K_FUEL], par[K_CHAR])
            k_out = gc[S - 1]
            kn = gc[0]
            for s in range(S - 1):
                ks, kn = kn, gc[s + 1]
                g = 4.0 * math.pi / ((1.0 / node[s] - 1.0 / radius[s]) / ks + (1.0 / radius[s] - 1.0 / node[s + 1]) / kn)
                gc[s] = g
                up[s] = -g
                lo[s + 1] = -g
                di[s] += g
                di[s + 1] += g
            g_in = 4.0 * math.pi * k_out / (1.0 / node[S - 1] - 1.0 / radius[S - 1])
            g_eff = g_in * b / (g_in + b)                        # the outer node to the surroundings [W/K]
            source = g_in * (a0 + b * T_surf) / (g_in + b)      # g_eff T_eq, T_eq = T_surf + a0 / b (b = 0 too)
            di[S - 1] += g_eff
            rhs[S - 1] += source
            for s in range(S):                                   # a boiling shell is held at T_b in the solve
                if mw[i, s] > 0.0 and T[i, s] >= Tb * (1.0 - 1e-12):
                    di[s], lo[s], up[s], rhs[s] = 1.0, 0.0, 0.0, Tb
            solve_tridiagonal(lo, di, up, rhs, C, node)           # C: the new T (node: scratch)
            for s in range(S):                                   # the fluxes at that solution, conservatively
                rhs[s] = 0.0
            for s in range(S - 1):
                flow = gc[s] * (C[s + 1] - C[s]) * dt
                rhs[s] += flow
                rhs[s + 1] -= flow
            q = (source - g_eff * C[S - 1]) * dt
            rhs[S - 1] += q
            out[i, OUT_T_SURF] = C[S - 1] + q / dt / g_in                # the surface, behind the outer node's film
        out[i, OUT_Q_CONV], out[i, OUT_Q_RAD], out[i, OUT_Q_EXT] = _split_exchange(q, hA, esA, env[i, ENV_TG], env[i, ENV_TRAD], T_surf,
                                                                     env[i, ENV_QEXT], dt)
        for s in range(S):
            H[s] += rhs[s]
        # temperature from enthalpy (Newton from the linear solution); 5: boiling
        for s in range(S):
            Ts = shell_temperature(H[s], mw[i, s], mf[i, s], mc[i, s], ma[i, s], C[s] if S > 1 else T[i, s], hw, ho, cp)
            if mw[i, s] > 0.0 and Ts > Tb:
                Hb = shell_enthalpy(mw[i, s], mf[i, s], mc[i, s], ma[i, s], Tb, hw, ho, cp)[0]
                hv = _species_h(nasa6, Tb, H2O) / 18.015
                hl = hw + 4184.0 * (Tb - 298.15)
                dm = min(mw[i, s], (H[s] - Hb) / (hv - hl))
                mw[i, s] -= dm
                if mw[i, s] < 1e-14 * (mw[i, s] + dm):
                    mw[i, s] = 0.0
                H[s] -= dm * hv
                out[i, OUT_H_GAS] += dm * hv
                out[i, H2O] += dm / 18.015
                Ts = Tb if mw[i, s] > 0.0 else shell_temperature(H[s], mw[i, s], mf[i, s], mc[i, s], ma[i, s], Tb, hw, ho, cp)
            T[i, s] = Ts
        if S == 1:
            out[i, OUT_T_SURF] = T[i, 0]
        _check(i, S, mw, mf, mc, V, T, out)


@njit(cache=True, inline="always")
def _split_exchange(q, hA, esA, T_g, T_rad, T_s0, q_ext, dt):
    """The step's surface exchange q [J] in its parts: convection, radiation, external, at the one
    mean surface temperature that makes the linearised exchange a0 - b (T_s - T_s0) add up to q."""
    b = hA + 4.0 * esA * T_s0 ** 3
    if b <= 0.0:
        return 0.0, 0.0, q_ext * dt
    a0 = hA * (T_g - T_s0) + esA * (T_rad ** 4 - T_s0 ** 4) + q_ext
    dTs = (a0 - q / dt) / b
    return (hA * (T_g - T_s0 - dTs) * dt, esA * (T_rad ** 4 - T_s0 ** 4 - 4.0 * T_s0 ** 3 * dTs) * dt,
            q_ext * dt)


@njit(cache=True, inline="always")
def _check(i, S, mw, mf, mc, V, T, out):
    for s in range(S):
        if not T[i, s] == T[i, s]:
            out[i, OUT_STATUS] = NONFINITE
        elif T[i, s] > T_MAX:
            out[i, OUT_STATUS] = TOO_HOT
        elif mw[i, s] < 0.0 or mf[i, s] < 0.0 or mc[i, s] < 0.0 or not V[i, s] > 0.0:
            out[i, OUT_STATUS] = NEGATIVE


@njit(cache=True, parallel=True)
def advance_parallel(dt, mw, mf, mc, ma, V, T, env, par, nasa6, out, blocks):
    """All particles in `blocks` contiguous blocks, threaded (each particle alone: the same bits as serial)."""
    n = mw.shape[0]
    for b in prange(blocks):
        advance_block(b * n // blocks, (b + 1) * n // blocks, dt, mw, mf, mc, ma, V, T, env, par, nasa6, out)


@njit(cache=True)
def advance_serial(dt, mw, mf, mc, ma, V, T, env, par, nasa6, out):
    advance_block(0, mw.shape[0], dt, mw, mf, mc, ma, V, T, env, par, nasa6, out)
