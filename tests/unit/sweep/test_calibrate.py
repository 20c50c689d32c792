"""Calibration against the weighted linear least-squares solution: three linear observations of
two parameters with their uncertainties give the analytic fit and covariance sigma^2 (A^T A)^-1
(to the solver's tolerance); one observation of their sum leaves the difference unconstrained,
said so; a calibration run again runs no case twice (every evaluation is in the journal)."""
from __future__ import annotations

import numpy as np

from coupled_grate.sweep import parse_sweep, run_sweep
from coupled_grate.sweep.backends import Serial
from tests.sweep_cases import observations

MEASURED = {"y1": 3.1, "y2": -0.9, "y3": 5.2}
SIGMA = 0.1


def spec(targets):
    text = ('[sweep]\nscene = "unused"\ndesign = "calibration"\nsamples = 30\noutputs = ["y1", "y2", "y3"]\n'
            '[[vary]]\nkey = "p1"\nrange = [-5.0, 5.0]\n[[vary]]\nkey = "p2"\nrange = [-5.0, 5.0]\nstart = 1.0\n')
    text += "".join(f'[[target]]\noutput = "{n}"\nvalue = {MEASURED[n]}\nsigma = {SIGMA}\n' for n in targets)
    return parse_sweep(text, "cal.toml", check_outputs=False)


def test_a_linear_calibration_gives_the_least_squares_fit_and_its_covariance(tmp_path):
    A = np.array([[1.0, 1.0], [1.0, -1.0], [2.0, 1.0]])
    y = np.array([MEASURED[n] for n in ("y1", "y2", "y3")])
    p = np.linalg.lstsq(A, y, rcond=None)[0]
    std = SIGMA * np.sqrt(np.diag(np.linalg.inv(A.T @ A)))
    s = spec(["y1", "y2", "y3"])
    r = run_sweep(s, folder=tmp_path, backend=Serial(), function=observations, progress=False, out=None)
    cal = r.calibration
    assert np.allclose([cal.values["p1"], cal.values["p2"]], p, atol=1e-6)
    assert np.allclose([cal.sigma["p1"], cal.sigma["p2"]], std, rtol=1e-6)
    residual = (A @ p - y) / SIGMA
    assert abs(cal.chi2 - residual @ residual) < 1e-8 and cal.converged and not cal.unidentifiable
    lines = (tmp_path / "journal.jsonl").read_text().splitlines()
    again = run_sweep(s, folder=tmp_path, backend=Serial(), function=observations, progress=False, out=None)
    assert (tmp_path / "journal.jsonl").read_text().splitlines() == lines      # nothing ran twice
    assert again.calibration.values == cal.values


def test_one_target_for_two_keys_leaves_their_difference_unidentifiable(tmp_path):
    r = run_sweep(spec(["y1"]), folder=tmp_path, backend=Serial(), function=observations, progress=False, out=None)
    cal = r.calibration
    assert abs(cal.values["p1"] + cal.values["p2"] - MEASURED["y1"]) < 1e-6            # the sum is met
    assert len(cal.unidentifiable) == 1 and np.allclose(np.abs(cal.unidentifiable[0]), [2 ** -0.5] * 2)
    assert all(not np.isfinite(v) for v in cal.sigma.values())
