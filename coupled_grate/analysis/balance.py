"""The bed's mass balance from a run file: what left the grate, the residual of the balance, and the
mass fed and out per vibration period (Sousa & Azevedo's Fig. 8)."""
from __future__ import annotations

import numpy as np


def out_mass(run) -> np.ndarray:
    """Cumulative mass out of the grate [kg]: through the exit plus fed particles that fell off."""
    return run.tasks["out_bed_mass"] + run.tasks["out_particles_mass"]


def balance_residual(run) -> np.ndarray:
    """initial + fed - bed - out - airborne [kg] at each record (zero for a conserving run)."""
    t = run.tasks
    return (float(run.grid_attrs["initial_mass"]) + t["fed_mass"] - t["bed_mass"]
            - out_mass(run) - t["airborne_mass"])


def cycle_edges(run) -> np.ndarray:
    """Start times of the complete vibration periods within the run, plus the last one's end
    (the first `vibration_cycles` periods when that is > 0); empty when there is no whole period."""
    from ..bed.vibration import VibrationSchedule
    schedule = VibrationSchedule.from_attrs(run.grid_attrs)
    if schedule.law == 0:
        return np.array([])
    edges = schedule.cycle_edges(float(run.time[-1]))
    edges = edges[edges >= run.time[0] - 1e-9 * schedule.period]
    return edges if len(edges) >= 2 else np.array([])


def cycle_balance(run):
    """(edges, fed_per_cycle, out_per_cycle) [s, kg, kg]: mass fed and mass out (exit plus
    particles off the grate) in each vibration period [edges[k], edges[k+1]), interpolated on the
    cumulative series at the edges."""
    edges = cycle_edges(run)
    if len(edges) < 2:
        return edges, np.array([]), np.array([])
    fed = np.interp(edges, run.time, run.tasks["fed_mass"])
    out = np.interp(edges, run.time, out_mass(run))
    return edges, np.diff(fed), np.diff(out)


def throughput_ratio(t, fed, out, window=100.0):
    """out / fed over the trailing `window` [s] at each record (t [s], cumulative fed and out
    [kg]): 1 for a bed whose throughput is steady (what leaves, as gas and solid, is what comes
    in); nan where the window reaches before the run's start or nothing was fed in it."""
    t, fed, out = (np.asarray(a, float) for a in (t, fed, out))
    ratio = np.full(len(t), np.nan)
    ok = t - window >= t[0] - 1e-9 * max(window, 1.0) if len(t) else np.zeros(0, bool)
    if ok.any():
        start = t[ok] - window
        d_fed = fed[ok] - np.interp(start, t, fed)
        d_out = out[ok] - np.interp(start, t, out)
        ratio[ok] = np.where(d_fed > 0.0, d_out / np.where(d_fed > 0.0, d_fed, 1.0), np.nan)
    return ratio


def steady_throughput_since(t, fed, out, window=100.0, tolerance=0.05):
    """The first record time from which on the bed's throughput stays steady: out / fed over the
    trailing `window` [s] within `tolerance` of 1 at every later record (issue 14's criterion:
    fed = out over the last 100 s within 5 %); nan when it is not steady at the run's end."""
    t = np.asarray(t, float)
    ratio = throughput_ratio(t, fed, out, window)
    off = np.flatnonzero(~(np.abs(ratio - 1.0) <= tolerance))
    if len(off) == 0:
        return float(t[0]) if len(t) else float("nan")
    return float(t[off[-1] + 1]) if off[-1] + 1 < len(t) else float("nan")
