"""Eulerian bed elements of Sousa & Azevedo: momentum along the grate (Eq. 5-7) and continuity.

Grid: columns j = 0..nx-1 along the grate (x, from its upper end), layers i = 0..ny-1 normal to it
(y, from the grate). The bed has a constant bulk density rho_b; each column holds a mass M_j [kg],
stacked from the grate up, so that layers are full (fill 1) below the surface, the surface element
is partly filled and the elements above are empty. The vertical velocity therefore follows from
continuity (constant density), as in the paper.

The along-grate velocity lives on the faces between elements (a staggered grid: face k between
columns k-1 and k; face 0 is the back wall at the feeder end, face nx the grate's exit); the
momentum balance of Eq. 5 is written for the element-sized volume centred on each face (mass
m = (m_{k-1} + m_k) / 2). On element-centred velocities a surface with a sawtooth of one element's
wavelength would feel no pressure gradient (central differences cannot see it) and could never
relax; on faces the gradient (h_k - h_{k-1}) / dx is compact.

Momentum of the volume at face k of layer i, per unit mass (Eq. 5):

    a = d_k  - friction  + (F_W - F_E) / m
    d_k = g sin(theta) - K g_n (h_k - h_{k-1}) / dx   weight (Eq. 5) and pressure gradient (Eq. 4)
    friction capacity  f = mu g_n,  g_n = max(0, g cos(theta) + a_v(x))      (Eq. 6a - 6b)

Eq. 6a and 6b give the friction on the north and south faces from the weight above; their
difference, mu m g_n, is the net friction capacity of the element. Friction is a reaction force:
an element at rest stays at rest (static yield) until its driving force exceeds mu m g_n; a moving
element is decelerated by it but never reversed. F_W, F_E are the compression-only neighbour
forces of Eq. 7a, 7b; with them every layer is a tridiagonal system in the accelerations, solved by
the Thomas algorithm, with an active set for the compression-only faces and the resting elements.

The pressure term: Eq. 4 carries d(tau_xx - P)/dx, which Eq. 5 as printed drops. With friction
proportional to weight (Eq. 6), the yield condition of Eq. 5 alone is the same at every depth and
in every column (tan(theta) against mu): a bed would translate as a rigid slab and no surface slope
could ever relax. We keep the lithostatic part of Eq. 4, P = K rho_b g_n (h - y) (Savage & Hutter
1989; K = 0.5 by default, Jaky's at-rest coefficient 1 - sin(phi) for phi = 30 deg), whose
gradient is the same per unit mass over the depth of a column. The scene's bed.earth_pressure = 0
recovers Eq. 5 exactly as printed.
"""
import math

from numba import njit

from .thomas import solve_tridiagonal

MAX_ACTIVE_SET_ITERATIONS = 60


EMPTY = 1e-12  # an element filled to less than this fraction carries no motion (its mass stays)


@njit(cache=True)
def fill_fractions(col_mass, m_full, fill):
    """fill[i, j] = min(1, M_j / m_full - i): the column stacked at constant density. A fill below
    EMPTY counts as empty: upwind transport empties an element only geometrically, and such a
    remnant (its mass kept in M_j) would otherwise be carried, and accelerated, for ever."""
    ny, nx = fill.shape
    for j in range(nx):
        layers = col_mass[j] / m_full
        for i in range(ny):
            f = layers - i
            fill[i, j] = 0.0 if f < EMPTY else min(1.0, f)


@njit(cache=True)
def face_drive(h, dx, g_sin, g_n, k_earth, drive):
    """Driving acceleration along the grate at each face k = 1..nx [m/s2]: g sin(theta) - K g_n dh/dx,
    g_n [m/s2] the normal acceleration at each face; dh/dx = (h_k - h_{k-1}) / dx. The exit face
    feels its weight only: no pressure difference holds it back or pushes it over the edge (the
    bed's end is left to its own motion). drive[0] = 0 (the back wall).
    """
    nx = h.shape[0]
    drive[0] = 0.0
    for k in range(1, nx):
        drive[k] = g_sin - k_earth * g_n[k] * (h[k] - h[k - 1]) / dx
    drive[nx] = g_sin


@njit(cache=True)
def _pushes(a_up, a_down):
    """Eq. 7: the upstream volume pushes the downstream one when it would accelerate faster (beyond
    round-off, so that equal accelerations never flip the active set back and forth)."""
    return a_up - a_down > 1e-12 * (abs(a_up) + abs(a_down))


