"""The conservative remap and the flows form of the bed's gas: what a segment layout carries per m
of depth (mass, each species, enthalpy, radiated power) is kept to round-off by any other layout
covering the same span, by a time mean and by an under-relaxation (conservation laws)."""
from __future__ import annotations

import numpy as np
import pytest

from coupled_grate.coupling.exchange import BedToGas, GasToBed
from coupled_grate.coupling.flows import change, flows_of, gas_of
from coupled_grate.coupling.remap import Stretch, overlap, remap_bed_gas, remap_flux

SPECIES = ("O2", "CO", "N2")
CP = np.array([1000.0, 1100.0, 1200.0])          # J/(kg K): a linear ideal-gas thermo, inverted exactly
H_F = np.array([0.0, -3.9e6, 0.0])                # J/kg at 298.15 K


def enthalpy(T, Y):
    return Y @ H_F + (Y @ CP) * (np.asarray(T) - 298.15)


def temperature(h, Y, T_guess):
    return 298.15 + (h - Y @ H_F) / (Y @ CP)


def _gas(n=7, seed=1, zero=()):
    rng = np.random.default_rng(seed)
    edges = np.concatenate([[0.0], np.sort(rng.uniform(0.0, 0.5, n - 1)), [0.5]])
    G = rng.uniform(0.05, 0.4, n)
    G[list(zero)] = 0.0
    Y = rng.uniform(0.1, 1.0, (n, 3))
    return BedToGas(edges, G, SPECIES, Y / Y.sum(axis=1, keepdims=True), rng.uniform(300, 1400, n),
                    rng.uniform(400, 1500, n), rng.uniform(0.0, 0.05, n))


def _integrals(g):
    w = np.diff(g.x_edges)
    m = g.mass_flux * w
    return np.concatenate([[m.sum()], m @ g.Y, [m @ enthalpy(g.T_gas, g.Y), w @ g.T_surface ** 4,
                                                 w @ g.surface_height]])


def test_overlap_lengths_sum_to_the_segments():
    a, b = np.array([0.0, 0.1, 0.35, 0.5]), np.linspace(0.0, 0.5, 6)
    L = overlap(a, b)
    assert np.allclose(L.sum(axis=1), np.diff(a), atol=1e-15) and np.allclose(L.sum(axis=0), np.diff(b), atol=1e-15)


@pytest.mark.parametrize("n_target", [1, 3, 10, 64])
def test_bed_gas_remap_keeps_mass_species_enthalpy_and_power(n_target):
    g = _gas(zero=(2,))
    r = remap_bed_gas(g, np.linspace(0.0, 0.5, n_target + 1), enthalpy, temperature)
    assert np.allclose(_integrals(r), _integrals(g), rtol=1e-12, atol=1e-12)
    back = remap_bed_gas(r, g.x_edges, enthalpy, temperature)            # refined and back: the same integrals
    assert np.allclose(_integrals(back), _integrals(g), rtol=1e-12, atol=1e-12)


def test_identical_layouts_remap_to_themselves():
    g = _gas()
    r = remap_bed_gas(g, g.x_edges, enthalpy, temperature)
    for name in ("mass_flux", "T_gas", "T_surface", "surface_height", "Y"):
        assert np.allclose(getattr(r, name), getattr(g, name), rtol=1e-13), name


def test_a_segment_without_gas_keeps_the_gas_temperature_it_has():
    g = BedToGas([0.0, 0.2, 0.5], [0.0, 0.1], SPECIES, [[0.21, 0.0, 0.79]] * 2, [800.0, 400.0], [900.0, 500.0])
    r = remap_bed_gas(g, [0.0, 0.1, 0.2, 0.5], enthalpy, temperature)
    assert r.mass_flux[0] == 0.0 and r.T_gas[0] == pytest.approx(800.0) and r.T_gas[2] == pytest.approx(400.0)


