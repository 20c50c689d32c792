"""Read a scene TOML file and validate it against the schema (`scene.schema`).

Validation is driven by the dataclass declarations: the type of each field, and the unit, range,
choices and description in its `param` metadata. A field whose type is a dataclass is a sub-table.
Every problem is reported as one `SceneError` naming the file, the dotted key path and what is
allowed; the first problem found stops the load. Cross-field consistency is checked last, by
`Scene.check()`.
"""
from __future__ import annotations

import dataclasses
import difflib
import math
import re
import tomllib
import types
import typing
from importlib import resources
from pathlib import Path

from .schema import Scene

_TOML_TYPES = {bool: "boolean", int: "integer", float: "float", str: "string", dict: "table",
               list: "array"}


class SceneError(Exception):
    """A scene file that cannot be used: `path` (as given), `key` (dotted, "" for the file), `message`."""

    def __init__(self, path, key: str, message: str):
        self.path, self.key, self.message = str(path), key, message
        super().__init__(str(self))

    def __str__(self) -> str:
        where = f"{self.path}: {self.key}: " if self.key else f"{self.path}: "
        return where + " ".join(self.message.split())


class _Invalid(Exception):
    """A validation problem at `key`, before the file name is known to be attached."""

    def __init__(self, key: str, message: str):
        super().__init__(message)
        self.key, self.message = key, message


@dataclasses.dataclass(frozen=True)
class LoadedScene:
    """A validated scene together with its TOML source and where it came from."""
    scene: Scene
    text: str
    path: str


# ---------------------------------------------------------------------------------------------
# describing what a key allows

def _got(value) -> str:
    """'string '0.5'', 'boolean true', 'table', ...: what the file holds, in TOML terms."""
    kind = _TOML_TYPES.get(type(value), type(value).__name__)
    if isinstance(value, bool):
        return f"{kind} {str(value).lower()}"
    return kind if isinstance(value, (dict, list)) else f"{kind} {value!r}"


def _unit(meta) -> str:
    """The unit of a field, "" when it has none or is dimensionless ('-')."""
    unit = meta.get("unit", "")
    return "" if unit == "-" else unit


def _kind(ftype) -> str:
    """The TOML name of what a field of type `ftype` holds."""
    if _tables(ftype):
        return "table"
    if _table_array(ftype) is not None:
        return "array of tables"
    return {float: "float", int: "int", str: "string", bool: "boolean", tuple: "array of numbers"}[ftype]


def _tables(ftype) -> list:
    """The section classes a field may hold: [cls] for a table, several for a union chosen by its
    `model` key, [] for a value. (`X | None` is an optional table.)"""
    if dataclasses.is_dataclass(ftype):
        return [ftype]
    if typing.get_origin(ftype) in (typing.Union, types.UnionType):
        return [t for t in typing.get_args(ftype) if dataclasses.is_dataclass(t)]
    return []


def _table_array(ftype):
    """The section class of an array of tables (`tuple[Section, ...]`), or None."""
    args = typing.get_args(ftype)
    if typing.get_origin(ftype) is tuple and args and dataclasses.is_dataclass(args[0]):
        return args[0]
    return None


def _pick(classes, table: dict, key: str):
    """The class of a union chosen by the table's first key (`model` of a bed, `type` of a grate):
    the class whose choices for that key hold the table's value (default: the first class)."""
    if len(classes) == 1:
        return classes[0]
    tag = dataclasses.fields(classes[0])[0]
    models = {m: c for c in classes for m in dataclasses.fields(c)[0].metadata["choices"]}
    model = table.get(tag.name, tag.default)
    if not isinstance(model, str) or model not in models:
        allowed = ", ".join(repr(m) for m in models)
        raise _Invalid(_join(key, tag.name), f"= {model!r} is not one of {allowed}")
    return models[model]


