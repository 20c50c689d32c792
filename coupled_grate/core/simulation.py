"""Simulation: a model, a clock, a stop criterion, and the writers called on their schedules.

Models never import this module. Schedules are whole numbers of model steps, so output and
checkpoint times are exact and a restarted run meets them at the same steps.
"""
from __future__ import annotations

import math

from .diagnostics import check_balance


class Simulation:
    """Advance `model` to `end` [s], recording every `output_interval` and checkpointing every
    `checkpoint_interval` (both in s, rounded to whole steps). `stop_requested`: a callable polled
    after each record or checkpoint; when it says True the run checkpoints, publishes its records
    and returns early (`stopped`), so that a restart continues bit for bit. `finished(model)`: a
    stop criterion besides the end time (a coupled run's steady state), tested after each advance;
    when True the run records, checkpoints and ends (`finished_early`). `callbacks`: (interval [s],
    callable(model)) pairs, each called every interval (rounded to whole steps) after the writer."""

    def __init__(self, model, *, end, output_interval, checkpoint_interval, writer=None,
                 checkpointer=None, progress=None, stop_requested=None, finished=None, callbacks=()):
        if not math.isfinite(end) or end <= 0.0:
            raise ValueError("a simulation needs a finite end time > 0 (its stop criterion)")
        self.model = model
        dt = model.dt
        self.end_step = int(round(end / dt))
        self.out_every = max(1, int(round(output_interval / dt)))
        self.chk_every = max(1, int(round(checkpoint_interval / dt)))
        self.writer, self.checkpointer, self.progress = writer, checkpointer, progress
        self.stop_requested, self.finished = stop_requested, finished
        self.callbacks = [(max(1, int(round(every / dt))), fn) for every, fn in callbacks]
        self.stopped = self.finished_early = False

    def _next(self, step, every):
        return (step // every + 1) * every

    def run(self):
        """Run to the end; returns the model. Exceptions leave the last checkpoint in place."""
        m = self.model
        if self.writer is not None and not self.writer.has_records():
            self.writer.record(m)
        while m.step < self.end_step:
            target = min([self._next(m.step, self.out_every), self._next(m.step, self.chk_every), self.end_step]
                         + [self._next(m.step, every) for every, _ in self.callbacks])
            before = m.time
            m.advance(target * m.dt)
            check_balance(m.balance())
            done = self.finished is not None and self.finished(m) and m.step < self.end_step
            if self.writer is not None and (m.step % self.out_every == 0 or m.step == self.end_step or done):
                self.writer.record(m)
            for every, fn in self.callbacks:
                if m.step % every == 0:
                    fn(m)
            stop = (self.stop_requested is not None and self.stop_requested() and m.step < self.end_step) or done
            if self.checkpointer is not None and (m.step % self.chk_every == 0 or m.step == self.end_step or stop):
                self.checkpointer.save(m)
                if self.writer is not None:
                    self.writer.publish()
            if self.progress is not None:
                self.progress(m.time - before)
            if done:
                self.finished_early = True
                break
            if stop:
                self.stopped = True
                break
        return m
