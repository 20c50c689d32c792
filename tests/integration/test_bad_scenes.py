"""The bad-scene corpus (tests/corpus/<kind>/*.toml): each file is its folder's _valid*.toml with one
defect, and says on its second line what `check` must answer (`# expect: KEY: FRAGMENT`).

For every file, both `coupled-grate check` and `coupled-grate run` exit 2 with one line on stderr,
"FILE: KEY: message" holding the fragment, nothing on stdout (no Cantera banner), and `run`
writes nothing. In process (the CLI's own main, stdout and stderr caught at the file
descriptors, so output from C libraries counts too); a few through a real process as well.
"""
from __future__ import annotations

import re
from pathlib import Path

import pytest

from coupled_grate.cli import main
from tests.conftest import run_cli

CORPUS = Path(__file__).resolve().parents[1] / "corpus"
BAD = sorted(p for p in CORPUS.glob("*/*.toml") if not p.name.startswith("_valid"))
VALID = sorted(CORPUS.glob("*/_valid*.toml"))


def expectation(path: Path):
    """(key, fragment) from the file's `# expect: KEY: FRAGMENT` line."""
    for line in path.read_text().splitlines()[:3]:
        m = re.match(r"# expect: ([^ ]*): (.*)$", line)
        if m:
            return m.group(1), m.group(2)
    raise AssertionError(f"{path} has no '# expect: KEY: FRAGMENT' line")


def _assert_refused(path, code, out, err):
    key, fragment = expectation(path)
    assert code == 2, err
    assert out == "", out
    lines = err.splitlines()
    assert len(lines) == 1, err
    head = f"{path}: {key}: " if key else f"{path}: "
    assert lines[0].startswith(head) and fragment in lines[0], lines[0]
    assert "Traceback" not in err and "****" not in err


def test_the_corpus_holds_80_bad_scenes_of_every_kind():
    kinds = {p.parent.name for p in BAD}
    assert len(BAD) >= 80 and kinds == {"continuum", "dem", "freeboard", "conversion", "coupled"}


@pytest.mark.parametrize("path", BAD, ids=lambda p: f"{p.parent.name}/{p.stem}")
def test_check_refuses_the_bad_scene_in_one_line(path, capfd):
    code = main(["check", str(path)])
    out, err = capfd.readouterr()
    _assert_refused(path, code, out, err)


@pytest.mark.parametrize("path", BAD, ids=lambda p: f"{p.parent.name}/{p.stem}")
def test_run_refuses_the_bad_scene_and_writes_nothing(path, capfd, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code = main(["run", str(path), "--quiet", "--out", str(tmp_path / "run.h5")])
    out, err = capfd.readouterr()
    _assert_refused(path, code, out, err)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("path", VALID, ids=lambda p: f"{p.parent.name}/{p.stem}")
def test_the_valid_bases_pass_check(path, capfd):
    assert main(["check", str(path)]) == 0
    out, err = capfd.readouterr()
    assert out.startswith(f"{path}: ok: ") and ("memory about" in out or "memory up to" in out), out


def test_no_message_echoes_a_foreign_file():
    """The mechanism named is a text file of private notes: its content appears nowhere."""
    path = CORPUS / "freeboard" / "lab_mechanism_not_yaml.toml"
    proc = run_cli("check", path)
    assert proc.returncode == 2 and "PRIVATE" not in proc.stderr + proc.stdout and "hunter2" not in proc.stderr


@pytest.mark.parametrize("name", ["continuum/typo_key", "dem/zero_stiffness", "freeboard/lab_composition_unknown_species",
                                  "freeboard/lab_huge_mesh", "continuum/syntax_error"])
def test_a_real_process_exits_2_with_one_line(name):
    path = CORPUS / f"{name}.toml"
    proc = run_cli("check", path)
    _assert_refused(path, proc.returncode, proc.stdout, proc.stderr)
