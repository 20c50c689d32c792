"""Coarse-grained burning DEM beds (`bed.conversion.coarse_grain` = g): a DEM particle of diameter
D stands for g^3 particles of D / g in one state (bed/dem/burning.py). Checked: a parcel in a gas
stream converts exactly as the g x g lattice of its particles it replaces (per particle, and per
depth of slice), where the particles of the lattice see the same gas and no furnace; a moving
coarse-grained bed closes its balances to round-off."""
import numpy as np
import pytest

from coupled_grate.scene.build import build_bed

from ..conftest import scene

pytest.importorskip("cantera")

G = 2                                   # the coarse-graining ratio of the checks
D = 0.006                               # the particles' diameter [m]

IN_HOT_AIR = {"bed__container__length": G * D, "bed__container__height": 0.1,
              "bed__initial__jitter": 0.0, "bed__initial__settle": 0.0,
              "bed__conversion__model": '"lumped"', "bed__conversion__gas_cell": 0.05,
              "bed__conversion__air[0]__x_end": G * D, "bed__conversion__air[0]__T": 1000.0,
              "bed__conversion__flux[0]__x_end": G * D, "bed__conversion__flux[0]__q": 0.0,
              "fuel__emissivity": 1e-9, "time__end": 90.0}


def lattice(n, d, **more):
    return build_bed(scene("fixed_bed_pot", bed__initial__columns=n, bed__initial__rows=n,
                           bed__initial__spacing=d, bed__initial__origin=[0.5 * d, 0.5 * d],
                           bed__particles__diameters=[d], **IN_HOT_AIR, **more))


@pytest.fixture(scope="module")
def fine_and_coarse():
    """The same 2 x 2 cm of bed in 1000 K air for 90 s: a G x G lattice of 6 mm pellets, a slice
    one pellet deep; one parcel of G of their diameter, a slice one parcel deep."""
    fine = lattice(G, D)
    coarse = lattice(1, G * D, bed__conversion__coarse_grain=float(G))
    for m in (fine, coarse):
        m.advance(90.0)
    return fine, coarse


def test_a_parcel_converts_as_the_particles_it_stands_for(fine_and_coarse):
    """In one gas cell, with no furnace to see (emissivity 1e-9: the lattice's top row would
    radiate, its bottom row not), the lattice's particles all see the same gas; each carries
    the per-particle air G W D / G^2 of the parcel's particles (G W G D / G^3): their drying,
    pyrolysis and temperature equal the parcel's particles' (observed: T to 2e-11, the char
    formed to 5e-10, the lattice's rows apart by what their 1e-9 emissivity still radiates;
    bounds 1e-9, 1e-8), and what the slices hold and release per depth is the same (the
    parcel's slice is G times deeper; observed 2e-14, bound 1e-12)."""
    fine, coarse = fine_and_coarse
    f, c = fine.burning.model, coarse.burning.model
    assert c.n == 1 and f.n == G * G
    assert np.allclose(f.diameter(), c.diameter(), rtol=1e-10)
    for name, bound in (("T", 1e-9), ("mw", 1e-8), ("mf", 1e-8), ("mc", 1e-8)):
        a, b = getattr(f, name), getattr(c, name)
        assert np.allclose(a, b[0], rtol=bound, atol=0.0), (name, a, b)
    assert c.mw.sum() == 0.0 and c.mc.sum() > 5e-5 * c.mf.sum() and c.T.max() > 500.0   # dried, pyrolysing
    bf, bc = fine.burning.balance(), coarse.burning.balance()
    for key in ("solid", "gas_out", "air_in"):
        assert bf[key] / D == pytest.approx(bc[key] / (G * D), rel=1e-12), key
    assert abs(bc["mass"]) < 1e-12 and abs(bc["energy"]) < 1e-12 and np.abs(bc["elements"]).max() < 1e-12
    assert coarse.system.m[0] == pytest.approx(G ** 3 * c.mass()[0], rel=1e-12)      # the parcel's mechanics
    assert coarse.system.r[0] == pytest.approx(0.5 * G * c.diameter()[0], rel=0.005)      # (lists: at 0.5 %)


def test_a_moving_coarse_grained_bed_closes_its_balances_with_the_feed():
    """A hot pot of 4 mm parcels of 2 mm pellets (G = 2), fed from above, burning while it
    settles: solid + fed + air = solid + gas + solid out in mass, elements and enthalpy to
    round-off (bound 1e-12), and the bed's parcels keep G^3 of their particles' mass (or the
    floor of it) in the mechanics."""
    from .test_burning_dem import HOT_POT
    changes = dict(HOT_POT, bed__particles__diameters=[0.004], bed__initial__columns=6, bed__initial__rows=2,
                   bed__initial__spacing=0.0044, bed__initial__origin=[0.0022, 0.0022],
                   bed__particle_particle__stiffness=400.0, bed__particle_wall__stiffness=400.0,
                   bed__conversion__coarse_grain=2.0, time__end=30.0)
    m = build_bed(scene("fixed_bed_pot", **changes))
    m.advance(30.0)
    b = m.burning.balance()
    assert abs(b["mass"]) < 1e-12 and abs(b["energy"]) < 1e-12 and np.abs(b["elements"]).max() < 1e-12, b
    assert b["fed"] > 0.0 and b["gas_out"] > b["air_in"]
    s, model = m.system, m.burning.model
    assert np.allclose(s.m, 8.0 * np.maximum(model.mass(), 0.5 * s.conv_m0), rtol=1e-12)
    assert np.allclose(s.conv_m0[s.birth > 0.0], 1150.0 * np.pi / 6.0 * 0.002 ** 3, rtol=1e-12)
    d = m.balance()
    assert abs(d["residual"]) < 1e-12 * (d["initial"] + d["fed"])
