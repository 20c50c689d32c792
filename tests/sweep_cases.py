"""Python functions of a case's values for the sweep tests: they run in the driver's workers
(spawned processes import this module; Dask's get it by value)."""
from __future__ import annotations

import ctypes
import time


def quadratic(values):
    """f = x^2 + 3 y."""
    return {"f": values["x"] ** 2 + 3.0 * values.get("y", 0.0)}


def misbehaving(values):
    """x = 2 raises, x = 3 segfaults (reads address 0), the others give f = x."""
    x = values["x"]
    if x == 2:
        raise ValueError("case two raises")
    if x == 3:
        ctypes.string_at(0)
    return {"f": float(x)}


def slow(values):
    """f = x after 0.3 s."""
    time.sleep(0.3)
    return {"f": float(values["x"])}


def observations(values):
    """Three linear observations of two parameters: p1 + p2, p1 - p2, 2 p1 + p2."""
    p1, p2 = values["p1"], values["p2"]
    return {"y1": p1 + p2, "y2": p1 - p2, "y3": 2.0 * p1 + p2}


def g_failing_at_the_top(values):
    """Sobol's g-function of the values that raises where x1 > 0.9 (a region a model cannot run)."""
    from coupled_grate.sweep.sensitivity import sobol_g
    if values["x1"] > 0.9:
        raise RuntimeError("x1 beyond what the model runs")
    return sobol_g(values)
