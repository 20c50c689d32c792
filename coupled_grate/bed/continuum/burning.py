"""Conversion on the continuum bed ([bed.conversion] with a [fuel]): each element is a packet of
particles of the fed size (state.py holds and moves its contents), stepped as one mean particle
with the packet's weight by the packed-bed step of bed/conversion (packed.py), every `dt` of the
conversion (a whole number of the mechanics' steps).

Per element the sub-models are the particle's of bed/conversion: drying (Eq. 3-7 to 3-9),
pyrolysis, char burnout (Eq. 3-14 to 3-16) with the film and ash-layer resistances, and the gas of
the element's cell (bedgas.py: the element grid is the gas's, columns along the grate, cells up
through the layers) for its films, O2 and vapour. The particle is lumped (one temperature), even
where the DEM takes radial shells (a thermally thick pellet, Bi > 0.1 at 1200 K): an element is
the mixture of the packets that the feed, the vibration and every restacking of a shrinking column
bring together, and the mean of their shells, shell by shell, is no particle (a burnt particle's
outer shell is a film of ash, a fresh one's its largest shell of fuel; their mean put a cold fuel
shell under a 2200 K char shell, whose next step ran away to 3300 K). The lumped mean of a mixture
is one. Its cost is the thick particle's lag: on the burning DEM lab grate lumped pellets burn
12 % more by 150 s than 5 to 20 shells (benchmarks/burning_grate.py shells). What differs from the DEM
is also where heat comes from:
- between elements (and to a grate at bed.conversion.wall_temperature, from the bottom layer):
  conduction through the packing, G = k_eff A / L between neighbouring element centres (A: the
  face the two share: across a column face the lower fill's height, on a layer face the part an
  element thinner than a particle covers, fill dy / d), k_eff the
  packed bed's effective conductivity: Zehner & Schlünder's (1970) stagnant bed of spheres, with
  the solid's conductivity the outer shells' (their char's pore radiation in it), plus radiation
  across the pores as between gray surfaces a particle diameter d apart,
  k_rad = sigma eps / (2 - eps) d (T_a + T_b)(T_a^2 + T_b^2) (the secant of 4 sigma T^3: exact
  for T^4). Explicit and limited by the two-body mean factor as bedheat.py's pairs, and given to
  each packet's outer layer before its conversion step (kernels.take_heat: its shells'
  temperatures from their enthalpies), so that the new temperatures are weighted means of the
  old at any step. (As a constant source in the particle's step, as the DEM's pairs are, a hot
  char-burning packet's thin ash shell could not pass on what its neighbours draw.)
- the furnace: the surface layer one fed diameter d deep takes the column's incident flux q dx W,
  each element of it in proportion to the packing mass it holds there (a column thinner than that
  intercepts its share, the rest falling on the grate between its particles), and exposes that
  share of dx W / d^2 particles' upper halves (d their present mean diameter: the DEM slice's
  exposure, a particle of the surface intercepting d x d) for the emission, shared among its N
  particles.
The step's error is first order in dt, as the DEM's burning bed's.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..conversion import kernels as K
from ..conversion.model import ConversionModel, fuel_mechanism
from ..conversion.packed import ELEMENTS, PackedBed, along_fronts, bed_balance, profile, summary_line
from ..conversion.solid import SIGMA, shell_enthalpy, shell_temperature
from .state import COUNT, ENTH, MA, MC, MF, MW, PACKING, VOL, restack, slot, slots

B_SPHERES = 1.25                     # Zehner & Schlünder's shape factor of spheres, B = 1.25 ((1 - psi) / psi)^(10/9)


@njit(cache=True, inline="always")
def zehner_schluender(k_s, k_g, porosity):
    """The stagnant effective conductivity [W/(m K)] of a packed bed of spheres (conductivity k_s)
    in a gas (k_g) at the porosity psi: Zehner & Schlünder (1970), no contact flattening,
    k/k_g = 1 - sqrt(1 - psi) + sqrt(1 - psi) k_c, k_c = 2/N [B (kappa - 1) / (N^2 kappa)
    ln(kappa / B) - (B + 1)/2 - (B - 1)/N], N = 1 - B / kappa, kappa = k_s / k_g."""
    kappa = k_s / k_g
    B = B_SPHERES * ((1.0 - porosity) / porosity) ** (10.0 / 9.0)
    root = math.sqrt(1.0 - porosity)
    N = 1.0 - B / kappa
    if abs(N) < 1e-6:                                      # kappa = B: the limit of the bracket
        kappa = B / (1.0 - 1e-6)
        N = 1.0 - B / kappa
    k_c = 2.0 / N * (B * (kappa - 1.0) / (N * N * kappa) * math.log(kappa / B) - 0.5 * (B + 1.0) - (B - 1.0) / N)
    return k_g * (1.0 - root + root * k_c)


@njit(cache=True, inline="always")
def _mean_factor(z):
    return 1.0 - 0.5 * z if z < 1e-8 else -math.expm1(-z) / z


@njit(cache=True)
def element_exchange(occ_i, occ_j, index, fill, T, k_s, k_g, C, eps, d, porosity, dx, dy, width, T_wall, dt, q,
                     q_wall):
    """The heat [W] each occupied element's packet receives from its four neighbours (q) and from
    a grate at T_wall [K] under the bottom layer (q_wall; none for T_wall <= 0), by conduction
    through the packing (module docstring). occ_i, occ_j: the occupied elements' layer and column,
    index (ny, nx): their rows (-1: empty); fill (ny, nx); per row: T, k_s the outer shells' [K,
    W/(m K)], k_g the gas's, C the packet's outer capacity [J/K]."""
    ny, nx = index.shape
    n = occ_i.shape[0]
    G = np.zeros(n)
    pairs = np.zeros((2 * n, 3))
    m = 0
    for a in range(n):
        i, j = occ_i[a], occ_j[a]
        for di, dj in ((0, 1), (1, 0)):
            ii, jj = i + di, j + dj
            if ii >= ny or jj >= nx or index[ii, jj] < 0:
                continue
            b = index[ii, jj]
            Ta, Tb = T[a], T[b]
            k_rad = SIGMA * eps / (2.0 - eps) * d * (Ta + Tb) * (Ta * Ta + Tb * Tb)
            k = zehner_schluender(0.5 * (k_s[a] + k_s[b]), 0.5 * (k_g[a] + k_g[b]), porosity) + k_rad
            if dj == 1:                                    # across the shared height
                g = k * dy * width * min(fill[i, j], fill[ii, jj]) / dx
            else:                                          # over the part of the face the upper one covers
                cover = min(1.0, fill[ii, jj] * dy / d)
                g = k * dx * width * cover / (0.5 * dy * (fill[i, j] + max(fill[ii, jj], d / dy)))
            pairs[m, 0], pairs[m, 1], pairs[m, 2] = a, b, g
            G[a] += g
            G[b] += g
            m += 1
    gw = np.zeros(n)
    if T_wall > 0.0:
        for a in range(n):
            if occ_i[a] == 0:
                Ta = T[a]
                k_rad = SIGMA * eps / (2.0 - eps) * d * (Ta + T_wall) * (Ta * Ta + T_wall * T_wall)
                f = fill[0, occ_j[a]]
                gw[a] = (zehner_schluender(k_s[a], k_g[a], porosity) + k_rad) * dx * width * min(1.0, f * dy / d) / (
                    0.5 * dy * max(f, d / dy))
                G[a] += gw[a]
    for e in range(m):
        a, b, g = int(pairs[e, 0]), int(pairs[e, 1]), pairs[e, 2]
        flow = g * (T[b] - T[a]) * _mean_factor(dt * (G[a] / C[a] + G[b] / C[b]))
        q[a] += flow
        q[b] -= flow
    for a in range(n):
        if gw[a] > 0.0:
            q_wall[a] += gw[a] * (T_wall - T[a]) * _mean_factor(dt * G[a] / C[a])


@njit(cache=True)
def unpack(Q, occ_i, occ_j, S, par, T_guess, mw, mf, mc, ma, V, T):
    """The mean particle of each occupied element: contents / N, its shells' T from their enthalpy
    (Newton from T_guess (ny, nx, S)). Returns the first row whose T did not settle, or -1."""
    hw, ho, cp = par[K.HF_WATER], par[K.HF_ORG], par[K.CP_ORG]
    for a in range(occ_i.shape[0]):
        i, j = occ_i[a], occ_j[a]
        N = Q[i, j, COUNT]
        for s in range(S):
            mw[a, s] = Q[i, j, slot(MW, s, S)] / N
            mf[a, s] = Q[i, j, slot(MF, s, S)] / N
            mc[a, s] = Q[i, j, slot(MC, s, S)] / N
            ma[a, s] = Q[i, j, slot(MA, s, S)] / N
            V[a, s] = Q[i, j, slot(VOL, s, S)] / N
            if mw[a, s] + mf[a, s] + mc[a, s] + ma[a, s] <= 0.0:
                T[a, s] = T_guess[i, j, s]
                continue
            T[a, s] = shell_temperature(Q[i, j, slot(ENTH, s, S)] / N, mw[a, s], mf[a, s], mc[a, s], ma[a, s],
                                        T_guess[i, j, s], hw, ho, cp)
            if not math.isfinite(T[a, s]):
                return a
    return -1


@njit(cache=True)
def pack(Q, occ_i, occ_j, S, par, m_p, V0, mw, mf, mc, ma, V, T, T_guess):
    """The packets' contents back from their mean particles: N times each shell's masses, volume
    and enthalpy; the packing mass P = N m_p V / V0 (m_p, V0: the fed particle's mass and volume)."""
    hw, ho, cp = par[K.HF_WATER], par[K.HF_ORG], par[K.CP_ORG]
    for a in range(occ_i.shape[0]):
        i, j = occ_i[a], occ_j[a]
        N = Q[i, j, COUNT]
        vol = 0.0
        for s in range(S):
            Q[i, j, slot(MW, s, S)] = N * mw[a, s]
            Q[i, j, slot(MF, s, S)] = N * mf[a, s]
            Q[i, j, slot(MC, s, S)] = N * mc[a, s]
            Q[i, j, slot(MA, s, S)] = N * ma[a, s]
            Q[i, j, slot(VOL, s, S)] = N * V[a, s]
            Q[i, j, slot(ENTH, s, S)] = N * shell_enthalpy(mw[a, s], mf[a, s], mc[a, s], ma[a, s], T[a, s], hw, ho,
                                                           cp)[0]
            T_guess[i, j, s] = T[a, s]
            vol += V[a, s]
        Q[i, j, PACKING] = N * m_p * vol / V0


class ContinuumConversion:
    """The burning state of a ContinuumBed `bed` (its grid, pellets and col_mass); section:
    BedConversionSection; fuel: FuelSection."""

    def __init__(self, bed, section, fuel):
        self.section, self.grid = section, bed
        self.solution, self.fuel = fuel_mechanism(fuel, section.mechanism)
        p = bed.pellets
        self.d0 = p.diameter
        self.S = 1                                           # lumped: the module docstring says why
        self.model = ConversionModel(fuel, self.solution, self.fuel, [self.d0], section.temperature, self.S,
                                     section.pressure)
        fresh = self.model.fresh([self.d0], section.temperature)
        self.m_fresh = float(self.model.mass(fresh)[0])
        self.V0 = float(fresh["V"].sum())
        self.m_p = bed.m_particle                            # the packing mass of a fresh particle
        self.porosity = 1.0 - p.bulk_density / p.density
        self.q_fresh = self._contents(fresh)
        self.bed = PackedBed(self.model, section, 0.0, bed.length, 0.0, bed.height, bed.width, columns=bed.nx,
                             cell=bed.dy, layers=bed.ny)
        t = self.bed.totals
        t.update({f"{way}_{q}": 0.0 for way in ("fed", "out") for q in ("mass", "enthalpy") + ELEMENTS})
        t["out_unburnt"] = 0.0
        self.q_out = np.zeros(slots(self.S))
        self.T_guess = np.full((bed.ny, bed.nx, self.S), float(section.temperature))
        self.m_full = p.bulk_density * bed.dx * bed.dy * bed.width    # an element's packing mass, full
        self.Q = self.initial_contents(bed.col_mass)
        self.steps = 0
        self.initial = self.holdings()
        self.initial_formation = self.formation(self.Q)

    def _contents(self, state, N=1.0):
        """The contents vector (state.py's slots) of N particles of `state` (a `fresh` dict, one row)."""
        S = self.S
        q = np.zeros(slots(S))
        H = np.zeros(S)
        for s in range(S):
            H[s] = shell_enthalpy(state["mw"][0, s], state["mf"][0, s], state["mc"][0, s], state["ma"][0, s],
                                  state["T"][0, s], self.model.par[K.HF_WATER], self.model.par[K.HF_ORG],
                                  self.model.par[K.CP_ORG])[0]
        q[PACKING] = self.m_p * state["V"].sum() / self.V0
        q[COUNT] = 1.0
        for k, a in ((MW, state["mw"]), (MF, state["mf"]), (MC, state["mc"]), (MA, state["ma"]), (VOL, state["V"]),
                     (ENTH, H[None, :])):
            q[2 + k * S:2 + (k + 1) * S] = a[0]
        return N * q

    def initial_contents(self, col_mass):
        """The contents Q (ny, nx, nq) of the initial bed: fresh particles filling the columns'
        packing masses col_mass (nx,) [kg], stacked."""
        g, m_full = self.grid, self.m_full
        Q = np.zeros((g.ny, g.nx, slots(self.S)))
        layers = np.clip(col_mass[None, :] / m_full - np.arange(g.ny)[:, None], 0.0, 1.0)
        layers[-1] += np.clip(col_mass / m_full - g.ny, 0.0, None)
        Q[...] = (layers * m_full / self.m_p)[:, :, None] * self.q_fresh[None, None, :]
        return Q

    # ---------------------------------------------------------------- totals of what is held
    def _sums(self, q):
        """(mass [kg], enthalpy [J], elements (4,) [kmol]) of contents q (..., nq), summed."""
        S = self.S
        q = np.asarray(q).reshape(-1, q.shape[-1])
        part = {name: q[:, 2 + k * S:2 + (k + 1) * S].sum(axis=0, keepdims=True)
                for name, k in (("mw", MW), ("mf", MF), ("mc", MC), ("ma", MA))}
        mass = float(sum(part[k].sum() for k in ("mw", "mf", "mc", "ma")))
        return mass, float(q[:, 2 + ENTH * S:2 + (ENTH + 1) * S].sum()), self.model.elements(part)[0]

    def formation(self, q):
        """Formation enthalpy [J] of contents q (..., nq): their moisture's and organic fuel's."""
        S, par = self.S, self.model.par
        q = np.asarray(q)
        return float(q[..., 2 + MW * S:2 + (MW + 1) * S].sum() * par[K.HF_WATER]
                     + q[..., 2 + MF * S:2 + (MF + 1) * S].sum() * par[K.HF_ORG])

    def holdings(self):
        """What the bed and its overbed particles in the air hold: (mass, enthalpy, elements)."""
        airborne = self.grid.airborne()
        m, H, E = self._sums(self.Q)
        mf, Hf, Ef = self._sums(self.q_fresh[None, :])
        return m + airborne * mf, H + airborne * Hf, E + airborne * Ef

    # ---------------------------------------------------------------- one step
    def step(self, dt):
        """One conversion step of dt [s] on the contents Q; the columns restacked after (the bed
        shrinks). Returns the new column packing masses (nx,) [kg]."""
        from ...core.diagnostics import NumericalFailure
        g, m, S, Q, m_full = self.grid, self.model, self.S, self.Q, self.m_full
        occ_i, occ_j = np.nonzero(Q[:, :, COUNT] > 0.0)
        n = occ_i.size
        index = np.full((g.ny, g.nx), -1, np.int64)
        index[occ_i, occ_j] = np.arange(n)
        for name in ("mw", "mf", "mc", "ma", "V", "T"):
            setattr(m, name, np.zeros((n, S)))
        m.out, m.released, m.heat = np.zeros((n, K.N_OUT)), np.zeros((n, K.N_SPECIES)), np.zeros((n, 3))
        m.gas_enthalpy, m.env = np.zeros(n), np.zeros((n, K.N_ENV))
        bad = unpack(Q, occ_i, occ_j, S, m.par, self.T_guess, m.mw, m.mf, m.mc, m.ma, m.V, m.T)
        if bad >= 0:
            raise NumericalFailure(f"continuum bed: the element of layer {occ_i[bad]}, column {occ_j[bad]} holds an "
                                   "enthalpy no temperature of its contents has")
        N = Q[occ_i, occ_j, COUNT]
        fill = np.clip(Q[:, :, PACKING] / m_full, 0.0, None)
        power, sky = self._exposure(Q, occ_i, occ_j, N, m_full)
        k_out, C_out = np.zeros(n), np.zeros(n)             # the heat between packets, first (split):
        K.outer_shell(m.mw, m.mf, m.mc, m.ma, m.T, m.par, k_out, C_out)
        q, q_wall = np.zeros(n), np.zeros(n)
        element_exchange(occ_i, occ_j, index, fill, np.ascontiguousarray(m.T[:, -1]), k_out,
                         self.bed.props["k"][occ_j, occ_i], N * C_out, m.par[K.EPS], self.d0, self.porosity, g.dx,
                         g.dy, g.width, self.section.wall_temperature, dt, q, q_wall)
        K.take_heat(m.mw, m.mf, m.mc, m.ma, m.V, m.T, m.par, (q + q_wall) * dt / N, m.out)
        m.check(dt)
        self.bed.totals["walls"] += float(q_wall.sum() * dt)
        m.out[:] = 0.0

        def none(T, k, C):                                   # (taken above)
            return np.zeros(n), np.zeros(n)
        self.bed.step(dt, occ_j, occ_i, power, sky, none, weight=N)
        pack(Q, occ_i, occ_j, S, m.par, self.m_p, self.V0, m.mw, m.mf, m.mc, m.ma, m.V, m.T, self.T_guess)
        work = np.zeros((g.ny, Q.shape[2]))
        for j in range(g.nx):
            restack(Q, j, m_full, work)
        self.steps += 1
        return Q[:, :, PACKING].sum(axis=0)

    def _exposure(self, Q, occ_i, occ_j, N, m_full):
        """(power [W], sky share) per occupied element's mean particle: the surface layer, one fed
        diameter deep, takes each column's q(x) dx W by packing mass, and the share of it an element
        holds exposes that share of dx W / d^2 upper half-spheres, d its particles' present mean
        diameter (module docstring)."""
        g = self.grid
        P = Q[:, :, PACKING]
        top = P.sum(axis=0)
        m_d = m_full * self.d0 / g.dy                        # the packing mass of a layer d deep
        below = np.cumsum(P, axis=0) - P                     # packing under each element
        share = np.clip(np.minimum(below + P, top) - np.maximum(below, top - m_d), 0.0, None) / m_d
                                                             # of a full surface layer (a thinner one lets the rest pass)
        x = (np.arange(g.nx) + 0.5) * g.dx
        q = profile(self.bed.flux, x)
        a = share[occ_i, occ_j]
        power = q[occ_j] * g.dx * g.width * a / N
        d = self._diameters(Q, occ_i, occ_j, N)
        sky = np.minimum(0.5, 0.5 * g.dx * g.width / d ** 2 * a / N)
        return power, sky

    def _diameters(self, Q, occ_i, occ_j, N):
        """The present mean particle diameter [m] of each occupied element."""
        return (6.0 / np.pi * Q[occ_i, occ_j, 2 + VOL * self.S:2 + (VOL + 1) * self.S].sum(axis=1) / N) ** (1.0 / 3.0)

    # ---------------------------------------------------------------- what came and went
    def count_fed(self, particles):
        """`particles` fresh particles fed since the last call."""
        t = self.bed.totals
        mass, H, E = self._sums(self.q_fresh[None, :])
        t["fed_mass"] += particles * mass
        t["fed_enthalpy"] += particles * H
        t["fed_formation"] += particles * self.formation(self.q_fresh)
        for e, v in zip(ELEMENTS, E):
            t[f"fed_{e}"] += particles * float(v)

    def count_out(self):
        """Move what left the grate since the last call (q_out) to the totals."""
        t, S = self.bed.totals, self.S
        mass, H, E = self._sums(self.q_out[None, :])
        t["out_mass"] += mass
        t["out_enthalpy"] += H
        t["out_formation"] += self.formation(self.q_out)
        for e, v in zip(ELEMENTS, E):
            t[f"out_{e}"] += float(v)
        t["out_unburnt"] += float(self.q_out[2 + MW * S:2 + MA * S].sum())
        self.q_out[:] = 0.0

    # ---------------------------------------------------------------- results
    def mean_temperature(self):
        """The mass-weighted mean particle temperature [K] per element (ny, nx) (0: empty): of the
        last step's shells."""
        S, Q = self.S, self.Q
        held = sum(Q[:, :, 2 + k * S:2 + (k + 1) * S] for k in (MW, MF, MC, MA))
        heat = (held * self.T_guess).sum(axis=2)
        mass = held.sum(axis=2)
        return np.where(mass > 0.0, heat / np.maximum(mass, 1e-300), 0.0)

    def fields(self):
        """Per element (ny, nx): moisture, organic, char, ash [kg] and the mean T [K]."""
        S, Q = self.S, self.Q
        out = {f"element_{name}": Q[:, :, 2 + k * S:2 + (k + 1) * S].sum(axis=2)
               for name, k in (("moisture", MW), ("organic", MF), ("char", MC), ("ash", MA))}
        out["element_T"] = self.mean_temperature()
        return out

    def along(self, edges):
        """The bed along the grate per column (edges: the columns'): along_* masses [kg], along_T
        and the fronts (packed.along_fronts)."""
        f = self.fields()
        out = {f"along_{name}": f[f"element_{name}"].sum(axis=0) for name in ("moisture", "organic", "char", "ash")}
        held = sum(f[f"element_{name}"] for name in ("moisture", "organic", "char", "ash"))
        out["along_T"] = np.where(held.sum(axis=0) > 0.0, (f["element_T"] * held).sum(axis=0)
                                  / np.maximum(held.sum(axis=0), 1e-300), 0.0)
        out.update(along_fronts(out, edges))
        return out

    def bed_to_gas(self):
        """The gas leaving the bed per column (coupling.exchange.BedToGas): the surface layer's
        temperature (its elements' outer shells: the T whose sigma T^4 is their mean emitted flux,
        by the area each exposes) and the bed's thickness."""
        g, Q = self.grid, self.Q
        P = Q[:, :, PACKING]
        occ_i, occ_j = np.nonzero(Q[:, :, COUNT] > 0.0)
        N = Q[occ_i, occ_j, COUNT]
        power, sky = self._exposure(Q, occ_i, occ_j, N, self.m_full) if occ_i.size else (np.zeros(0), np.zeros(0))
        w = sky * N * self._diameters(Q, occ_i, occ_j, N) ** 2         # each element's emitting area, to scale
        T_out = self.T_guess[occ_i, occ_j, -1]
        num = np.bincount(occ_j, w * T_out ** 4, minlength=g.nx)
        den = np.bincount(occ_j, w, minlength=g.nx)
        T_s = np.where(den > 0.0, (num / np.maximum(den, 1e-300)) ** 0.25, np.nan)
        return self.bed.bed_to_gas(T_s, P.sum(axis=0) / (g.pellets.bulk_density * g.dx * g.width))

    def balance(self) -> dict:
        """The bed's balances over the run, all through the gas (packed.bed_balance; the bed and its
        overbed particles in flight hold the solid)."""
        self.count_out()
        held = self.formation(self.Q) + self.grid.airborne() * self.formation(self.q_fresh)
        return bed_balance(self.bed.totals, self.holdings(), self.initial, self.fuel, (self.initial_formation, held))

    def summary(self) -> str:
        """One line for the end of a run (packed.summary_line)."""
        return summary_line(self.balance(), self.initial[0])

    def outputs(self) -> dict:
        """The burning bed's record: the DEM's scalars and gas, and the element fields."""
        g = self.bed.gas
        b = self.balance()
        top = self.bed_to_gas()
        f = self.fields()
        T = f["element_T"]
        burning = T >= self.section.front_temperature
        rows = np.nonzero(burning)[0]
        out = {"moisture_mass": f["element_moisture"].sum(), "organic_mass": f["element_organic"].sum(),
               "char_mass": f["element_char"].sum(), "ash_mass": f["element_ash"].sum(), "T_max": float(T.max()),
               "front_height": float(rows.min() * self.grid.dy) if rows.size else -1.0,
               "gas_T": g.T_cell.copy(), "gas_O2": g.Y_cell[:, :, self.bed.species.index("O2")].copy(),
               "gas_mass_flux": top.mass_flux, "gas_T_out": top.T_gas, "gas_Y_out": top.Y, "surface_T": top.T_surface,
               "heat_furnace": b["furnace"], "heat_released": b["heat_released"], "unburnt_out": b["unburnt_out"],
               "balance_mass": b["mass"],
               "balance_energy": b["energy"], "balance_elements": b["elements"]}
        out.update(f)
        return out

    def apply(self, flux) -> None:
        """The furnace's radiation from now on (coupling.exchange.GasToBed): q_rad_in [W/m2] per
        segment in place of the scene's profile; its segments must cover the grate."""
        edges = flux.x_edges
        if edges[0] > 1e-12 or edges[-1] < self.grid.length - 1e-12:
            raise ValueError(f"GasToBed: its segments span x {edges[0]:.4g}..{edges[-1]:.4g} m, the grate "
                             f"0..{self.grid.length:.4g} m: they must cover it")
        self.bed.flux = [(float(e), float(q)) for e, q in zip(edges[1:], flux.q_rad_in)]

    def state(self) -> dict:
        g, t = self.bed.gas, self.bed.totals
        return {"gas_T": g.T_cell.copy(), "gas_Y": g.Y_cell.copy(), "gas_G": g.G_cell.copy(),
                "flux": np.array(self.bed.flux, float).reshape(-1, 2), "T_guess": self.T_guess.copy(),
                "q_out": self.q_out.copy(), "totals": np.array([t[k] for k in sorted(t)]),
                "steps": np.int64(self.steps), "Q": self.Q.copy(),
                "emission": np.zeros(0) if self.bed.emission is None else self.bed.emission.copy(),
                "initial": np.concatenate([[self.initial[0], self.initial[1]], self.initial[2]]),
                "initial_formation": np.float64(self.initial_formation)}

    def restore(self, st: dict) -> None:
        g, t = self.bed.gas, self.bed.totals
        if len(st["totals"]) != len(t) or st["T_guess"].shape != self.T_guess.shape:
            raise ValueError("the checkpoint's burning bed was written by another version or another shell count: "
                             "start the run afresh")
        g.T_cell[...], g.Y_cell[...], g.G_cell[...] = st["gas_T"], st["gas_Y"], st["gas_G"]
        self.bed.flux = [(float(e), float(q)) for e, q in np.asarray(st["flux"]).reshape(-1, 2)]
        for k, v in zip(sorted(t), st["totals"]):
            t[k] = float(v)
        self.T_guess[...] = st["T_guess"]
        self.q_out[:] = st["q_out"]
        self.Q = np.array(st["Q"])
        self.steps = int(st["steps"])
        emission = np.asarray(st.get("emission", np.zeros(0)), float)
        self.bed.emission = emission.copy() if emission.size else None
        ini = np.asarray(st["initial"])
        self.initial = (float(ini[0]), float(ini[1]), ini[2:].copy())
        self.initial_formation = float(st["initial_formation"])
        self.bed.props = self.bed._cell_properties()
