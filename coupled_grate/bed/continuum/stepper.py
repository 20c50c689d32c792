"""The continuum bed's time step, compiled: feeding, overbed particles, element momentum, continuity.

One call advances many steps without returning to Python. A step of dt is split into n_sub equal
sub-steps when the bed's fastest signal (the speed of a pressure wave sqrt(K g_n h) plus the
fastest element) would cross more than WAVE_CFL (resp. TRANSPORT_CFL) of an element: the
explicit momentum / continuity update is stable only below that; the sub-step count is logged.

Within a sub-step: (1) particles fly (Eq. 2a, 2b), slide (Eq. 3) and are deposited; (2) every layer's
accelerations are solved (Eq. 5-7, Thomas), velocities updated; (3) mass moves between columns by
upwind face fluxes and each column is restacked at constant density (the vertical velocity).
"""
import math

import numpy as np
from numba import njit

from ..vibration import vibration_acceleration
from .elements import (MAX_ACTIVE_SET_ITERATIONS, apply_fluxes, face_drive, face_masses,
                       fill_fractions, horizontal_fluxes, layer_accelerations, release_empty_faces,
                       update_velocity)
from .overbed import FLYING, FREE, SLIDING, drag_rate, flight, slide, surface, to_grate, to_world
from .state import deposit, transport

OK, NEED_CAPACITY, GRID_FULL, NONFINITE, DIVERGED, NEGATIVE_MASS = 0, 1, 2, 3, 4, 5
WAVE_CFL = 0.9
TRANSPORT_CFL = 0.5
U_DIVERGED = 100.0  # m/s: no pellet bed moves this fast on a grate
# counters[]: fed mass, mass out at the exit (bed), mass out of the domain (particles), sub-steps,
# layer solves whose active set did not settle within MAX_ACTIVE_SET_ITERATIONS
FED, OUT_BED, OUT_PARTICLES, SUBSTEPS, UNSETTLED = 0, 1, 2, 3, 4
N_COUNTERS = 5


@njit(cache=True)
def _release(t0, t1, next_release, feed_interval, feed_start, feed_stop, pstate):
    """Number of feed particles due in [t0, t1), or -1 if there are not enough free slots."""
    if feed_interval <= 0.0:
        return 0
    n = 0
    k = next_release[0]
    while True:
        tk = feed_start + k * feed_interval
        if tk >= t1 or tk >= feed_stop:
            break
        n += 1
        k += 1
    free = 0
    for q in range(pstate.shape[0]):
        if pstate[q] == FREE:
            free += 1
    return n if free >= n else -1


@njit(cache=True)
def _fly(q, px, py, pu, pv, ps, hcol, dx, dy, length, ct, st, theta, diameter, m_p,
         mu_d, restitution, rho_gas, c_drag, u_gas, v_gas, g, h):
    """Advance particle q in flight by h (Eq. 2a, 2b). Returns (state, time left [s]): FREE if it
    left the domain, SLIDING with the time left after it landed, or FLYING.

    The landing point is interpolated between the last position above the surface and the first
    below it. On impact the normal velocity w < 0 is replaced by -e w and, friction being a reaction
    to the normal force (Sousa & Azevedo Fig. 1, Eq. 3), the impulsive normal force m (1 + e)|w|
    takes up to mu_d (1 + e)|w| off the tangential speed (Coulomb friction over the impact)."""
    speed = math.sqrt(pu[q] ** 2 + pv[q] ** 2) + g * h
    n = max(1, int(math.ceil(speed * h / (0.5 * min(dx, dy)))))
    hp = h / n
    X, Z = to_world(px[q], py[q], ct, st)
    u, v = pu[q], pv[q]
    above = py[q] - surface(px[q], hcol, dx)[0]
    for step in range(n):
        X0, Z0, u0, v0 = X, Z, u, v
        A = drag_rate(diameter, m_p, rho_gas, c_drag, u_gas - u, v_gas - v)
        u, v, X, Z = flight(u, v, X, Z, u_gas, v_gas, A, g, hp)
        x, y = to_grate(X, Z, ct, st)
        if x >= length:
            return FREE, 0.0
        if x < 0.0:                       # back wall at the feeder end: loses its x velocity
            x = 0.0
            vx = u * ct - v * st
            u -= vx * ct
            v += vx * st
            X, Z = to_world(x, y, ct, st)
        below = y - surface(x, hcol, dx)[0]
        if below <= 0.0:
            f = above / (above - below) if above > 0.0 else 0.0
            X, Z = X0 + f * (X - X0), Z0 + f * (Z - Z0)
            u, v = u0 + f * (u - u0), v0 + f * (v - v0)
            x, y = to_grate(X, Z, ct, st)
            x = min(max(x, 0.0), length * (1.0 - 1e-12))
            hs, slope = surface(x, hcol, dx)
            alpha = theta - math.atan(slope)
            ca, sa = math.cos(alpha), math.sin(alpha)
            s = u * ca - v * sa           # along the surface, downhill positive
            w = u * sa + v * ca           # normal to it, outward positive
            px[q], py[q] = x, hs
            if w < 0.0:                   # impact: Eq. 3 with the impulsive normal force
                s = math.copysign(max(0.0, abs(s) + mu_d * (1.0 + restitution) * w), s)
                w = -restitution * w
            if w * w < g * diameter:      # rebound lower than d/2: it slides (Eq. 3)
                ps[q] = s
                pv[q] = 0.0               # from now on: the count of rests (see _slide)
                return SLIDING, (1.0 - f) * hp + (n - 1 - step) * hp
            u, v = s * ca + w * sa, -s * sa + w * ca
            X, Z = to_world(x, hs, ct, st)
            below = 0.0
        above = below
    px[q], py[q] = to_grate(X, Z, ct, st)
    pu[q], pv[q] = u, v
    return FLYING, 0.0


