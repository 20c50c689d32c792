"""The DEM time step, compiled: Verlet neighbour lists, contact forces with history, velocity Verlet.

State (struct of arrays, first `n` entries active): x, y, vx, vy [m, m/s], w [rad/s] (spin about z),
r [m], m [kg], inertia [kg m2], pid (particle ids, never reused).

Neighbour lists (Verlet lists with a skin, as in LAMMPS): every particle keeps up to K entries:
nidx (a partner's index, or -(wall + 1) for a wall), nkey (the partner's id, or the same negative
wall key) and xi [m], the tangential spring of that contact, which therefore needs no search. The
lists hold every particle and wall within reach + skin and are rebuilt from cell lists when some
particle or wall has moved more than skin / 2 since the last build; a rebuild carries each spring
over by its key. Each particle computes its own contacts (a full list): no two threads ever write
the same particle, so the threaded path gives exactly the serial result (tested). A pair is
computed twice, once from each side, with the same operations: the two forces are exactly opposite.

Walls (walls.py): segments and circles moved by their laws; the contact point is the closest point
of the wall, so a segment's ends are handled like any other point, and the wall's velocity there
(translation and rotation) enters the contact, so a moving wall drags particles by friction.
"""
import math

import numpy as np
from numba import njit, prange

from .contact import pair_force, rolling_torque
from .walls import AX, AY, BX, BY, OMEGA, place_walls, wall_gap, wall_velocity

EMPTY = -(2 ** 62)                 # an unused list entry
OK, TOO_MANY_NEIGHBOURS, NONFINITE = 0, 1, 2
# material rows: 0 particle-particle, 1 particle-wall; columns:
K_N, DAMP, K_T, GAMMA_T, MU, MU_R = 0, 1, 2, 3, 4, 5
# per list entry: springs nxi[i, a] = (xi, M_r), pair constants npair[i, a] = (gamma_n, R*)


@njit(cache=True)
def build_cells(x, y, n, x0, y0, size, ncx, ncy, head, nxt):
    """Linked-list cell lists: head[c] is the last particle put in cell c, nxt[i] the one before.
    Particles outside the grid are clamped into its border cells (they are removed elsewhere)."""
    head[:] = -1
    for i in range(n):
        cx = min(max(int((x[i] - x0) / size), 0), ncx - 1)
        cy = min(max(int((y[i] - y0) / size), 0), ncy - 1)
        c = cy * ncx + cx
        nxt[i] = head[c]
        head[c] = i


