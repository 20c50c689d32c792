"""Sensitivity analysis of a sweep (SALib): Morris's elementary effects (Morris 1991; mu* of
Campolongo et al. 2007) for screening, Sobol' first-order and total indices (Saltelli et al.
2010's estimators, as SALib implements them) for variance shares, each with its bootstrap
confidence interval (95 %, 1,000 resamples). And the analytic check functions whose indices are
known: Ishigami & Homma (1990) and Sobol's g-function (Saltelli & Sobol' 1995).
"""
from __future__ import annotations

import numpy as np

RESAMPLES, CONFIDENCE = 1000, 0.95


def analyse(spec, table) -> dict:
    """{output: {index name: array over the keys, "used": trajectories or base samples analysed,
    "of": those in the design}} for a Morris or Sobol-indices design. The design is made of
    independent blocks (a Morris trajectory of k + 1 cases; Saltelli's k + 2 per base sample), so
    a block holding a failed case or a non-finite output is left out and the rest analysed; an
    output with fewer than two whole blocks is not analysed."""
    if spec.design not in ("morris", "sobol_indices"):
        return {}
    problem, k = spec.problem(), len(spec.vary)
    size = k + 1 if spec.design == "morris" else k + 2
    out = {}
    for name in table.outputs_names:
        if name == "failed":
            continue
        y = table.outputs[name]
        blocks = len(y) // size
        whole = [b for b in range(blocks) if np.all(np.isfinite(y[b * size:(b + 1) * size]))]
        if len(whole) < 2:
            continue
        rows = np.concatenate([np.arange(b * size, (b + 1) * size) for b in whole])
        if spec.design == "morris":
            from SALib.analyze import morris
            r = morris.analyze(problem, table.points[rows], y[rows], num_resamples=RESAMPLES,
                               conf_level=CONFIDENCE, num_levels=spec.vary[0].levels, seed=spec.seed)
            out[name] = {key: np.asarray(r[key], float) for key in ("mu", "mu_star", "mu_star_conf", "sigma")}
        else:
            from SALib.analyze import sobol
            r = sobol.analyze(problem, y[rows], calc_second_order=False, num_resamples=RESAMPLES,
                              conf_level=CONFIDENCE, seed=spec.seed)
            out[name] = {key: np.asarray(r[key], float) for key in ("S1", "S1_conf", "ST", "ST_conf")}
        out[name].update(used=np.array(len(whole)), of=np.array(blocks))
    return out


def ranking(spec, indices: dict) -> list:
    """The keys by influence: Morris mu* or Sobol ST, largest first, as (key, value, conf)."""
    k, c = ("mu_star", "mu_star_conf") if "mu_star" in indices else ("ST", "ST_conf")
    order = np.argsort(-indices[k])
    return [(spec.keys[i], float(indices[k][i]), float(indices[c][i])) for i in order]


def report(spec, analysis: dict) -> str:
    """The indices as text, per output, keys ranked."""
    lines = []
    for name, ind in analysis.items():
        left = "" if ind["used"] == ind["of"] else f", {int(ind['of'] - ind['used'])} left out for a failed case"
        if "mu_star" in ind:
            lines.append(f"  Morris screening of {name} ({int(ind['used'])} of {int(ind['of'])} trajectories{left}; "
                         "mu* +- its 95 % interval, sigma):")
            for key, v, c in ranking(spec, ind):
                i = spec.keys.index(key)
                lines.append(f"    {key:40s} mu* {v:11.4g} +- {c:9.3g}   sigma {ind['sigma'][i]:11.4g}")
        else:
            lines.append(f"  Sobol indices of {name} (N = {int(ind['used'])} of {int(ind['of'])}{left}; first order S1, "
                         "total ST, +- 95 %):")
            for key, v, c in ranking(spec, ind):
                i = spec.keys.index(key)
                lines.append(f"    {key:40s} S1 {ind['S1'][i]:7.3f} +- {ind['S1_conf'][i]:6.3f}   "
                             f"ST {v:7.3f} +- {c:6.3f}")
    return "\n".join(lines)


# ---------------------------------------------------------------------------------------------
# analytic check functions (sweep.function = "ishigami" | "sobol_g")

ISHIGAMI_A, ISHIGAMI_B = 7.0, 0.1
SOBOL_G_A = (0.0, 1.0, 4.5, 9.0, 99.0, 99.0, 99.0, 99.0)


def ishigami(values: dict) -> dict:
    """f = sin x1 + a sin^2 x2 + b x3^4 sin x1 (a = 7, b = 0.1), the keys in order x1, x2, x3 on [-pi, pi]."""
    x1, x2, x3 = (float(v) for v in values.values())
    return {"f": np.sin(x1) + ISHIGAMI_A * np.sin(x2) ** 2 + ISHIGAMI_B * x3 ** 4 * np.sin(x1)}


def ishigami_indices(a=ISHIGAMI_A, b=ISHIGAMI_B):
    """Analytic (S1, ST) of the Ishigami function (Ishigami & Homma 1990; Sobol' & Levitan 1999)."""
    pi = np.pi
    V1 = 0.5 * (1.0 + b * pi ** 4 / 5.0) ** 2
    V2 = a ** 2 / 8.0
    V13 = b ** 2 * pi ** 8 * (1.0 / 18.0 - 1.0 / 50.0)
    V = V1 + V2 + V13
    return np.array([V1, V2, 0.0]) / V, np.array([V1 + V13, V2, V13]) / V


def sobol_g(values: dict) -> dict:
    """g = prod (|4 x_i - 2| + a_i) / (1 + a_i), x_i on [0, 1], a = SOBOL_G_A (as many as keys)."""
    x = np.array([float(v) for v in values.values()])
    a = np.array(SOBOL_G_A[:len(x)])
    return {"g": float(np.prod((np.abs(4.0 * x - 2.0) + a) / (1.0 + a)))}


def sobol_g_indices(a=SOBOL_G_A):
    """Analytic (S1, ST) of the g-function: V_i = 1 / (3 (1 + a_i)^2), V = prod (1 + V_i) - 1."""
    Vi = 1.0 / (3.0 * (1.0 + np.asarray(a, float)) ** 2)
    V = np.prod(1.0 + Vi) - 1.0
    ST = np.array([Vi[i] * np.prod(np.delete(1.0 + Vi, i)) for i in range(len(Vi))]) / V
    return Vi / V, ST


FUNCTIONS = {"ishigami": ishigami, "sobol_g": sobol_g}     # sweep.function's names