@njit(cache=True)
def _slide(q, px, py, pv, ps, hcol, dx, length, theta, mu_d, g, h):
    """Advance a sliding particle by h (Eq. 3). Returns -1 if it left over the grate's exit, the
    column j >= 0 where it stopped, or -2 if it is still sliding.

    A particle brought to rest on a slope steeper than mu_d slides back; brought to rest a second
    time it is trapped in a hollow of the surface and is deposited at its bottom (pv counts these
    rests while the particle slides; it holds no velocity then). One sliding into the back wall is
    deposited in the corner (column 0)."""
    if h <= 0.0:
        return -2
    n = max(1, int(math.ceil(abs(ps[q]) * h / (0.5 * dx) + 1e-12)))
    hp = h / n
    nx = hcol.shape[0]
    for _ in range(n):
        hs, slope = surface(px[q], hcol, dx)
        alpha = theta - math.atan(slope)
        moving = ps[q] != 0.0
        s, stopped = slide(ps[q], alpha, mu_d, g, hp)
        j = min(nx - 1, int(px[q] / dx))
        if stopped:
            return j
        if moving and s == 0.0:
            pv[q] += 1.0
            if pv[q] >= 2.0:
                k = j + 1 if alpha > 0.0 else j - 1
                return k if 0 <= k < nx and hcol[k] < hcol[j] else j
        x = px[q] + s * hp / math.sqrt(1.0 + slope * slope)
        if x >= length:
            return -1
        if x <= 0.0:                      # into the corner with the back wall: it stays there
            return 0
        px[q] = x
        py[q] = surface(x, hcol, dx)[0]
        ps[q] = s
    return -2


@njit(cache=True)
def _particles(px, py, pu, pv, ps, pstate, col_mass, hcol, counters, dx, dy, length, theta,
               diameter, m_p, mu_d, restitution, rho_gas, c_drag, u_gas, v_gas, g, h,
               Q, q_fresh, q_out, m_full, work):
    """Fly, slide and deposit the overbed particles for h [s]. A burning bed's elements carry their
    contents Q (ny, nx, nq): a landing particle brings the fresh fuel's q_fresh into the surface
    element of its column (restacked: state.py), one leaving the domain takes it to q_out."""
    ct, st = math.cos(theta), math.sin(theta)
    nq = q_fresh.shape[0]
    for q in range(pstate.shape[0]):
        left = h
        if pstate[q] == FLYING:
            pstate[q], left = _fly(q, px, py, pu, pv, ps, hcol, dx, dy, length, ct, st, theta,
                                   diameter, m_p, mu_d, restitution, rho_gas, c_drag, u_gas, v_gas, g, h)
            if pstate[q] == FREE:
                counters[OUT_PARTICLES] += m_p
                for c in range(nq):
                    q_out[c] += q_fresh[c]
        if pstate[q] == SLIDING:
            where = _slide(q, px, py, pv, ps, hcol, dx, length, theta, mu_d, g, left)
            if where == -1:
                pstate[q] = FREE
                counters[OUT_PARTICLES] += m_p
                for c in range(nq):
                    q_out[c] += q_fresh[c]
            elif where >= 0:
                pstate[q] = FREE
                if nq > 0:
                    deposit(Q, where, col_mass[where], m_full, q_fresh, work)
                col_mass[where] += m_p