@njit(cache=True)
def build_neighbours(n, x, y, r, m, pid, head, nxt, x0, y0, size, ncx, ncy, walls, mat, skin, nidx,
                     nkey, nxi, ngam, nn, tmp_idx, tmp_key, tmp_xi):
    """Rebuild every list (particles and walls within reach + skin), carrying springs over by key;
    each entry also gets its pair's normal damping gamma_n = C sqrt(m_eff) (Eq. 4-12), fixed for
    the pair. Returns OK or TOO_MANY_NEIGHBOURS."""
    slots = nidx.shape[1]
    for i in range(n):
        c = 0
        cx = min(max(int((x[i] - x0) / size), 0), ncx - 1)
        cy = min(max(int((y[i] - y0) / size), 0), ncy - 1)
        for gy in range(max(cy - 1, 0), min(cy + 2, ncy)):
            for gx in range(max(cx - 1, 0), min(cx + 2, ncx)):
                j = head[gy * ncx + gx]
                while j >= 0:
                    dx = x[i] - x[j]
                    dy = y[i] - y[j]
                    reach = r[i] + r[j] + skin
                    if j != i and dx * dx + dy * dy < reach * reach:
                        if c == slots:
                            return TOO_MANY_NEIGHBOURS
                        tmp_idx[c] = j
                        tmp_key[c] = pid[j]
                        c += 1
                    j = nxt[j]
        for k in range(walls.shape[0]):
            if wall_gap(i, k, x, y, r, walls)[0] > -skin:
                if c == slots:
                    return TOO_MANY_NEIGHBOURS
                tmp_idx[c] = -(k + 1)
                tmp_key[c] = -(k + 1)
                c += 1
        for a in range(c):                        # springs carried over by key
            tmp_xi[a, 0] = 0.0
            tmp_xi[a, 1] = 0.0
            for b in range(nn[i]):
                if nkey[i, b] == tmp_key[a]:
                    tmp_xi[a, 0] = nxi[i, b, 0]
                    tmp_xi[a, 1] = nxi[i, b, 1]
                    break
        for a in range(slots):
            if a < c:
                j = tmp_idx[a]
                nidx[i, a], nkey[i, a] = j, tmp_key[a]
                nxi[i, a, 0], nxi[i, a, 1] = tmp_xi[a, 0], tmp_xi[a, 1]
                if j >= 0:
                    ngam[i, a, 0] = mat[0, DAMP] * math.sqrt(m[i] * m[j] / (m[i] + m[j]))
                    ngam[i, a, 1] = r[i] * r[j] / (r[i] + r[j])
                else:
                    ngam[i, a, 0] = mat[1, DAMP] * math.sqrt(m[i])
                    ngam[i, a, 1] = r[i]
            else:
                nidx[i, a], nkey[i, a] = 0, EMPTY
                nxi[i, a, 0] = nxi[i, a, 1] = ngam[i, a, 0] = ngam[i, a, 1] = 0.0
        nn[i] = c
    return OK


@njit(cache=True, inline="always")
def _forces(lo, hi, x, y, vx, vy, w, r, nidx, nxi, ngam, nn, walls, mat, dt, fx, fy, tq):
    """Contact forces and torques on particles lo..hi-1 from their lists (each particle written
    only by its own iteration); a listed pair not in contact has its spring reset."""
    for i in range(lo, hi):
        f_x = 0.0
        f_y = 0.0
        t_z = 0.0
        for a in range(nn[i]):
            j = nidx[i, a]
            row = 0 if j >= 0 else 1
            if j >= 0:
                dx = x[i] - x[j]
                dy = y[i] - y[j]
                d2 = dx * dx + dy * dy
                reach = r[i] + r[j]
                if d2 >= reach * reach or d2 <= 0.0:
                    nxi[i, a, 0] = nxi[i, a, 1] = 0.0
                    continue
                dist = math.sqrt(d2)
                nx_ = dx / dist
                ny_ = dy / dist
                delta = reach - dist
                arm_i = r[i] - 0.5 * delta             # lever arms to the contact point, the
                arm_j = r[j] - 0.5 * delta             # middle of the overlap (conserves L)
                spin = arm_i * w[i] + arm_j * w[j]
                dvx, dvy, w_rel = vx[i] - vx[j], vy[i] - vy[j], w[i] - w[j]
            else:
                k = -j - 1
                delta, nx_, ny_, cx, cy = wall_gap(i, k, x, y, r, walls)
                if delta <= 0.0 or (nx_ == 0.0 and ny_ == 0.0):
                    nxi[i, a, 0] = nxi[i, a, 1] = 0.0
                    continue
                arm_i = r[i]
                spin = r[i] * w[i]
                wvx, wvy = wall_velocity(k, cx, cy, walls)
                dvx, dvy, w_rel = vx[i] - wvx, vy[i] - wvy, w[i] - walls[k, OMEGA]
            f_n, f_t, nxi[i, a, 0] = pair_force(nx_, ny_, delta, dvx, dvy, spin, ngam[i, a, 0],
                                                nxi[i, a, 0], mat[row, K_N], mat[row, K_T],
                                                mat[row, GAMMA_T], mat[row, MU], dt)
            f_x += f_n * nx_ - f_t * ny_
            f_y += f_n * ny_ + f_t * nx_
            t_z -= arm_i * f_t
            if mat[row, MU_R] > 0.0:
                nxi[i, a, 1] = rolling_torque(nxi[i, a, 1], w_rel, ngam[i, a, 1], f_n, mat[row, K_N],
                                              mat[row, MU_R], dt)
                t_z += nxi[i, a, 1]
        fx[i] = f_x
        fy[i] = f_y
        tq[i] = t_z


