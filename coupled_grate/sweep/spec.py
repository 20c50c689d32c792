"""A sweep file: a base scene, the scene keys to vary and how, the outputs to collect.

    [sweep]
    scene = "lab_pellet_grate_burning"   # an embedded scene, or a scene file (relative to this file)
    design = "grid"          # grid | list | latin_hypercube | sobol | morris | sobol_indices
    samples = 8              # latin_hypercube, sobol: cases; morris: trajectories; sobol_indices: N;
                             # calibration: the most evaluations of the fit (its Jacobians' apart)
    seed = 1                 # the sampled designs' seed (the same cases on every rerun)
    outputs = ["x_burnt", "T_max"]       # named extractors (sweep/extract.py)
    threads = 1              # numba threads per case

    [set]                    # scene keys changed in every case
    "time.end" = 600.0

    [[vary]]
    key = "fuel.moisture"
    values = [0.1, 0.2]      # or range = [lo, hi], with levels = n (grid, morris), scale = "log",
                             # integer = true

Designs: `grid` the product of every key's values (a range gives `levels` equally spaced ones);
`list` the i-th value of every key in case i (equal lengths); `latin_hypercube` (McKay et al.
1979) and `sobol` (a scrambled Sobol' sequence, scipy.stats.qmc) `samples` points over the
ranges; `morris` (Morris 1991, `samples` trajectories on `levels` levels, SALib) and
`sobol_indices` (Saltelli's 2010 scheme, N (k + 2) cases for k keys, SALib) are sampled for
their sensitivity analysis (sweep/sensitivity.py); `calibration` fits the keys to [[target]]
tables (output, value, sigma: the measurement and its standard uncertainty) by bounded least
squares (sweep/calibrate.py). A range on the log scale is sampled in log10.
Every problem is a SceneError naming the file and the key, before anything runs.
"""
from __future__ import annotations

import dataclasses
import difflib
import tomllib
from pathlib import Path

from ..scene.load import SceneError

DESIGNS = ("grid", "list", "latin_hypercube", "sobol", "morris", "sobol_indices", "calibration")
SAMPLED = ("latin_hypercube", "sobol", "morris", "sobol_indices", "calibration")
SWEEP_KEYS = {"scene": "the base scene: an embedded scene's name or a scene file",
              "design": "how the cases are laid: " + " | ".join(DESIGNS),
              "samples": "latin_hypercube, sobol: cases; morris: trajectories; sobol_indices: base samples N; "
                         "calibration: the most evaluations of the fit",
              "seed": "the sampled designs' seed", "outputs": "the named outputs to collect (sweep/extract.py)",
              "threads": "numba threads per case", "name": "the sweep's name (default: the file's stem)",
              "description": "what the sweep asks",
              "function": "instead of a scene, an analytic check function of the varied keys: ishigami | sobol_g"}
VARY_KEYS = ("key", "values", "range", "levels", "scale", "integer", "start")
TARGET_KEYS = ("output", "value", "sigma")


@dataclasses.dataclass(frozen=True)
class Vary:
    """One varied scene key: its `values` (grid, list), or a `range` [lo, hi] sampled on `scale`
    ("linear" | "log"), `levels` points of it for a grid or a Morris design; `integer` rounds;
    `start`: a calibration's first guess (default: the range's middle on its scale)."""
    key: str
    values: tuple | None = None
    range: tuple | None = None
    levels: int = 4
    scale: str = "linear"
    integer: bool = False
    start: float | None = None

    def bounds(self):
        """[lo, hi] in the space the designs sample (log10 of the range on the log scale)."""
        import math
        lo, hi = self.range
        return [math.log10(lo), math.log10(hi)] if self.scale == "log" else [float(lo), float(hi)]

    def value(self, x: float):
        """The scene value of a point x of `bounds()`."""
        v = 10.0 ** float(x) if self.scale == "log" else float(x)
        return int(round(v)) if self.integer else v

    def grid_values(self) -> list:
        if self.values is not None:
            return list(self.values)
        import numpy as np
        return [self.value(x) for x in np.linspace(*self.bounds(), self.levels)]


@dataclasses.dataclass(frozen=True)
class SweepSpec:
    """A validated sweep file. `scene`: what resolve_scene takes (a file's absolute path or an
    embedded name), or `function`: an analytic check function's name (sensitivity.FUNCTIONS);
    `fixed`: {dotted key: TOML literal} set in every case."""
    path: str
    name: str
    scene: str
    design: str
    vary: tuple
    outputs: tuple
    fixed: dict
    samples: int = 0
    seed: int = 0
    threads: int = 1
    description: str = ""
    text: str = ""
    function: str = ""
    targets: tuple = ()

    @property
    def keys(self) -> list[str]:
        return [v.key for v in self.vary]

    def problem(self) -> dict:
        """SALib's problem: the varied keys and the bounds they are sampled in."""
        return {"num_vars": len(self.vary), "names": self.keys, "bounds": [v.bounds() for v in self.vary]}