def _describe(f: dataclasses.Field, ftype) -> str:
    """'float, s: time step of the bed model': type, unit and description of a field."""
    unit = _unit(f.metadata)
    head = f"{_kind(ftype)}, {unit}" if unit else _kind(ftype)
    doc = f.metadata.get("doc")
    return f"{head}: {doc}" if doc else head


def _allowed_range(meta) -> str:
    """'0 < value <= 1 (s)', 'value >= 0', or 'finite values' when the field has no range."""
    lo, hi = meta.get("lo"), meta.get("hi")
    lo_op, hi_op = ("<" if meta.get("lo_open") else "<="), ("<" if meta.get("hi_open") else "<=")
    if lo is not None and hi is not None:
        text = f"{lo:g} {lo_op} value {hi_op} {hi:g}"
    elif lo is not None:
        text = f"value {lo_op.replace('<', '>')} {lo:g}"
    elif hi is not None:
        text = f"value {hi_op} {hi:g}"
    else:
        text = "finite values"
    return f"{text} ({_unit(meta)})" if _unit(meta) else text


def _in_range(x, meta) -> bool:
    """Whether the finite number `x` lies within the field's (open or closed) bounds."""
    lo, hi = meta.get("lo"), meta.get("hi")
    if lo is not None and (x <= lo if meta.get("lo_open") else x < lo):
        return False
    return hi is None or (x < hi if meta.get("hi_open") else x <= hi)


# ---------------------------------------------------------------------------------------------
# converting one value

def _number(value, key: str, meta, want: type, what: str):
    """A float or int checked for type, finiteness and range; ints are accepted for floats."""
    ok = (isinstance(value, int) or (want is float and isinstance(value, float))) \
        and not isinstance(value, bool)
    if not ok:
        noun = "a number" if want is float else "an integer"
        raise _Invalid(key, f"must be {noun} ({what}), got {_got(value)}")
    value = want(value)
    if not (math.isfinite(value) and _in_range(value, meta)):
        raise _Invalid(key, f"= {value!r} is out of range: allowed {_allowed_range(meta)}")
    return value


def _string(value, key: str, meta, folder):
    """A string, checked against the field's choices if it has any; a relative file path (a `path`
    key, not one of its `names`) joined to the scene file's `folder` (None: kept as it is)."""
    if not isinstance(value, str):
        raise _Invalid(key, f"must be a string, got {_got(value)}")
    choices = meta.get("choices")
    if choices and value not in choices:
        allowed = ", ".join(repr(c) for c in choices)
        raise _Invalid(key, f"= {value!r} is not one of {allowed}")
    if meta.get("path") and value and value not in meta.get("names", ()) and folder is not None \
            and not Path(value).is_absolute():
        return str(Path(folder) / value)
    return value


def _array(value, key: str, meta):
    """An array of numbers, as a tuple of floats, each checked like a float key."""
    if not isinstance(value, list):
        raise _Invalid(key, f"must be an array of numbers, got {_got(value)}")
    what = f"float, {_unit(meta)}" if _unit(meta) else "float"
    return tuple(_number(v, f"{key}[{i}]", meta, float, what) for i, v in enumerate(value))


def _value(f: dataclasses.Field, ftype, value, key: str, folder):
    """The file's `value` for field `f` converted to the field's type, or _Invalid."""
    element = _table_array(ftype)
    if element is not None:
        if not isinstance(value, list) or not all(isinstance(v, dict) for v in value):
            raise _Invalid(key, f"must be an array of tables [[{key}]], got {_got(value)}")
        return tuple(_build(element, v, f"{key}[{i}]", folder) for i, v in enumerate(value))
    tables = _tables(ftype)
    if tables:
        if not isinstance(value, dict):
            raise _Invalid(key, f"must be a table [{key}], got {_got(value)}")
        return _build(_pick(tables, value, key), value, key, folder)
    if isinstance(value, dict):
        raise _Invalid(key, f"must be a value ({_describe(f, ftype)}), got a table")
    if ftype is bool:
        if not isinstance(value, bool):
            raise _Invalid(key, f"must be true or false, got {_got(value)}")
        return value
    if ftype in (float, int):
        what = f"{_kind(ftype)}, {_unit(f.metadata)}" if _unit(f.metadata) else _kind(ftype)
        return _number(value, key, f.metadata, ftype, what)
    if ftype is str:
        return _string(value, key, f.metadata, folder)
    return _array(value, key, f.metadata)


