"""The gas through a bed: primary air entering under the grate, rising through the bed in columns of
cells, exchanging heat with the particles in each cell, giving them O2 and taking up their
moisture, volatiles and char gases; at the top, the gas leaving the bed (BedToGas per segment).

The gas is quasi-steady over a conversion step (its residence time in the bed, under a second,
is short against the step's particles' changes), and each cell well mixed, marched from the grate
up, twice per step:
- before the particles step (`prepare`): each cell's temperature and O2 from the inflow and the
  particles' state, implicitly, so that no cell gives more heat or O2 than it has:
      G (h(T_in) - h(T_c)) = sum_i hA_i (T_c - T_s,i)     (exactly, in the mixture's enthalpy),
      C_O2 = n_O2,in / (Q + sum_i G_i)           (Q the cell's volume flow, G_i the char's uptake
                                                 conductance, kernels.o2_conductances),
      C_H2O = (n_H2O,in + sum_i G_w,i C_sat,i) / (Q + sum_i G_w,i)   (Eq. 3-7's evaporation, likewise),
  CO2 from the last step's cells; these and the cell's properties (mixture-averaged,
  chemistry/properties.py) are the particles' environment for the step;
- after it (`collect`): what the particles actually exchanged (species [kmol] and the enthalpy they
  carried, the convective heat) changes the gas cell by cell, exactly, mass, elements and energy
  (T from h by Newton on the mechanism's NASA7 data).
Homogeneous reactions in the bed's gas are not modelled here (the freeboard burns what leaves).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from ...chemistry.thermo import GAS_CONSTANT, cell_enthalpy, cell_temperature, species_thermo
from . import kernels as K


@njit(cache=True)
def _film_balance(nasa, W, G, T_in, Y, S, ST, th):
    """The temperature [K] of a well-mixed cell whose gas (G [kg/s] of Y entering at T_in) exchanges
    with its particles' surfaces (S = sum h A [W/K], ST = sum h A T_s [W]): G (h(T_in) - h(T)) =
    S T - ST, by Newton on the mixture's enthalpy (its heat capacity varies: a constant one at
    T_in gives more heat than hot air holds)."""
    if S <= 0.0:
        return T_in
    h_in = cell_enthalpy(nasa, W, T_in, Y, th)[0]
    T = (G * cell_enthalpy(nasa, W, T_in, Y, th)[1] * T_in + ST) / (G * cell_enthalpy(nasa, W, T_in, Y, th)[1] + S)
    for _ in range(30):
        h, cp = cell_enthalpy(nasa, W, T, Y, th)
        dT = (G * (h_in - h) + ST - S * T) / (G * cp + S)
        T += dT
        if abs(dT) < 1e-10 * T:
            break
    return T


@njit(cache=True)
def prepare_cells(col_of, cell_of, ncol, nz, G_in, Y_in, T_in, P, W, nasa, idx, hA, Ts, T_shell, Gc, Gw, Csat,
                  T_cell, C_O2, C_H2O):
    """The pre-march: T_cell, C_O2, C_H2O (ncol, nz): each cell's temperature against its particles'
    surfaces (hA [W/K], Ts [K]), its O2 against their char's uptake conductances Gc [m3/s], its
    vapour against their evaporation conductances Gw [m3/s] at saturation Csat [kmol/m3]; the gas
    passed on to the cell above with the O2 taken and the vapour given, at the particles' outer
    shells' temperatures T_shell (as the step exchanges them: the march's mismatch with the
    post-march is then only what it cannot foresee, the pyrolysis and char gases)."""
    K_sp = W.shape[0]
    th = np.empty((4, K_sp))
    n = col_of.shape[0]
    sum_hA = np.zeros((ncol, nz))
    sum_hAT = np.zeros((ncol, nz))
    sum_G = np.zeros((ncol, nz))
    sum_Gw = np.zeros((ncol, nz))
    sum_GwC = np.zeros((ncol, nz))
    sum_Gh = np.zeros((ncol, nz))                            # the O2 and vapour enthalpies they carry
    sum_Gwh = np.zeros((ncol, nz))
    sum_GwCh = np.zeros((ncol, nz))
    o2, h2o = idx[K.O2], idx[K.H2O]
    for i in range(n):
        c, z = col_of[i], cell_of[i]
        sum_hA[c, z] += hA[i]
        sum_hAT[c, z] += hA[i] * Ts[i]
        sum_G[c, z] += Gc[i]
        sum_Gw[c, z] += Gw[i]
        sum_GwC[c, z] += Gw[i] * Csat[i]
        if Gc[i] > 0.0 or Gw[i] > 0.0:
            species_thermo(nasa, T_shell[i], th)
            h_o2 = GAS_CONSTANT * T_shell[i] * th[1, o2]
            h_w = GAS_CONSTANT * T_shell[i] * th[1, h2o]
            sum_Gh[c, z] += Gc[i] * h_o2
            sum_Gwh[c, z] += Gw[i] * h_w
            sum_GwCh[c, z] += Gw[i] * Csat[i] * h_w
    Y = np.empty(K_sp)
    for c in range(ncol):
        Y[:] = Y_in[c]
        T = T_in[c]
        G = G_in[c]
        for z in range(nz):
            T = _film_balance(nasa, W, G, T, Y, sum_hA[c, z], sum_hAT[c, z], th)
            T_cell[c, z] = T
            Wm = 0.0
            for k in range(K_sp):
                Wm += Y[k] / W[k]
            rho = P / (GAS_CONSTANT * T * Wm)
            Q = G / rho
            C = G * Y[o2] / W[o2] / (Q + sum_G[c, z]) if Q + sum_G[c, z] > 0.0 else 0.0
            C_O2[c, z] = C
            Cw = (G * Y[h2o] / W[h2o] + sum_GwC[c, z]) / (Q + sum_Gw[c, z]) if Q + sum_Gw[c, z] > 0.0 else 0.0
            C_H2O[c, z] = Cw
            if G > 0.0 and (sum_G[c, z] > 0.0 or sum_Gw[c, z] > 0.0):   # what leaves for the cell above
                taken = sum_G[c, z] * C * W[o2]
                given = (sum_GwC[c, z] - sum_Gw[c, z] * Cw) * W[h2o]
                H = G * cell_enthalpy(nasa, W, T, Y, th)[0] - sum_Gh[c, z] * C + sum_GwCh[c, z] - sum_Gwh[c, z] * Cw
                G_new = G - taken + given
                for k in range(K_sp):
                    Y[k] *= G / G_new
                Y[o2] -= taken / G_new
                Y[h2o] += given / G_new
                G = G_new
                T_mix = cell_temperature(nasa, W, H / G, Y, T, th)
                if 200.0 < T_mix < 5000.0:                   # (a weak flow's: its exchanges stay the film's)
                    T = T_mix


WEAK_FLOW = 1e-3                    # of a column's air: a flow that small carries no heat worth a temperature


@njit(cache=True)
def _responding_temperature(nasa, W, G, H, Y, B, T0, T, th):
    """T [K] with G h(T) + B (T - T0) = H (G [kg/s], H [W], B [W/K]), by Newton from T (the left side
    rises with T: one root); NaN if it does not settle."""
    for _ in range(50):
        h, cp = cell_enthalpy(nasa, W, T, Y, th)
        dT = (H - G * h - B * (T - T0)) / (G * cp + B)
        T += dT
        if abs(dT) <= 1e-12 * T:
            return T
    return math.nan


@njit(cache=True)
def collect_cells(col_of, cell_of, ncol, nz, dt, G_in, Y_in, T_in, P, W, nasa, idx, kmol, h_gas, q_conv, beta,
                  G_cell, Y_cell, T_cell, excess, status):
    """The post-march: the gas of every cell after the particles' exchange over dt [s]: G_cell
    (ncol, nz) [kg/s] leaving each cell, Y_cell (ncol, nz, K), T_cell (ncol, nz: on entry the
    pre-march's, T0). kmol (n, 6): the particles' species released (O2 < 0), h_gas (n,) [J] the
    enthalpy they carried, q_conv (n,) [J] the heat they took by convection from gas at T0, beta
    (n,) [J/K] how much more they take per kelvin the gas is hotter: each cell's temperature T
    solves G h(T) = H - sum beta (T - T0) / dt (H: what entered it), so that the gas and its
    particles agree on the exchange (the particles then take beta (T - T0) more: packed.py).
    A cell through which nothing flows keeps its gas and gives its heat to its particles (T = T0 +
    H / B; with none to take it, B = 0, to the cell above). A trickle through a cell (below WEAK_FLOW
    of its column's air, or any flow where there is no air) whose temperature would leave 200 to
    5000 K keeps its pre-march temperature, and the heat it cannot hold, excess (ncol, nz) [W], goes
    to its particles (packed.py, by their films' shares). status (3,) = (1, column, cell) for the
    first other cell whose temperature did not settle from its enthalpy or left 200 to 5000 K."""
    K_sp = W.shape[0]
    th = np.empty((4, K_sp))
    n = col_of.shape[0]
    src = np.zeros((ncol, nz, K_sp))                        # kg/s of each species
    heat = np.zeros((ncol, nz))                              # W into the gas
    response = np.zeros((ncol, nz))                          # W/K the particles take more
    for i in range(n):
        c, z = col_of[i], cell_of[i]
        for s in range(6):
            src[c, z, idx[s]] += kmol[i, s] * W[idx[s]] / dt
        heat[c, z] += (h_gas[i] - q_conv[i]) / dt
        response[c, z] += beta[i] / dt
    m = np.empty(K_sp)
    for c in range(ncol):
        G = G_in[c]
        for k in range(K_sp):
            m[k] = G * Y_in[c, k]
        H = G * cell_enthalpy(nasa, W, T_in[c], Y_in[c], th)[0]
        T = T_in[c]
        for z in range(nz):
            G = 0.0
            for k in range(K_sp):
                m[k] += src[c, z, k]
                G += m[k]
            H += heat[c, z]
            if G <= 0.0:                                     # no flow (no air, nothing released below):
                G = 0.0                                      # a stagnant cell keeps its gas, and its heat
                for k in range(K_sp):                        # goes to its particles (round-off of the
                    m[k] = 0.0                               # vapour its particles trade among themselves)
                G_cell[c, z] = 0.0
                B, T0 = response[c, z], T_cell[c, z]
                if B > 0.0:
                    T_cell[c, z] = T0 + H / B
                    H = 0.0
                T = T_cell[c, z]                             # (B = 0: the heat rises to the cell above)
                continue
            G_cell[c, z] = G
            for k in range(K_sp):
                Y_cell[c, z, k] = m[k] / G
            T0, B = T_cell[c, z], response[c, z]
            T = _responding_temperature(nasa, W, G, H, Y_cell[c, z], B, T0, T, th)
            if not 200.0 < T < 5000.0:
                if G <= WEAK_FLOW * G_in[c] or G_in[c] <= 0.0:    # a trickle (no air: what its particles
                    T = T0                                         # release) holds no heat: it stays at
                    excess[c, z] = H - G * cell_enthalpy(nasa, W, T0, Y_cell[c, z], th)[0]   # the pre-march's
                    H -= excess[c, z]                              # T, its particles take the rest
                    T_cell[c, z] = T
                    continue
                if status[0] == 0:
                    status[0], status[1], status[2] = 1, c, z
                T = T0
            H -= B * (T - T0)
            T_cell[c, z] = T


class GasColumns:
    """Columns of cells over x0..x1 [m] (ncol of them), cells of height dz [m] above the grate at
    y_floor [m], nz of them; depth D [m] of the slice; the mechanism's species (names, W, nasa).
    air: (x_end, mass flux [kg/(m2 s)], T [K], Y (K,)) per zone along x."""

    def __init__(self, x0, x1, ncol, y_floor, dz, nz, depth, species, W, nasa, air, P):
        self.x0, self.x1, self.ncol, self.y_floor, self.dz, self.nz = x0, x1, ncol, y_floor, dz, nz
        self.depth, self.P = depth, P
        self.species, self.W, self.nasa = list(species), np.asarray(W, float), np.ascontiguousarray(nasa)
        self.idx = np.array([self.species.index(s) for s in ("O2", "CO", "CO2", "H2O", "N2", "CmHn")], np.int64)
        self.edges = np.linspace(x0, x1, ncol + 1)
        centres = 0.5 * (self.edges[1:] + self.edges[:-1])
        width = np.diff(self.edges)
        K_sp = len(self.species)
        self.G_in, self.T_in, self.Y_in = np.zeros(ncol), np.zeros(ncol), np.zeros((ncol, K_sp))
        for c, xc in enumerate(centres):
            zone = next((z for z in air if xc <= z[0]), air[-1])
            self.G_in[c] = zone[1] * width[c] * depth
            self.T_in[c], self.Y_in[c] = zone[2], zone[3]
        self.T_cell = np.tile(self.T_in[:, None], (1, nz))
        self.Y_cell = np.tile(self.Y_in[:, None, :], (1, nz, 1))
        self.G_cell = np.tile(self.G_in[:, None], (1, nz))
        self.C_O2 = np.zeros((ncol, nz))

    def locate(self, x, y):
        """(column, cell) of points x, y [m]."""
        col = np.clip(np.searchsorted(self.edges, x, side="right") - 1, 0, self.ncol - 1)
        cell = np.clip(((y - self.y_floor) / self.dz).astype(np.int64), 0, self.nz - 1)
        return col.astype(np.int64), cell.astype(np.int64)

    def inflow_enthalpy(self):
        """W of the air entering (its enthalpy flux, formation enthalpies included)."""
        from ...chemistry.thermo import mixture_thermo
        cp, h = np.empty(self.ncol), np.empty(self.ncol)
        mixture_thermo(self.nasa, self.W, self.T_in.copy(), self.Y_in.copy(), cp, h)
        return float(self.G_in @ h)