def _error(path, key, message):
    return SceneError(path, key, message)


def _check_table(path, table: dict, allowed, prefix: str):
    for name in table:
        if name not in allowed:
            close = difflib.get_close_matches(name, list(allowed), n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise _error(path, f"{prefix}{name}", f"unknown key{hint} (allowed: {', '.join(allowed)})")


def _int(path, key, value, lo, hi):
    if isinstance(value, bool) or not isinstance(value, int) or not lo <= value <= hi:
        raise _error(path, key, f"got {value!r}: give a whole number in {lo}..{hi}")
    return value


def _vary(path, i, table, design) -> Vary:
    prefix = f"vary[{i}]."
    _check_table(path, table, VARY_KEYS, prefix)
    key = table.get("key")
    if not isinstance(key, str) or not key.strip():
        raise _error(path, prefix + "key", "give the dotted scene key to vary (e.g. \"fuel.moisture\")")
    values, rng = table.get("values"), table.get("range")
    if (values is None) == (rng is None):
        raise _error(path, f"vary[{i}] ({key})", "give either values = [...] or range = [lo, hi]")
    scale = table.get("scale", "linear")
    if scale not in ("linear", "log"):
        raise _error(path, prefix + "scale", f"got {scale!r}: allowed \"linear\" or \"log\"")
    integer = table.get("integer", False)
    if not isinstance(integer, bool):
        raise _error(path, prefix + "integer", f"got {integer!r}: give true or false")
    levels = _int(path, prefix + "levels", table.get("levels", 4), 2, 10_000)
    if values is not None:
        if not isinstance(values, list) or not values:
            raise _error(path, prefix + "values", f"got {values!r}: give a non-empty list of scene values")
        if design in SAMPLED:
            raise _error(path, prefix + "values", f"the {design} design samples ranges: give range = [lo, hi]")
        return Vary(key, values=tuple(values), levels=levels, scale=scale, integer=integer)
    ok = (isinstance(rng, list) and len(rng) == 2 and all(isinstance(v, (int, float)) and not isinstance(v, bool)
                                                          for v in rng) and rng[0] < rng[1])
    if not ok:
        raise _error(path, prefix + "range", f"got {rng!r}: give [lo, hi] with lo < hi")
    if scale == "log" and rng[0] <= 0.0:
        raise _error(path, prefix + "range", f"got {rng!r}: a log scale needs lo > 0")
    if design == "list":
        raise _error(path, prefix + "range", "the list design takes values = [...] per key")
    start = table.get("start")
    if start is not None and not (isinstance(start, (int, float)) and not isinstance(start, bool)
                                  and rng[0] <= start <= rng[1]):
        raise _error(path, prefix + "start", f"got {start!r}: give a number within the range {rng}")
    return Vary(key, range=(float(rng[0]), float(rng[1])), levels=levels, scale=scale, integer=integer,
                start=None if start is None else float(start))


def _targets(path, data, outputs, design):
    targets = data.get("target", [])
    if design != "calibration":
        if targets:
            raise _error(path, "target", "[[target]] tables are for design = \"calibration\"")
        return ()
    if not isinstance(targets, list) or not targets:
        raise _error(path, "target", "a calibration needs [[target]] tables (output, value, sigma)")
    out = []
    for i, t in enumerate(targets):
        _check_table(path, t, TARGET_KEYS, f"target[{i}].")
        name, value, sigma = t.get("output"), t.get("value"), t.get("sigma")
        if name not in outputs:
            raise _error(path, f"target[{i}].output", f"got {name!r}: give one of sweep.outputs ({', '.join(outputs)})")
        for key, v in (("value", value), ("sigma", sigma)):
            if not isinstance(v, (int, float)) or isinstance(v, bool):
                raise _error(path, f"target[{i}].{key}", f"got {v!r}: give a number (the measurement and its "
                                                         "standard uncertainty)")
        if sigma <= 0.0:
            raise _error(path, f"target[{i}].sigma", f"got {sigma!r}: the measurement's uncertainty must be > 0")
        out.append((name, float(value), float(sigma)))
    return tuple(out)


def _literal(path, key, value) -> str:
    import numpy as np
    from ..scene.edit import toml_literal
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, (int, float, bool, list)):
        return toml_literal(value)
    raise _error(path, key, f"got {value!r}: give a number, a string, true/false or a list")


def scene_literal(value) -> str:
    """A case's value of a varied key as the TOML text the scene takes."""
    return _literal("", "", value)


