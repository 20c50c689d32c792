"""Element fields as images in the grate frame."""
from __future__ import annotations

import numpy as np

from .common import exaggeration, new_figure, save, y_edges


def plot_fill_final(run, out_dir):
    """fill_final.png: the solid fraction of each element at the last record, with the surface."""
    i = len(run.time) - 1
    fill, h = run.tasks["fill"][i], run.tasks["surface_height"][i]
    ye = y_edges(run)
    top = min(ye[-1], max(1.3 * float(np.max(h)), 5 * (ye[1] - ye[0])))
    stretch = exaggeration(run, top / 1.3)
    fig, ax = new_figure(figsize=(10, 4.2))
    m = ax.pcolormesh(run.grid["x_edges"], ye, fill, cmap="cividis", vmin=0.0, vmax=1.0, shading="flat")
    ax.plot(run.grid["x"], h, color="C3", lw=1.2, label="surface height")
    fig.colorbar(m, cax=ax.inset_axes([1.02, 0.0, 0.02, 1.0]), label="fill (solid fraction) [-]")
    ax.set_ylim(0.0, top)
    ax.set_aspect(stretch)
    ax.set_xlabel("along the grate x [m]")
    ax.set_ylabel("normal to the grate y [m]")
    note = f" (y stretched {stretch:g}x)" if stretch > 1 else ""
    ax.set_title(f"Element fill at the last record, t = {run.time[i]:g} s{note}")
    ax.legend(loc="upper right", fontsize=9)
    return save(fig, out_dir, "fill_final.png")
