"""Mass balance figures: bed, fed, out and airborne mass vs time, and the per-cycle inlet minus
outlet of Sousa & Azevedo's Fig. 8."""
from __future__ import annotations

import numpy as np

from .common import new_figure, save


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
    from ..bed.grates.vibrating import VibrationSchedule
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


def plot_bed_mass(run, out_dir):
    """bed_mass.png: masses vs time, and the mass-balance residual below."""
    fig, (ax, axr) = new_figure(2, 1, figsize=(8, 6.5), sharex=True,
                                gridspec_kw={"height_ratios": [3, 1.4]})
    t, k = run.time, run.tasks
    ax.plot(t, k["bed_mass"], label="bed")
    ax.plot(t, k["fed_mass"], label="fed (cumulative)")
    ax.plot(t, out_mass(run), label="out: exit + particles off (cumulative)")
    ax.plot(t, k["airborne_mass"], label="airborne / sliding particles")
    ax.set_ylabel("mass [kg]")
    ax.set_title("Bed mass balance")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=9)
    res = balance_residual(run)
    axr.plot(t, res, color="C3")
    axr.ticklabel_format(axis="y", style="sci", scilimits=(0, 0))
    axr.axhline(0.0, color="k", lw=0.6)
    axr.set_ylabel("residual [kg]")
    axr.set_xlabel("time t [s]")
    axr.set_title("initial + fed - bed - out - airborne", fontsize=10)
    axr.grid(True, alpha=0.3)
    return save(fig, out_dir, "bed_mass.png")


def plot_inlet_outlet_per_cycle(run, out_dir):
    """inlet_outlet_per_cycle.png: (fed - out) in each vibration period (Sousa & Azevedo, Fig. 8)."""
    edges, fed, out = cycle_balance(run)
    n = np.arange(1, len(fed) + 1)
    fig, ax = new_figure(figsize=(8, 4.5))
    ax.bar(n, fed - out, color="C0", width=0.6, label="fed - out in the cycle")
    ax.plot(n, fed, "k--", marker="o", ms=4, label="fed in the cycle")
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_xticks(n)
    ax.set_xlabel("vibration cycle")
    ax.set_ylabel("mass [kg]")
    ax.set_title(f"Inlet minus outlet per vibration period ({float(run.grid_attrs['vibration_period']):g} s)")
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(fontsize=9)
    return save(fig, out_dir, "inlet_outlet_per_cycle.png")
