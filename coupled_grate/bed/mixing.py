"""Mixing and segregation measures of the dissertation (`seeds/001...`, section 4-1-1, after Peters
et al. 2005 and Kruggel-Emden et al. 2007), for either bed's particles, and residence times.

Coordinates: x along the grate, y normal to it (`grate_frame` turns world coordinates of a grate
inclined by `angle` into these). Every measure is a pure function of particle arrays, so it gives
the same numbers online (a model on a schedule) and afterwards from a run file (`coupled-grate
mixing`).

Velocity based (section 4-1-2):
- Eq. 4-14 to 4-16: v_i = vbar_i + v'_i, vbar_i the mean velocity of the particles within r_V of
  particle i (itself included). Eq. 4-16 as printed gives 0 for both branches; the first is 1
  (seeds/README).
- Eq. 4-17, 4-18: p_x(x, t), p_y(x, t), the RMS of v'_x, v'_y over the particles within dx / 2 of x
  (Eq. 4-20). Eq. 4-19 puts |v'| under the root unsquared; we take the RMS of |v'| as meant
  (seeds/README), so p^2 = p_x^2 + p_y^2.
- Eq. 4-21 to 4-23: P^t(x) = the RMS of p(x, t) over the records (the printed divisor N_t2 - N_t1 is
  the number of samples). A bin with no particle at a time is left out of that time's average.

Depth based (section 4-1-3):
- Eq. 4-24, 4-25: h(x_i, t) = y_top - y_bottom over the particles within dx / 2 of x_i (centres).
- Eq. 4-26: D_i = (y_top - y_i) / h: 0 at the top, 1 at the bottom (NaN where h = 0).
- Eq. 4-27 to 4-29: D^L(d', d'', t), the mean D of the particles with x1 <= x <= x2 and d' <= d <= d''.
- Eq. 4-30 to 4-32: D_i = Dbar_i + D'_i and M^t(x) = the RMS of D' over the particles within dx / 2
  of x and the records (RMS as meant, seeds/README). Dbar_i is taken per particle, its mean depth
  over the records while in [x1, x2] (Eq. 4-30 writes it with the index i; Eq. 4-31's sum over i
  would make it one number for all particles, and M^t the spread of depths, not their changes).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit


def grate_frame(x, y, angle):
    """World (X horizontal, Y up) to grate coordinates for a grate descending at `angle` [rad]
    towards +X: along the grate and normal to it [m]."""
    c, s = math.cos(angle), math.sin(angle)
    return x * c - y * s, x * s + y * c


@njit(cache=True)
def local_mean_velocity(x, y, vx, vy, r_v):
    """vbar of Eq. 4-15 for every particle: the mean velocity of the particles j (i included) with
    |x_j - x_i| <= r_V [m]; cell lists of cells r_V wide."""
    n = len(x)
    mx, my = np.zeros(n), np.zeros(n)
    if n == 0:
        return mx, my
    x0, y0 = x.min(), y.min()
    ncx = int((x.max() - x0) / r_v) + 1
    ncy = int((y.max() - y0) / r_v) + 1
    head = np.full(ncx * ncy, -1, np.int64)
    nxt = np.empty(n, np.int64)
    cx = ((x - x0) / r_v).astype(np.int64)
    cy = ((y - y0) / r_v).astype(np.int64)
    for i in range(n):
        c = cy[i] * ncx + cx[i]
        nxt[i] = head[c]
        head[c] = i
    r2 = r_v * r_v
    for i in range(n):
        sx = 0.0
        sy = 0.0
        k = 0
        for gy in range(max(cy[i] - 1, 0), min(cy[i] + 2, ncy)):
            for gx in range(max(cx[i] - 1, 0), min(cx[i] + 2, ncx)):
                j = head[gy * ncx + gx]
                while j >= 0:
                    if (x[j] - x[i]) ** 2 + (y[j] - y[i]) ** 2 <= r2:
                        sx += vx[j]
                        sy += vy[j]
                        k += 1
                    j = nxt[j]
        mx[i] = sx / k
        my[i] = sy / k
    return mx, my


def fluctuations(x, y, vx, vy, r_v):
    """v' = v - vbar (Eq. 4-14) [m/s]."""
    mx, my = local_mean_velocity(np.asarray(x, float), np.asarray(y, float), np.asarray(vx, float),
                                 np.asarray(vy, float), float(r_v))
    return vx - mx, vy - my


def _bin_rms(x, values, centres, dx):
    """RMS of `values` over the particles with |x_i - x| <= dx / 2 for each x of `centres` (NaN
    where there is none): the form of Eq. 4-17, 4-18 and 4-32."""
    out = np.full(len(centres), np.nan)
    for k, c in enumerate(centres):
        sel = np.abs(x - c) <= 0.5 * dx
        if sel.any():
            out[k] = math.sqrt(float(np.mean(values[sel] ** 2)))
    return out


def mixing_parameters(x, y, vx, vy, r_v, centres, dx):
    """(p_x, p_y, p) at the `centres` [m] along the grate (Eq. 4-17 to 4-20) [m/s]."""
    ux, uy = fluctuations(x, y, vx, vy, r_v)
    return (_bin_rms(x, ux, centres, dx), _bin_rms(x, uy, centres, dx),
            _bin_rms(x, np.hypot(ux, uy), centres, dx))


