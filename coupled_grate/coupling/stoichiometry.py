"""The furnace's air ratio and the exit O2 it implies, from the element balance alone.

What enters the furnace (the bed's gas and the nozzles' air, per m of depth) carries C, H, O and N
atoms. Burnt out completely, to CO2, H2O, N2 and the O2 left over, they make a flue gas whose O2
follows from the atoms alone: with n_C, n_H, n_O, n_N [kmol/s] in,
    O2 needed   = n_C + n_H / 4          (kmol O2 per s, to CO2 and H2O)
    O2 present  = n_O / 2
    lambda      = O2 present / O2 needed
    flue [kmol/s]: CO2 n_C, H2O n_H / 2, N2 n_N / 2, O2 (O2 present - O2 needed) (Ar as it came)
The exit of a steady freeboard holds the same atoms (its element balance); burning out what it
still carries (CO, CmHn) on paper must give that flue gas: `exit_burnt_out` does so from the exit's
composition, and the two O2 fractions differ only by the element balance's residual.
"""
from __future__ import annotations

import numpy as np


def _atoms(solution):
    names = list(solution.element_names)
    A = np.array([[solution.n_atoms(k, e) for e in range(solution.n_elements)] for k in range(solution.n_species)])
    return A, names


def flue_of_atoms(n, names, argon=0.0) -> dict:
    """{lambda, X_O2_dry, X_O2_wet} of the complete burnout of element flows n (by `names`) [kmol/s]."""
    get = lambda e: float(n[names.index(e)]) if e in names else 0.0           # noqa: E731
    c, h, o, nn = get("C"), get("H"), get("O"), get("N")
    need, have = c + h / 4.0, o / 2.0
    o2 = have - need
    wet = c + h / 2.0 + nn / 2.0 + o2 + argon
    dry = wet - h / 2.0
    return {"lambda": have / need if need > 0.0 else np.inf, "X_O2_wet": o2 / wet, "X_O2_dry": o2 / dry}


def furnace_air_ratio(freeboard) -> dict:
    """The air ratio of what enters `freeboard` and the O2 of its complete burnout (flue_of_atoms),
    against the exit's own composition burnt out the same way (`exit_X_O2_dry`): each from the
    steady state's inflow and outflow element flows."""
    sol, W = freeboard.solution, freeboard.mech.W
    A, names = _atoms(sol)
    gas = freeboard.gas
    (_, Ym_in, _), (_, Ym_out, _) = gas.inflow(), gas.outflow()
    ar = list(sol.species_names).index("AR") if "AR" in sol.species_names else None
    n_in, n_out = (Ym_in / W) @ A, (Ym_out / W) @ A
    into = flue_of_atoms(n_in, names, Ym_in[ar] / W[ar] if ar is not None else 0.0)
    out = flue_of_atoms(n_out, names, Ym_out[ar] / W[ar] if ar is not None else 0.0)
    return {"lambda": into["lambda"], "X_O2_dry": into["X_O2_dry"], "X_O2_wet": into["X_O2_wet"],
            "exit_X_O2_dry": out["X_O2_dry"], "exit_lambda": out["lambda"]}
