"""Burning continuum beds (bed/continuum/burning.py, state.py): the contents' transport and
restacking conserve what they move, the packed bed's conductivity lies within its physical bounds,
and the burning lab grate on the continuum closes its balances, shrinks as it converts, restarts
bit for bit and starts from the DEM's initial bed mass."""
import numpy as np
import pytest

from coupled_grate.bed.continuum.burning import zehner_schluender
from coupled_grate.bed.continuum.state import COUNT, PACKING, restack, transport
from coupled_grate.scene.build import build_bed
from coupled_grate.scene.load import SceneError, load_scene_text, parse_changes

from ..conftest import scene, scene_text

pytest.importorskip("cantera")

CONTINUUM = {"bed__model": '"continuum"'}


def lab(**changes):
    return build_bed(scene("lab_pellet_grate_burning", **CONTINUUM, **changes))


# ---------------------------------------------------------------- the contents' transport
def _stacked(rng, ny, nx, nq, m_full):
    """Random contents stacked at constant packing density (the state restack keeps)."""
    Q = np.zeros((ny, nx, nq))
    for j in range(nx):
        M = rng.uniform(0.0, (ny - 1) * m_full)
        for i in range(ny):
            Q[i, j, PACKING] = min(m_full, max(0.0, M - i * m_full))
    Q[:, :, COUNT] = Q[:, :, PACKING] / 0.01
    Q[:, :, 2:] = rng.uniform(0.5, 2.0, (ny, nx, nq - 2)) * Q[:, :, PACKING:PACKING + 1]
    return Q


def test_transport_and_restacking_conserve_every_content():
    """Donor-cell fluxes of packing mass (any, within the mechanics' CFL of 1/2 per face) move
    each donor's contents in proportion; restacking lays every column at constant packing
    density. Whatever the fluxes, the sum of each content over the grid plus what left at the exit
    is what it was (round-off: observed below 1e-15 relative, bound 1e-13), and after the restack
    every element below a column's top is full and the top holds the remainder."""
    rng = np.random.default_rng(4)
    ny, nx, nq, m_full = 8, 12, 9, 1.0
    Q = _stacked(rng, ny, nx, nq, m_full)
    before = Q.sum(axis=(0, 1))
    out = np.zeros(nq)
    for _ in range(20):
        u = rng.uniform(-0.5, 0.5, (ny, nx + 1))
        flux = np.zeros((ny, nx + 1))
        for i in range(ny):
            for k in range(1, nx + 1):
                d = k - 1 if u[i, k] > 0.0 else min(k, nx - 1)
                if k == nx and u[i, k] < 0.0:
                    continue
                flux[i, k] = u[i, k] * Q[i, d, PACKING] * 0.999      # (what the donor holds, times a CFL <= 1/2)
        transport(flux, Q, out, m_full, np.zeros_like(Q), np.zeros((ny, nq)))
        assert np.all(Q >= -1e-15)
    assert np.allclose(Q.sum(axis=(0, 1)) + out, before, rtol=1e-13, atol=0.0)
    P = Q[:, :, PACKING]
    for j in range(nx):
        M = P[:, j].sum()
        expect = np.clip(M / m_full - np.arange(ny), 0.0, 1.0) * m_full
        expect[-1] += max(0.0, M - ny * m_full)
        assert np.allclose(P[:, j], expect, atol=1e-12 * m_full)


def test_restacking_a_shrunken_column_lets_it_sink_conservatively():
    """A column whose elements lost packing (a pyrolysing, burning layer) is restacked: its
    contents fall towards the grate, each content's column sum kept (to round-off), and an
    element's share moves in proportion to its packing (the second element, emptied to a quarter,
    stays in the second layer, filled up by three quarters of the third's contents)."""
    Q = np.zeros((4, 1, 3))
    Q[:, 0, PACKING] = [1.0, 0.25, 1.0, 0.0]
    Q[:, 0, COUNT] = [10.0, 10.0, 10.0, 0.0]
    Q[:, 0, 2] = [1.0, 2.0, 3.0, 0.0]
    total = Q.sum(axis=(0, 1)).copy()
    restack(Q, 0, 1.0, np.zeros((4, 3)))
    assert np.allclose(Q.sum(axis=(0, 1)), total, rtol=1e-15)
    assert np.allclose(Q[:, 0, PACKING], [1.0, 1.0, 0.25, 0.0])
    assert np.allclose(Q[:, 0, 2], [1.0, 2.0 + 0.75 * 3.0, 0.25 * 3.0, 0.0])