@njit(cache=True)
def _bed(col_mass, u, v, fill_old, fill_new, flux, hcol, drive, fric, g_n, m, acc, astar, locked,
         held, lower, diag, upper, rhs, work, prev, counters, g_sin, mu, k_earth, m_full, m_line, dx,
         area_rho, h, Q, q_out, dQ, qwork):
    """One sub-step of the element momentum balance and continuity; returns (mass out [kg], whether
    anything moved).

    u: (ny, nx + 1) face velocities; g_n, drive, fric: (nx + 1) at the faces; area_rho = rho_b dx W."""
    ny, nxp1 = u.shape
    for k in range(nxp1):
        fric[k] = mu * g_n[k]
    face_drive(hcol, dx, g_sin, g_n, k_earth, drive)
    at_rest = True
    for k in range(1, nxp1):
        if abs(drive[k]) > fric[k]:
            at_rest = False
            break
    if at_rest:
        for i in range(ny):
            for k in range(nxp1):
                if u[i, k] != 0.0:
                    at_rest = False
    if at_rest:                          # every volume resting below its yield: nothing moves
        v[:, :] = 0.0
        return 0.0, False
    fill_fractions(col_mass, m_full, fill_old)
    for i in range(ny):
        face_masses(fill_old[i], m_full, m)
        solves = layer_accelerations(m, u[i], drive, fric, acc, astar, locked, held, lower, diag,
                                     upper, rhs, work, prev)
        if solves > MAX_ACTIVE_SET_ITERATIONS:
            counters[UNSETTLED] += 1
        update_velocity(u[i], acc, m, h)
    release_empty_faces(u, fill_old)
    horizontal_fluxes(u, fill_old, m_line, h, flux)
    if Q.shape[2] > 0:
        transport(flux, Q, q_out, m_full, dQ, qwork)
    return apply_fluxes(flux, col_mass, fill_old, fill_new, m_full, v, area_rho * h), True


@njit(cache=True)
def _substeps(col_mass, u, hcol, dt, dx, area_rho, g_sin, g_n_max, mu, k_earth):
    """Sub-steps needed in a step of dt: a pressure wave sqrt(K g_n h) may cross WAVE_CFL of an
    element per sub-step, and the fastest face, with what it can gain in the step (the largest
    acceleration weight, pressure and friction allow), TRANSPORT_CFL of one."""
    nx = col_mass.shape[0]
    hmax = 0.0
    slope = 0.0
    for j in range(nx):
        hcol[j] = col_mass[j] / area_rho
        hmax = max(hmax, hcol[j])
        if j > 0:
            slope = max(slope, abs(hcol[j] - hcol[j - 1]) / dx)
    umax = 0.0
    for i in range(u.shape[0]):
        for k in range(u.shape[1]):
            umax = max(umax, abs(u[i, k]))
    a_max = abs(g_sin) + k_earth * g_n_max * slope + mu * g_n_max
    wave = math.sqrt(k_earth * g_n_max * hmax)
    return max(1, int(math.ceil(max(wave * dt / (WAVE_CFL * dx),
                                    (umax + a_max * dt) * dt / (TRANSPORT_CFL * dx)))))


@njit(cache=True)
def _check_and_integrate(u, v, u_int, v_int, col_mass, m_full, h):
    """Stop on a non-finite or diverging velocity or a negative column mass (never clipped);
    otherwise add the sub-step to the velocity integrals. Returns (status, layer, face or column)."""
    ny, nxp1 = u.shape
    for j in range(nxp1 - 1):
        if col_mass[j] < -1e-12 * m_full:
            return NEGATIVE_MASS, 0, j
    for i in range(ny):
        for k in range(nxp1):
            if not math.isfinite(u[i, k]):
                return NONFINITE, i, k
            if abs(u[i, k]) > U_DIVERGED:
                return DIVERGED, i, k
            u_int[i, k] += u[i, k] * h
        for j in range(nxp1 - 1):
            if not math.isfinite(v[i, j]):
                return NONFINITE, i, j
            v_int[i, j] += v[i, j] * h
    return OK, 0, 0


