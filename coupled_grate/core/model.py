"""The model contract: what `Simulation`, the run file, the checkpoints and a `CoupledModel` ask
of any model (a bed, a freeboard, a single particle, a coupled pair), and nothing more.

    name: str                      what it is ("dem", "continuum", "freeboard", "coupled", ...)
    dt: float                      its step [s] (the schedules are whole numbers of it)
    step: int, time: float         steps done, simulated time [s] (a freeboard's: pseudo-time)
    advance(t_target)              march to the step nearest t_target [s]
    outputs() -> {name: array}     one record (the run file's /tasks/<name>)
    grid_description() -> dict     the static discretisation (/grid: arrays, "attrs", sub-dicts)
    balance() -> dict              its conservation check (Simulation checks a bed's `residual`)
    state() -> {name: array}       everything to continue bit for bit; restore(state) continues it

A bed that exchanges with a freeboard adds `sources() -> BedToGas`, `apply(GasToBed)` and
`conversion_dt`; a freeboard adds `apply(BedToGas)`, `solve_steady()` and `flux_to_bed() ->
GasToBed` (coupling/exchange.py).
"""
from __future__ import annotations

from typing import Protocol, runtime_checkable

CONTRACT = ("name", "dt", "step", "time", "advance", "outputs", "grid_description", "balance", "state", "restore")
BED_EXCHANGE = ("sources", "apply", "conversion_dt")
FREEBOARD_EXCHANGE = ("apply", "solve_steady", "flux_to_bed")


@runtime_checkable
class Model(Protocol):
    """The contract above, for isinstance checks and type hints."""
    name: str

    @property
    def dt(self) -> float: ...

    def advance(self, t_target: float) -> None: ...

    def outputs(self) -> dict: ...

    def grid_description(self) -> dict: ...

    def balance(self) -> dict: ...

    def state(self) -> dict: ...

    def restore(self, state: dict) -> None: ...


def missing(model, members=CONTRACT) -> list[str]:
    """The members of the contract (or of `members`) that `model` lacks."""
    return [m for m in members if not hasattr(model, m)]
