"""How the exchanged profiles travel between the bed and the freeboard: in memory (one process,
tests) or as files in a directory (each side may run in its own process, as the dissertation's
DEM and Fluent did).

A message is one profile (`BedToGas` or `GasToBed`) with its `iteration` (the coupling step it
belongs to), `time` [s] and `producer`. In a folder it is one HDF5 file per kind,
`bed_to_gas.h5` and `gas_to_bed.h5`, with root attributes `schema_version`, `kind`, `iteration`,
`time`, `producer`, `species`, one dataset per field and, under `extra/`, what the producer adds
(the freeboard's records, flows and state: loop.py); it is written to a temporary name in
the same folder and `os.replace`d, so that a reader sees the previous message or the new one,
never half of one (a writer killed mid-write leaves the previous message readable). A file of
another schema or kind, one that cannot be read (truncated), or one of a later iteration than
asked for is an ExchangeError naming it; one of an earlier iteration is a message not yet
written: the reader waits for it, and says which file it waited for after `timeout` [s] (the
producer died or stalls), or at once when its `alive()` check says the producer is gone.
"""
from __future__ import annotations

import os
import time as clock
from dataclasses import MISSING, dataclass, field, fields
from pathlib import Path

import h5py
import numpy as np

from .exchange import BedToGas, GasToBed

SCHEMA_VERSION = 1
KINDS = {"bed_to_gas": BedToGas, "gas_to_bed": GasToBed}


class ExchangeError(RuntimeError):
    """An exchange message that cannot be used (its file named), or one that never came."""


@dataclass(frozen=True)
class Message:
    """One exchanged profile: kind ('bed_to_gas' or 'gas_to_bed'), iteration, time [s], producer;
    extra: named arrays the producer adds ({'outputs/T': ..., ...})."""
    kind: str
    iteration: int
    time: float
    producer: str
    payload: BedToGas | GasToBed
    extra: dict = field(default_factory=dict)


class MemoryTransport:
    """The last message of each kind, kept in memory (one process)."""

    def __init__(self):
        self.messages = {}

    def send(self, message: Message) -> None:
        self.messages[message.kind] = message

    def receive(self, kind: str, iteration: int, alive=None) -> Message:
        m = self.messages.get(kind)
        if m is None or m.iteration != iteration:
            have = "none" if m is None else f"iteration {m.iteration}"
            raise ExchangeError(f"no {kind} message of iteration {iteration} in memory (have {have})")
        return m


def write_message(path, message: Message) -> None:
    """`message` to `path`, atomically (a temporary file in the same folder, then os.replace)."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    p = message.payload
    with h5py.File(tmp, "w") as f:
        f.attrs.update(schema_version=SCHEMA_VERSION, kind=message.kind, iteration=int(message.iteration),
                       time=float(message.time), producer=str(message.producer))
        for fld in fields(p):
            value = getattr(p, fld.name)
            if fld.name == "species":
                f.attrs["species"] = ",".join(value)
            else:
                f[fld.name] = np.asarray(value, float)
        for name, value in message.extra.items():
            f[f"extra/{name}"] = np.asarray(value)
        f.flush()
        os.fsync(f.id.get_vfd_handle())
    os.replace(tmp, path)


def read_message(path) -> Message:
    """The message in `path`; ExchangeError naming the file if it is not a whole one of this schema."""
    try:
        with h5py.File(path, "r") as f:
            a = dict(f.attrs)
            if a.get("schema_version") != SCHEMA_VERSION or a.get("kind") not in KINDS:
                raise ExchangeError(f"{path}: not an exchange file of schema {SCHEMA_VERSION} (schema_version "
                                    f"{a.get('schema_version')!r}, kind {a.get('kind')!r})")
            cls = KINDS[a["kind"]]
            values = {}
            for fld in fields(cls):
                if fld.name == "species":
                    values["species"] = tuple(str(a["species"]).split(","))
                elif fld.name in f:
                    values[fld.name] = f[fld.name][()]
                elif fld.default is MISSING:
                    raise ExchangeError(f"{path}: the {a['kind']} message lacks its field {fld.name!r}")
            payload = cls(**values)
            extra = {}
            if "extra" in f:
                f["extra"].visititems(lambda name, obj: extra.__setitem__(name, obj[()])
                                      if isinstance(obj, h5py.Dataset) else None)
            return Message(str(a["kind"]), int(a["iteration"]), float(a["time"]), str(a["producer"]), payload, extra)
    except (OSError, KeyError) as e:
        raise ExchangeError(f"{path}: cannot read the exchange file (truncated or not HDF5): {e}") from None
    except ValueError as e:
        raise ExchangeError(f"{path}: {e}") from None


class FileTransport:
    """Messages as files in `folder` (created if absent); `receive` waits up to `timeout` [s],
    polling every `poll` [s], for the message of the iteration asked for."""

    def __init__(self, folder, timeout=600.0, poll=0.05):
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)
        self.timeout, self.poll = float(timeout), float(poll)

    def path(self, kind: str) -> Path:
        return self.folder / f"{kind}.h5"

    def send(self, message: Message) -> None:
        write_message(self.path(message.kind), message)

    def latest(self, kind: str) -> Message | None:
        """The last complete message of `kind`, or None if none was written."""
        path = self.path(kind)
        return read_message(path) if path.exists() else None

    def receive(self, kind: str, iteration: int, alive=None) -> Message:
        """The message of `kind` and `iteration`, waited for; alive(): None while its producer
        runs, else why it does not (then the wait ends at once, naming the file)."""
        path = self.path(kind)
        deadline = clock.monotonic() + self.timeout
        seen = None
        while True:
            gone = alive() if alive is not None else None     # (asked first: a message written before it died counts)
            if path.exists():
                m = read_message(path)
                if m.iteration == iteration:
                    return m
                if m.iteration > iteration:
                    raise ExchangeError(f"{path}: holds iteration {m.iteration}, ahead of the {iteration} asked for "
                                        "(another run writes to this folder, or a worker runs ahead)")
                seen = m.iteration
            have = "no file" if seen is None else f"iteration {seen}"
            if gone:
                raise ExchangeError(f"{path}: no message of iteration {iteration} (it holds {have}): {gone}")
            if clock.monotonic() > deadline:
                raise ExchangeError(f"{path}: no message of iteration {iteration} after {self.timeout:g} s (it holds "
                                    f"{have}): its producer died or stalls")
            clock.sleep(self.poll)
