"""Heat between the particles of a bed, its walls and the furnace above, compiled, on pair lists
(the DEM's neighbour lists): what each particle receives [W], antisymmetric pair by pair so that
the bed's internal exchanges sum to zero exactly.

- Contact conduction (dissertation Eq. 3-1, 3-2): Q_ij = H_c (T_j - T_i), H_c = 2 k_s sqrt(r* delta)
  (transfer.contact_conductance: the Hertz radius of the linear spring's force by the static E*
  match), with each particle's outer-shell temperature and conductivity; to a wall at T_w (r* = r).
- Radiation between neighbours (Eq. 3-5; the dissertation gives no view factor, this is the model):
  a particle's surface is shared equally among its radiation neighbours (the particles and walls
  within a gap of its own radius), F_ij = 1 / N_i; a pair exchanges
      Q_ij = sigma eps_ij A_ij (T_j^4 - T_i^4),   A_ij = min(A_i F_ij, A_j F_ji),
      eps_ij = 1 / (1/eps_i + 1/eps_j - 1)   (two gray surfaces facing each other),
  reciprocal, so the bed only redistributes what it holds. A particle that sees the furnace
  (exposed) keeps half its surface for that.
- The furnace (Eq. 3-6, the dissertation's A_i / sum A_i being the share by exposed half-sphere
  areas): looking down on the bed, each particle intercepts the radiation q(x) falling on the part
  of its shadow no higher particle covers (`sky_view`: width s_i, power q s_i D, D the slice's
  depth); it emits to the furnace from that share of its upper half, f_i = s_i / (2 r_i) / 2; the
  conversion step takes both as its radiation environment (kernels.ENV_TRAD, ENV_FRAD = f_i),
  implicitly. A particle f_i of whose surface sees the furnace keeps that share for it in the pair
  radiation.

Coarse-grained parcels (a DEM particle of radius R standing for grain^3 particles of R / grain, all
in one state; dem/burning.py): contact conduction between parcels as between spheres of R, whose
network conducts as the particles' does (H_c grows with R at the same overlap fraction, the
distance it bridges too: the bed's conductivity is size-free); radiation between neighbours
divided by grain (a bed's pore radiation conducts in proportion to its particle size, Zehner &
Schluender's k_rad = 4 sigma T^3 d x(eps): the parcels' sphere areas over their spacing would give
grain times the particles'); a wall's contact conductance times grain (contacts per wall area go
with 1 / R^2, each with R: a finer bed touches a wall more closely, per area 1 / size).

In time the exchanges are explicit (each particle receives a constant q over the conversion step),
with each pair's flow G_ij (T_j - T_i) limited by the mean factor (1 - exp(-z)) / z, z = dt (G_i /
C_i + G_j / C_j): the mean flow over the step of two bodies of capacities C relaxing through G_ij
alone, exact there, and exact for the fastest mode of a uniform lattice (the checkerboard, where
plain explicit steps change sign beyond dt = C / G). At any dt, every particle's new temperature is
a weighted mean of its own and its neighbours' old ones (sum_j dt G_ij f(z_ij) / C_i <= 1 - exp(-dt
G_i / C_i) < 1, f falling): no overshoot, however small a particle (a burning char's outer shell
holds millijoules per kelvin) or long the step. The smooth modes' error is first order in dt G / C;
the pot's step study shows it (benchmarks/fixed_bed_pot.py). C is the capacity of the particle's
outer layer (kernels.outer_shell: the shell that receives q, and those its implicit conduction
ties to it when it has burnt out to ash).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .transfer import contact_conductance

SIGMA = 5.670374419e-8


@njit(cache=True, inline="always")
def _pair_conductance(i, j, gap, r, T, k, eps, sky, neighbours, grain):
    """(contact, radiation) conductances [W/K] of the pair i, j a gap [m] apart: Q_ij = G (T_j - T_i),
    the radiation's the secant sigma eps_ij A_ij (T_i + T_j)(T_i^2 + T_j^2) / grain, exact for T^4."""
    H = contact_conductance(r[i], r[j], k[i], k[j], -gap) if gap < 0.0 else 0.0
    R = 0.0
    if gap < min(r[i], r[j]):
        share_i = 4.0 * math.pi * r[i] * r[i] * (1.0 - sky[i]) / neighbours[i]
        share_j = 4.0 * math.pi * r[j] * r[j] * (1.0 - sky[j]) / neighbours[j]
        e_ij = 1.0 / (1.0 / eps[i] + 1.0 / eps[j] - 1.0)
        R = SIGMA * e_ij * min(share_i, share_j) * (T[i] + T[j]) * (T[i] * T[i] + T[j] * T[j]) / grain
    return H, R


@njit(cache=True, inline="always")
def _mean_factor(z):
    """(1 - exp(-z)) / z: the mean over a step of a difference decaying as exp(-z t / dt)."""
    return 1.0 - 0.5 * z if z < 1e-8 else -math.expm1(-z) / z


@njit(cache=True)
def bed_exchange(pi, pj, gap, wi, wgap, r, T, k, eps, sky, k_wall, T_wall, C, dt, q, q_wall, grain=1.0):
    """Add to q [W] each particle's mean heat over a step of dt [s] from its neighbours (pairs pi, pj
    a gap [m] apart, gap < 0: overlapping: contact conduction and radiation) and to q_wall from the
    walls it touches (wi, wgap: contact conduction to a wall at T_wall [K], conductivity k_wall;
    none for T_wall <= 0). r radii [m], T the outer shells' temperatures [K], k their
    conductivities [W/(m K)], C their heat capacities [J/K], eps emissivities, sky: the share of
    each surface that sees the furnace. Each pair's flow is G_ij (T_j - T_i) times the mean factor
    of z = dt (G_i / C_i + G_j / C_j) (G_i: all of i's conductances): exact for two bodies, exact
    for a lattice's checkerboard mode, and monotone at any dt (module docstring). grain: the
    particles are coarse-grained parcels (module docstring), of grain times their particles' size."""
    n = r.shape[0]
    neighbours = np.zeros(n)
    for e in range(pi.shape[0]):
        i, j = pi[e], pj[e]
        if gap[e] < min(r[i], r[j]):
            neighbours[i] += 1.0
            neighbours[j] += 1.0
    G = np.zeros(n)
    for e in range(pi.shape[0]):
        i, j = pi[e], pj[e]
        H, R = _pair_conductance(i, j, gap[e], r, T, k, eps, sky, neighbours, grain)
        G[i] += H + R
        G[j] += H + R
    Gw = np.zeros(wi.shape[0])
    if T_wall > 0.0:
        for e in range(wi.shape[0]):
            if wgap[e] < 0.0:
                i = wi[e]
                Gw[e] = grain * contact_conductance(r[i], 1e30, k[i], k_wall, -wgap[e])
                G[i] += Gw[e]
    for e in range(pi.shape[0]):
        i, j = pi[e], pj[e]
        H, R = _pair_conductance(i, j, gap[e], r, T, k, eps, sky, neighbours, grain)
        if H + R > 0.0:
            flow = (H + R) * (T[j] - T[i]) * _mean_factor(dt * (G[i] / C[i] + G[j] / C[j]))
            q[i] += flow
            q[j] -= flow
    for e in range(wi.shape[0]):
        if Gw[e] > 0.0:
            i = wi[e]
            q_wall[i] += Gw[e] * (T_wall - T[i]) * _mean_factor(dt * G[i] / C[i])


@njit(cache=True)
def sky_view(x, y, r, x0, x1, pixel, seen):
    """seen [m]: the width of each particle's shadow that no higher particle covers, looking down
    from above on pixels of `pixel` [m] over x0..x1: the part of the bed surface's incident
    radiation each particle intercepts is q seen D (the dissertation's Eq. 3-6 with the exposed
    half-spheres' shares, shadows taken into account: a small particle on top - an ash residue -
    takes only its own width, the rest falls through to what lies below)."""
    n = x.shape[0]
    npx = max(1, int((x1 - x0) / pixel))
    covered = np.zeros(npx, np.bool_)
    order = np.argsort(-(y + r))
    for k in range(n):
        i = order[k]
        a = max(0, int((x[i] - r[i] - x0) / pixel))
        b = min(npx, int((x[i] + r[i] - x0) / pixel) + 1)
        c = 0
        for p in range(a, b):
            centre = x0 + (p + 0.5) * pixel
            if abs(centre - x[i]) <= r[i] and not covered[p]:
                covered[p] = True
                c += 1
        seen[i] = c * pixel
