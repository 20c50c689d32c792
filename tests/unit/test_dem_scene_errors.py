"""DEM scene validation: every file of bad_dem_scenes/ (its _valid.toml with one defect) gives one
clear, one-line SceneError naming the key."""
from pathlib import Path

import pytest

from coupled_grate.bed.dem.materials import MATERIAL_SETS
from coupled_grate.scene.load import SceneError, load_scene
from coupled_grate.scene.schema import MATERIAL_SETS as SCHEMA_SETS

BAD = Path(__file__).parent / "bad_dem_scenes"

CASES = {
    "unknown_model": ("bed.model", "= 'dme' is not one of 'continuum', 'dem'"),
    "custom_without_contacts": ("bed.particle_wall", "missing required table [bed.particle_wall] (bed.material = 'custom')"),
    "named_set_with_tables": ("bed.particles", "given with bed.material = 'dissertation_wood', which sets it"),
    "dt_above_stability": ("time.dt", "= 0.001 s exceeds the stability limit of the contacts: allowed dt <= t_n / 5 = 0.000197 s"),
    "feeder_outside": ("bed.feeder.region", "must lie inside the domain 0..0.4 x 0..0.6 m"),
    "fractions_mismatch": ("bed.particles.fractions", "has 3 values for 2 diameters"),
    "lattice_overlaps": ("bed.initial.spacing", "= 0.01 is less than the largest diameter 0.012"),
    "lattice_outside": ("bed.initial.columns", "outside the domain 0..0.4 x 0..0.6 m"),
    "bool_for_parallel": ("bed.parallel", "must be true or false, got integer 1"),
    "zero_stiffness": ("bed.particle_particle.stiffness", "= 0.0 is out of range: allowed 0 < value <= 1e+12 (N/m)"),
    "disc_without_thickness": ("bed.particles.thickness", "discs need a thickness > 0"),
    "wall_points_count": ("bed.walls[0].points", "has 4 values: a circle needs 3"),
    "wall_stroke_without_speed": ("bed.walls[0].length", "a stroke needs length, v_forward and v_return > 0"),
    "wall_not_a_table": ("bed.walls", "must be an array of tables [[bed.walls]], got integer 3"),
}


def test_every_bad_dem_scene_is_in_the_table_and_the_base_is_valid():
    assert {p.stem for p in BAD.glob("*.toml")} - {"_valid"} == set(CASES)
    assert load_scene(BAD / "_valid.toml").scene.bed.model == "dem"


@pytest.mark.parametrize("name", sorted(CASES))
def test_bad_dem_scene_gives_one_line_error(name):
    key, fragment = CASES[name]
    path = str(BAD / f"{name}.toml")
    with pytest.raises(SceneError) as info:
        load_scene(path)
    text = str(info.value)
    assert "\n" not in text and info.value.key == key
    assert text.startswith(f"{path}: {key}: ") and fragment in text, text


def test_the_schema_offers_exactly_the_named_material_sets():
    assert set(SCHEMA_SETS) == {"custom"} | set(MATERIAL_SETS)


def test_dissertation_set_uses_table_4_3_ratios_a_possible_poisson_ratio_and_table_4_4_sizes():
    """Eq. 4-11 for two equal materials, (1 - nu) / (1 - nu / 2), gives Table 4-3's 0.87 at nu = 0.23;
    Table 4-2's E = 10 MPa, G = 3 MPa would need nu = E / 2G - 1 = 0.67 > 0.5 (impossible)."""
    from coupled_grate.bed.dem.contact import stiffness_ratio
    particles, pp, pw = MATERIAL_SETS["dissertation_wood"]
    assert stiffness_ratio(0.23, 1.0, 0.23, 1.0) == pytest.approx(pp.tangential_ratio, abs=0.002)
    assert 10.0 / (2 * 3.0) - 1.0 > 0.5
    assert pp.tangential_stiffness == 870.0 and pw.tangential_stiffness == 860.0
    assert particles.diameters == (0.0083, 0.0157, 0.0227, 0.0298, 0.0367) and len(set(particles.fractions)) == 1
    assert (particles.density, pp.restitution, pp.friction, pw.friction) == (700.0, 0.3, 0.5, 0.5)


def test_scene_walls_become_walls_with_their_motion_laws(tmp_path):
    """[[bed.walls]]: a roll turning about its axis and a bar on a stroke, next to the box."""
    from coupled_grate.bed.dem.walls import OMEGA, ROTATE, STROKE, VX
    from coupled_grate.scene.build import build_bed
    text = (BAD / "_valid.toml").read_text() + (
        '\n[[bed.walls]]\nshape = "circle"\npoints = [0.2, 0.3, 0.05]\nlaw = "rotate"\npivot = [0.2, 0.3]\n'
        'omega = -0.5\n\n[[bed.walls]]\npoints = [0.0, 0.2, 0.1, 0.2]\nlaw = "stroke"\ndirection = [1.0, 0.0]\n'
        'length = 0.05\nv_forward = 0.01\nv_return = 0.02\n')
    path = tmp_path / "walls.toml"
    path.write_text(text)
    s = build_bed(load_scene(path).scene).system
    assert list(s.wall_law) == [0, 0, 0, ROTATE, STROKE]           # floor, two sides, the two walls
    assert s.walls[3, OMEGA] == -0.5 and s.walls[4, VX] == 0.01      # at t = 0: forward at 10 mm/s
