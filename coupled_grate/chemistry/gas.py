"""Mechanisms by name or path, as Cantera Solutions (one per process and mechanism).

Embedded: `dissertation_global` (Eq. 3-10 to 3-13), `westbrook_dryer` (two-step CH4),
`jones_lindstedt` (four-step CH4), in mechanisms/; `gri30` (GRI-Mech 3.0, shipped with Cantera:
the detailed reference); or a path to a Cantera YAML file of the user's.
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

MECHANISMS = Path(__file__).parent / "mechanisms"
EMBEDDED = tuple(sorted(p.stem for p in MECHANISMS.glob("*.yaml")))


def mechanism_path(name: str) -> str:
    """The file of an embedded mechanism, 'gri30.yaml', or `name` itself if it is a file;
    ValueError naming what is allowed."""
    if name in EMBEDDED:
        return str(MECHANISMS / f"{name}.yaml")
    if name in ("gri30", "gri30.yaml"):
        return "gri30.yaml"
    if Path(name).is_file():
        return str(Path(name))
    raise ValueError(f"mechanism {name!r}: allowed {', '.join(EMBEDDED)}, gri30, or a Cantera YAML file")


@lru_cache(maxsize=None)
def solution(name: str):
    """The Cantera Solution of a mechanism (cached: one per process)."""
    import cantera as ct
    return ct.Solution(mechanism_path(name))


def reactor_for(name: str, **tolerances):
    """The split-step reactor of a mechanism: the compiled StiffReactor where the compiled path
    takes the mechanism (global reactions), else Cantera's reactors (detailed mechanisms such as
    GRI-Mech 3.0: correct, but about a millisecond per cell and step). `tolerances`: rtol, atol."""
    from .cantera_reactors import CanteraReactors
    from .rates import CompiledMechanism, UnsupportedMechanism
    from .reactor import StiffReactor
    gas = solution(name)
    try:
        mechanism = CompiledMechanism(gas)
    except UnsupportedMechanism:
        return CanteraReactors(gas, **tolerances)
    return StiffReactor(mechanism, **tolerances)
