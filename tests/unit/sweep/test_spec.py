"""Sweep files: every problem is one line naming the file and the key, before anything runs;
the designs lay the cases they promise (counts, strata, bounds, scales, seeds)."""
from __future__ import annotations

import numpy as np
import pytest

from coupled_grate.scene.load import SceneError
from coupled_grate.sweep.cases import make_cases, validate
from coupled_grate.sweep.spec import parse_sweep
from tests.conftest import run_cli

BASE = '''[sweep]
scene = "sousa_continuous"
design = "{design}"
samples = 16
seed = 5
outputs = ["bed_mass", "wall_time"]
[set]
"time.end" = 2.0
[[vary]]
key = "bed.friction"
{a}
[[vary]]
key = "pellets.surface_friction"
{b}
'''


def sweep(design="grid", a="values = [0.4, 0.5]", b="values = [0.5, 0.6, 0.7]", text=None):
    return parse_sweep(text or BASE.format(design=design, a=a, b=b), "s.toml")


BAD = {  # what is wrong -> (the key the message names, a word of what it says)
    "design": (BASE.format(design="factorial", a="values = [0.4]", b="values = [0.5]"), "sweep.design", "allowed"),
    "no range or values": (BASE.format(design="grid", a="", b="values = [0.5]"), "vary[0] (bed.friction)", "either"),
    "range reversed": (BASE.format(design="latin_hypercube", a="range = [0.6, 0.4]", b="range = [0.5, 0.6]"),
                       "vary[0].range", "lo < hi"),
    "log of zero": (BASE.format(design="sobol", a="range = [0.0, 0.4]\nscale = \"log\"", b="range = [0.5, 0.6]"),
                    "vary[0].range", "lo > 0"),
    "values in a sampled design": (BASE.format(design="morris", a="values = [0.4]", b="range = [0.5, 0.6]"),
                                   "vary[0].values", "range"),
    "unequal lists": (BASE.format(design="list", a="values = [0.4, 0.5]", b="values = [0.5]"), "vary", "one length"),
    "unknown output": (BASE.format(design="grid", a="values = [0.4]", b="values = [0.5]").replace("bed_mass", "bed_mas"),
                       "sweep.outputs[0]", "did you mean 'bed_mass'"),
    "typo in the sweep table": (BASE.format(design="grid", a="values = [0.4]", b="values = [0.5]").replace("seed", "sead"),
                                "sweep.sead", "did you mean 'seed'"),
    "varied and set": (BASE.format(design="grid", a="values = [0.4]", b="values = [0.5]").replace('"time.end"', '"bed.friction"'),
                       "set.bed.friction", "one place"),
}


@pytest.mark.parametrize("case", list(BAD))
def test_a_bad_sweep_file_is_one_line_naming_the_key(case):
    text, key, words = BAD[case]
    with pytest.raises(SceneError) as e:
        parse_sweep(text, "s.toml")
    assert e.value.key == key and words in str(e.value) and str(e.value).startswith("s.toml: ")


@pytest.mark.parametrize("a, where, words", [
    ('values = [0.4, 12.0]', "vary[0] (bed.friction = 12.0, case 2)", "allowed"),        # out of the key's range
    ('values = ["x"]', "vary[0] (bed.friction = \"x\", case 0)", "number"),
])
def test_a_case_the_scene_refuses_names_its_vary_entry(a, where, words):
    spec = sweep(a=a, b="values = [0.5, 0.6]")
    with pytest.raises(SceneError) as e:
        validate(spec, make_cases(spec))
    assert e.value.key == where and words in e.value.message


def test_a_scene_key_that_does_not_exist_is_named(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text(BASE.format(design="grid", a="values = [0.4]", b="values = [0.5]").replace(
        "pellets.surface_friction", "pellets.surface_frction"))
    r = run_cli("sweep", path, "--out", tmp_path / "out", "--quiet")
    assert r.returncode == 2 and "pellets.surface_frction" in r.stderr and "surface_friction" in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and not (tmp_path / "out").exists()      # nothing started


def test_grid_and_list_lay_their_cases():
    grid = make_cases(sweep())
    assert len(grid) == 6 and {tuple(c.values.values()) for c in grid} == {(a, b) for a in (0.4, 0.5) for b in (0.5, 0.6, 0.7)}
    lst = make_cases(sweep("list", b="values = [0.5, 0.6]"))
    assert [tuple(c.values.values()) for c in lst] == [(0.4, 0.5), (0.5, 0.6)]
    assert len({c.key for c in grid}) == 6                                                  # every case named apart
    ranged = make_cases(sweep(a="range = [0.1, 1000.0]\nlevels = 4\nscale = \"log\"", b="values = [0.5]"))
    assert np.allclose([c.values["bed.friction"] for c in ranged], [0.1, 2.15443469, 46.41588834, 1000.0])


def test_latin_hypercube_has_one_case_per_stratum_and_a_seed_repeats_it():
    spec = sweep("latin_hypercube", a="range = [0.2, 0.6]", b="range = [0.1, 1.0]\nscale = \"log\"")
    cases = make_cases(spec)
    a = np.array([c.values["bed.friction"] for c in cases])
    b = np.array([c.values["pellets.surface_friction"] for c in cases])
    assert len(cases) == 16
    assert sorted(np.floor((a - 0.2) / 0.4 * 16).astype(int)) == list(range(16))          # McKay's strata
    assert sorted(np.floor((np.log10(b) + 1.0) * 16).astype(int)) == list(range(16))       # on the log scale
    assert [c.key for c in make_cases(spec)] == [c.key for c in cases]
    other = parse_sweep(spec.text.replace("seed = 5", "seed = 6"), "s.toml")
    assert not set(c.key for c in make_cases(other)) & set(c.key for c in cases)


def test_sobol_sequence_and_morris_stay_in_their_bounds():
    s = make_cases(sweep("sobol", a="range = [0.2, 0.6]", b="range = [0.5, 0.7]"))
    assert len(s) == 16 and all(0.2 <= c.values["bed.friction"] <= 0.6 for c in s)
    m = make_cases(sweep("morris", a="range = [0.2, 0.6]", b="range = [0.5, 0.7]"))
    assert len(m) == 16 * 3                                                                # r (k + 1)
    levels = {round(c.values["bed.friction"], 12) for c in m}
    assert levels <= {0.2, round(0.2 + 0.4 / 3, 12), round(0.2 + 0.8 / 3, 12), 0.6}       # Morris's 4 levels


def _embedded():
    from coupled_grate.sweep.spec import embedded_sweeps
    return sorted(embedded_sweeps())


@pytest.mark.parametrize("name", _embedded())
def test_every_embedded_sweep_loads_and_its_cases_validate(name):
    from coupled_grate.sweep.cases import cases_to_check
    from coupled_grate.sweep.spec import load_sweep
    spec = load_sweep(name)
    cases = cases_to_check(spec)
    if not spec.function:
        validate(spec, cases)
    assert cases and spec.description
