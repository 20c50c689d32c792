"""The driver's sensitivity analysis on the check functions whose indices are known: the Sobol
indices of the Ishigami function (a = 7, b = 0.1) and of Sobol's g-function (a = 0, 1, 4.5, 9,
99, 99, 99, 99) within the confidence intervals the analysis states (95 %, bootstrap), and a
Morris screening of the g-function that ranks its inputs as their total indices do. The cases
run through the whole driver (design, journal, table, analysis), in this process."""
from __future__ import annotations

import numpy as np

from coupled_grate.sweep import parse_sweep, run_sweep
from coupled_grate.sweep.backends import Serial
from coupled_grate.sweep.sensitivity import SOBOL_G_A, ishigami_indices, sobol_g_indices


def _spec(function, design, n, bounds, seed=3):
    vary = "".join(f'[[vary]]\nkey = "x{i + 1}"\nrange = [{lo!r}, {hi!r}]\n' for i, (lo, hi) in enumerate(bounds))
    out = "f" if function == "ishigami" else "g"
    return parse_sweep(f'[sweep]\nfunction = "{function}"\ndesign = "{design}"\nsamples = {n}\nseed = {seed}\n'
                       f'outputs = ["{out}"]\n' + vary, f"{function}.toml")


def test_ishigami_sobol_indices_within_their_stated_confidence(tmp_path):
    spec = _spec("ishigami", "sobol_indices", 1024, [(-np.pi, np.pi)] * 3)
    r = run_sweep(spec, folder=tmp_path, backend=Serial(), progress=False, out=None)
    ind = r.analysis["f"]
    S1, ST = ishigami_indices()
    assert len(r.table.index) == 1024 * 5
    assert np.all(np.abs(ind["S1"] - S1) <= ind["S1_conf"]), (ind["S1"], S1, ind["S1_conf"])
    assert np.all(np.abs(ind["ST"] - ST) <= ind["ST_conf"]), (ind["ST"], ST, ind["ST_conf"])
    assert np.all(ind["ST_conf"] < 0.1)                  # intervals that say something at N = 1024


def test_sobol_g_indices_within_their_stated_confidence_and_morris_ranks_alike(tmp_path):
    k = len(SOBOL_G_A)
    spec = _spec("sobol_g", "sobol_indices", 1024, [(0.0, 1.0)] * k)
    ind = run_sweep(spec, folder=tmp_path / "sobol", backend=Serial(), progress=False, out=None).analysis["g"]
    S1, ST = sobol_g_indices()
    assert np.all(np.abs(ind["S1"] - S1) <= ind["S1_conf"]), (ind["S1"], S1, ind["S1_conf"])
    assert np.all(np.abs(ind["ST"] - ST) <= ind["ST_conf"]), (ind["ST"], ST, ind["ST_conf"])
    morris = _spec("sobol_g", "morris", 40, [(0.0, 1.0)] * k)
    m = run_sweep(morris, folder=tmp_path / "morris", backend=Serial(), progress=False, out=None).analysis["g"]
    assert list(np.argsort(-m["mu_star"])[:4]) == [0, 1, 2, 3]          # x1 > x2 > x3 > x4, as ST
    assert np.all(m["mu_star"][4:] < 0.05 * m["mu_star"][0])             # a = 99: screened out


def test_a_trajectory_with_a_failed_case_is_left_out_and_the_rest_analysed(tmp_path):
    """Morris's trajectories are independent: those touching x1 = 1 (where the function raises)
    are left out, and the others still rank x1 > x2 > x3 > x4 and screen out x5-x8."""
    from tests.sweep_cases import g_failing_at_the_top
    spec = _spec("sobol_g", "morris", 40, [(0.0, 1.0)] * len(SOBOL_G_A))
    r = run_sweep(spec, folder=tmp_path, backend=Serial(), function=g_failing_at_the_top, progress=False, out=None)
    m = r.analysis["g"]
    assert 2 <= m["used"] < m["of"] == 40 and not r.table.ok().all()
    assert list(np.argsort(-m["mu_star"])[:4]) == [0, 1, 2, 3]
    assert np.all(m["mu_star"][4:] < 0.05 * m["mu_star"][0])
