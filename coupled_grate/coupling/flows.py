"""The bed's gas as flows per segment, the form in which it is averaged in time and relaxed.

A BedToGas profile becomes, per segment of width w [m], the row
    [m, m Y_1 .. m Y_K, m h, T_s^4, height, T, Y_1 .. Y_K]
with m = G w [kg/(s m)] the mass flow per m of depth, m h [W/m] its enthalpy flow, T_s^4 [K^4]
the surface's emitted power over sigma, the height [m], and the gas's own T and Y (which a segment
carries no gas through keeps). A mean in time (the interval's gas) and an under-relaxation are
linear combinations of such rows, so both keep the mass, every species and the energy that the
bed released; the profile back is the flows' mixing-cup state (T from the mean enthalpy).
"""
from __future__ import annotations

import numpy as np

from .exchange import BedToGas


def flows_of(gas: BedToGas, enthalpy) -> np.ndarray:
    """(n, 2K + 5) flows of `gas`; enthalpy(T (n,), Y (n, K)) -> h [J/kg]."""
    w = np.diff(gas.x_edges)
    m = gas.mass_flux * w
    return np.column_stack([m, m[:, None] * gas.Y, m * enthalpy(gas.T_gas, gas.Y), gas.T_surface ** 4,
                            gas.surface_height, gas.T_gas, gas.Y])


def gas_of(F, x_edges, species, temperature) -> BedToGas:
    """The BedToGas of flows F on segments x_edges; temperature(h, Y, T_guess) -> T [K]."""
    K = len(species)
    w = np.diff(x_edges)
    m = F[:, 0]
    flowing = m > 0.0
    Y = F[:, K + 5:].copy()
    T = F[:, K + 4].copy()
    Y[flowing] = F[flowing, 1:K + 1] / m[flowing, None]
    if flowing.any():
        T[flowing] = temperature(F[flowing, K + 1] / m[flowing], Y[flowing], T[flowing])
    Y = np.maximum(Y, 0.0)                  # (a species flow relaxed from two non-negative ones stays >= 0)
    return BedToGas(np.asarray(x_edges, float), m / w, tuple(species), Y / Y.sum(axis=1, keepdims=True), T,
                    F[:, K + 2] ** 0.25, F[:, K + 3])


def change(new, old, K) -> dict:
    """Relative changes between two flows (n, 2K + 5): `mass_flux` (sum |dm| / sum m), `species`
    (the largest over species of sum |d(m Y_k)| / sum m), `T_gas` (sum m |dT| / sum m T of the
    new flows' mixing-cup T, taken from the plain T columns), `T_surface` (of T_s^4)."""
    scale = max(float(np.abs(new[:, 0]).sum()), 1e-300)
    m = new[:, 0]
    T_new, T_old = new[:, K + 4], old[:, K + 4]
    return {"mass_flux": float(np.abs(new[:, 0] - old[:, 0]).sum() / scale),
            "species": float(np.abs(new[:, 1:K + 1] - old[:, 1:K + 1]).sum(axis=0).max() / scale),
            "T_gas": float((np.abs(T_new - T_old) * np.maximum(m, 0.0)).sum()
                           / max(float((T_new * np.maximum(m, 0.0)).sum()), 1e-300)),
            "T_surface": float(np.abs(new[:, K + 2] - old[:, K + 2]).sum() / max(float(new[:, K + 2].sum()), 1e-300))}
