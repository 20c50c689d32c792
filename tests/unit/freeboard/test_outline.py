"""A furnace outline meshed by gmsh (OutlineMesh): its geometry, P1 radiation on its triangles
against the P1 slab's analytic solution, the steady freeboard's balances on the WtE outline, the
cell velocity of a uniform flow, and bad outlines refused naming the key."""
import numpy as np
import pytest

from coupled_grate.freeboard.mesh import OutlineMesh
from coupled_grate.scene.load import SceneError, load_scene_text

from ...conftest import scene_text
from .scenes import model_of
from .test_radiation import p1_wall_flux

pytest.importorskip("fipy")
pytest.importorskip("gmsh")

WTE = [(8.0, 3.5), (6.0, 6.0), (6.0, 12.0), (2.0, 12.0), (2.0, 7.0), (0.0, 4.5)]
WTE_SIDES = ["right", "right", "top", "left", "left", "left"]


@pytest.fixture(scope="module")
def wte_mesh():
    return OutlineMesh(8.0, WTE, WTE_SIDES, 0.5)


def test_the_outline_mesh_fills_the_polygon_and_its_sides_follow_the_walls(wte_mesh):
    """Cell areas sum to the polygon's (shoelace, round-off); each side's faces tile it without gap
    or overlap (their intervals along it are contiguous and their areas sum to its length);
    together the sides are the whole boundary; arc lengths run up the side walls from the grate
    (a face on the vertical front wall at height y sits at y) and along the roof from its left."""
    g = wte_mesh
    assert g.volume.sum() == pytest.approx(69.0, rel=1e-12) and g.gas_area == pytest.approx(69.0, rel=1e-12)
    lengths = {"bottom": 8.0, "right": 3.5 + np.hypot(2, 2.5) + 6.0, "top": 4.0, "left": 5.0 + np.hypot(2, 2.5) + 4.5}
    exterior = np.flatnonzero(np.asarray(g.mesh.exteriorFaces))
    assert np.array_equal(np.sort(np.concatenate([g.faces[s] for s in lengths])), exterior)
    centres = np.asarray(g.mesh.faceCenters)
    for side, length in lengths.items():
        lo, hi = g.intervals[side]
        assert g.span(side) == pytest.approx(length, rel=1e-12)
        assert np.allclose(lo[1:], hi[:-1], atol=1e-12) and lo[0] == pytest.approx(0.0, abs=1e-12)
        assert g.area[g.faces[side]].sum() == pytest.approx(length, rel=1e-12)
    front = g.faces["left"][g.centres_along("left") < 4.5]
    assert np.allclose(centres[0, front], 0.0, atol=1e-12)
    assert np.allclose(centres[1, front], g.centres_along("left")[: len(front)], atol=1e-12)
    assert np.allclose(centres[0, g.faces["top"]], 2.0 + g.centres_along("top"), atol=1e-12)


@pytest.mark.parametrize("kappa", [0.5, 1.0, 5.0])
def test_p1_on_triangles_matches_the_p1_slab_solution(kappa):
    """A 1 m x 0.25 m strip in triangles, cold black walls at x = 0 and 1, symmetry above and
    below: the mean wall flux against the P1 slab's analytic flux (test_radiation.p1_wall_flux).
    On triangles FiPy's two-point flux is not orthogonal, an error that does not vanish at a
    fixed order: measured 0.02-0.4 % at cells of 0.05 and 0.025 m; held at 1 %."""
    from coupled_grate.freeboard.radiation import P1
    exact = p1_wall_flux(kappa, 1.0, 1000.0)
    for h in (0.05, 0.025):
        g = OutlineMesh(1.0, [(1.0, 0.25), (0.0, 0.25)], ["top", "left"], h)
        walls = {s: (g.face_mask(g.faces[s]), 0.0, 1.0) for s in ("left", "right")}
        _, q, _ = P1(g.mesh, walls).solve(kappa, 1000.0)
        for s in walls:
            ids = np.sort(g.faces[s])
            mean = float((q[s] * g.area[ids]).sum() / g.area[ids].sum())
            assert mean == pytest.approx(exact, rel=1e-2)


