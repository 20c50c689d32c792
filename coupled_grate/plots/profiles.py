"""Bed surface profiles over the grate in the world frame (Sousa & Azevedo, Fig. 3, 4, 7, 9)."""
from __future__ import annotations

import numpy as np

from .common import new_figure, profile_records, save, to_world, unique_records, vibration_windows

N_VIBRATION_PROFILES = 5
LINESTYLES = ("-", "--", "-.", ":")


def draw_grate(ax, run):
    """The grate plate as a thick line from its feed end to its exit, world frame."""
    X, Z = to_world(run, [0.0, float(run.grid_attrs["length"])], [0.0, 0.0])
    ax.plot(X, Z, color="k", lw=3, solid_capstyle="butt", label="grate", zorder=3)
    top = float(np.max(run.tasks["surface_height"][:, 0])) * 1.1
    if top > 0:
        X, Z = to_world(run, [0.0, 0.0], [0.0, top])
        ax.plot(X, Z, color="0.5", lw=2, label="upper end x = 0", zorder=3)


def surface_line(run, i):
    """World coordinates of the bed surface at record i: element centres, closed at the grate ends."""
    x, h = run.grid["x"], run.tasks["surface_height"][i]
    xs = np.concatenate([[run.grid["x_edges"][0]], x, [run.grid["x_edges"][-1]]])
    hs = np.concatenate([[h[0]], h, [h[-1]]])
    return to_world(run, xs, hs)


def _profiles_figure(run, records, title):
    """A world-frame figure with the grate and the bed surface at each of `records`."""
    import matplotlib.pyplot as plt
    fig, ax = new_figure(figsize=(8, 5))
    colors = plt.cm.viridis(np.linspace(0.0, 0.9, max(len(records), 1)))
    draw_grate(ax, run)
    for n, (c, i) in enumerate(zip(colors, records)):
        X, Z = surface_line(run, i)
        ax.plot(X, Z, color=c, lw=1.6, ls=LINESTYLES[n % len(LINESTYLES)], label=f"t = {run.time[i]:g} s")
    ax.set_aspect("equal")
    ax.set_xlabel("horizontal X [m]")
    ax.set_ylabel("vertical Z [m]")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right", fontsize=9, framealpha=0.9)
    return fig


def plot_surface_profiles(run, out_dir):
    """surface_profiles.png: bed surface at the profile times, world frame."""
    fig = _profiles_figure(run, profile_records(run), "Bed surface profiles")
    return save(fig, out_dir, "surface_profiles.png")


def plot_surface_during_vibration(run, out_dir):
    """surface_during_vibration.png: ~5 surface profiles within the run's first vibration window."""
    b, e = vibration_windows(run)[0]
    records = unique_records(run, np.linspace(b, e, N_VIBRATION_PROFILES))
    fig = _profiles_figure(run, records, f"Bed surface during the first vibration ({b:g} s to {e:g} s)")
    return save(fig, out_dir, "surface_during_vibration.png")
