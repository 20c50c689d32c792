"""A sweep's figures: each output against each varied key (the responses), and for a Morris or
Sobol design the sensitivity indices with their confidence intervals."""
from __future__ import annotations

import numpy as np

from .common import new_figure, save


def _axis_values(table, key):
    """A key's values as numbers (a list of names: their places, labelled)."""
    v = table.values[key]
    if all(isinstance(x, (int, float, np.number)) and not isinstance(x, bool) for x in v):
        return np.asarray(v, float), None
    names = list(dict.fromkeys(map(str, v)))
    return np.array([names.index(str(x)) for x in v], float), names


def plot_responses(table, out_dir):
    """sweep_responses.png: a panel per (output, varied key), every case a dot (failed cases as
    crosses on the axis' floor)."""
    outs = [n for n in table.outputs_names if n != "failed"]
    keys = table.keys
    fig, axes = new_figure(len(outs), len(keys), figsize=(3.2 * len(keys), 2.6 * len(outs)), squeeze=False)
    ok = table.ok()
    for i, name in enumerate(outs):
        y = table.outputs[name]
        for j, key in enumerate(keys):
            ax = axes[i][j]
            x, names = _axis_values(table, key)
            ax.plot(x[ok], y[ok], "o", ms=4, alpha=0.7)
            if (~ok).any():
                floor = np.nanmin(y[ok]) if ok.any() and np.isfinite(y[ok]).any() else 0.0
                ax.plot(x[~ok], np.full((~ok).sum(), floor), "x", color="C3", label="failed")
            if names is not None:
                ax.set_xticks(range(len(names)), names, rotation=30, ha="right", fontsize=7)
            if i == len(outs) - 1:
                ax.set_xlabel(key, fontsize=8)
            if j == 0:
                ax.set_ylabel(name, fontsize=8)
            ax.tick_params(labelsize=7)
    fig.suptitle(f"sweep {table.attrs.get('name', '')}: {len(table.index)} cases ({table.attrs.get('design', '')})")
    fig.tight_layout()
    return save(fig, out_dir, "sweep_responses.png")


def plot_sensitivity(table, out_dir):
    """sweep_sensitivity.png: Morris mu* against sigma with mu*'s interval, or Sobol S1 and ST
    bars with theirs, per output (in the sweep's order; the wall time left out when others are)."""
    outs = [n for n in table.outputs_names if n in table.analysis and n != "wall_time"] or list(table.analysis)
    cols = min(3, len(outs))
    rows = -(-len(outs) // cols)
    fig, axes = new_figure(rows, cols, figsize=(5.0 * cols, 3.8 * rows), squeeze=False)
    for ax in axes.flat[len(outs):]:
        ax.set_visible(False)
    for ax, name in zip(axes.flat, outs):
        ind = table.analysis[name]
        if "mu_star" in ind:
            ax.errorbar(ind["mu_star"], ind["sigma"], xerr=ind["mu_star_conf"], fmt="o")
            for k, key in enumerate(table.keys):
                ax.annotate(key.split(".")[-1], (ind["mu_star"][k], ind["sigma"][k]), fontsize=7,
                            xytext=(3, 3), textcoords="offset points")
            ax.set_xlabel("mu* (mean |elementary effect|)")
            ax.set_ylabel("sigma (interaction, nonlinearity)")
        else:
            k = np.arange(len(table.keys))
            ax.bar(k - 0.2, ind["S1"], 0.4, yerr=ind["S1_conf"], label="S1")
            ax.bar(k + 0.2, ind["ST"], 0.4, yerr=ind["ST_conf"], label="ST")
            ax.set_xticks(k, [key.split(".")[-1] for key in table.keys], rotation=30, ha="right", fontsize=7)
            ax.set_ylabel("Sobol index")
            ax.legend(fontsize=8)
        ax.set_title(name, fontsize=9)
    fig.tight_layout()
    return save(fig, out_dir, "sweep_sensitivity.png")


def plot_sweep(path, out_dir) -> list:
    from ..sweep.results import read_table
    table = read_table(path)
    figures = [plot_responses(table, out_dir)]
    if table.analysis and "calibration" not in table.analysis:
        figures.append(plot_sensitivity(table, out_dir))
    return figures