def test_the_cell_velocity_of_a_uniform_flow_is_exact_on_triangles(wte_mesh):
    """The least-squares fit of the faces' normal fluxes returns a uniform mass flux exactly."""
    from coupled_grate.freeboard.arrays import array
    from coupled_grate.freeboard.flow import cell_mass_flux
    g = wte_mesh
    m = np.array([0.3, -1.2])
    face_flux = (m[:, None] * array(g.mesh.faceNormals)).sum(axis=0) * g.area
    u, v = cell_mass_flux(g, face_flux)
    assert np.allclose(u, 0.3, rtol=1e-12) and np.allclose(v, -1.2, rtol=1e-12)


def outline_scene(cell_size=1.0, **changes):
    text = scene_text("freeboard_wte_outline", freeboard__furnace__cell_size=cell_size, **changes)
    return load_scene_text(text, "outline-test").scene.freeboard


@pytest.mark.slow                   # a whole steady-state freeboard run
def test_the_steady_outline_furnace_balances_mass_elements_and_energy():
    """The WtE outline (1 m triangles, P1, potential flow) at its steady state: mass to round-off,
    every element and the energy (heat to walls and bed included) well within the issue's 0.5 %
    (observed 6.2e-6 and 2.8e-5 at 1 m, held at 1e-4 and 3e-4: 16x and 11x; 1e-5 at 0.25 m); every
    wall face radiates; the bed segments get their share."""
    model = model_of(outline_scene())
    steps, residual = model.solve_steady()
    b = model.balance()
    assert abs(b["mass_residual"]) < 1e-12
    assert b["element_residual"] < 1e-4 and abs(b["energy_residual"]) < 3e-4
    f = model.flux_to_bed()
    g = model.grid
    assert float(np.sum(f.q_rad_net * np.diff(f.x_edges))) == pytest.approx(
        float(model.wall_flux["bottom"] @ g.area[g.faces["bottom"]]), rel=1e-10)
    assert model.outputs()["T"].shape == (g.n_cells,)


@pytest.mark.parametrize("outline, key, words", [
    ("[{ x = 0.0, y = 4.5, side = \"left\" }, { x = 8.0, y = 3.5, side = \"left\" }]", "freeboard.furnace.outline",
     "counter-clockwise"),
    ("[{ x = 8.0, y = 6.0, side = \"right\" }, { x = 6.0, y = 6.0, side = \"top\" }, { x = 6.0, y = 2.0, side = \"left\" }, "
     "{ x = 7.0, y = 4.0, side = \"left\" }, { x = 0.0, y = 4.0, side = \"left\" }]", "freeboard.furnace.outline", "cross"),
    ("[{ x = 8.0, y = 5.0, side = \"top\" }, { x = 0.0, y = 5.0, side = \"right\" }]", "freeboard.furnace.outline",
     "right, then top"),
    ("[{ x = 8.0, y = 5.0, side = \"right\" }, { x = 0.0, y = 5.0, side = \"left\" }]", "freeboard.furnace.outline",
     "'top' (roof) edge"),
])
def test_a_bad_outline_is_refused_naming_the_key(outline, key, words):
    text = scene_text("freeboard_wte_outline")
    start = text.index("outline = [")
    end = text.index("]\n", start) + 1
    with pytest.raises(SceneError, match=key) as e:
        load_scene_text(text[:start] + f"outline = {outline}" + text[end:], "bad-outline")
    assert words in str(e.value)


@pytest.mark.parametrize("changes, key", [
    (dict(freeboard__radiation__method='"S4"'), "freeboard.radiation.method"),
    (dict(freeboard__gas__flow='"navier_stokes"', freeboard__gas__buoyancy="true"), "freeboard.gas.buoyancy"),
    (dict(freeboard__furnace__cell_size=0.0), "freeboard.furnace.cell_size"),
    (dict(freeboard__outlet__end=4.5), "freeboard.outlet.end"),
    (dict(freeboard__furnace__nx=40), "freeboard.furnace.nx"),
])
def test_what_an_outline_cannot_take_is_refused_naming_the_key(changes, key):
    with pytest.raises(SceneError, match=key.replace(".", r"\.")):
        load_scene_text(scene_text("freeboard_wte_outline", **changes), "bad-outline")