def parse_sweep(text: str, path, folder=None, *, check_outputs=True) -> SweepSpec:
    """A sweep file's text -> SweepSpec (the scene's keys and values are validated by
    sweep.cases.validate, which loads every case's scene). check_outputs=False: the outputs are
    named by a Python function the API passes to run_sweep, not by the extractors."""
    path = str(path)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise _error(path, "", f"not valid TOML: {e}") from None
    _check_table(path, data, ("sweep", "set", "vary", "target"), "")
    sweep = data.get("sweep")
    if not isinstance(sweep, dict):
        raise _error(path, "sweep", "a sweep file needs a [sweep] table (scene, design, outputs)")
    _check_table(path, sweep, SWEEP_KEYS, "sweep.")
    design = sweep.get("design", "grid")
    if design not in DESIGNS:
        raise _error(path, "sweep.design", f"got {design!r}: allowed {', '.join(DESIGNS)}")
    scene, function = sweep.get("scene"), sweep.get("function", "")
    if function:
        from .sensitivity import FUNCTIONS
        if function not in FUNCTIONS or scene is not None:
            raise _error(path, "sweep.function", f"got {function!r}: allowed {', '.join(FUNCTIONS)}, without a scene")
        scene = ""
    elif not isinstance(scene, str) or not scene:
        raise _error(path, "sweep.scene", "give the base scene: an embedded scene's name or a scene file")
    elif folder is not None and (Path(folder) / scene).is_file():
        scene = str((Path(folder) / scene).resolve())
    outputs = sweep.get("outputs")
    if not isinstance(outputs, list) or not outputs or not all(isinstance(o, str) for o in outputs):
        raise _error(path, "sweep.outputs", "give the outputs to collect as a list of names (e.g. [\"x_burnt\"])")
    from .extract import check_output
    for k, name in enumerate(outputs if check_outputs and not function else ()):   # a function names its own
        problem = check_output(name)
        if problem:
            raise _error(path, f"sweep.outputs[{k}]", problem)
    vary = data.get("vary", [])
    if not isinstance(vary, list) or not vary or not all(isinstance(v, dict) for v in vary):
        raise _error(path, "vary", "give the keys to vary as [[vary]] tables (key, values or range)")
    varied = tuple(_vary(path, i, v, design) for i, v in enumerate(vary))
    keys = [v.key for v in varied]
    for i, k in enumerate(keys):
        if k in keys[:i]:
            raise _error(path, f"vary[{i}].key", f"{k!r} is varied twice")
    if design == "morris" and len({v.levels for v in varied}) > 1:
        raise _error(path, "vary", "a Morris design lays every key on one grid of levels: give them one `levels` "
                                   f"(got {', '.join(str(v.levels) for v in varied)})")
    if design == "list" and len({len(v.values) for v in varied}) > 1:
        raise _error(path, "vary", "the list design takes the i-th value of every key: give lists of one length "
                                   f"(got {', '.join(str(len(v.values)) for v in varied)})")
    samples = sweep.get("samples", 20 if design == "calibration" else 0)
    if design in SAMPLED:
        samples = _int(path, "sweep.samples", samples, 2 if design in ("morris", "sobol_indices") else 1, 1_000_000)
    sweep_set = data.get("set", {})
    if not isinstance(sweep_set, dict):
        raise _error(path, "set", "give [set] as a table of dotted scene keys and values")
    fixed = {}
    for k, v in sweep_set.items():
        if k in keys:
            raise _error(path, f"set.{k}", "this key is also varied: set it in one place")
        fixed[k] = _literal(path, f"set.{k}", v)
    name = sweep.get("name", Path(path).stem)
    return SweepSpec(path=path, name=str(name), scene=scene, design=design, vary=varied, outputs=tuple(outputs),
                     fixed=fixed, samples=samples, seed=_int(path, "sweep.seed", sweep.get("seed", 0), 0, 2**32 - 1),
                     threads=_int(path, "sweep.threads", sweep.get("threads", 1), 1, 1024),
                     description=str(sweep.get("description", "")), text=text, function=function,
                     targets=_targets(path, data, outputs, design))


def embedded_sweeps() -> dict:
    """{name: path} of the sweep files shipped in coupled_grate/sweeps/."""
    from importlib import resources
    folder = resources.files("coupled_grate") / "sweeps"
    return {p.name[:-5]: p for p in folder.iterdir() if p.name.endswith(".toml")}


def load_sweep(name_or_path) -> SweepSpec:
    """A sweep file, or the embedded sweep of that name."""
    p = Path(name_or_path)
    if p.is_file():
        return parse_sweep(p.read_text(encoding="utf-8"), p, p.parent)
    sweeps = embedded_sweeps()
    name = str(name_or_path).removesuffix(".toml")
    if name in sweeps:
        return parse_sweep(sweeps[name].read_text(encoding="utf-8"), sweeps[name], Path(str(sweeps[name])).parent)
    close = difflib.get_close_matches(name, list(sweeps), n=1)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    raise SceneError(name_or_path, "", f"no such sweep file or embedded sweep{hint} "
                                       f"(embedded sweeps: {', '.join(sorted(sweeps)) or '(none)'})")
