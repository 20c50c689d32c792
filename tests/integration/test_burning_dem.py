"""Burning DEM beds whose mechanics run (`bed.conversion.mechanics = "moving"`): a small pot of
hot 2 mm pellets, fed from above, that burns out while it settles, and the lab grate's first
seconds, whose particles fall off its end: balances with feed and outflow, fed particles' fresh
state, ash kept in the bed, the mechanics' mass floor, restart."""
import math

import numpy as np
import pytest

from coupled_grate.bed.conversion import kernels as K
from coupled_grate.scene.build import build_bed
from coupled_grate.scene.edit import embedded_text, with_changes
from coupled_grate.scene.load import load_scene_text

from ..conftest import scene

pytest.importorskip("cantera")

HOT_POT = {"bed__container__length": 0.03, "bed__initial__columns": 12, "bed__initial__rows": 3,
           "bed__initial__spacing": 0.0022, "bed__initial__origin": [0.0012, 0.0012],
           "bed__particles__diameters": [0.002], "bed__particle_particle__stiffness": 100.0,
           "bed__particle_wall__stiffness": 100.0, "fuel__moisture": 0.0,
           "bed__conversion__mechanics": '"moving"', "bed__conversion__model": '"lumped"',
           "bed__conversion__mass_floor": 0.5, "bed__conversion__temperature": 900.0,
           "bed__conversion__air[0]__x_end": 0.03, "bed__conversion__air[0]__T": 1000.0,
           "bed__conversion__flux[0]__x_end": 0.03, "bed__conversion__flux[0]__q": 1e5,
           "bed__feeder__rate": 1.5e-6, "bed__feeder__region": [0.005, 0.03, 0.025, 0.04],
           "bed__feeder__interval": 1.0, "time__end": 45.0}


def balances_close(m, bound):
    b = m.burning.balance()
    assert abs(b["mass"]) < bound and abs(b["energy"]) < bound and np.abs(b["elements"]).max() < bound, b
    return b


@pytest.fixture(scope="module")
def burnt_moving():
    """The hot pot after 45 s: fed, pyrolysed, burnt; most of the first particles are ash."""
    m = build_bed(scene("fixed_bed_pot", **HOT_POT))
    m.advance(45.0)
    return m


def test_a_moving_burning_bed_closes_its_balances_with_the_feed(burnt_moving):
    """Solid + fed + air = solid + gas + solid out, in mass, elements and enthalpy (with the
    furnace's radiation), to round-off (observed below 1e-14; bound 1e-12); the DemBed's mass
    balance (the conversion's masses, not the mechanics') likewise."""
    m = burnt_moving
    b = balances_close(m, 1e-12)
    assert b["fed"] > 0.0
    d = m.balance()
    assert abs(d["residual"]) < 1e-12 * (d["initial"] + d["fed"])


def test_fed_particles_enter_fresh_and_burnt_ones_stay_as_ash(burnt_moving):
    """Particles born after the start carry the fresh fuel's state (their initial mass is the
    fuel's density times their volume, their first T the scene's); burnt-out particles stay in
    the bed as their ash at the ash density; the DEM's mass of every particle is its conversion
    mass or, below it, mass_floor of its initial mass."""
    m = burnt_moving
    s, model = m.system, m.burning.model
    fed = s.birth > 0.0
    assert fed.any()
    d = 0.002
    assert np.allclose(s.conv_m0[fed], 1150.0 * math.pi / 6.0 * d ** 3, rtol=1e-12)
    ash = (model.mw + model.mf + model.mc).sum(axis=1) == 0.0
    assert ash.any() and not ash.all()
    r_ash = (3.0 * model.ma[ash].sum(axis=1) / (4.0 * math.pi * model.par[K.RHO_ASH])) ** (1.0 / 3.0)
    assert np.allclose(s.r[ash], r_ash, rtol=1e-12)
    floor = 0.5 * s.conv_m0
    assert np.array_equal(s.m, np.maximum(model.mass(), floor))
    assert (s.m[ash] == floor[ash]).all()


def test_a_moving_burning_bed_restarts_bit_for_bit():
    m = build_bed(scene("fixed_bed_pot", **HOT_POT))
    m.advance(6.0)
    st = m.state()
    m.advance(12.0)
    again = build_bed(scene("fixed_bed_pot", **HOT_POT))
    again.restore(st)
    again.advance(12.0)
    for name in ("x", "y", "r", "m", "conv_T", "conv_mc", "conv_mf"):
        assert np.array_equal(getattr(m.system, name), getattr(again.system, name)), name
    assert m.burning.balance()["mass"] == again.burning.balance()["mass"]


