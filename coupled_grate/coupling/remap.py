"""Conservative remap of the exchanged profiles between segment layouts along the grate.

The bed's columns, the exchange's segments and the freeboard's bed faces cut the grate
differently. Every profile is piecewise constant per segment, and moves by the overlap lengths
L_ij [m] of source segment i with target segment j (Jones 1999's first-order conservative
remapping in 1-D): what a segment holds per m of depth is the sum of what its overlaps hold.

- gas leaving the bed (BedToGas): the mass flow m_i = G_i w_i, each species' m_i Y_ik and the
  enthalpy flow m_i h(T_i, Y_i) are summed over the overlaps; the target's T solves h(T, Y_j) =
  H_j / m_j (the mixing-cup temperature), so mass, every species and the energy are kept to
  round-off. A target segment through which no gas flows takes the length-weighted T and Y.
  T_surface keeps the emitted power (sigma T^4 length-weighted), the height its length mean.
- radiation onto the bed (GasToBed): q_rad_in and q_rad_net length-weighted (the power onto
  the bed kept), the gas temperature above it length-weighted.

Two coordinates: the bed's (its columns' x, along the grate) and the freeboard's (0 .. its
furnace length). `Stretch` maps one onto the other linearly; fluxes per m2 are divided by the
stretch so that the integrals, not the per-area values, are what is kept (a 0.5 m inclined grate
under a 0.47 m long furnace: the furnace's bed takes the grate's whole gas).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .exchange import BedToGas, GasToBed

SIGMA = 5.670374419e-8          # [W/(m2 K4)] Stefan-Boltzmann


def overlap(src_edges, dst_edges) -> np.ndarray:
    """(n_src, n_dst) overlap lengths [m] of source segment i with target segment j."""
    a, b = np.asarray(src_edges, float), np.asarray(dst_edges, float)
    lo = np.maximum(a[:-1, None], b[None, :-1])
    hi = np.minimum(a[1:, None], b[None, 1:])
    return np.maximum(hi - lo, 0.0)


def _covered(src_edges, dst_edges, what):
    """ValueError unless the source segments cover the target's span (what would be lost)."""
    tol = 1e-9 * max(1.0, abs(dst_edges[-1]))
    if src_edges[0] > dst_edges[0] + tol or src_edges[-1] < dst_edges[-1] - tol:
        raise ValueError(f"{what}: the segments span {src_edges[0]:.6g}..{src_edges[-1]:.6g} m, the target "
                         f"{dst_edges[0]:.6g}..{dst_edges[-1]:.6g} m: they must cover it")


def remap_bed_gas(gas: BedToGas, edges, enthalpy, temperature) -> BedToGas:
    """`gas` on the segments `edges` [m] (the same coordinate), keeping mass, species and
    enthalpy flows. enthalpy(T (n,), Y (n, K)) -> h (n,) [J/kg]; temperature(h, Y, T_guess) -> T
    [K]: the mechanism's thermo. ValueError if gas's segments do not cover `edges`, or `edges`
    lose gas that flows outside them."""
    edges = np.asarray(edges, float)
    _covered(gas.x_edges, edges, "bed gas")
    L = overlap(gas.x_edges, edges)
    width = np.diff(edges)
    inside = L.sum(axis=1)
    outside = gas.mass_flux @ (np.diff(gas.x_edges) - inside)
    if outside > 1e-12 * max(gas.mass_flux @ np.diff(gas.x_edges), 1e-300):
        raise ValueError(f"bed gas: {outside:.3g} kg/(m s) flows through segments outside "
                         f"{edges[0]:.6g}..{edges[-1]:.6g} m and would be lost")
    m = gas.mass_flux[:, None] * L                                  # kg/(m s) per overlap
    rate = m.sum(axis=0)
    h = enthalpy(gas.T_gas, gas.Y)
    mean = lambda v: (L.T @ v) / (width if v.ndim == 1 else width[:, None])     # noqa: E731  length-weighted
    flowing = rate > 0.0
    Y = mean(gas.Y)
    Y[flowing] = (m.T @ gas.Y)[flowing] / rate[flowing, None]
    T = mean(gas.T_gas)
    if flowing.any():
        H = (m.T @ h)[flowing] / rate[flowing]
        T[flowing] = temperature(H, Y[flowing], T[flowing])
    T_s = (mean(gas.T_surface ** 4)) ** 0.25
    return BedToGas(edges, rate / width, gas.species, Y / Y.sum(axis=1, keepdims=True), T, T_s,
                    mean(gas.surface_height))


def remap_flux(flux: GasToBed, edges) -> GasToBed:
    """`flux` on the segments `edges` [m], keeping the power onto the bed (q length-weighted) and
    averaging the gas temperature above it. ValueError if flux's segments do not cover `edges`."""
    edges = np.asarray(edges, float)
    _covered(flux.x_edges, edges, "radiation onto the bed")
    L = overlap(flux.x_edges, edges)
    width = np.diff(edges)
    mean = lambda v: (L.T @ v) / width                              # noqa: E731
    return GasToBed(edges, mean(flux.q_rad_in), mean(flux.q_rad_net), mean(flux.T_gas_above))


@dataclass(frozen=True)
class Stretch:
    """The bed's span [bed_start, bed_end] [m] (its coordinate) laid onto the freeboard's bed
    [0, length] [m]: x_f = (x_b - bed_start) * ratio with ratio = length / (bed_end - bed_start).
    Fluxes per m2 are divided by the ratio going up and multiplied going down, so that what a
    segment carries per m of depth is kept."""
    bed_start: float
    bed_end: float
    length: float

    @property
    def ratio(self) -> float:
        return self.length / (self.bed_end - self.bed_start)

    def to_freeboard(self, gas: BedToGas) -> BedToGas:
        x = (gas.x_edges - self.bed_start) * self.ratio
        tol = 1e-12 * self.length                                  # the span's ends exactly on the furnace's
        x[np.abs(x) < tol], x[np.abs(x - self.length) < tol] = 0.0, self.length
        return BedToGas(x, gas.mass_flux / self.ratio, gas.species, gas.Y, gas.T_gas, gas.T_surface,
                        gas.surface_height)

    def to_bed(self, flux: GasToBed) -> GasToBed:
        x = flux.x_edges / self.ratio + self.bed_start
        return GasToBed(x, flux.q_rad_in * self.ratio, flux.q_rad_net * self.ratio, flux.T_gas_above)
