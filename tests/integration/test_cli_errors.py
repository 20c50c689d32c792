"""`coupled-grate check` on bad scenes: exit status 2 and one plain line on stderr, no traceback."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BAD = ROOT / "tests" / "unit" / "bad_scenes"

# bad scene -> key path its error names
CASES = {
    "typo_key": "grate.lenght",
    "string_for_float": "grate.length",
    "missing_table": "pellets",
    "range_closed_hi": "grate.inclination_deg",
    "bed_longer_than_grate": "bed.initial.length",
    "dt_too_coarse": "time.dt",
}


def _check(path: Path) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")])))
    return subprocess.run([sys.executable, "-m", "coupled_grate.cli", "check", str(path)],
                          capture_output=True, text=True, cwd=ROOT, env=env, timeout=120)


@pytest.mark.parametrize("name", sorted(CASES))
def test_check_bad_scene_exits_2_with_one_line(name):
    path = BAD / f"{name}.toml"
    proc = _check(path)
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.splitlines()
    assert len(lines) == 1 and lines[0].strip(), proc.stderr
    assert "Traceback" not in proc.stderr
    assert lines[0].startswith(str(path)) and CASES[name] in lines[0]


def test_check_syntax_error_exits_2():
    proc = _check(BAD / "syntax_error.toml")
    assert proc.returncode == 2 and len(proc.stderr.splitlines()) == 1
    assert "line 13" in proc.stderr and "Traceback" not in proc.stderr


def test_check_valid_scene_exits_0():
    proc = _check(BAD / "_valid.toml")
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr
