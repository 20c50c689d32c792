"""Named scalar outputs of a run file, what a sweep collects from each case.

A name is `name` or `name(argument)` (`exit_X_dry(O2)`, `residence_time(0)`). Values that
fluctuate with the grate's motion are means over the run's last fifth of simulated time (its
records from t_end - 0.2 (t_end - t_0) on, the last one at least); a coupled run's bed and
freeboard records are found under their parts. `wall_time` [s] and `failed` (0 / 1) are the
driver's, for every case; an output a run file cannot give is an error naming it.
"""
from __future__ import annotations

import re

import numpy as np

TAIL = 0.2           # the share of the run's time whose records a fluctuating output averages


def _task(run, name):
    for full in (name, f"bed/{name}", f"freeboard/{name}"):
        if full in run.tasks:
            return run.tasks[full]
    raise KeyError(f"{run.path}: the run file has no '{name}' record (is it the kind of run this output is for?)")


def _tail(run):
    t = run.time
    return t >= t[-1] - TAIL * (t[-1] - t[0]) - 1e-12


def tail_mean(run, name):
    """The mean of a scalar record over the run's last fifth."""
    return float(np.mean(np.asarray(_task(run, name), float)[_tail(run)]))


def _front(name):
    def extract(run, arg):
        x = np.asarray(_task(run, name), float)[_tail(run)]
        return float(np.mean(np.where(x < 0.0, 0.0, x)))
    extract.__doc__ = (f"{name} [m]: the front along the grate (packed.FRONT_SHARE), mean of the last fifth; a "
                       "record with none of it left anywhere (-1) counts as a front at the grate's head, 0")
    return extract


def _exit_X(run, species, dry):
    names = None
    for key in ("freeboard/species", "species"):
        if key in run.grid_attrs:
            names = str(run.grid_attrs[key]).split(",")
    if names is None:
        raise KeyError(f"{run.path}: no freeboard in this run (no exit composition)")
    if species not in names:
        raise KeyError(f"{run.path}: the freeboard's gas has no {species!r} (it has {', '.join(names)})")
    X = np.asarray(_task(run, "exit_X"), float)[_tail(run)]
    x = X[:, names.index(species)]
    if dry:
        if species == "H2O":
            raise KeyError("H2O on a dry basis is zero by definition")
        x = x / (1.0 - (X[:, names.index("H2O")] if "H2O" in names else 0.0))
    return float(np.mean(x))


def exit_T(run, arg):
    """Furnace exit temperature [K], mixing-cup, mean of the last fifth."""
    return float(np.mean(np.asarray(_task(run, "exit_T"), float)[_tail(run), 1]))


def exit_X(run, species):
    """Exit mole fraction (wet) of `species` [-], mean of the last fifth."""
    return _exit_X(run, species, False)


def exit_X_dry(run, species):
    """Exit mole fraction of `species` on a dry basis [-], mean of the last fifth."""
    return _exit_X(run, species, True)


def T_max(run, arg):
    """The hottest particle or element over the whole run [K]."""
    return float(np.max(_task(run, "T_max")))


def unburnt_fraction(run, arg):
    """Solid that left the grate not burnt out, of the solid fed and initially on it [-], at the end."""
    initial = float(run.grid_attrs.get("initial_mass", run.grid_attrs.get("bed/initial_mass", 0.0)))
    return float(_task(run, "unburnt_out")[-1] / (initial + _task(run, "fed_mass")[-1]))


def bed_mass(run, arg):
    """The solid on the grate [kg], mean of the last fifth."""
    return tail_mean(run, "bed_mass")


def residence_time(run, arg):
    """Mean residence time [s] of the particles that left the grate (DEM), of size class `arg`
    (its index in the run's classes) or of all when no class is given."""
    from ..bed import mixing
    out = run.logs.get("outflow") if run.logs else None
    if out is None or not len(out):
        raise KeyError(f"{run.path}: no particle left the grate (no outflow log): no residence time")
    classes = run.grid.get("classes", run.grid.get("bed/classes"))
    if arg is None:
        rtd = mixing.residence_times(out, classes)
        n = sum(r["n"] for r in rtd.values())
        return float(sum(r["n"] * r["mean"] for r in rtd.values() if r["n"]) / n) if n else float("nan")
    k = int(arg)
    if not 0 <= k < len(classes):
        raise KeyError(f"residence_time({arg}): the run has size classes 0..{len(classes) - 1}")
    return float(mixing.residence_times(out, classes)[float(classes[k])]["mean"])


def vertical_mixing(run, arg):
    """The vertical mixing index M^t (dissertation Eq. 4-30 to 4-32) over the run's last fifth,
    averaged along the grate [-] (DEM)."""
    from ..analysis.mixing import run_mixing
    t = run.time
    M = run_mixing(run, t1=float(t[_tail(run)][0]))["M"]
    return float(np.nanmean(M))


