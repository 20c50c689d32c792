"""The sweep driver's backends and its resumption:
- one small sweep of sousa_continuous run in this process, on a pool of 2 worker processes and on
  a Dask LocalCluster of 2 workers gives the same table, bit for bit;
- a case that raises and one that segfaults are recorded (failed with its error; crashed with
  its signal, after a second try on another worker) and the rest finish, on the pool and on Dask;
  --retry-failed runs those two again and nothing else;
- a driver killed (SIGKILL) mid-sweep loses no finished case, and its rerun runs none twice;
- the command line: a sweep, its summary, its table and `plot` on its folder."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from coupled_grate.sweep import backend_for, parse_sweep, run_sweep
from coupled_grate.sweep.results import read_table
from coupled_grate.sweep.spec import SweepSpec, Vary
from tests.conftest import ROOT, run_cli

SOUSA = '''[sweep]
scene = "sousa_continuous"
design = "grid"
outputs = ["bed_mass", "outflow_rate", "wall_time"]
[set]
"time.end" = 4.0
"output.profile_times" = [0.0]
[[vary]]
key = "bed.friction"
values = [0.3, 0.47]
[[vary]]
key = "pellets.surface_friction"
values = [0.4, 0.6]
'''


def function_spec(values):
    return SweepSpec(path="<test>", name="t", scene="", design="grid", vary=(Vary("x", values=tuple(values)),),
                     outputs=("f", "wall_time"), fixed={})


def test_serial_the_process_pool_and_dask_give_one_table(tmp_path):
    spec = parse_sweep(SOUSA, tmp_path / "s.toml")
    tables = {}
    for name, backend in (("serial", backend_for(workers=1)), ("processes", backend_for(workers=2)),
                          ("dask", backend_for(cluster=True, workers=2))):
        r = run_sweep(spec, folder=tmp_path / name, backend=backend, progress=False, out=None)
        assert r.table.ok().all(), r.table.error
        tables[name] = read_table(tmp_path / name / "results.h5")
    ref = tables["serial"]
    assert len(ref.index) == 4 and np.all(ref.outputs["bed_mass"] > 0.0)
    for name in ("processes", "dask"):
        t = tables[name]
        assert t.case_keys == ref.case_keys
        for out in ("bed_mass", "outflow_rate"):
            assert np.array_equal(t.outputs[out], ref.outputs[out]), (name, out)
    assert len(set(tables["processes"].worker)) == 2                       # both workers took cases


@pytest.mark.parametrize("backend", ["processes", "dask"])
def test_a_case_that_raises_and_one_that_segfaults_are_recorded_and_the_rest_finish(tmp_path, backend):
    import cloudpickle

    import tests.sweep_cases as cases
    cloudpickle.register_pickle_by_value(cases)                          # Dask's workers get it by value
    spec = function_spec([1, 2, 3, 4, 5])
    b = backend_for(workers=2) if backend == "processes" else backend_for(cluster=True, workers=2)
    r = run_sweep(spec, folder=tmp_path, backend=b, function=cases.misbehaving, progress=False, out=None)
    t = r.table
    assert t.status == ["ok", "failed", "crashed", "ok", "ok"]
    assert t.error[1] == "ValueError: case two raises"
    assert "SIGSEGV" in t.error[2] or "died" in t.error[2]
    assert list(t.outputs["f"][[0, 3, 4]]) == [1.0, 4.0, 5.0] and np.isnan(t.outputs["f"][1])
    again = run_sweep(spec, folder=tmp_path, backend=b, function=cases.misbehaving, retry_failed=True,
                      progress=False, out=None)
    assert again.ran == 2 and again.skipped == 3
    lines = [json.loads(x) for x in (tmp_path / "journal.jsonl").read_text().splitlines()]
    assert [x["values"]["x"] for x in lines[5:]] in ([2, 3], [3, 2])


DRIVER = '''
import sys
from tests.sweep_cases import slow
from tests.integration.test_sweep import function_spec
from coupled_grate.sweep import backend_for, run_sweep
run_sweep(function_spec(range(12)), folder=sys.argv[1], backend=backend_for(workers=2), function=slow,
          progress=False, out=None)
'''


def test_a_killed_driver_loses_no_finished_case_and_its_rerun_runs_none_twice(tmp_path):
    folder = tmp_path / "sweep"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    p = subprocess.Popen([sys.executable, "-c", DRIVER, str(folder)], env=env, cwd=ROOT)
    journal = folder / "journal.jsonl"
    deadline = time.time() + 120
    while time.time() < deadline and (not journal.exists() or len(journal.read_text().splitlines()) < 4):
        time.sleep(0.05)
    p.send_signal(signal.SIGKILL)
    p.wait()
    before = journal.read_text().splitlines()
    assert 4 <= len(before) < 12
    r = subprocess.run([sys.executable, "-c", DRIVER, str(folder)], env=env, cwd=ROOT, timeout=120)
    assert r.returncode == 0
    after = journal.read_text().splitlines()
    assert after[:len(before)] == before                                   # the finished cases kept as they were
    keys = [json.loads(x)["key"] for x in after if x.strip()]
    assert len(keys) == 12 and len(set(keys)) == 12                        # every case once
    t = read_table(folder / "results.h5")
    assert list(t.outputs["f"]) == [float(x) for x in range(12)]


def test_the_command_line_runs_a_sweep_summarises_and_plots_it(tmp_path):
    path = tmp_path / "g.toml"
    path.write_text('[sweep]\nfunction = "sobol_g"\ndesign = "morris"\nsamples = 6\nseed = 1\noutputs = ["g"]\n'
                    + "".join(f'[[vary]]\nkey = "x{i}"\nrange = [0.0, 1.0]\n' for i in range(4)))
    r = run_cli("sweep", path, "--out", tmp_path / "g", "--quiet")
    assert r.returncode == 0, r.stderr
    assert "30 cases): 30 ok" in r.stdout and "Morris screening of g" in r.stdout
    assert (tmp_path / "g" / "results.csv").read_text().count("\n") == 31
    r = run_cli("plot", tmp_path / "g", "--out", tmp_path / "figs")
    assert r.returncode == 0, r.stderr
    assert {p.name for p in (tmp_path / "figs").iterdir()} == {"sweep_responses.png", "sweep_sensitivity.png"}


@pytest.mark.parametrize("workers", [1, 2])
def test_a_signal_stops_the_sweep_and_the_same_command_goes_on(tmp_path, workers):
    """SIGTERM to `coupled-grate sweep` (in this process or on a pool): it stops (exit 143)
    saying so, the cases it had finished kept, the ones running not recorded as failures; the
    same command again runs the rest."""
    path = tmp_path / "s.toml"
    path.write_text(SOUSA.replace('"time.end" = 4.0', '"time.end" = 30.0'))
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    cmd = [sys.executable, "-m", "coupled_grate.cli", "sweep", str(path), "--out", str(tmp_path / "o"), "--quiet",
           "--workers", str(workers)]
    p = subprocess.Popen(cmd, env=env, cwd=ROOT, stderr=subprocess.PIPE, text=True)
    journal = tmp_path / "o" / "journal.jsonl"
    deadline = time.time() + 300
    while time.time() < deadline and (not journal.exists() or not journal.read_text().strip()):
        time.sleep(0.05)
    p.send_signal(signal.SIGTERM)
    _, err = p.communicate(timeout=120)
    assert p.returncode == 143, err
    assert "stopped by SIGTERM" in err and "run the same command again" in err
    first = [json.loads(x) for x in journal.read_text().splitlines()]
    assert 1 <= len(first) < 4 and all(r["status"] == "ok" for r in first)
    r = subprocess.run(cmd, env=env, cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    keys = [json.loads(x)["key"] for x in journal.read_text().splitlines()]
    assert len(keys) == 4 and len(set(keys)) == 4


def test_an_output_added_later_is_read_from_the_run_files_kept(tmp_path):
    """A sweep run again with one more output runs nothing: the new output comes from each case's
    run file in runs/ (the same number a fresh sweep gives); a case whose run file is gone runs."""
    first = parse_sweep(SOUSA.replace('"outflow_rate", ', ""), tmp_path / "s.toml")
    run_sweep(first, folder=tmp_path / "a", backend=backend_for(workers=1), progress=False, out=None)
    more = parse_sweep(SOUSA, tmp_path / "s.toml")
    (tmp_path / "a" / read_table(tmp_path / "a" / "results.h5").run[2]).unlink()
    r = run_sweep(more, folder=tmp_path / "a", backend=backend_for(workers=1), progress=False, out=None)
    assert r.ran == 1                                                    # the case without its run file
    fresh = run_sweep(more, folder=tmp_path / "b", backend=backend_for(workers=1), progress=False, out=None)
    assert np.array_equal(r.table.outputs["outflow_rate"], fresh.table.outputs["outflow_rate"])
