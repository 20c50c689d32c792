"""The exchange's transports: a message comes back exactly as sent (in memory and through a file);
a file is replaced atomically, so a writer killed mid-write leaves the previous message readable;
a truncated, foreign, stale or early file is a clear error naming it."""
from __future__ import annotations

import signal
import subprocess
import sys

import h5py
import numpy as np
import pytest

from coupled_grate.coupling.exchange import BedToGas, GasToBed
from coupled_grate.coupling.transport import (ExchangeError, FileTransport, MemoryTransport, Message,
                                              read_message, write_message)

SPECIES = ("O2", "CO2", "N2")


def _gas(n=4, seed=0):
    rng = np.random.default_rng(seed)
    Y = rng.uniform(0.1, 1.0, (n, 3))
    return BedToGas(np.linspace(0.0, 0.5, n + 1), rng.uniform(0.0, 0.3, n), SPECIES, Y / Y.sum(axis=1, keepdims=True),
                    rng.uniform(300, 1200, n), rng.uniform(300, 1200, n), rng.uniform(0, 0.1, n))


def _same(a, b):
    for name in a.__dataclass_fields__:
        va, vb = getattr(a, name), getattr(b, name)
        assert (va == vb if name == "species" else np.array_equal(va, vb)), name


@pytest.mark.parametrize("transport", ["memory", "files"])
def test_round_trip_is_exact(transport, tmp_path):
    t = MemoryTransport() if transport == "memory" else FileTransport(tmp_path / "x", timeout=1.0)
    gas = _gas()
    flux = GasToBed(gas.x_edges, np.array([1e4, 2e4, 3e4, 4e4]) / 3.0, np.full(4, -1.0 / 7.0), np.full(4, 1234.5))
    t.send(Message("bed_to_gas", 3, 180.0, "bed", gas))
    extra = {"outputs/T": np.arange(6.0).reshape(2, 3) / 7.0, "flows/in": 0.1, "steps": 17}
    t.send(Message("gas_to_bed", 3, 180.0, "freeboard", flux, extra))
    m = t.receive("bed_to_gas", 3)
    assert (m.kind, m.iteration, m.time, m.producer, m.extra) == ("bed_to_gas", 3, 180.0, "bed", {})
    _same(m.payload, gas)
    m = t.receive("gas_to_bed", 3)
    _same(m.payload, flux)
    assert set(m.extra) == set(extra) and all(np.array_equal(m.extra[k], v) for k, v in extra.items())


def test_truncated_foreign_and_early_files_are_errors_naming_them(tmp_path):
    t = FileTransport(tmp_path, timeout=0.3)
    path = t.path("bed_to_gas")
    write_message(path, Message("bed_to_gas", 2, 60.0, "bed", _gas()))
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(ExchangeError, match="bed_to_gas.h5: cannot read"):
        read_message(path)
    with h5py.File(path, "w") as f:
        f.attrs["schema_version"] = 99
    with pytest.raises(ExchangeError, match="not an exchange file of schema 1"):
        read_message(path)
    write_message(path, Message("bed_to_gas", 5, 60.0, "bed", _gas()))
    with pytest.raises(ExchangeError, match="ahead of the 4 asked for"):
        t.receive("bed_to_gas", 4)
    with pytest.raises(ExchangeError, match=r"bed_to_gas.h5: no message of iteration 6 after 0.3 s .*producer died"):
        t.receive("bed_to_gas", 6)                                  # a stale file: its producer never wrote the next
    t.timeout = 60.0                                                # a producer known gone: no waiting for the timeout
    with pytest.raises(ExchangeError, match=r"no message of iteration 6 \(it holds iteration 5\): the worker exited"):
        t.receive("bed_to_gas", 6, alive=lambda: "the worker exited")
    assert t.receive("bed_to_gas", 5, alive=lambda: "the worker exited").iteration == 5   # what it wrote still counts


def test_a_message_lacking_a_field_is_refused(tmp_path):
    path = tmp_path / "gas_to_bed.h5"
    write_message(path, Message("gas_to_bed", 1, 0.0, "freeboard", GasToBed([0, 1], [1.0], [0.5], [900.0])))
    with h5py.File(path, "a") as f:
        del f["q_rad_net"]
    with pytest.raises(ExchangeError, match="lacks its field 'q_rad_net'"):
        read_message(path)


WRITER = """
import os, sys, time, numpy as np
from coupled_grate.coupling.exchange import BedToGas
from coupled_grate.coupling.transport import Message, write_message
def stalled(fd):                               # the write is done but not yet in place: the kill lands here
    print("mid-write", flush=True)
    time.sleep(60)
os.fsync = stalled
n = 1000
Y = np.tile([0.2, 0.1, 0.7], (n, 1))
gas = BedToGas(np.linspace(0, 1, n + 1), np.full(n, 0.1), ("O2", "CO2", "N2"), Y, np.full(n, 900.0), np.full(n, 950.0))
write_message(sys.argv[1], Message("bed_to_gas", 2, 2.0, "bed", gas))
"""


def test_a_writer_killed_mid_write_leaves_the_previous_message(tmp_path):
    path = tmp_path / "bed_to_gas.h5"
    write_message(path, Message("bed_to_gas", 1, 1.0, "bed", _gas()))
    proc = subprocess.Popen([sys.executable, "-c", WRITER, str(path)], stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "mid-write"
    assert list(tmp_path.glob(".bed_to_gas.h5.*.tmp")), "the new message is being written beside the old"
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)
    m = read_message(path)
    assert m.iteration == 1 and m.payload.mass_flux.size == 4        # the previous message, whole
    _same(m.payload, _gas())
