"""A sweep's cases: the design laid out as points, each a set of scene changes with a key that
names it (the hash of its changes and base scene), and every case's scene validated before
anything runs."""
from __future__ import annotations

import dataclasses
import hashlib
import itertools
import json

import numpy as np

from ..scene.load import SceneError
from .spec import SweepSpec, scene_literal


@dataclasses.dataclass(frozen=True)
class Case:
    """index: its place in the design; values: {varied key: scene value}; point: the design's
    coordinates (the sampled space: log10 on a log scale), what the sensitivity analysis takes;
    key: what the results know it by (the same case in a rerun or an extended sweep)."""
    index: int
    values: dict
    point: tuple
    key: str

    def changes(self, spec: SweepSpec) -> dict:
        """The scene changes of this case: the sweep's [set], then its varied keys."""
        return {**spec.fixed, **{k: scene_literal(v) for k, v in self.values.items()}}


def _key(base_text: str, spec: SweepSpec, values: dict) -> str:
    """A case's name: the hash of the base scene's text and the case's changes (a sweep file
    moved keeps its results; a base scene edited runs its cases anew)."""
    text = json.dumps([base_text, spec.fixed, sorted((k, scene_literal(v)) for k, v in values.items())])
    return hashlib.sha1(text.encode()).hexdigest()[:16]


def _coordinate(values: tuple, x) -> float:
    """A grid or list value as a number for plots and analysis: itself, or its place in `values`."""
    return float(x) if isinstance(x, (int, float)) and not isinstance(x, bool) else float(values.index(x))


def design_points(spec: SweepSpec) -> np.ndarray:
    """(cases, keys) points of a sampled design in the space of spec.problem()'s bounds."""
    problem, n, seed = spec.problem(), spec.samples, spec.seed
    if spec.design in ("morris", "sobol_indices"):
        from importlib.util import find_spec
        if find_spec("SALib") is None:
            raise SceneError(spec.path, "sweep.design", f"the {spec.design} design is sampled and analysed by SALib, "
                                                        "which is not installed: pip install 'coupled_grate[sweep]'")
    if spec.design == "latin_hypercube":
        from scipy.stats import qmc
        unit = qmc.LatinHypercube(d=problem["num_vars"], seed=seed).random(n)
    elif spec.design == "sobol":
        from scipy.stats import qmc
        unit = qmc.Sobol(d=problem["num_vars"], scramble=True, seed=seed).random(n)
    elif spec.design == "morris":
        from SALib.sample import morris
        levels = spec.vary[0].levels
        return morris.sample(problem, N=n, num_levels=levels, seed=seed)
    elif spec.design == "sobol_indices":
        from SALib.sample import sobol
        return sobol.sample(problem, n, calc_second_order=False, seed=seed)
    else:
        raise ValueError(spec.design)
    lo, hi = np.array(problem["bounds"]).T
    return lo + unit * (hi - lo)


def make_cases(spec: SweepSpec, base_text: str | None = None) -> list[Case]:
    """The sweep's cases in design order; base_text names what they vary (default: the base
    scene's text, or the check function's name)."""
    from ..scene.load import resolve_scene
    if base_text is None and spec.function:
        base_text = f"function {spec.function}"
    if base_text is None:
        try:
            base_text = resolve_scene(spec.scene).text
        except SceneError as e:
            raise SceneError(spec.path, "sweep.scene", str(e)) from None
    if spec.design in ("grid", "list"):
        levels = [tuple(v.grid_values()) for v in spec.vary]
        rows = list(itertools.product(*levels)) if spec.design == "grid" else list(zip(*levels))
        points = [tuple(_coordinate(lv, x) for lv, x in zip(levels, row)) for row in rows]
    else:
        pts = design_points(spec)
        rows = [tuple(v.value(x) for v, x in zip(spec.vary, p)) for p in pts]
        points = [tuple(map(float, p)) for p in pts]
    cases = []
    for i, (row, point) in enumerate(zip(rows, points)):
        values = dict(zip(spec.keys, row))
        cases.append(Case(i, values, point, _key(base_text, spec, values)))
    return cases


def cases_to_check(spec: SweepSpec) -> list[Case]:
    """The cases whose scenes `validate` loads: the design's, or a calibration's (whose cases the
    fit chooses as it goes) its ranges' lower and upper corners and its start."""
    if spec.design != "calibration":
        return make_cases(spec)
    corners = [{v.key: v.value(v.bounds()[i]) for v in spec.vary} for i in (0, 1)]
    corners.append({v.key: v.start if v.start is not None else v.value(sum(v.bounds()) / 2) for v in spec.vary})
    return [Case(i, values, (), "") for i, values in enumerate(corners)]


def _where(spec: SweepSpec, case: Case, key: str) -> str:
    """The sweep file's place that set a scene key which failed."""
    for i, v in enumerate(spec.vary):
        if v.key == key:
            return f"vary[{i}] ({key} = {scene_literal(case.values[key])}, case {case.index})"
    if key in spec.fixed:
        return f"set.{key}"
    return f"case {case.index} ({', '.join(f'{k} = {scene_literal(x)}' for k, x in case.values.items())}): {key}"


def validate(spec: SweepSpec, cases: list[Case]) -> None:
    """Load and verify every case's scene; SceneError naming the sweep file, the [[vary]] or
    [set] entry and what the scene allows, for the first case that fails."""
    from ..scene.load import resolve_scene
    from ..scene.verify import verify
    for case in cases:
        try:
            verify(resolve_scene(spec.scene, case.changes(spec)))
        except SceneError as e:
            key = e.key or ""
            raise SceneError(spec.path, _where(spec, case, key) if key else f"case {case.index}",
                             e.message) from None
