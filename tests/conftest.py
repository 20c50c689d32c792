"""Shared helpers: embedded scenes with a few keys changed, run in memory or through the CLI."""
from __future__ import annotations

import re
from importlib import resources

import pytest

from coupled_grate.scene.build import build_bed
from coupled_grate.scene.load import load_scene_text


def scene_text(name: str, **changes) -> str:
    """The TOML text of embedded scene `name` with keys changed: section__key=value, e.g.
    time__end=20.0, grate__vibration__law='"none"' (values are TOML literals or Python numbers)."""
    text = (resources.files("coupled_grate") / "scenes" / f"{name}.toml").read_text()
    for dotted, value in changes.items():
        *section, key = dotted.split("__")
        text = _set(text, ".".join(section), key, value)
    return text


def _set(text, section, key, value):
    lines, current, done = text.splitlines(), "", False
    literal = value if isinstance(value, str) else repr(value)
    for n, line in enumerate(lines):
        m = re.match(r"\s*\[([^\]]+)\]", line)
        if m:
            if current == section and not done:       # key absent from the section: add it
                lines.insert(n, f"{key} = {literal}")
                done = True
                break
            current = m.group(1).strip()
        elif current == section and re.match(rf"\s*{re.escape(key)}\s*=", line):
            lines[n] = f"{key} = {literal}"
            done = True
            break
    if not done:
        if current != section:
            lines.append(f"[{section}]")
        lines.append(f"{key} = {literal}")
    return "\n".join(lines) + "\n"


def scene(name: str, **changes):
    """A validated Scene (embedded `name` with `changes`)."""
    return load_scene_text(scene_text(name, **changes), f"<{name}>").scene


def bed(name: str, **changes):
    """The bed model of scene(name, **changes)."""
    return build_bed(scene(name, **changes))


@pytest.fixture
def write_scene(tmp_path):
    """write_scene(name, **changes) -> path of the changed scene in tmp_path."""
    def _write(name, filename=None, **changes):
        path = tmp_path / (filename or f"{name}.toml")
        path.write_text(scene_text(name, **changes))
        return path
    return _write
