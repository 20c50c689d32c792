"""Mixing figures of a DEM run, like the dissertation's Fig. 4-2 to 4-7: the time-averaged mixing
parameters P_x^t, P_y^t, P^t along the grate, the vertical mixing M^t(x), and the average
normalised depth D^L of each size class over time."""
from __future__ import annotations

from .common import new_figure, save


def plot_mixing_along_grate(run, out_dir, result=None, name="mixing_along_grate.png"):
    """P_x^t, P_y^t, P^t (Eq. 4-21 to 4-23) and M^t (Eq. 4-32) against x over the second half of
    the run (or the window of `result`)."""
    from ..analysis.mixing import run_mixing
    res = result if result is not None else run_mixing(run, t1=0.5 * float(run.time[-1]))
    fig, (a, b) = new_figure(2, 1, figsize=(8, 6), sharex=True)
    for key, label in (("P_x", "$P_x^t$"), ("P_y", "$P_y^t$"), ("P", "$P^t$")):
        a.plot(res["x"], res[key], label=label)
    a.set_ylabel("mixing parameter [m/s]")
    a.legend(fontsize=8)
    a.set_title(f"t = {res['time'][0]:.0f} .. {res['time'][-1]:.0f} s", fontsize=9)
    b.plot(res["x"], res["M"], color="k")
    b.set_ylabel("$M^t$ [-]")
    b.set_xlabel("x along the domain [m]")
    return save(fig, out_dir, name)


def plot_class_depths(run, out_dir, name="class_depths.png"):
    """D^L(d, t) of each size class (Eq. 4-27), as recorded at each output time."""
    t, dl = run.time, run.tasks["class_depth"]
    fig, ax = new_figure(figsize=(8, 4))
    for k, d in enumerate(run.grid["classes"]):
        ax.plot(t, dl[:, k], label=f"d = {1000 * d:.1f} mm")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("average normalised depth $D^L$ [-]")
    ax.set_ylim(1, 0)
    ax.legend(fontsize=8)
    return save(fig, out_dir, name)