def outflow_rate(run, arg):
    """The solid leaving the grate [kg/s] over the run's last fifth (its cumulative out_mass)."""
    t, out = run.time, np.asarray(_task(run, "out_mass"), float)
    k = int(np.flatnonzero(_tail(run))[0])
    if t[-1] <= t[k]:
        raise KeyError(f"{run.path}: one record only: no outflow rate")
    return float((out[-1] - out[k]) / (t[-1] - t[k]))


def holdup_time(run, arg):
    """The bed's mean residence time by Little's law [s]: the solid on the grate over the solid
    leaving it per second, both over the run's last fifth (a steady throughput's mean residence
    time, from runs too short for the particles fed to leave); inf when nothing leaves."""
    rate = outflow_rate(run, arg)
    return bed_mass(run, arg) / rate if rate > 0.0 else float("inf")


def mixing_parameter(run, arg):
    """The mixing parameter p (dissertation Eq. 4-19) averaged along the grate and over the run's
    last fifth [m/s] (DEM)."""
    return float(np.nanmean(np.asarray(_task(run, "p"), float)[_tail(run)]))


def segregation(run, arg):
    """The smallest size class's mean normalised depth D^L less the largest's (Eq. 4-27), over
    the run's last fifth [-] (DEM): > 0 where the small particles sink below the large."""
    depth = np.asarray(_task(run, "class_depth"), float)[_tail(run)]
    return float(np.nanmean(depth[:, 0]) - np.nanmean(depth[:, -1]))


def fed_lost_fraction(run, arg):
    """The share of the pellets fed that slid over the bed and off the grate without joining it
    (the overbed's particles out, S&A Eq. 2-3), of all fed [-], at the end."""
    fed = float(_task(run, "fed_mass")[-1])
    return float(_task(run, "out_particles_mass")[-1]) / fed if fed > 0.0 else float("nan")


def cycles_to_balance(run, arg):
    """The first vibration cycle (1-based) whose solid out reaches the solid fed in it (Sousa &
    Azevedo's Fig. 8: inlet minus outlet per cycle falls to zero); nan if none does."""
    from ..analysis.balance import cycle_balance
    _, fed, out = cycle_balance(run)
    reached = np.flatnonzero(fed - out <= 0.0)
    return float(reached[0] + 1) if len(reached) else float("nan")


def cycle_imbalance(run, arg):
    """Inlet minus outlet per vibration cycle over the cycles from `arg` (1-based, default 6) to
    the run's last whole one, relative to the solid fed per cycle [-] (0: the bed no longer grows)."""
    from ..analysis.balance import cycle_balance
    _, fed, out = cycle_balance(run)
    first = int(arg or 6) - 1
    if len(fed) <= first:
        raise KeyError(f"{run.path}: the run has {len(fed)} whole vibration cycles, cycle_imbalance needs more "
                       f"than {first}")
    return float(np.sum(fed[first:] - out[first:]) / np.sum(fed[first:]))


EXTRACTORS = {"x_dried": _front("x_dried"), "x_pyrolysed": _front("x_pyrolysed"), "x_burnt": _front("x_burnt"),
              "exit_T": exit_T, "exit_X": exit_X, "exit_X_dry": exit_X_dry, "T_max": T_max,
              "unburnt_fraction": unburnt_fraction, "bed_mass": bed_mass, "residence_time": residence_time,
              "vertical_mixing": vertical_mixing, "outflow_rate": outflow_rate, "holdup_time": holdup_time,
              "mixing_parameter": mixing_parameter, "segregation": segregation, "fed_lost_fraction": fed_lost_fraction, "cycles_to_balance": cycles_to_balance,
              "cycle_imbalance": cycle_imbalance}
NEEDS_ARGUMENT = ("exit_X", "exit_X_dry")
DRIVER = ("wall_time", "failed")


def _split(name: str):
    m = re.fullmatch(r"([A-Za-z_][A-Za-z0-9_]*)(?:\(([^()]*)\))?", name.strip())
    return (m.group(1), m.group(2)) if m else (None, None)


def check_output(name: str) -> str | None:
    """What is wrong with an output's name, or None."""
    base, arg = _split(name)
    if base in DRIVER:
        return None if arg is None else f"{base} takes no argument"
    if base not in EXTRACTORS:
        import difflib
        close = difflib.get_close_matches(str(base or name), list(EXTRACTORS) + list(DRIVER), n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        return f"{name!r}: no such output{hint} (outputs: {', '.join(list(EXTRACTORS) + list(DRIVER))})"
    if base in NEEDS_ARGUMENT and not arg:
        return f"{name!r}: give the species, e.g. {base}(O2)"
    return None


def extract(names, run) -> dict:
    """{name: value} of the run file for every output name but the driver's."""
    out = {}
    for name in names:
        base, arg = _split(name)
        if base not in DRIVER:
            out[name] = EXTRACTORS[base](run, arg)
    return out
