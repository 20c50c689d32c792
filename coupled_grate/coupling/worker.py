"""The freeboard in a process of its own: `coupled-grate worker freeboard FOLDER`.

A coupled run with coupling.freeboard = 'worker' (or 'external') keeps the bed in its own
process and writes FOLDER/job.h5: the scene and the coupled model's state to start from, in the
checkpoint format (output/checkpoint.py). The worker builds the coupled scene as the run does
(scene/build.build_coupled), takes the freeboard's state from the job (a restarted run's warm
start) and answers each bed_to_gas message through the folder (loop.answer, transport.FileTransport)
until the run writes FOLDER/stop, the process that started it ends, or no message comes within
coupling.timeout. 'worker': the run starts the worker itself (in a session of its own, so that a
Ctrl-C reaches the run alone, which stops it), its output in FOLDER/freeboard_worker.log, and
notices at once when it dies; 'external': the user starts it (another machine on a shared folder).
"""
from __future__ import annotations

import os
import subprocess
import sys
import time as clock
from pathlib import Path

from .loop import answer
from .transport import KINDS, ExchangeError, FileTransport

JOB, STOP, LOG = "job.h5", "stop", "freeboard_worker.log"


def prepare(folder, model, scene_text: str, scene_path: str) -> Path:
    """Make `folder` ready for a worker: the messages and stop of an earlier run removed (the
    run owns its folder), the job written (atomically) from `model`'s state as it is now."""
    from ..output.checkpoint import Checkpointer
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    for name in [f"{kind}.h5" for kind in KINDS] + [STOP]:
        (folder / name).unlink(missing_ok=True)
    Checkpointer(folder / JOB, scene_text, scene_path).save(model)
    return folder


def serve(folder) -> int:
    """The worker's loop (see the module's docstring); 0 when the run told it to stop."""
    from ..output.checkpoint import load_checkpoint
    from ..scene.build import build_coupled
    from ..scene.load import load_scene_text
    from ..scene.verify import verify
    folder = Path(folder)
    state, attrs = load_checkpoint(folder / JOB)
    scene_path = str(attrs.get("scene_path", ""))
    loaded = load_scene_text(str(attrs["scene"]), f"{folder / JOB}[scene]", Path(scene_path).parent if scene_path else None)
    scene = loaded.scene
    transport = FileTransport(folder, timeout=scene.coupling.timeout)
    model = build_coupled(scene, verify(loaded).freeboard, transport=transport)
    if "coupling/gas" in state:
        model.restore_freeboard(state)
    parent, stop = os.getppid(), folder / STOP

    def alive():
        if stop.exists():
            return "the run stopped"
        return "the run that started this worker ended" if os.getppid() != parent else None
    iteration = int(state["coupling/counters"][1])
    while True:
        iteration += 1
        try:
            answer(model.freeboard, transport, iteration, alive=alive, producer=f"freeboard worker {os.getpid()}")
        except ExchangeError:
            if stop.exists():
                return 0
            raise


class FreeboardWorker:
    """A worker process the run starts on `folder` (prepared); `alive()` for the transport's
    wait: None while it runs, else how it ended and its log's last line."""

    def __init__(self, folder):
        self.folder = Path(folder)
        self.log = self.folder / LOG
        with open(self.log, "wb") as log:
            self.process = subprocess.Popen([sys.executable, "-m", "coupled_grate.cli", "worker", "freeboard",
                                             str(self.folder)], stdout=log, stderr=subprocess.STDOUT,
                                            stdin=subprocess.DEVNULL, start_new_session=True)

    def alive(self):
        code = self.process.poll()
        if code is None:
            return None
        lines = self.log.read_text(errors="replace").strip().splitlines() if self.log.exists() else []
        said = f": {lines[-1]}" if lines else ""
        return f"the freeboard worker (pid {self.process.pid}) exited with code {code}{said} (its log {self.log})"

    def stop(self, wait=30.0):
        """Tell it to stop; end it if it does not within `wait` [s]."""
        (self.folder / STOP).touch()
        deadline = clock.monotonic() + wait
        while self.process.poll() is None and clock.monotonic() < deadline:
            clock.sleep(0.05)
        if self.process.poll() is None:
            self.process.kill()
            self.process.wait()