# ---------------------------------------------------------------- the packing's conductivity
@pytest.mark.parametrize("porosity", [0.26, 0.4, 0.476])
def test_the_packed_beds_conductivity_lies_within_the_bounds_of_any_two_phase_medium(porosity):
    """Zehner & Schlünder's stagnant conductivity of a packed bed of spheres: equal to the gas's
    when the solid conducts as the gas does (kappa = 1, to round-off), and for any kappa between
    the series and parallel arrangements of its phases (Wiener's bounds, which any two-phase
    medium obeys)."""
    k_g = 0.03
    assert zehner_schluender(k_g, k_g, porosity) == pytest.approx(k_g, rel=1e-12)
    for kappa in (0.1, 2.0, 5.0, 30.0, 1000.0):
        k_s = kappa * k_g
        k = zehner_schluender(k_s, k_g, porosity)
        series = 1.0 / (porosity / k_g + (1.0 - porosity) / k_s)
        parallel = porosity * k_g + (1.0 - porosity) * k_s
        assert series < k < parallel


# ---------------------------------------------------------------- the burning lab grate
@pytest.fixture(scope="module")
def burning_grate():
    """The lab grate on the continuum bed to 130 s: fed, ignited, two vibrations (0-1 s, 60-61 s)."""
    m = lab(time__end=130.0)
    m.advance(130.0)
    return m


def test_the_burning_continuum_grate_closes_its_balances(burning_grate):
    """Solid + fed + air = solid (in the bed and in flight) + gas + solid out, in mass, in each
    element C, H, O, N and in enthalpy with heats of formation (the furnace's radiation in):
    the issue's bounds are 1e-9, 1e-6 and 1e-4; observed below 1e-13 (bound 1e-11: the bed moves,
    restacks and converts but creates nothing); the bed's mechanics' packing equals its
    contents' (the column masses the mechanics stack are the packets' packing masses)."""
    m = burning_grate
    b = m.burning.balance()
    assert abs(b["mass"]) < 1e-11 and abs(b["energy"]) < 1e-11 and np.abs(b["elements"]).max() < 1e-11, b
    assert b["fed"] > 0.4 and b["gas_out"] > b["air_in"]
    assert np.allclose(m.col_mass, m.burning.Q[:, :, PACKING].sum(axis=0), rtol=1e-12, atol=1e-15)
    d = m.balance()
    assert abs(d["residual"]) < 1e-11 * (d["initial"] + d["fed"])


def test_the_continuum_grate_ignites_and_its_bed_sinks_as_it_converts(burning_grate):
    """By 130 s the surface has ignited (char, and elements past 1000 K), and the bed's packing
    has lost volume with the mass converted: the packing mass falls below what the bed would
    stack fresh (initial + deposited, less what left), by at least the pyrolysed share times
    (1 - shrinkage 0.9) - a bed that does not sink would keep it."""
    m = burning_grate
    f = m.burning.fields()
    assert f["element_char"].sum() > 0.0 and f["element_T"].max() > 1000.0
    b = m.burning
    N = b.Q[:, :, COUNT].sum()
    fresh_packing = N * b.m_p
    assert m.col_mass.sum() < 0.98 * fresh_packing


def test_the_continuum_grate_restarts_bit_for_bit():
    """A run stopped at 62 s (after the second vibration began) and restored into a new model
    continues exactly as the uninterrupted run to 64 s."""
    a = lab(time__end=64.0)
    a.advance(62.0)
    st = a.state()
    a.advance(64.0)
    b = lab(time__end=64.0)
    b.restore({k: np.array(v) for k, v in st.items()})
    b.advance(64.0)
    assert np.array_equal(a.burning.Q, b.burning.Q)
    assert np.array_equal(a.burning.bed.gas.T_cell, b.burning.bed.gas.T_cell)


