"""What a burning continuum bed's elements hold, and how it moves with the solids, compiled.

Each element carries the extensive contents Q[i, j, :] of its packet of particles (all of the fed
size when fresh): P, the packing mass [kg] (the mass its particles would have fresh at the size
they have now: P = m_p0 V / V0, what the mechanics stacks at the bed's bulk density, so that a
pyrolysing, burning bed sinks), N, the number of particles, and per shell s of S (equal-thickness
shells of bed/conversion) the moisture, organic fuel, char and ash [kg], the volume [m3] and the
enthalpy [J, formation enthalpies included] of all N: index PACKING + ... by `slot(k, s, S)`.

Transport is the mechanics' own donor cell (first order, conservative): across each face of a
layer the fraction flux / P_donor of the donor element's contents moves with the packing mass the
mechanics moved (elements.horizontal_fluxes); then every column is restacked at constant density
as the mechanics stacks it (`restack`: each element's contents shared among the layers its
packing mass spans when the column's packing is laid from the grate up - a conservative remap,
the vertical donor cell). Packets that meet mix: their mean particle is what the conversion steps
(the mixing a continuum has by construction; it is first order in the element size).
"""
import math

from numba import njit

PACKING, COUNT = 0, 1
N_SHELL_FIELDS = 6                   # moisture, organic, char, ash, volume, enthalpy per shell
MW, MF, MC, MA, VOL, ENTH = range(N_SHELL_FIELDS)


def slots(S):
    """Number of contents per element for S shells."""
    return 2 + N_SHELL_FIELDS * S


@njit(cache=True, inline="always")
def slot(k, s, S):
    """The index in Q of shell field k (MW .. ENTH) of shell s."""
    return 2 + k * S + s


@njit(cache=True)
def restack(Q, j, m_full, work):
    """Lay column j's contents from the grate up at constant packing density: new layer i holds the
    packing mass in [i m_full, (i + 1) m_full) of the column's cumulative packing (the top layer
    whatever lies above), with each old element's contents in proportion to the share of its
    packing mass that lands there. Conservative; work (ny, nq)."""
    ny, nq = Q.shape[0], Q.shape[2]
    for i in range(ny):
        for c in range(nq):
            work[i, c] = 0.0
    bottom = 0.0
    for k in range(ny):
        P = Q[k, j, PACKING]
        if P <= 0.0:
            if Q[k, j, COUNT] > 0.0:                 # (no volume: its contents go to the layer below)
                i = min(ny - 1, int(bottom / m_full))
                for c in range(nq):
                    work[i, c] += Q[k, j, c]
            continue
        top = bottom + P
        i = min(ny - 1, int(bottom / m_full))
        while True:
            upper = (i + 1) * m_full if i < ny - 1 else math.inf
            share = (min(top, upper) - max(bottom, i * m_full)) / P
            if share > 0.0:
                for c in range(nq):
                    work[i, c] += share * Q[k, j, c]
            if top <= upper or i == ny - 1:
                break
            i += 1
        bottom = top
    for i in range(ny):
        for c in range(nq):
            Q[i, j, c] = work[i, c]


@njit(cache=True)
def deposit(Q, j, M, m_full, q_fresh, work):
    """A fed particle lands on column j (packing mass M [kg] before it): its contents q_fresh join
    the surface element, and the column is restacked."""
    ny, nq = Q.shape[0], Q.shape[2]
    i = min(ny - 1, int(M / m_full))
    for c in range(nq):
        Q[i, j, c] += q_fresh[c]
    restack(Q, j, m_full, work)


@njit(cache=True)
def transport(flux, Q, q_out, m_full, dQ, work):
    """Move the contents with the mechanics' face fluxes of packing mass flux (ny, nx + 1) [kg] of
    one sub-step (face 0 the back wall, face nx the exit: what crosses it adds to q_out), each
    donor giving flux / P_donor of everything it holds; then restack every column."""
    ny, nx, nq = Q.shape
    for i in range(ny):
        for j in range(nx):
            for c in range(nq):
                dQ[i, j, c] = 0.0
    for i in range(ny):
        for k in range(1, nx + 1):
            f = flux[i, k]
            if f == 0.0:
                continue
            d = k - 1 if f > 0.0 else k
            P = Q[i, d, PACKING]
            if P <= 0.0:
                continue
            share = abs(f) / P                   # <= TRANSPORT_CFL: the sub-steps see to it
            to = k if f > 0.0 else k - 1
            for c in range(nq):
                moved = share * Q[i, d, c]
                dQ[i, d, c] -= moved
                if to < nx:
                    dQ[i, to, c] += moved
                else:
                    q_out[c] += moved
    for i in range(ny):
        for j in range(nx):
            for c in range(nq):
                Q[i, j, c] += dQ[i, j, c]
    for j in range(nx):
        restack(Q, j, m_full, work)