@njit(cache=True)
def _assemble(m, astar, locked, acc, lower, diag, upper, rhs):
    """Eq. 5 + 7a/7b for one layer with the compression faces taken from the current `acc`."""
    n = m.shape[0]
    for j in range(n):
        lower[j] = 0.0
        upper[j] = 0.0
        if m[j] <= 0.0 or locked[j]:
            diag[j] = 1.0
            rhs[j] = 0.0
            continue
        cw = 0.0
        ce = 0.0
        if j > 0 and m[j - 1] > 0.0 and _pushes(acc[j - 1], acc[j]):      # Eq. 7a
            cw = 0.5 * (m[j - 1] + m[j])
            if not locked[j - 1]:
                lower[j] = -cw
        if j < n - 1 and m[j + 1] > 0.0 and _pushes(acc[j], acc[j + 1]):  # Eq. 7b
            ce = 0.5 * (m[j + 1] + m[j])
            if not locked[j + 1]:
                upper[j] = -ce
        diag[j] = m[j] + cw + ce
        rhs[j] = m[j] * astar[j]


@njit(cache=True)
def _force_at_rest(j, m, drive, acc):
    """Force [N] on volume j if it stays at rest: its weight and pressure, and the neighbours'
    compression (Eq. 7a, 7b with a_j = 0)."""
    n = m.shape[0]
    force = m[j] * drive[j]
    if j > 0 and m[j - 1] > 0.0 and _pushes(acc[j - 1], 0.0):
        force += 0.5 * (m[j - 1] + m[j]) * acc[j - 1]
    if j < n - 1 and m[j + 1] > 0.0 and _pushes(0.0, acc[j + 1]):
        force += 0.5 * (m[j + 1] + m[j]) * acc[j + 1]
    return force


@njit(cache=True)
def _update_resting(m, u, drive, fric, acc, locked, held, astar):
    """Static yield and friction as a reaction, for the volumes at rest (u = 0) in this step.

    A locked volume is released once its force at rest exceeds mu m g_n, towards that force. A
    released one that the solve drives against its assumed direction is re-examined at rest, once
    (`held` marks it, so the iteration ends): it sticks if friction can hold it, else it turns to the
    direction of its force. Index 0 is the back wall. Returns whether anything changed."""
    changed = False
    for j in range(1, m.shape[0]):
        if m[j] <= 0.0 or u[j] != 0.0:
            continue
        if locked[j]:
            force = _force_at_rest(j, m, drive, acc)
            if abs(force) > m[j] * fric[j]:
                locked[j] = False
                astar[j] = drive[j] - fric[j] * math.copysign(1.0, force)
                changed = True
        elif not held[j] and fric[j] > 0.0 and acc[j] * (drive[j] - astar[j]) < 0.0:
            force = _force_at_rest(j, m, drive, acc)
            held[j] = True
            if abs(force) <= m[j] * fric[j] or force * (drive[j] - astar[j]) > 0.0:
                locked[j] = True
                astar[j] = 0.0
            else:
                astar[j] = drive[j] - fric[j] * math.copysign(1.0, force)
            changed = True
    return changed


@njit(cache=True)
def layer_accelerations(m, u, drive, fric, acc, astar, locked, held, lower, diag, upper, rhs, work, prev):
    """Accelerations a [m/s2] of one layer of face volumes (Eq. 5, 6a/6b, 7a/7b), in `acc`.

    m: masses [kg] of the volumes at faces 0..nx (0: the back wall, held at rest, pushing back on
    its neighbour through Eq. 7a); u: velocities [m/s]; drive, fric: per-mass driving acceleration
    and friction capacity [m/s2] at each face. The active set (compression faces, resting volumes)
    is iterated until it no longer changes. Returns the solves used (MAX_ACTIVE_SET_ITERATIONS + 1
    if it did not settle: the caller counts those).
    """
    n = m.shape[0]
    for j in range(n):
        locked[j] = False
        held[j] = False
        if m[j] <= 0.0:
            astar[j] = 0.0
        elif u[j] != 0.0:
            astar[j] = drive[j] - fric[j] * math.copysign(1.0, u[j])
        elif abs(drive[j]) <= fric[j]:
            astar[j] = 0.0
            locked[j] = True
        else:
            astar[j] = drive[j] - fric[j] * math.copysign(1.0, drive[j])
        acc[j] = astar[j]
    locked[0] = True
    astar[0] = 0.0
    acc[0] = 0.0
    for it in range(MAX_ACTIVE_SET_ITERATIONS):
        for j in range(n):
            prev[j] = acc[j]
        _assemble(m, astar, locked, acc, lower, diag, upper, rhs)
        solve_tridiagonal(lower, diag, upper, rhs, acc, work)
        same = not _update_resting(m, u, drive, fric, acc, locked, held, astar)
        for j in range(n - 1):
            if _pushes(prev[j], prev[j + 1]) != _pushes(acc[j], acc[j + 1]):
                same = False
                break
        if same:
            return it + 1
    return MAX_ACTIVE_SET_ITERATIONS + 1