def test_particles_leaving_the_grate_carry_their_holdings_out():
    """The lab grate on the DEM, burning: in its first 2 s particles fall off the plate's end
    and leave the box; what they hold counts as solid out (unburnt: all but their ash), and the
    balances close (observed below 1e-15)."""
    pot = embedded_text("fixed_bed_pot")
    text = embedded_text("lab_vibrating_grate_dem") + "\n" + pot[pot.index("[fuel]"):pot.index("[bed]")] + """
[bed.conversion]
dt = 0.05
mechanics = "moving"
columns = 10
gas_cell = 0.02

[[bed.conversion.air]]
x_end = 0.6
mass_flux = 0.1
T = 300.0

[[bed.conversion.flux]]
x_end = 0.6
q = 150e3
"""
    m = build_bed(load_scene_text(with_changes(text, {"time.end": 2.0}), "<burning lab grate>").scene)
    m.advance(2.0)
    b = balances_close(m, 1e-12)
    assert b["solid_out"] > 0.0 and len(m.system.outflow) > 0
    assert 0.99 * b["solid_out"] < b["unburnt_out"] < b["solid_out"]      # fresh pellets: all but their ash
    assert "not burnt out" in m.burning.summary()


def test_the_bed_along_the_grate_holds_all_of_its_solid(burnt_moving):
    """The profiles along x (the record's along_*) hold every particle's moisture, organic, char
    and ash: their sum is the bed's solid mass (to round-off), each bin's mean T within the
    particles' range."""
    m = burnt_moving
    o = m.outputs()
    total = sum(o[f"along_{n}"].sum() for n in ("moisture", "organic", "char", "ash"))
    assert total == pytest.approx(m.burning.balance()["solid"], rel=1e-12)
    T = o["along_T"][o["along_T"] > 0.0]
    assert T.size and T.min() >= m.burning.model.T.min() - 1e-9 and T.max() <= m.burning.model.T.max() + 1e-9


def test_the_fronts_along_x_are_where_the_last_moisture_organic_and_char_lie(burnt_moving):
    """x_dried, x_pyrolysed, x_burnt: the downstream edge of the last bin whose solid holds 1 % of
    moisture, organic fuel, char (-1 where none is left): recomputed from the particles."""
    m = burnt_moving
    o = m.outputs()
    s, model = m.system, m.burning.model
    edges = m.edges
    k = np.clip(np.searchsorted(edges, s.x, side="right") - 1, 0, len(edges) - 2)
    solid = np.bincount(k, model.mass(), minlength=len(edges) - 1)
    for name, a in (("dried", model.mw), ("pyrolysed", model.mf), ("burnt", model.mc)):
        part = np.bincount(k, a.sum(axis=1), minlength=len(edges) - 1)
        bins = np.flatnonzero((part >= 0.01 * solid) & (solid > 0.0))
        assert o[f"x_{name}"] == (edges[bins[-1] + 1] if bins.size else -1.0), name


@pytest.mark.slow
@pytest.mark.parametrize("name", ["reverse_acting_grate_burning", "roller_grate_burning"])
def test_plant_deep_waste_beds_settle_stiffly_and_burn_balanced(name):
    """The WtE burning scenes: their 0.6 m beds of parcels (27 waste particles each), settled on
    the raised stiffness (48000 N/m), rest with overlaps below 0.1 of the smaller radius of each
    pair (the stiffness's purpose; observed 0.029-0.03, bound 0.1); the reverse-acting grate's bed,
    over the slice's 0.1067 m, is as dense as the plant's waste, 173.2 kg/m3 (the scene's argument
    for its depth; observed 18.5 kg per m2 of its side over 6.19 m x 0.6 m, bound 3 %); the first
    second of burning (two conversion steps of 0.5 s) closes the balances (round-off; bound
    1e-11) while the feeder brings the plant's rate scaled to the slice (67 g/s)."""
    m = build_bed(scene(name, time__end=1.0))
    assert m.max_overlap() < 0.1
    assert m.feeder.rate == pytest.approx(5.03 * 0.1067 / 8.0, rel=1e-12)
    if name == "reverse_acting_grate_burning":
        assert m.burning.holdings()[0] / ((6.5 - 0.31) * 0.6 * 0.1067) == pytest.approx(173.2, rel=0.03)
    m.advance(1.0)
    assert m.burning.steps == 2
    balances_close(m, 1e-11)
