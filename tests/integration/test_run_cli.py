"""`coupled-grate run`: the run file's layout, bit-for-bit restart, and the exit codes."""
import subprocess
import sys

import h5py
import numpy as np
import pytest

from coupled_grate.output.checkpoint import load_checkpoint
from coupled_grate.output.read import read_run
from coupled_grate.run import _scene_and_state, run_scene


def cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "coupled_grate.cli", *map(str, args)],
                          capture_output=True, text=True, cwd=cwd)


def test_default_scene_is_the_coupled_lab_rig():
    loaded, state = _scene_and_state(None, None)
    assert loaded.scene.scene.name == "lab_pellet_grate_coupled" and state is None


def test_run_file_layout(write_scene, tmp_path):
    path = write_scene("sousa_continuous", time__end=3.0, output__interval=1.0, output__checkpoint_interval=2.0)
    out = tmp_path / "run.h5"
    r = cli("run", path, "--out", out, "--quiet")
    assert r.returncode == 0, r.stderr
    with h5py.File(out, "r") as f:
        assert f.attrs["scene"] == path.read_text()
        assert f.attrs["version"] and "run" in f.attrs["command"]
        time = f["scales/time"][:]
        np.testing.assert_allclose(time, [0.0, 1.0, 2.0, 3.0])
        assert list(f["scales/iteration"][:]) == [0, 200, 400, 600]
        for name in ("surface_height", "u", "v", "fill", "bed_mass", "fed_mass"):
            ds = f["tasks"][name]
            assert ds.shape[0] == 4 and ds.dims[0][0] == f["scales/time"]
    assert not (tmp_path / "run.h5.partial").exists()
    assert (tmp_path / "run.checkpoint.h5").exists()


@pytest.mark.parametrize("name, end, changes", [
    ("sousa_continuous", 70.0, {}),                                  # feeding and vibration
    ("sousa_still_grate_feed", 3.0, dict(feed__rate=0.5, output__interval=0.5)),  # > 64 in flight
], ids=["continuous", "particle_arrays_grow"])
def test_restart_is_bit_for_bit(write_scene, tmp_path, name, end, changes):
    """Across the restart, the final state and every record equal the uninterrupted run's."""
    changes = dict(dict(output__interval=5.0, output__checkpoint_interval=30.0), **changes)
    full = write_scene(name, filename="full.toml", time__end=end, **changes)
    first = write_scene(name, filename="first.toml", time__end=end / 2, **changes)
    run_scene(str(full), out=tmp_path / "a.h5", progress=False)
    run_scene(str(first), out=tmp_path / "b.h5", progress=False)
    chk = tmp_path / "b.checkpoint.h5"
    assert load_checkpoint(chk)[1]["time"] == pytest.approx(end / 2)
    run_scene(str(full), out=tmp_path / "b.h5", restart=str(chk), progress=False)
    a, _ = load_checkpoint(tmp_path / "a.checkpoint.h5")
    b, _ = load_checkpoint(tmp_path / "b.checkpoint.h5")
    assert a.keys() == b.keys()
    for k in a:
        assert np.array_equal(a[k], b[k]), k
    if "feed__rate" in changes:
        assert a["pstate"].size > 64                      # the particle arrays grew
    ra, rb = read_run(tmp_path / "a.h5"), read_run(tmp_path / "b.h5")
    assert np.array_equal(ra.time, rb.time)
    for k in ra.tasks:
        assert np.array_equal(ra.tasks[k], rb.tasks[k]), k


def test_restart_without_scene_uses_the_checkpoint_scene(write_scene, tmp_path):
    path = write_scene("sousa_vibration_only", time__end=1.0)
    run_scene(str(path), out=tmp_path / "v.h5", progress=False)
    r = cli("run", "--restart", tmp_path / "v.checkpoint.h5", "--out", tmp_path / "w.h5", "--quiet")
    assert r.returncode == 0, r.stderr           # nothing left to do: end already reached
    assert read_run(tmp_path / "w.h5").time[-1] == pytest.approx(1.0)


def test_a_nan_stops_the_run_with_exit_1_and_keeps_the_checkpoint(write_scene, tmp_path):
    path = write_scene("sousa_continuous", time__end=2.0, output__checkpoint_interval=1.0)
    run_scene(str(path), out=tmp_path / "n.h5", progress=False)
    chk = tmp_path / "n.checkpoint.h5"
    with h5py.File(chk, "a") as f:               # a NaN enters the state
        f["u"][0, 7] = np.nan
    longer = write_scene("sousa_continuous", filename="longer.toml", time__end=4.0)
    r = cli("run", longer, "--restart", chk, "--out", tmp_path / "m.h5", "--quiet")
    assert r.returncode == 1
    line = r.stderr.strip()
    assert "\n" not in line and "Traceback" not in line
    assert "non-finite solids velocity" in line and "layer 0" in line and "x = 0.07" in line
    assert f"last checkpoint {chk}" in line
    assert chk.exists() and read_run(tmp_path / "m.h5").time[0] == pytest.approx(2.0)


def test_bed_above_the_grid_stops_with_exit_1(write_scene, tmp_path):
    path = write_scene("sousa_still_grate_feed", time__end=200.0, bed__height=0.03, bed__ny=3,
                       feed__height=0.03)
    r = cli("run", path, "--out", tmp_path / "g.h5", "--quiet")
    assert r.returncode == 1
    assert "reached the top of the grid" in r.stderr and "raise bed.height" in r.stderr
    assert read_run(tmp_path / "g.h5").time.size > 1       # what was written is kept, readable


def test_bad_checkpoint_is_exit_2(tmp_path, write_scene):
    bogus = tmp_path / "bogus.h5"
    bogus.write_bytes(b"not hdf5")
    r = cli("run", write_scene("sousa_vibration_only"), "--restart", bogus, "--quiet")
    assert r.returncode == 2 and str(bogus) in r.stderr and "Traceback" not in r.stderr


def test_bad_scene_is_exit_2_and_writes_nothing(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('[scene]\nname = "x"\n')
    r = cli("run", bad, "--out", tmp_path / "x.h5", "--quiet")
    assert r.returncode == 2 and "missing required" in r.stderr
    assert not (tmp_path / "x.h5").exists()


def test_restart_onto_a_run_file_of_another_grid_is_refused(write_scene, tmp_path):
    run_scene(str(write_scene("sousa_vibration_only", filename="a.toml", time__end=1.0)),
              out=tmp_path / "a.h5", progress=False)
    run_scene(str(write_scene("sousa_vibration_only", filename="b.toml", time__end=1.0, bed__nx=40)),
              out=tmp_path / "b.h5", progress=False)
    before = read_run(tmp_path / "b.h5")
    r = cli("run", write_scene("sousa_vibration_only", filename="c.toml", time__end=2.0),
            "--restart", tmp_path / "a.checkpoint.h5", "--out", tmp_path / "b.h5", "--quiet")
    assert r.returncode == 2 and "another grid" in r.stderr and "Traceback" not in r.stderr
    after = read_run(tmp_path / "b.h5")
    assert np.array_equal(before.time, after.time)          # nothing already written is lost
    assert not (tmp_path / "b.h5.partial").exists()


@pytest.mark.parametrize("out", ["missing/run.h5", "."])
def test_unwritable_run_file_is_exit_2(write_scene, tmp_path, out):
    r = cli("run", write_scene("sousa_vibration_only", time__end=0.1), "--out", tmp_path / out, "--quiet")
    assert r.returncode == 2 and "cannot write" in r.stderr and "Traceback" not in r.stderr