@njit(cache=True)
def forces_serial(n, x, y, vx, vy, w, r, nidx, nxi, ngam, nn, walls, mat, dt, fx, fy, tq):
    _forces(0, n, x, y, vx, vy, w, r, nidx, nxi, ngam, nn, walls, mat, dt, fx, fy, tq)


@njit(cache=True, parallel=True)
def forces_parallel(n, x, y, vx, vy, w, r, nidx, nxi, ngam, nn, walls, mat, dt, fx, fy, tq, threads):
    """The same, one contiguous block of particles per thread (a `prange` over the particles
    themselves ran no faster than serial here); the results are those of `forces_serial`."""
    blocks = max(1, min(threads, n))
    for b in prange(blocks):
        _forces(b * n // blocks, (b + 1) * n // blocks, x, y, vx, vy, w, r, nidx, nxi, ngam, nn, walls,
                mat, dt, fx, fy, tq)


@njit(cache=True)
def needs_rebuild(n, x, y, x_ref, y_ref, walls, walls_ref, skin):
    """True once a particle or a wall end has moved more than skin / 2 since the last build."""
    lim = 0.25 * skin * skin
    for i in range(n):
        if (x[i] - x_ref[i]) ** 2 + (y[i] - y_ref[i]) ** 2 > lim:
            return True
    for k in range(walls.shape[0]):
        if ((walls[k, AX] - walls_ref[k, AX]) ** 2 + (walls[k, AY] - walls_ref[k, AY]) ** 2 > lim
                or (walls[k, BX] - walls_ref[k, BX]) ** 2 + (walls[k, BY] - walls_ref[k, BY]) ** 2 > lim):
            return True
    return False


@njit(cache=True)
def kick(n, vx, vy, w, fx, fy, tq, m, inertia, gx, gy, half_dt):
    """Half a velocity-Verlet kick: v += (F / m + g) dt / 2, w += (T / J) dt / 2 (Eq. 4-2, 4-3)."""
    for i in range(n):
        vx[i] += (fx[i] / m[i] + gx) * half_dt
        vy[i] += (fy[i] / m[i] + gy) * half_dt
        w[i] += tq[i] / inertia[i] * half_dt


@njit(cache=True)
def drift(n, x, y, vx, vy, dt):
    for i in range(n):
        x[i] += vx[i] * dt
        y[i] += vy[i] * dt


def make_cells(x0, y0, x1, y1, r_max, skin):
    """Cell grid over the box [x0, x1] x [y0, y1] with cells no smaller than a list's reach."""
    size = 2.0 * r_max + skin
    ncx = max(1, int((x1 - x0) / size))
    ncy = max(1, int((y1 - y0) / size))
    size = max((x1 - x0) / ncx, (y1 - y0) / ncy)
    return size, ncx, ncy, np.full(ncx * ncy, -1, np.int64)


@njit(cache=True)
def fluid_forces(n, r, m, vx, vy, fluid, rho_p, gx, gy, fx, fy):
    """Buoyancy and drag of a surrounding fluid (dissertation section 4.1), added to fx, fy [N]:
    F_b = -rho_f V g with V = m / rho_p, F_d = 1/2 rho_f C_D pi r^2 |u_f - v| (u_f - v).
    fluid = (rho_f [kg/m3], u_f, v_f [m/s], C_D); nothing when rho_f = 0."""
    rho_f, uf, vf, cd = fluid[0], fluid[1], fluid[2], fluid[3]
    if rho_f <= 0.0:
        return
    for i in range(n):
        vol = m[i] / rho_p
        dx, dy = uf - vx[i], vf - vy[i]
        k = 0.5 * rho_f * cd * math.pi * r[i] * r[i] * math.sqrt(dx * dx + dy * dy)
        fx[i] += -rho_f * vol * gx + k * dx
        fy[i] += -rho_f * vol * gy + k * dy