# ---------------------------------------------------------------------------------------------
# building the tree

def _join(prefix: str, name: str) -> str:
    return f"{prefix}.{name}" if prefix else name


def _unknown(name: str, value, allowed: list[str], prefix: str) -> _Invalid:
    """The error for a key the table does not declare, with the closest allowed key suggested."""
    what = "table" if isinstance(value, dict) else "key"
    where = f"in [{prefix}]" if prefix else "at the top level"
    close = difflib.get_close_matches(name, allowed, n=1)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    return _Invalid(_join(prefix, name), f"unknown {what} {name!r} {where}{hint} "
                                         f"(allowed: {', '.join(allowed)})")


def _doc_line(cls) -> str:
    """The first line of a section's docstring, without its final period."""
    return cls.__doc__.splitlines()[0].rstrip(".")


def _required(f: dataclasses.Field) -> bool:
    return f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING


def _build(cls, table: dict, prefix: str = "", folder=None):
    """An instance of dataclass `cls` from the TOML `table`, validated key by key (file paths
    relative to `folder`)."""
    fields = {f.name: f for f in dataclasses.fields(cls)}
    types = typing.get_type_hints(cls)
    for name in table:
        if name not in fields:
            raise _unknown(name, table[name], list(fields), prefix)
    kwargs = {}
    for name, f in fields.items():
        key = _join(prefix, name)
        if name in table:
            kwargs[name] = _value(f, types[name], table[name], key, folder)
        elif _required(f) and _tables(types[name]):
            raise _Invalid(key, f"missing required table [{key}] ({_doc_line(_tables(types[name])[0])})")
        elif _required(f) and _table_array(types[name]) is not None:
            raise _Invalid(key, f"missing required array of tables [[{key}]] "
                                f"({_doc_line(_table_array(types[name]))})")
        elif _required(f):
            raise _Invalid(key, f"missing required key {key!r} ({_describe(f, types[name])})")
    return cls(**kwargs)


# ---------------------------------------------------------------------------------------------
# one scene, either bed model

BED_MODELS = ("continuum", "dem")
CONTINUUM_TOP = ("grate", "pellets", "feed", "overbed", "time")   # its tables at the top level


def _merged(into: dict, extra: dict, key: str) -> None:
    """Merge the tables of `extra` into `into` (recursively); a key given in both is an error."""
    for name, value in extra.items():
        if isinstance(value, dict) and isinstance(into.get(name), dict):
            _merged(into[name], value, _join(key, name))
        elif name in into:
            raise _Invalid(_join(key, name), "given both in the shared tables and in the bed model's own: give it once")
        else:
            into[name] = value


def choose_bed_model(data: dict) -> dict:
    """A scene that describes both bed models: [bed.dem] and [bed.continuum] hold what is each
    model's own (the continuum's [grate], [pellets], [feed], [overbed] and its [time] keys inside
    [bed.continuum]);
    bed.model picks one, whose tables join the shared ones ([bed.conversion], [fuel], ...); the
    other is dropped. Scenes without them pass unchanged."""
    bed = data.get("bed")
    if not isinstance(bed, dict) or not any(isinstance(bed.get(m), dict) for m in BED_MODELS):
        return data
    model = bed.get("model")
    if model not in BED_MODELS:
        raise _Invalid("bed.model", f"= {model!r}: a scene with [bed.dem] / [bed.continuum] picks one by "
                                    f"bed.model; allowed: {', '.join(map(repr, BED_MODELS))}")
    if not isinstance(bed.get(model), dict):
        raise _Invalid(f"bed.{model}", f"missing: bed.model = {model!r} needs the table [bed.{model}]")
    data = {k: (dict(v) if k == "bed" else v) for k, v in data.items()}
    own = dict(data["bed"].pop(model))
    for m in BED_MODELS:
        data["bed"].pop(m, None)
    if model == "continuum":
        for name in CONTINUUM_TOP:
            if name in own:
                _merged(data, {name: own.pop(name)}, "")
    _merged(data["bed"], own, "bed")
    return data


