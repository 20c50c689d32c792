"""The DEM time step, compiled: cell lists, contact forces with history, velocity Verlet.

State (struct of arrays, first `n` entries active): x, y, vx, vy [m, m/s], w [rad/s] (spin about z),
r [m], m [kg], inertia [kg m2], pid (particle ids, never reused). Contact history: each particle
keeps up to K slots (partner key, tangential spring xi [m]); the key is the partner's id, or
-(wall + 1) for a wall. Each particle computes its own contacts (a full neighbour list): no two
threads ever write the same particle, so the `prange` path gives exactly the serial result and a
run is deterministic either way (a test holds the two paths equal). A pair is computed twice, once from each side, with the same
floating-point operations, so the two forces are exactly opposite.

Walls: line segments (x0, y0) - (x1, y1) moving at (vx, vy); the contact point is the closest point
of the segment, so its ends are handled like any other point.
"""
import math

import numpy as np
from numba import njit, prange

from .contact import pair_force

EMPTY = -(2 ** 62)                 # an unused history slot
OK, TOO_MANY_CONTACTS, NONFINITE = 0, 1, 2
# material rows: 0 particle-particle, 1 particle-wall; columns:
K_N, DAMP, K_T, GAMMA_T, MU = 0, 1, 2, 3, 4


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


@njit(cache=True, inline="always")
def _slot(hid, i, key):
    """The history slot of particle i for `key`, a fresh one if new, or -1 if all are taken."""
    free = -1
    for s in range(hid.shape[1]):
        if hid[i, s] == key:
            return s
        if free < 0 and hid[i, s] == EMPTY:
            free = s
    return free


@njit(cache=True, inline="always")
def _wall_contact(i, k, x, y, r, walls):
    """(overlap, n_x, n_y) of particle i with wall segment k at its closest point; overlap <= 0 if
    they do not touch."""
    ax, ay = walls[k, 0], walls[k, 1]
    ex, ey = walls[k, 2] - ax, walls[k, 3] - ay
    u = min(max(((x[i] - ax) * ex + (y[i] - ay) * ey) / (ex * ex + ey * ey), 0.0), 1.0)
    dx = x[i] - (ax + u * ex)
    dy = y[i] - (ay + u * ey)
    d2 = dx * dx + dy * dy
    if d2 >= r[i] * r[i] or d2 <= 0.0:
        return 0.0, 0.0, 0.0
    dist = math.sqrt(d2)
    return r[i] - dist, dx / dist, dy / dist


@njit(cache=True, inline="always")
def _forces(lo, hi, x, y, vx, vy, w, r, m, pid, hid, hxi, seen, head, nxt, x0, y0, size, ncx, ncy,
            walls, mat, dt, fx, fy, tq, status):
    """Contact forces and torques on particles lo..hi-1 (each written only by its own iteration).
    The loop body is inline: a per-particle call would pass, and reference-count, every array."""
    n_slots = hid.shape[1]
    for i in range(lo, hi):
        f_x = 0.0
        f_y = 0.0
        t_z = 0.0
        bad = False
        for s in range(n_slots):
            seen[i, s] = False
        cx = min(max(int((x[i] - x0) / size), 0), ncx - 1)
        cy = min(max(int((y[i] - y0) / size), 0), ncy - 1)
        for gy in range(max(cy - 1, 0), min(cy + 2, ncy)):
            for gx in range(max(cx - 1, 0), min(cx + 2, ncx)):
                j = head[gy * ncx + gx]
                while j >= 0:
                    dx = x[i] - x[j]
                    dy = y[i] - y[j]
                    d2 = dx * dx + dy * dy
                    reach = r[i] + r[j]
                    if j != i and d2 < reach * reach and d2 > 0.0:
                        s = _slot(hid, i, pid[j])
                        if s < 0:
                            bad = True
                        else:
                            dist = math.sqrt(d2)
                            nx_ = dx / dist
                            ny_ = dy / dist
                            delta = reach - dist
                            arm_i = r[i] - 0.5 * delta     # lever arms to the contact point, the
                            arm_j = r[j] - 0.5 * delta     # middle of the overlap (conserves L)
                            xi = hxi[i, s] if hid[i, s] == pid[j] else 0.0
                            f_n, f_t, xi = pair_force(nx_, ny_, delta, vx[i] - vx[j], vy[i] - vy[j],
                                                      arm_i * w[i] + arm_j * w[j],
                                                      m[i] * m[j] / (m[i] + m[j]), xi, mat[0, K_N],
                                                      mat[0, DAMP], mat[0, K_T], mat[0, GAMMA_T],
                                                      mat[0, MU], dt)
                            hid[i, s] = pid[j]
                            hxi[i, s] = xi
                            seen[i, s] = True
                            f_x += f_n * nx_ - f_t * ny_
                            f_y += f_n * ny_ + f_t * nx_
                            t_z -= arm_i * f_t
                    j = nxt[j]
        for k in range(walls.shape[0]):
            delta, nx_, ny_ = _wall_contact(i, k, x, y, r, walls)
            if delta > 0.0:
                key = -(k + 1)
                s = _slot(hid, i, key)
                if s < 0:
                    bad = True
                else:
                    xi = hxi[i, s] if hid[i, s] == key else 0.0
                    f_n, f_t, xi = pair_force(nx_, ny_, delta, vx[i] - walls[k, 4], vy[i] - walls[k, 5],
                                              r[i] * w[i], m[i], xi, mat[1, K_N], mat[1, DAMP],
                                              mat[1, K_T], mat[1, GAMMA_T], mat[1, MU], dt)
                    hid[i, s] = key
                    hxi[i, s] = xi
                    seen[i, s] = True
                    f_x += f_n * nx_ - f_t * ny_
                    f_y += f_n * ny_ + f_t * nx_
                    t_z -= r[i] * f_t
        for s in range(n_slots):                  # contacts that ended lose their spring
            if not seen[i, s]:
                hid[i, s] = EMPTY
                hxi[i, s] = 0.0
        fx[i] = f_x
        fy[i] = f_y
        tq[i] = t_z
        status[i] = TOO_MANY_CONTACTS if bad else OK


