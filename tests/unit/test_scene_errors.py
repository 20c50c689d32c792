"""Scene validation: every file of the bad-scene corpus gives one clear, one-line SceneError.

Each `bad_scenes/*.toml` is `bad_scenes/_valid.toml` with a single defect (its first line says which).
"""
from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from coupled_grate.scene import load
from coupled_grate.scene.load import LoadedScene, SceneError, load_scene, load_scene_text, resolve_scene

BAD = Path(__file__).parent / "bad_scenes"
VALID = BAD / "_valid.toml"

# file -> (key path named by the error, fragment of its message)
CASES = {
    "unknown_table": ("grates", "did you mean 'grate'?"),
    "typo_key": ("grate.lenght", "did you mean 'length'?"),
    "string_for_float": ("grate.length", "must be a number (float, m), got string '0.5'"),
    "float_for_int": ("bed.nx", "must be an integer (int), got float 50.0"),
    "bool_for_float": ("bed.friction", "must be a number (float), got boolean true"),
    "table_for_value": ("pellets.diameter", "got a table"),
    "value_for_table": ("grate.vibration", "must be a table [grate.vibration], got integer 5"),
    "string_for_array": ("output.profile_times[1]", "must be a number (float, s), got string '5'"),
    "missing_key": ("time.end", "missing required key 'time.end' (float, s: simulated time at which the run stops)"),
    "missing_table": ("pellets", "missing required table [pellets]"),
    "range_closed_hi": ("grate.inclination_deg", "= 95.0 is out of range: allowed 0 <= value <= 60 (deg)"),
    "range_closed_lo": ("pellets.diameter", "allowed 0.0001 <= value <= 0.5 (m)"),
    "range_open_hi": ("pellets.restitution", "= 1.0 is out of range: allowed 0 <= value < 1"),
    "dt_zero": ("time.dt", "inconsistent values: = 0 (or missing): the continuum bed needs a time step time.dt > 0"),
    "dt_negative": ("time.dt", "= -0.005 is out of range: allowed 0 <= value <= 1 (s)"),
    "range_one_sided": ("grate.vibration.cycles", "= -1 is out of range: allowed value >= 0"),
    "nan_value": ("pellets.density", "= nan is out of range: allowed 10 <= value <= 5000 (kg/m3)"),
    "inf_value": ("time.end", "= inf is out of range"),
    "bad_choice": ("bed.initial.shape", "= 'cone' is not one of 'empty', 'layer', 'wedge'"),
    "syntax_error": ("", "invalid TOML: Expected '=' after a key in a key/value pair (at line 13, column 7)"),
    "bed_longer_than_grate": ("bed.initial.length", "inconsistent values: = 0.7 must be > 0 and not longer "
                                                    "than the grate (grate.length = 0.5)"),
    "feed_x_outside": ("feed.x", "inconsistent values: = 0.6: the feed point is outside the domain"),
    "feed_height_outside": ("feed.height", "inconsistent values: = 0.3: the feed point is outside the domain"),
    "on_time_exceeds_period": ("grate.vibration.on_time", "inconsistent values: = 70.0 exceeds "
                                                          "grate.vibration.period = 60.0"),
    "wedge_below_grate": ("bed.initial.surface_angle_deg", "inconsistent values: = 15.0 must exceed "
                                                           "grate.inclination_deg = 20.0"),
    "bulk_above_particle": ("pellets.bulk_density", "inconsistent values: = 1200.0 exceeds pellets.density"),
    "dt_too_coarse": ("time.dt", "inconsistent values: = 0.05 resolves the vibration at 5.0 rps with fewer "
                                 "than 8 steps per revolution: allowed dt <= 0.025"),
    "gas_velocity_components": ("overbed.gas_velocity", "inconsistent values: must have 2 components"),
}


def test_every_bad_scene_is_in_the_table():
    files = {p.stem for p in BAD.glob("*.toml")} - {"_valid"}
    assert files == set(CASES)
    assert len(files) >= 18


@pytest.mark.parametrize("name", sorted(CASES))
def test_bad_scene_gives_one_line_error(name):
    key, fragment = CASES[name]
    path = str(BAD / f"{name}.toml")
    with pytest.raises(SceneError) as info:
        load_scene(path)
    err, text = info.value, str(info.value)
    assert "\n" not in text
    assert text.startswith(path + ": ")
    assert err.path == path and err.key == key
    assert text.startswith(f"{path}: {key}: " if key else f"{path}: ")
    assert fragment in err.message and fragment in text


def test_unknown_key_lists_the_allowed_keys():
    with pytest.raises(SceneError) as info:
        load_scene(BAD / "typo_key.toml")
    assert "allowed: length, width, inclination_deg, vibration" in info.value.message