@njit(cache=True)
def advance(n_steps, step0, dt, col_mass, u, v, u_int, v_int, px, py, pu, pv, ps, pstate,
            counters, next_release, theta, length, width, dy, rho_b, mu, k_earth,
            vib_law, vib_r, vib_f, vib_period, vib_on, vib_start, vib_cycles, vib_exit_ratio,
            diameter, m_p, mu_d, restitution, rho_gas, c_drag, u_gas, v_gas,
            feed_interval, feed_start, feed_stop, feed_x, feed_y, feed_u, feed_v, g, Q, q_fresh, q_out):
    """Advance the bed n_steps steps of dt from step index step0 (t = step0 dt).

    A burning bed's element contents Q (ny, nx, nq) move with its solids (state.py), the fed
    particles bringing q_fresh (nq,) each, what leaves the grate summed in q_out (nq,); nq = 0:
    a bed that does not convert.

    u, u_int: (ny, nx + 1) on the faces; v, v_int: (ny, nx) at the element centres.
    Returns (status, steps done, i, j): status OK, or NEED_CAPACITY (particle arrays full, nothing
    of that step done), GRID_FULL (column j reached the grid top), NONFINITE / DIVERGED (layer i,
    face or column j), NEGATIVE_MASS (column j).
    """
    ny, nx = v.shape
    dx = length / nx
    m_full = rho_b * dx * dy * width
    m_line = rho_b * dy * width
    g_sin, g_cos = g * math.sin(theta), g * math.cos(theta)
    amp = vib_r * (2.0 * math.pi * vib_f) ** 2 if vib_law != 0 else 0.0
    fill_old = np.empty((ny, nx))
    fill_new = np.empty((ny, nx))
    flux = np.empty((ny, nx + 1))
    hcol = np.empty(nx)
    drive = np.empty(nx + 1)
    fric = np.empty(nx + 1)
    g_n = np.empty(nx + 1)
    scratch = np.zeros((9, nx + 1))
    m, acc, astar, lower, diag, upper, rhs, work, prev = (scratch[0], scratch[1], scratch[2], scratch[3],
                                                          scratch[4], scratch[5], scratch[6], scratch[7],
                                                          scratch[8])
    locked = np.zeros(nx + 1, np.bool_)
    held = np.zeros(nx + 1, np.bool_)
    dQ = np.zeros(Q.shape)
    qwork = np.zeros((ny, Q.shape[2]))
    for n in range(n_steps):
        t = (step0 + n) * dt
        due = _release(t, t + dt, next_release, feed_interval, feed_start, feed_stop, pstate)
        if due < 0:
            return NEED_CAPACITY, n, 0, 0
        q = 0
        for _ in range(due):
            while pstate[q] != FREE:
                q += 1
            px[q], py[q], pu[q], pv[q], ps[q], pstate[q] = feed_x, feed_y, feed_u, feed_v, 0.0, FLYING
            counters[FED] += m_p
            next_release[0] += 1
        n_sub = _substeps(col_mass, u, hcol, dt, dx, rho_b * dx * width, g_sin, g_cos + amp, mu, k_earth)
        h = dt / n_sub
        for sub in range(n_sub):
            tm = t + (sub + 0.5) * h
            a_v = vibration_acceleration(tm, vib_law, vib_r, vib_f, vib_period, vib_on, vib_start, vib_cycles)
            for k in range(nx + 1):
                g_n[k] = max(0.0, g_cos + a_v * (1.0 - (1.0 - vib_exit_ratio) * k / nx))
            for j in range(nx):
                hcol[j] = col_mass[j] / (rho_b * dx * width)
            _particles(px, py, pu, pv, ps, pstate, col_mass, hcol, counters, dx, dy, length, theta,
                       diameter, m_p, mu_d, restitution, rho_gas, c_drag, u_gas, v_gas, g, h,
                       Q, q_fresh, q_out, m_full, qwork)
            for j in range(nx):
                hcol[j] = col_mass[j] / (rho_b * dx * width)
                if col_mass[j] > ny * m_full * (1.0 + 1e-12):
                    return GRID_FULL, n, ny - 1, j
            out, moved = _bed(col_mass, u, v, fill_old, fill_new, flux, hcol, drive, fric, g_n, m, acc,
                              astar, locked, held, lower, diag, upper, rhs, work, prev, counters,
                              g_sin, mu, k_earth, m_full, m_line, dx, rho_b * dx * width, h, Q, q_out, dQ, qwork)
            counters[OUT_BED] += out
            if moved:
                status, i, j = _check_and_integrate(u, v, u_int, v_int, col_mass, m_full, h)
                if status != OK:
                    return status, n, i, j
        counters[SUBSTEPS] += n_sub
    return OK, n_steps, 0, 0