@njit(cache=True)
def forces_serial(n, x, y, vx, vy, w, r, m, pid, hid, hxi, seen, head, nxt, x0, y0, size, ncx, ncy,
                  walls, mat, dt, fx, fy, tq, status):
    _forces(0, n, x, y, vx, vy, w, r, m, pid, hid, hxi, seen, head, nxt, x0, y0, size, ncx, ncy,
            walls, mat, dt, fx, fy, tq, status)


@njit(cache=True, parallel=True)
def forces_parallel(n, x, y, vx, vy, w, r, m, pid, hid, hxi, seen, head, nxt, x0, y0, size, ncx, ncy,
                    walls, mat, dt, fx, fy, tq, status, threads):
    """The same, one contiguous block of particles per thread (a `prange` over the particles
    themselves ran no faster than serial here); the results are those of `forces_serial`."""
    blocks = max(1, min(threads, n))
    for b in prange(blocks):
        _forces(b * n // blocks, (b + 1) * n // blocks, x, y, vx, vy, w, r, m, pid, hid, hxi, seen,
                head, nxt, x0, y0, size, ncx, ncy, walls, mat, dt, fx, fy, tq, status)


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


@njit(cache=True)
def move_walls(walls, dt):
    for k in range(walls.shape[0]):
        walls[k, 0] += walls[k, 4] * dt
        walls[k, 1] += walls[k, 5] * dt
        walls[k, 2] += walls[k, 4] * dt
        walls[k, 3] += walls[k, 5] * dt


def make_cells(x0, y0, x1, y1, r_max):
    """Cell grid over the box [x0, x1] x [y0, y1] with cells no smaller than a contact's reach."""
    size = 2.0 * r_max
    ncx = max(1, int((x1 - x0) / size))
    ncy = max(1, int((y1 - y0) / size))
    size = max((x1 - x0) / ncx, (y1 - y0) / ncy)
    return size, ncx, ncy, np.full(ncx * ncy, -1, np.int64)


@njit(cache=True)
def predict(n, vx, vy, w, fx, fy, tq, m, inertia, gx, gy, half_dt, px, py, pw):
    """Velocities at the end of the step predicted from the last forces, for the dashpots: with the
    half-step velocities the damping lags by dt / 2 and e_n is only first-order accurate in dt."""
    for i in range(n):
        px[i] = vx[i] + (fx[i] / m[i] + gx) * half_dt
        py[i] = vy[i] + (fy[i] / m[i] + gy) * half_dt
        pw[i] = w[i] + tq[i] / inertia[i] * half_dt


@njit(cache=True)
def run_steps(n_steps, n, x, y, vx, vy, w, r, m, inertia, pid, hid, hxi, seen, head, nxt, fx, fy, tq,
              status, x0, y0, size, ncx, ncy, walls, mat, gx, gy, dt, threads, pvx, pvy, pw):
    """n_steps of velocity Verlet (the forces of the last step are in fx, fy, tq on entry and exit);
    `threads` > 1 computes the forces in that many blocks in parallel. Returns (status, steps done)."""
    half = 0.5 * dt
    for step in range(n_steps):
        kick(n, vx, vy, w, fx, fy, tq, m, inertia, gx, gy, half)
        drift(n, x, y, vx, vy, dt)
        move_walls(walls, dt)
        build_cells(x, y, n, x0, y0, size, ncx, ncy, head, nxt)
        predict(n, vx, vy, w, fx, fy, tq, m, inertia, gx, gy, half, pvx, pvy, pw)
        if threads > 1:
            forces_parallel(n, x, y, pvx, pvy, pw, r, m, pid, hid, hxi, seen, head, nxt, x0, y0, size,
                            ncx, ncy, walls, mat, dt, fx, fy, tq, status, threads)
        else:
            forces_serial(n, x, y, pvx, pvy, pw, r, m, pid, hid, hxi, seen, head, nxt, x0, y0, size,
                          ncx, ncy, walls, mat, dt, fx, fy, tq, status)
        for i in range(n):
            if status[i] != OK:
                return status[i], step
        kick(n, vx, vy, w, fx, fy, tq, m, inertia, gx, gy, half)
        for i in range(n):
            if not (math.isfinite(vx[i]) and math.isfinite(vy[i])):
                return NONFINITE, step
    return OK, n_steps
