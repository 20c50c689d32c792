"""Mean solids velocity during one vibration, grate frame (Sousa & Azevedo, Fig. 5 / Fig. 10)."""
from __future__ import annotations

import numpy as np

from .common import exaggeration, new_figure, record_index, save, vibration_windows

FILLED = 0.5


def vibration_velocity_window(run):
    """(cycle number from 1, record a, record b): the vibration window of the 2nd cycle if it is
    in the run, else the 1st, as the records nearest its begin and end."""
    windows = vibration_windows(run)
    k = 1 if len(windows) > 1 else 0
    b, e = windows[k]
    return k + 1, record_index(run, b), record_index(run, e)


def mean_velocity(run, a, b):
    """Mean (u, v) [m/s] between records a and b from the time integrals of u and v."""
    dt = float(run.time[b] - run.time[a])
    if dt <= 0:
        return run.tasks["u"][b], run.tasks["v"][b]
    du = run.tasks["u_integral"][b] - run.tasks["u_integral"][a]
    dv = run.tasks["v_integral"][b] - run.tasks["v_integral"][a]
    return du / dt, dv / dt


def _quiver(fig, ax, run, u, v, mask):
    """Arrows of (u, v) at the filled element centres, coloured by speed, true directions."""
    X, Y = np.meshgrid(run.grid["x"], run.grid["y"])
    speed = np.hypot(u, v)
    q = ax.quiver(X[mask], Y[mask], u[mask], v[mask], speed[mask], cmap="viridis",
                  angles="uv", pivot="middle", width=0.0025, headwidth=3.5)
    fig.colorbar(q, cax=ax.inset_axes([1.02, 0.0, 0.02, 1.0]), label="mean speed [m/s]")
    vmax = float(np.max(speed[mask]))
    ax.quiverkey(q, 0.97, -0.16, vmax, f"{vmax:.3g} m/s", labelpos="W", coordinates="axes")


def plot_velocity_vibration(run, out_dir):
    """velocity_vibration.png: quiver of the mean (u, v) over the filled elements, with the surface."""
    cycle, a, b = vibration_velocity_window(run)
    u, v = mean_velocity(run, a, b)
    x, h = run.grid["x"], run.tasks["surface_height"][b]
    top = max(float(np.max(h)), 0.02)
    stretch = exaggeration(run, top)
    fig, ax = new_figure(figsize=(10, 4.2))
    ax.fill_between(x, 0.0, h, color="0.92", zorder=0)
    ax.plot(x, h, color="k", lw=1.2)
    ax.axhline(0.0, color="k", lw=3)
    mask = run.tasks["fill"][b] > FILLED
    if mask.any():
        _quiver(fig, ax, run, u, v, mask)
    ax.set_aspect(stretch)
    ax.set_xlim(run.grid["x_edges"][0], run.grid["x_edges"][-1])
    ax.set_ylim(-0.004, 1.15 * top)
    ax.set_xlabel("along the grate x [m]")
    ax.set_ylabel("normal to the grate y [m]")
    note = f"; y stretched {stretch:g}x, arrows in true directions" if stretch > 1 else ""
    ax.set_title(f"Mean solids velocity during vibration {cycle} ({run.time[a]:g} s to {run.time[b]:g} s)\n"
                 f"surface at t = {run.time[b]:g} s{note}", fontsize=11)
    return save(fig, out_dir, "velocity_vibration.png")