@pytest.mark.parametrize("changes", [{"bed__conversion__air[0]__mass_flux": 0.0},
                                     {"bed__conversion__flux[0]__q": 0.0}], ids=["no_air", "no_flux"])
def test_the_continuum_grate_without_air_or_without_flux_stays_stable_and_balanced(changes):
    """No primary air: the bed heats under the flux but nothing burns (no O2 reaches it: no char is
    oxidised; a trickle of released gas through a cell keeps its temperature, its particles take
    the heat it cannot hold); no flux from above (air at 300 K): nothing heats (drying cools the bed
    a little), nothing converts beyond drying. Both stay bounded (T within the
    inlet's and the flux's range) and close their balances (bound 1e-11)."""
    m = lab(time__end=40.0, **changes)
    m.advance(40.0)
    b = m.burning.balance()
    assert abs(b["mass"]) < 1e-11 and abs(b["energy"]) < 1e-11 and np.abs(b["elements"]).max() < 1e-11, b
    f = m.burning.fields()
    if "bed__conversion__flux[0]__q" in changes:
        assert f["element_T"].max() < 301.0 and f["element_char"].sum() < 1e-12   # (kg: below the cutoff's round-off)
    else:
        released = m.burning.model.released                 # (the last step's, per mean particle)
        assert f["element_T"].max() > 400.0
        assert np.all(released[:, 0] == 0.0)                # no O2 taken


def test_one_scene_starts_both_bed_models_from_the_same_bed_mass():
    """lab_pellet_grate_burning's continuum layer is sized to hold the DEM's settled initial bed
    (16 slices of one pellet's depth over the grate's 0.15 m width): the two initial masses agree
    within 1 % (observed 0.05 %)."""
    dem = build_bed(scene("lab_pellet_grate_burning", bed__dem__initial__settle=1.0))
    cont = lab()
    m_dem = dem.burning.initial[0] * 0.15 / dem.burning.depth
    assert cont.burning.initial[0] == pytest.approx(m_dem, rel=0.01)


def test_set_switches_the_bed_model_and_names_a_bad_choice():
    """--set bed.model=continuum switches the scene's bed (a bare word is taken as a string); a
    model the scene has no tables for is a SceneError naming bed.model and what is allowed."""
    text = scene_text("lab_pellet_grate_burning")
    from coupled_grate.scene.edit import with_changes
    s = load_scene_text(with_changes(text, parse_changes(["bed.model=continuum", "time.end=60"])), "x").scene
    assert s.bed.model == "continuum" and s.time.end == 60.0 and s.time.dt == 0.005 and s.grate.length == 0.5
    with pytest.raises(SceneError, match="bed.model.*allowed: 'continuum', 'dem'"):
        load_scene_text(with_changes(text, parse_changes(["bed.model=roller"])), "x")
    with pytest.raises(SceneError, match="bed.conversion.model.*'shells'"):
        load_scene_text(with_changes(text, {"bed.model": '"continuum"', "bed.conversion.model": '"shells"'}), "x")


def test_the_heat_released_in_the_bed_is_bounded_by_its_char_burning_to_co2(burning_grate):
    """The heat the bed's reactions released (the fall of the formation enthalpies of solid and
    gas, packed.heat_released): the bed's only exothermic reaction is the char's oxidation
    (drying, pyrolysis at 150 kJ/kg and gasification take heat; its gas does not burn), at most
    C + O2 -> CO2, 393.5 MJ per kmol of O2 taken, and what drying and pyrolysis take lowers it.
    By 130 s: positive (the burning outweighs them) and below the CO2 bound (observed 0.20 of it:
    the char burns mostly to CO, 221 MJ per kmol of O2, and the feed dries and pyrolyses)."""
    b = burning_grate.burning.balance()
    o2 = burning_grate.burning.bed.totals["o2_taken"]
    assert o2 > 0.0
    assert 0.0 < b["heat_released"] < 393.5e6 * o2
