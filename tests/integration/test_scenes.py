"""The embedded scenes: all valid, listed by the CLI, and a bed-only scene loads no gas-phase stack."""
import subprocess
import sys

import pytest

from coupled_grate.scene.load import embedded_scenes, resolve_scene


@pytest.mark.parametrize("name", sorted(embedded_scenes()))
def test_embedded_scene_is_valid(name):
    s = resolve_scene(name).scene
    assert s.scene.name == name and s.scene.description


def test_scenes_command_lists_them():
    """Every embedded scene, then every embedded sweep marked so."""
    from coupled_grate.sweep.spec import embedded_sweeps
    r = subprocess.run([sys.executable, "-m", "coupled_grate.cli", "scenes"], capture_output=True, text=True)
    assert r.returncode == 0
    lines = r.stdout.splitlines()
    assert {line.split()[0] for line in lines if "(sweep)" not in line} == set(embedded_scenes())
    assert {line.split()[0] for line in lines if line.split()[1] == "(sweep)"} == set(embedded_sweeps())


def test_bed_only_run_imports_neither_cantera_nor_fipy(tmp_path):
    code = ("import sys\n"
            "from coupled_grate.run import run_scene\n"
            "from coupled_grate.scene.load import resolve_scene\n"
            "from coupled_grate.scene.build import build_bed\n"
            "build_bed(resolve_scene('sousa_vibration_only').scene).advance(0.1)\n"
            "print(sorted(m for m in ('cantera', 'fipy', 'matplotlib') if m in sys.modules))\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "[]"