def test_walls_that_run_on_along_one_line_are_an_outline_not_a_crossing():
    """Edges on one straight line that do not overlap (a nose that comes back to the rear wall's
    line, a wall in several pieces) make a simple polygon: accepted and meshed, its right wall
    as long as its edges."""
    from coupled_grate.freeboard.mesh import outline_problem
    corners = [(8.0, 3.0), (6.0, 4.5), (8.0, 6.0), (8.0, 10.0), (0.0, 10.0)]
    sides = ["right", "right", "right", "top", "left"]
    points = np.vstack([[0.0, 0.0], [8.0, 0.0], corners])
    assert outline_problem(points, ["bottom", "right"] + sides) == ""
    g = OutlineMesh(8.0, corners, sides, 1.0)
    assert g.span("right") == pytest.approx(3.0 + 2 * 2.5 + 4.0, rel=1e-12)
    assert g.volume.sum() == pytest.approx(80.0 - 0.5 * 3.0 * 2.0, rel=1e-12)


def test_a_rectangle_refuses_an_outline_cell_size():
    with pytest.raises(SceneError, match=r"freeboard\.furnace\.cell_size"):
        load_scene_text(scene_text("freeboard_wte", freeboard__furnace__cell_size=0.5), "bad-rectangle")


@pytest.mark.slow                   # gmsh, SIMPLE and a steady freeboard on 718 triangles, under a minute
def test_the_simple_flow_runs_on_the_furnace_outline_and_balances():
    """flow = 'navier_stokes' on the WtE outline (gmsh triangles of 0.5 m: 718 cells), laminar nu +
    the scene's constant nu_t 0.1 m2/s, on the gas's own density, flow and gas together: the flow
    settles (its change 5.6e-4 after 106 SIMPLE iterations and 140 steps, observed), the gas
    recirculates somewhere (v < 0: -0.13 m/s observed), and the balances close as on the
    rectangle (mass 0, elements 2.8e-6, energy 6.1e-6 observed; test_model.py's bounds)."""
    import dataclasses
    s = outline_scene(0.5)
    s = dataclasses.replace(s, gas=dataclasses.replace(s.gas, flow="navier_stokes", flow_tolerance=1e-3))
    m = model_of(s)
    m.solve_steady()
    b = m.balance()
    assert abs(b["mass_residual"]) < 1e-11 and b["element_residual"] < 5e-4 and abs(b["energy_residual"]) < 1e-3
    assert m.flow_change < 1e-3 and m.cell_velocity()[1].min() < 0.0


def test_a_diverging_simple_flow_stops_with_its_own_message_before_the_gas_marches_on_it():
    """k-epsilon on the WtE outline (0.5 m triangles), the inflows' turbulence at 5 % and a length
    scale of 0.1 m (ten times the default, meant for the lab's centimetre slots; still little
    nu_t for an 8 m furnace), diverges: the velocity grows from 34 m/s at the second iteration to
    1e34 at the third and 1e202 at the seventh, still finite. The solve stops
    there with SIMPLE's own message (a change over 1e3 times the largest speed in one iteration),
    not after its first batch of iterations with a march that cannot find a temperature for the
    field's enthalpy (what it did before the bound)."""
    import dataclasses
    s = outline_scene(0.5)
    s = dataclasses.replace(s, gas=dataclasses.replace(s.gas, flow="navier_stokes", turbulence="k_epsilon",
                                                       turbulent_viscosity=0.0, inflow_length_scale=0.1))
    with pytest.raises(RuntimeError, match=r"SIMPLE diverged at iteration 3 "):
        model_of(s)