# ---------------------------------------------------------------------------------------------
# public entry points

def load_scene_text(text: str, path_label, folder=None) -> LoadedScene:
    """Parse and validate the TOML `text`; errors name `path_label` as the file; relative file
    paths in it are taken from `folder` (None: from the working directory)."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise SceneError(path_label, "", f"invalid TOML: {e}") from None
    try:
        scene = _build(Scene, choose_bed_model(data), "", folder)
        for key, message in scene.check():
            raise _Invalid(key, f"inconsistent values: {message}")
    except _Invalid as e:
        raise SceneError(path_label, e.key, e.message) from None
    return LoadedScene(scene=scene, text=text, path=str(path_label))


def load_scene(path) -> LoadedScene:
    """Read, parse and validate the scene file at `path`."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as e:
        raise SceneError(path, "", f"cannot read the scene file: {e.strerror or e}") from None
    except UnicodeDecodeError as e:
        raise SceneError(path, "", f"the scene file is not UTF-8 text: {e.reason}") from None
    return load_scene_text(text, path, Path(path).parent)


def embedded_scenes() -> dict:
    """The scenes packaged in `coupled_grate/scenes/`: name (without .toml) -> resource path."""
    root = resources.files("coupled_grate") / "scenes"
    if not root.is_dir():
        return {}
    found = (p for p in root.iterdir() if p.name.endswith(".toml") and p.is_file())
    return {p.name.removesuffix(".toml"): p for p in sorted(found, key=lambda p: p.name)}


def parse_changes(pairs) -> dict:
    """`KEY=VALUE` strings (the command line's --set) as with_changes' dict: VALUE a TOML value
    (0.5, true, [1, 2], "text"), or else taken as a string (bed.model=continuum)."""
    changes = {}
    for pair in pairs or ():
        key, sep, value = pair.partition("=")
        if not sep or not re.fullmatch(r"[A-Za-z0-9_.\[\]]+", key.strip()):
            raise SceneError("--set", "", f"{pair!r}: give KEY=VALUE with a dotted key (bed.model=continuum)")
        try:
            tomllib.loads(f"v = {value}")
            changes[key.strip()] = value
        except tomllib.TOMLDecodeError:
            changes[key.strip()] = '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    return changes


def resolve_scene(name_or_path, changes=None) -> LoadedScene:
    """Load a scene file if `name_or_path` is one, else the embedded scene of that name; with
    `changes` (scene.edit.with_changes' dict) applied to its text first."""
    from .edit import with_changes
    if Path(name_or_path).is_file():
        if not changes:
            return load_scene(name_or_path)
        text = Path(name_or_path).read_text(encoding="utf-8")
        return load_scene_text(with_changes(text, changes), name_or_path, Path(name_or_path).parent)
    scenes = embedded_scenes()
    name = str(name_or_path).removesuffix(".toml")
    if name in scenes:
        text = scenes[name].read_text(encoding="utf-8")
        return load_scene_text(with_changes(text, changes or {}), str(scenes[name]), Path(str(scenes[name])).parent)
    close = difflib.get_close_matches(name, list(scenes), n=1)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    names = ", ".join(scenes) or "(none)"
    raise SceneError(name_or_path, "", f"no such scene file or embedded scene{hint} "
                                       f"(embedded scenes: {names})")
