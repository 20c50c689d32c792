"""Calibration of a sweep's keys to measured values: bounded nonlinear least squares
(scipy.optimize.least_squares, trust-region reflective) of r_i = (y_i(p) - y_i,measured) / sigma_i
over the keys' ranges, each key scaled to [0, 1] on its own scale (log10 on a log one).

Every evaluation is a case of the sweep's backend and journal: the Jacobian's forward
differences (step STEP of each range; backward at the upper bound) run as one parallel batch of
k cases, and a calibration run again finds every case it already ran in the journal (the fit is
deterministic), so a stopped calibration goes on where it stopped.

Uncertainty (1 sigma) of the fitted keys from the linearised model at the fit: cov = (J^T J)^-1 in
the scaled keys (the residuals are already in units of sigma), by SVD; a direction along which the
targets do not constrain the keys (singular value below 1e-6 of the largest: fewer independent
targets than keys, or a key the outputs do not feel) makes the keys it moves by more than
NULL_SHARE of its unit vector unidentifiable, reported so, with that combination, instead of a
number; the other keys' uncertainties hold those combinations fixed (the pseudo-inverse). The fit's chi^2 = sum r_i^2 against the number of
targets says whether the model can meet the measurements within their uncertainties at all.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from ..core.diagnostics import NumericalFailure
from .cases import Case, _key

STEP = 0.05
NULL_SHARE = 0.1       # a key is unidentifiable where an unconstrained direction moves it by this share

@dataclasses.dataclass
class Calibration:
    """keys, fitted values, their 1-sigma uncertainties on each key's scale (nan: unidentifiable),
    the targets (output, measured, sigma) with the fitted outputs, chi^2, evaluations, the
    unidentifiable combinations (unit vectors over the scaled keys), converged and why."""
    keys: list
    values: dict
    sigma: dict
    targets: list
    fitted: list
    chi2: float
    evaluations: int
    unidentifiable: list
    converged: bool
    message: str

    def arrays(self) -> dict:
        """The fit as arrays for results.h5's /analysis/calibration."""
        return {"values": np.array([self.values[k] for k in self.keys], float),
                "sigma": np.array([self.sigma[k] for k in self.keys], float),
                "measured": np.array([t[1] for t in self.targets], float),
                "target_sigma": np.array([t[2] for t in self.targets], float),
                "fitted": np.array(self.fitted, float), "chi2": np.array(self.chi2),
                "unidentifiable": np.array(self.unidentifiable, float).reshape(-1, len(self.keys))}


def _uncertainty(J, spec):
    """1-sigma of each key on its scale (inf where unidentifiable) and the null directions."""
    _, s, vt = np.linalg.svd(J, full_matrices=True)
    k = J.shape[1]
    s = np.concatenate([s, np.zeros(k - len(s))])
    weak = s <= 1e-6 * max(s.max(), 1e-300)
    cov = (vt[~weak].T / s[~weak] ** 2) @ vt[~weak]
    std_unit = np.sqrt(np.maximum(np.diag(cov), 0.0))
    null = vt[weak]
    involved = np.any(np.abs(null) > NULL_SHARE, axis=0) if len(null) else np.zeros(k, bool)
    widths = np.array([np.diff(v.bounds())[0] for v in spec.vary])
    std = np.where(involved, np.inf, std_unit * widths)
    return std, null


def calibrate(spec, runner) -> Calibration:
    """Fit spec's keys to spec.targets, running every evaluation through `runner` (driver.CaseRunner)."""
    from scipy.optimize import least_squares
    lo = np.array([v.bounds()[0] for v in spec.vary])
    hi = np.array([v.bounds()[1] for v in spec.vary])
    by_key = {c.key: c for c in runner.cases}

    def case_at(u):
        x = lo + np.clip(u, 0.0, 1.0) * (hi - lo)
        values = {v.key: v.value(xi) for v, xi in zip(spec.vary, x)}
        key = _key(runner.base_text, spec, values)
        if key not in by_key:
            by_key[key] = Case(len(by_key), values, tuple(map(float, x)), key)
        return by_key[key]

    def residuals(points):
        cases = [case_at(u) for u in points]
        runner.run(cases)
        if runner.stopped:
            raise KeyboardInterrupt
        out = []
        for c in cases:
            r = runner.records[c.key]
            if r["status"] != "ok":
                raise NumericalFailure(f"calibration: case {c.index} ({', '.join(f'{k} = {v:g}' for k, v in c.values.items())}) "
                                       f"{r['status']}: {r['error']}; narrow the range or fix the case")
            out.append(np.array([(r["outputs"][name] - value) / sigma for name, value, sigma in spec.targets]))
        return out

    def fun(u):
        return residuals([u])[0]

    def jac(u):
        steps = np.where(u + STEP <= 1.0, STEP, -STEP)
        points = [u] + [u + steps[j] * np.eye(len(u))[j] for j in range(len(u))]
        r = residuals(points)
        return np.column_stack([(r[j + 1] - r[0]) / steps[j] for j in range(len(u))])

    u0 = np.array([0.5 if v.start is None else ((np.log10(v.start) if v.scale == "log" else v.start) - a) / (b - a)
                   for v, a, b in zip(spec.vary, lo, hi)])
    fit = least_squares(fun, u0, jac=jac, bounds=(0.0, 1.0), method="trf", max_nfev=spec.samples, x_scale=1.0)
    std, null = _uncertainty(fit.jac, spec)
    best = case_at(fit.x)
    r = runner.records[best.key]
    return Calibration(keys=spec.keys, values=dict(best.values), sigma=dict(zip(spec.keys, map(float, std))),
                       targets=list(spec.targets), fitted=[r["outputs"][t[0]] for t in spec.targets],
                       chi2=float(np.sum(fit.fun ** 2)), evaluations=len({c.key for c in runner.cases}),
                       unidentifiable=[list(map(float, v)) for v in null], converged=bool(fit.status > 0),
                       message=str(fit.message))


def report(spec, cal: Calibration) -> str:
    lines = [f"  calibration of {len(cal.keys)} keys to {len(cal.targets)} targets: {cal.evaluations} cases run, "
             f"chi^2 {cal.chi2:.4g} for {len(cal.targets)} targets ({'converged' if cal.converged else 'NOT converged'}: "
             f"{cal.message})"]
    for v in spec.vary:
        s = cal.sigma[v.key]
        unc = ("unidentifiable from these targets" if not np.isfinite(s) else
               (f"x/ {10 ** s:.3g} (1 sigma)" if v.scale == "log" else f"+- {s:.3g} (1 sigma)"))
        at = " (at its bound)" if min(abs(cal.values[v.key] - b) for b in v.range) <= 1e-6 * (v.range[1] - v.range[0]) else ""
        lines.append(f"    {v.key:40s} {cal.values[v.key]:.6g} {unc}{at}")
    for (name, value, sigma), y in zip(cal.targets, cal.fitted):
        lines.append(f"    target {name}: measured {value:g} +- {sigma:g}, fitted {y:.5g} ({(y - value) / sigma:+.2f} sigma)")
    for v in cal.unidentifiable:
        combo = " ".join(f"{c:+.2f} {k}" for c, k in zip(v, cal.keys) if abs(c) > 0.05)
        lines.append(f"    not constrained by the targets: the combination {combo} (scaled keys)")
    return "\n".join(lines)