def test_valid_scene_loads_in_si_with_the_declared_types():
    loaded = load_scene(VALID)
    assert isinstance(loaded, LoadedScene) and loaded.path == str(VALID)
    assert loaded.text == VALID.read_text()
    s = loaded.scene
    assert s.scene.name == "bad-scene-base"
    assert (s.time.dt, s.time.end) == (0.005, 10.0) and type(s.time.end) is float  # int in the file
    assert (s.grate.length, s.grate.width, s.grate.inclination_deg) == (0.5, 0.15, 20.0)
    assert s.grate.inclination == pytest.approx(0.3490658503988659)  # rad
    v = s.grate.vibration
    assert (v.law, v.radius, v.frequency, v.period, v.on_time) == ("eccentric", 0.005, 5.0, 60.0, 1.0)
    assert all(type(x) is float for x in (v.frequency, v.period, v.on_time))
    p = s.pellets
    assert (p.diameter, p.density, p.bulk_density, p.surface_friction) == (0.008, 1150.0, 650.0, 0.5)
    assert type(p.density) is float and p.restitution == 0.0  # default
    b = s.bed
    assert (b.nx, b.ny, b.height, b.friction) == (50, 20, 0.2, 0.6)
    assert type(b.nx) is int and type(b.ny) is int
    assert (b.initial.shape, b.initial.length, b.initial.surface_angle_deg) == ("wedge", 0.5, 30.0)
    assert (s.feed.rate, s.feed.x, s.feed.height) == (0.0037, 0.03, 0.15)
    assert s.output.profile_times == (0.0, 5.0, 10.0)
    assert all(type(t) is float for t in s.output.profile_times)
    assert s.overbed.gas_velocity == (0.0, 0.0)
    assert list(s.check()) == []
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.time.dt = 1.0


def test_load_scene_text_names_the_label():
    text = VALID.read_text().replace("nx = 50", "nx = 1")
    with pytest.raises(SceneError) as info:
        load_scene_text(text, "<inline>")
    assert str(info.value) == "<inline>: bed.nx: = 1 is out of range: allowed 2 <= value <= 5000"


def test_missing_file_is_a_scene_error(tmp_path):
    path = str(tmp_path / "nowhere.toml")
    with pytest.raises(SceneError) as info:
        load_scene(path)
    assert info.value.key == "" and str(info.value).startswith(f"{path}: cannot read the scene file")
    assert "\n" not in str(info.value)


def test_scene_error_str_without_key():
    assert str(SceneError("a.toml", "", "broken")) == "a.toml: broken"
    assert str(SceneError("a.toml", "time.dt", "bad\nvalue")) == "a.toml: time.dt: bad value"


def test_resolve_scene_loads_a_file_path():
    assert resolve_scene(str(VALID)).scene.scene.name == "bad-scene-base"
    assert resolve_scene(VALID).path == str(VALID)


@pytest.fixture
def fake_embedded(monkeypatch, tmp_path):
    """Two embedded scenes, 'vibrating_grate' and 'fixed_grate', in a temporary folder."""
    scenes = {}
    for name in ("vibrating_grate", "fixed_grate"):
        scenes[name] = tmp_path / f"{name}.toml"
        scenes[name].write_text(VALID.read_text().replace("bad-scene-base", name))
    monkeypatch.setattr(load, "embedded_scenes", lambda: scenes)
    monkeypatch.chdir(tmp_path / "..")  # so that the bare names are not file paths
    return scenes


def test_resolve_scene_by_embedded_name(fake_embedded):
    assert resolve_scene("fixed_grate").scene.scene.name == "fixed_grate"
    assert resolve_scene("vibrating_grate.toml").scene.scene.name == "vibrating_grate"


def test_resolve_scene_unknown_name_suggests_and_lists(fake_embedded):
    with pytest.raises(SceneError) as info:
        resolve_scene("vibrating_grat")
    text = str(info.value)
    assert "\n" not in text and text.startswith("vibrating_grat: ")
    assert "no such scene file or embedded scene" in text
    assert "did you mean 'vibrating_grate'?" in text
    assert "embedded scenes: vibrating_grate, fixed_grate" in text


def test_resolve_scene_unknown_name_with_the_real_package():
    with pytest.raises(SceneError) as info:
        resolve_scene("no_such_scene_xyz")
    assert "no such scene file or embedded scene" in str(info.value)
    assert "embedded scenes: " in str(info.value)


def test_embedded_scenes_are_toml_files():
    for name, res in load.embedded_scenes().items():
        assert res.name == f"{name}.toml" and res.is_file()
