"""`coupled-grate mixing RUN.h5`: the mixing measures of a DEM run, from its particle records.

The same functions the bed records online (bed/dem/model.py `mixing_outputs`, with the scene's
[bed.mixing] settings kept in the run file's /grid) applied to /particles give the same numbers
(tested); over a time window they also give the time averages P^t(x) (Eq. 4-21 to 4-23), the
vertical mixing M^t(x) (Eq. 4-30 to 4-32) and, from /logs/outflow, the residence-time
distribution of each size class.
"""
from __future__ import annotations

import numpy as np

from ..bed import mixing
from ..bed.dem.model import mixing_outputs
from ..core.diagnostics import InputError


def run_mixing(run, t1=None, t2=None, settings=None):
    """{name: array} of a DEM run over the records with t1 <= t <= t2 (default: all): per record
    p_x, p_y, p (bins x) and class_depth (classes); P_x, P_y, P (time averages), M (vertical
    mixing), and per class the residence times' n, mean, std and histogram (common edges).
    settings (r_V, bin width, x1, x2) [m]: the run's [bed.mixing] when None."""
    if not run.has_particles:
        raise InputError(f"{run.path}: holds no particle records (not a DEM run)")
    settings = tuple(float(v) for v in (run.grid_attrs["mixing"] if settings is None else settings))
    centres, classes = run.grid["x"], run.grid["classes"]
    t1 = run.time[0] if t1 is None else t1
    t2 = run.time[-1] if t2 is None else t2
    records = [k for k, t in enumerate(run.time) if t1 - 1e-12 <= t <= t2 + 1e-12]
    if not records:
        raise InputError(f"{run.path}: no record between t = {t1} and {t2} s")
    per = {name: [] for name in ("p_x", "p_y", "p", "class_depth")}
    depths = []
    r_v, dx, x1, x2 = settings
    for k in records:
        q = run.particles(k)
        x, y = q["position"][:, 0], q["position"][:, 1]
        for name, value in mixing_outputs(x, y, q["vx"], q["vy"], q["radius"], centres, classes, settings).items():
            per[name].append(value)
        depths.append((q["id"], x, mixing.normalised_depth(x, y, dx)))
    out = {name: np.array(v) for name, v in per.items()}
    out.update(time=run.time[records], x=centres, classes=classes,
               P_x=mixing.time_average(out["p_x"]), P_y=mixing.time_average(out["p_y"]),
               P=mixing.time_average(out["p"]), M=mixing.vertical_mixing(depths, centres, dx, x1, x2))
    rtd = mixing.residence_times(run.logs.get("outflow", np.zeros((0, 5))), classes)
    out.update(residence_n=np.array([rtd[float(c)]["n"] for c in classes]),
               residence_mean=np.array([rtd[float(c)]["mean"] for c in classes]),
               residence_std=np.array([rtd[float(c)]["std"] for c in classes]),
               residence_histogram=np.array([rtd[float(c)]["histogram"] for c in classes]),
               residence_edges=rtd[float(classes[0])]["edges"])
    return out


def report(result) -> str:
    """The mixing of a run as text: P^t and M^t along the grate, D^L and residence times per class."""
    lines = [f"records {len(result['time'])}, t = {result['time'][0]:g} .. {result['time'][-1]:g} s",
             "   x [m]    P_x [m/s]  P_y [m/s]  P [m/s]    M [-]"]
    for row in zip(result["x"], result["P_x"], result["P_y"], result["P"], result["M"]):
        lines.append("  " + "  ".join(f"{v:9.4g}" for v in row))
    lines.append("   d [m]    D^L last   D^L mean   out   residence mean [s]  std [s]")
    for k, d in enumerate(result["classes"]):
        dl = result["class_depth"][:, k]
        lines.append(f"  {d:9.4g}  {dl[-1]:9.4g}  {np.nanmean(dl) if np.isfinite(dl).any() else np.nan:9.4g}"
                     f"  {result['residence_n'][k]:4d}  {result['residence_mean'][k]:18.4g}  {result['residence_std'][k]:7.4g}")
    return "\n".join(lines)