@njit(cache=True)
def update_velocity(u, acc, m, dt):
    """u <- u + a dt, friction never reversing a motion (it stops the element instead)."""
    n = u.shape[0]
    for j in range(n):
        if m[j] <= 0.0:
            u[j] = 0.0
            continue
        new = u[j] + acc[j] * dt
        if u[j] != 0.0 and new * u[j] < 0.0:
            new = 0.0
        u[j] = new


@njit(cache=True)
def face_masses(fill_row, m_full, m):
    """Masses [kg] of the volumes centred on faces 0..nx of one layer: half of each neighbour."""
    nx = fill_row.shape[0]
    m[0] = 0.5 * fill_row[0] * m_full
    for k in range(1, nx):
        m[k] = 0.5 * (fill_row[k - 1] + fill_row[k]) * m_full
    m[nx] = 0.5 * fill_row[nx - 1] * m_full


@njit(cache=True)
def release_empty_faces(u, fill):
    """A face whose upwind element is empty carries nothing: its volume's material has moved on
    with the next face, so its velocity is reset to rest (it starts again when material arrives).
    Without this, a face behind the last material of a layer would accelerate for ever."""
    ny, nxp1 = u.shape
    nx = nxp1 - 1
    for i in range(ny):
        for k in range(1, nxp1):
            if u[i, k] > 0.0 and fill[i, k - 1] <= 0.0:
                u[i, k] = 0.0
            elif u[i, k] < 0.0 and (k == nx or fill[i, k] <= 0.0):
                u[i, k] = 0.0


@njit(cache=True)
def horizontal_fluxes(u, fill, m_line, dt, flux):
    """Mass [kg] crossing each face in one step, with the fill of the upwind element:
    flux[i, k] = m_line fill_up u[i, k] dt; face 0 (the back wall) carries nothing, face nx (the
    exit) only outwards. m_line = rho_b dy W [kg/m]: the mass per metre of a full layer."""
    ny, nxp1 = u.shape
    nx = nxp1 - 1
    for i in range(ny):
        flux[i, 0] = 0.0
        for k in range(1, nx):
            up = fill[i, k - 1] if u[i, k] > 0.0 else fill[i, k]
            flux[i, k] = m_line * up * u[i, k] * dt
        flux[i, nx] = m_line * fill[i, nx - 1] * max(u[i, nx], 0.0) * dt


@njit(cache=True)
def apply_fluxes(flux, col_mass, fill_old, fill_new, m_full, v, dt_area_rho):
    """Column masses from the face fluxes; the vertical velocity from continuity (constant density).

    The upward mass flow through the top of layer i of column j is what layers 0..i received
    from their sides minus what they kept; v at the element centre is the mean of its bottom and top
    face values. dt_area_rho = rho_b dx W dt. Returns the mass leaving through the exit [kg].
    """
    ny, nxp1 = flux.shape
    nx = nxp1 - 1
    for j in range(nx):
        dm = 0.0
        for i in range(ny):
            dm += flux[i, j] - flux[i, j + 1]
        col_mass[j] += dm
    fill_fractions(col_mass, m_full, fill_new)
    for j in range(nx):
        below = 0.0
        received = 0.0
        kept = 0.0
        for i in range(ny):
            received += flux[i, j] - flux[i, j + 1]
            kept += (fill_new[i, j] - fill_old[i, j]) * m_full
            top = (received - kept) / dt_area_rho
            v[i, j] = 0.5 * (below + top) if fill_new[i, j] > 0.0 else 0.0
            below = top
    out = 0.0
    for i in range(ny):
        out += flux[i, nx]
    return out