def test_remap_refuses_to_lose_gas():
    g = _gas()
    with pytest.raises(ValueError, match="must cover"):
        remap_bed_gas(g, [0.0, 0.6], enthalpy, temperature)
    with pytest.raises(ValueError, match="would be lost"):
        remap_bed_gas(g, [0.0, 0.3], enthalpy, temperature)


def test_flux_remap_keeps_the_power_onto_the_bed():
    f = GasToBed([0.0, 0.2, 0.5], [5e4, 9e4], [1e4, -2e3], [1200.0, 1400.0])
    r = remap_flux(f, np.linspace(0.0, 0.5, 7))
    w0, w1 = np.diff(f.x_edges), np.diff(r.x_edges)
    assert r.q_rad_in @ w1 == pytest.approx(f.q_rad_in @ w0, rel=1e-14)
    assert r.q_rad_net @ w1 == pytest.approx(f.q_rad_net @ w0, rel=1e-14)


def test_stretch_keeps_what_a_segment_carries_per_m_of_depth():
    g = _gas()
    s = Stretch(0.0, 0.5, 0.47)                     # a 0.5 m grate under a 0.47 m furnace
    up = s.to_freeboard(g)
    assert up.x_edges[-1] == 0.47 and np.allclose(_integrals(up)[:5], _integrals(g)[:5], rtol=1e-13)
    f = GasToBed(up.x_edges, np.full(7, 8e4), np.full(7, 3e4), np.full(7, 1300.0))
    down = s.to_bed(f)
    assert down.q_rad_in @ np.diff(down.x_edges) == pytest.approx(f.q_rad_in @ np.diff(f.x_edges), rel=1e-13)


def test_flows_round_trip_and_their_means_keep_the_integrals():
    a, b = _gas(seed=2), _gas(seed=3)
    b = BedToGas(a.x_edges, b.mass_flux, SPECIES, b.Y, b.T_gas, b.T_surface, b.surface_height)
    Fa, Fb = flows_of(a, enthalpy), flows_of(b, enthalpy)
    back = gas_of(Fa, a.x_edges, SPECIES, temperature)
    assert np.allclose(_integrals(back), _integrals(a), rtol=1e-12)
    mean = gas_of(0.3 * Fa + 0.7 * Fb, a.x_edges, SPECIES, temperature)       # a time mean or a relaxation
    assert np.allclose(_integrals(mean), 0.3 * _integrals(a) + 0.7 * _integrals(b), rtol=1e-12)
    assert change(Fa, Fa, 3)["mass_flux"] == 0.0
    assert change(Fb, Fa, 3)["mass_flux"] == pytest.approx(
        np.abs(Fb[:, 0] - Fa[:, 0]).sum() / Fb[:, 0].sum(), rel=1e-14)


def test_the_mechanism_thermo_keeps_the_enthalpy_too():
    """The same law with the real NASA thermo of the embedded global mechanism (the loop's)."""
    from coupled_grate.freeboard.gas import enthalpy as h_mech, temperature as T_mech
    from coupled_grate.freeboard.inputs import mechanism
    from coupled_grate.scene.freeboard_schema import GasModelSection, RadiationSection
    sol, mech = mechanism(GasModelSection(), RadiationSection())
    names = tuple(sol.species_names)
    rng = np.random.default_rng(4)
    Y = rng.uniform(0.0, 1.0, (5, len(names)))
    g = BedToGas([0.0, 0.05, 0.1, 0.3, 0.45, 0.5], rng.uniform(0.0, 0.3, 5), names, Y / Y.sum(axis=1, keepdims=True),
                 rng.uniform(300, 1500, 5), rng.uniform(300, 1500, 5))
    h = lambda T, Y: h_mech(mech, T, Y)                               # noqa: E731
    r = remap_bed_gas(g, np.linspace(0.0, 0.5, 4), h, lambda hh, Y, T: T_mech(mech, hh, Y, T))
    w, wr = np.diff(g.x_edges), np.diff(r.x_edges)
    assert (r.mass_flux * wr) @ h(r.T_gas, r.Y) == pytest.approx((g.mass_flux * w) @ h(g.T_gas, g.Y), rel=1e-10)
