"""The bed-freeboard exchange on grate segments with edges x_edges [m] (DESIGN.md, Contracts).

BedToGas: the gas leaving the bed surface per segment; GasToBed: what the freeboard returns.
Both validate their shapes and values on construction, so a bad profile is refused where it is
made, with the field named. They travel by coupling/transport.py; the loop is coupling/loop.py.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def _edges(x_edges):
    x = np.asarray(x_edges, float)
    if x.ndim != 1 or x.size < 2 or not np.all(np.diff(x) > 0.0) or not np.all(np.isfinite(x)):
        raise ValueError(f"x_edges must be at least two increasing finite values, got {x_edges!r}")
    return x


def _per_segment(name, value, n, lo=None):
    v = np.asarray(value, float)
    if v.shape != (n,) or not np.all(np.isfinite(v)) or (lo is not None and np.any(v < lo)):
        raise ValueError(f"{name}: needs {n} finite values{'' if lo is None else f' >= {lo}'}, got {value!r}")
    return v


@dataclass(frozen=True)
class BedToGas:
    """x_edges (n+1,) [m]; mass_flux (n,) [kg/(m2 s)] of gas leaving the bed surface; Y (n, K) its
    mass fractions over `species` (each row sums to 1); T_gas (n,) [K]; T_surface (n,) [K];
    surface_height (n,) [m] (the rectangular freeboard's bed is at y = 0: recorded, not meshed)."""
    x_edges: np.ndarray
    mass_flux: np.ndarray
    species: tuple
    Y: np.ndarray
    T_gas: np.ndarray
    T_surface: np.ndarray
    surface_height: np.ndarray | None = None

    def __post_init__(self):
        x = _edges(self.x_edges)
        n = x.size - 1
        object.__setattr__(self, "x_edges", x)
        object.__setattr__(self, "mass_flux", _per_segment("mass_flux", self.mass_flux, n, lo=0.0))
        object.__setattr__(self, "T_gas", _per_segment("T_gas", self.T_gas, n, lo=1.0))
        object.__setattr__(self, "T_surface", _per_segment("T_surface", self.T_surface, n, lo=1.0))
        h = np.zeros(n) if self.surface_height is None else _per_segment("surface_height", self.surface_height, n)
        object.__setattr__(self, "surface_height", h)
        Y = np.asarray(self.Y, float)
        if Y.shape != (n, len(self.species)):
            raise ValueError(f"Y: needs ({n}, {len(self.species)}) mass fractions, got shape {Y.shape}")
        bad = ~np.isfinite(Y) | (Y < 0.0)
        if bad.any():
            seg, k = (int(v[0]) for v in np.nonzero(bad))
            raise ValueError(f"Y: needs finite mass fractions >= 0; segment {seg} has {self.species[k]} = {Y[seg, k]!r}")
        if np.any(np.abs(Y.sum(axis=1) - 1.0) > 1e-6):
            raise ValueError(f"Y: the mass fractions of segment(s) {np.flatnonzero(np.abs(Y.sum(axis=1) - 1) > 1e-6)} "
                             "do not sum to 1")
        object.__setattr__(self, "Y", Y)


@dataclass(frozen=True)
class GasToBed:
    """x_edges (n+1,) [m]; q_rad_in (n,) [W/m2] radiation incident on each segment; q_rad_net (n,)
    [W/m2] its net gain (absorbed less emitted, eps (q_in - sigma T_s^4)); T_gas_above (n,) [K]
    of the gas next to it. q_rad_net is what the freeboard's energy balance holds; q_rad_in is
    inferred from it, and P1 can make it negative over a segment far hotter than the gas and walls
    it sees (its intensity, G / 4 pi + 3 q . s / 4 pi, goes negative there: Modest 2013, 16.5):
    kept as P1 gives it (the run summary says so), finite."""
    x_edges: np.ndarray
    q_rad_in: np.ndarray
    q_rad_net: np.ndarray
    T_gas_above: np.ndarray

    def __post_init__(self):
        x = _edges(self.x_edges)
        n = x.size - 1
        object.__setattr__(self, "x_edges", x)
        object.__setattr__(self, "q_rad_in", _per_segment("q_rad_in", self.q_rad_in, n))
        object.__setattr__(self, "q_rad_net", _per_segment("q_rad_net", self.q_rad_net, n))
        object.__setattr__(self, "T_gas_above", _per_segment("T_gas_above", self.T_gas_above, n, lo=1.0))