@njit(cache=True)
def predict(n, vx, vy, w, fx, fy, tq, m, inertia, gx, gy, half_dt, px, py, pw):
    """Velocities at the end of the step predicted from the last forces, for the dashpots: with the
    half-step velocities the damping lags by dt / 2 and e_n is only first-order accurate in dt."""
    for i in range(n):
        px[i] = vx[i] + (fx[i] / m[i] + gx) * half_dt
        py[i] = vy[i] + (fy[i] / m[i] + gy) * half_dt
        pw[i] = w[i] + tq[i] / inertia[i] * half_dt


@njit(cache=True)
def rebuild(n, x, y, r, m, pid, head, nxt, x0, y0, size, ncx, ncy, walls, mat, skin, nidx, nkey, nxi,
            ngam, nn, tmp_idx, tmp_key, tmp_xi, x_ref, y_ref, walls_ref):
    build_cells(x, y, n, x0, y0, size, ncx, ncy, head, nxt)
    status = build_neighbours(n, x, y, r, m, pid, head, nxt, x0, y0, size, ncx, ncy, walls, mat, skin,
                              nidx, nkey, nxi, ngam, nn, tmp_idx, tmp_key, tmp_xi)
    x_ref[:n] = x[:n]
    y_ref[:n] = y[:n]
    walls_ref[:, :] = walls
    return status


@njit(cache=True)
def run_steps(n_steps, step0, n, x, y, vx, vy, w, r, m, inertia, pid, head, nxt, nidx, nkey, nxi, ngam, nn,
              tmp_idx, tmp_key, tmp_xi, x_ref, y_ref, walls_ref, fx, fy, tq, x0, y0, size, ncx, ncy,
              walls, wall_base, wall_law, wall_par, skin, mat, gx, gy, dt, threads, pvx, pvy, pw,
              fluid, rho_p):
    """n_steps of velocity Verlet from step index step0 (the forces of the last step are in fx, fy,
    tq on entry and exit; the walls are placed by their laws at each step's end time);
    `threads` > 1 computes the forces in that many blocks in parallel. Returns (status, steps done,
    list rebuilds)."""
    half = 0.5 * dt
    builds = 0
    for step in range(n_steps):
        kick(n, vx, vy, w, fx, fy, tq, m, inertia, gx, gy, half)
        drift(n, x, y, vx, vy, dt)
        place_walls((step0 + step + 1) * dt, wall_base, wall_law, wall_par, walls)
        if needs_rebuild(n, x, y, x_ref, y_ref, walls, walls_ref, skin):
            builds += 1
            if rebuild(n, x, y, r, m, pid, head, nxt, x0, y0, size, ncx, ncy, walls, mat, skin, nidx, nkey,
                       nxi, ngam, nn, tmp_idx, tmp_key, tmp_xi, x_ref, y_ref, walls_ref) != OK:
                return TOO_MANY_NEIGHBOURS, step, builds
        predict(n, vx, vy, w, fx, fy, tq, m, inertia, gx, gy, half, pvx, pvy, pw)
        if threads > 1:
            forces_parallel(n, x, y, pvx, pvy, pw, r, nidx, nxi, ngam, nn, walls, mat, dt, fx, fy, tq, threads)
        else:
            forces_serial(n, x, y, pvx, pvy, pw, r, nidx, nxi, ngam, nn, walls, mat, dt, fx, fy, tq)
        fluid_forces(n, r, m, pvx, pvy, fluid, rho_p, gx, gy, fx, fy)
        kick(n, vx, vy, w, fx, fy, tq, m, inertia, gx, gy, half)
        for i in range(n):
            if not (math.isfinite(vx[i]) and math.isfinite(vy[i])):
                return NONFINITE, step, builds
    return OK, n_steps, builds