def time_average(p_records):
    """P^t(x) of Eq. 4-21 to 4-23: the RMS over the records (rows) of p(x, t), bins empty at a
    time left out."""
    p = np.asarray(p_records, float)
    count = np.sum(np.isfinite(p), axis=0)
    total = np.nansum(p ** 2, axis=0)
    return np.where(count > 0, np.sqrt(total / np.maximum(count, 1)), np.nan)


@njit(cache=True)
def _window_extremes(xs, ys, dx):
    """Top and bottom y over the window |x_j - x_i| <= dx / 2 of each particle (xs sorted)."""
    n = len(xs)
    top, bottom = np.empty(n), np.empty(n)
    lo = 0
    hi = 0
    for i in range(n):
        while xs[i] - xs[lo] > 0.5 * dx:
            lo += 1
        while hi + 1 < n and xs[hi + 1] - xs[i] <= 0.5 * dx:
            hi += 1
        t = -np.inf
        b = np.inf
        for j in range(lo, hi + 1):
            t = max(t, ys[j])
            b = min(b, ys[j])
        top[i] = t
        bottom[i] = b
    return top, bottom


def normalised_depth(x, y, dx):
    """D_i of Eq. 4-24 to 4-26: (y_top - y_i) / h over the window dx around each particle
    (NaN where h = 0)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    order = np.argsort(x, kind="stable")
    top, bottom = np.empty(len(x)), np.empty(len(x))
    top[order], bottom[order] = _window_extremes(x[order], y[order], float(dx))
    h = top - bottom
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(h > 0.0, (top - y) / h, np.nan)


def class_depth(depth, x, d, x1, x2, d_lo, d_hi):
    """D^L(d', d'', t) of Eq. 4-27 to 4-29: the mean depth of the particles with x1 <= x <= x2
    and d' <= d <= d'' (NaN if none)."""
    sel = (x >= x1) & (x <= x2) & (d >= d_lo) & (d <= d_hi) & np.isfinite(depth)
    return float(np.mean(depth[sel])) if sel.any() else math.nan


def vertical_mixing(records, centres, dx, x1, x2):
    """M^t(x) of Eq. 4-30 to 4-32 from records of (ids, x, depth): D' = D - the particle's mean
    depth over the records while in [x1, x2], then its RMS within dx / 2 of each centre over all
    records."""
    ids = np.concatenate([r[0] for r in records])
    xs = np.concatenate([r[1] for r in records])
    ds = np.concatenate([r[2] for r in records])
    keep = (xs >= x1) & (xs <= x2) & np.isfinite(ds)
    ids, xs, ds = ids[keep], xs[keep], ds[keep]
    uniq, inverse = np.unique(ids, return_inverse=True)
    mean = np.bincount(inverse, weights=ds, minlength=len(uniq)) / np.bincount(inverse, minlength=len(uniq))
    return _bin_rms(xs, ds - mean[inverse], centres, dx)


def residence_times(outflow, diameters, edges=None):
    """Residence-time distribution per size class from an outflow log of rows (id, birth, exit,
    mass, radius): {diameter: dict(n, mean, std, times, histogram, edges)} [s]; `edges` of the
    histogram (default 20 bins over the whole range)."""
    log = np.asarray(outflow, float).reshape(-1, 5)
    t = log[:, 2] - log[:, 1]
    d = 2.0 * log[:, 4]
    if edges is None:
        lo, hi = (float(t.min()), float(t.max())) if len(t) else (0.0, 1.0)
        if hi - lo <= 1e-9 * max(abs(hi), 1e-30):        # one value: a unit-wide range around it
            lo, hi = lo - 0.5, hi + 0.5
        edges = np.linspace(lo, hi, 21)
    out = {}
    for dc in diameters:
        tc = t[np.isclose(d, dc, rtol=1e-9)]
        hist = np.histogram(tc, edges)[0]
        out[float(dc)] = dict(n=len(tc), mean=float(tc.mean()) if len(tc) else math.nan,
                              std=float(tc.std()) if len(tc) else math.nan, times=tc, histogram=hist, edges=edges)
    return out


def steady_time(t, values, window=60.0, tolerance=0.02, final=100.0):
    """When a record (t, values) has reached its steady state: the first time after which its
    running mean over `window` [s] stays within `tolerance` of its mean over the last `final` [s]
    (the average class depths D^L of Eq. 4-29: the dissertation's "reaches a steady state").
    Per column of values (n_t, n); nan for a column that never settles or has no values."""
    t = np.asarray(t, float)
    v = np.asarray(values, float).reshape(len(t), -1)
    if len(t) < 2:
        return np.full(v.shape[1], math.nan)
    w = max(1, int(round(window / np.median(np.diff(t)))))
    out = np.full(v.shape[1], math.nan)
    last = t >= t[-1] - final
    for c in range(v.shape[1]):
        col = v[:, c]
        if not np.isfinite(col[last]).any():
            continue
        target = np.nanmean(col[last])
        mean = np.array([np.nanmean(col[max(0, k - w + 1):k + 1]) for k in range(len(t))])   # trailing window
        off = np.flatnonzero(~(np.abs(mean - target) <= tolerance))
        out[c] = t[0] if len(off) == 0 else (t[off[-1] + 1] if off[-1] + 1 < len(t) else math.nan)
    return out
