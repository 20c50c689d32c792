"""Where a sweep's cases run: in this process (`serial`), in a pool of worker processes of this
machine (`processes`, the default), or on a Dask cluster (`dask`: a scheduler's address, or a
LocalCluster started here on loopback). Each worker is a fresh Python process that builds its own
Cantera objects and loads its own numba caches; a case runs on `threads` numba threads.

A worker process that dies in a case (a segfault, the out-of-memory killer, a kill) loses that case
only: it is run again on another worker (`attempts` tries in all, Dask's allowed-failures), and
after the last it is recorded as crashed with the exit signal; the other cases go on.

Every backend's run(tasks, started, done, stop) calls started(case) when a case starts on a
worker and done(case, outcome) when it ends, in the driver's process, and ends early, dropping the
cases still running (they run again next time), once stop() is true (a signal to the driver).
A case interrupted by a signal to its worker is not a result: it runs again (a try, as a lost
worker's case).
"""
from __future__ import annotations

import collections
import os
import signal

from .evaluate import Outcome, evaluate


def _crashed(task, how: str) -> Outcome:
    case = task[0]
    return Outcome(case.key, "crashed", {}, how)


def _exit_text(code) -> str:
    if code is not None and code < 0:
        try:
            return f"killed by signal {-code} ({signal.Signals(-code).name})"
        except ValueError:
            return f"killed by signal {-code}"
    return f"exited with code {code}"


class Serial:
    """The cases one after another in this process (a crash ends the sweep; the journal keeps
    the cases finished before it)."""
    name = "serial"

    def run(self, tasks, started, done, stop=lambda: False):
        for case, args in tasks:
            started(case)
            outcome = evaluate(*args)
            if outcome.status == "interrupted":       # the signal reached the run: on to the driver's handler
                signal.raise_signal(int(outcome.outputs["signal"]))
            if stop():
                return
            done(case, outcome)


def _worker_main(conn, threads):
    """A pool worker: take (work, key, changes, values, run_file), answer its Outcome, until None."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)         # the driver stops its workers itself
    os.environ.setdefault("NUMBA_NUM_THREADS", str(threads))
    while True:
        try:
            message = conn.recv()
        except EOFError:
            return
        if message is None:
            return
        conn.send(evaluate(*message))


class Processes:
    """`workers` worker processes of this machine (spawned, so none inherits the driver's state),
    each one case at a time."""
    name = "processes"

    def __init__(self, workers: int = 2, threads: int = 1, attempts: int = 2):
        self.workers, self.threads, self.attempts = max(1, int(workers)), threads, attempts

    def _start(self, ctx):
        parent, child = ctx.Pipe()
        p = ctx.Process(target=_worker_main, args=(child, self.threads), daemon=True)
        p.start()
        child.close()
        return {"process": p, "conn": parent, "task": None}

    def run(self, tasks, started, done, stop=lambda: False):
        import multiprocessing as mp
        from multiprocessing.connection import wait
        ctx = mp.get_context("spawn")
        queue, tries = collections.deque(tasks), collections.Counter()
        pool = []
        try:
            while (queue or any(w["task"] for w in pool)) and not stop():
                busy = sum(w["task"] is not None for w in pool)
                while len(pool) < min(self.workers, busy + len(queue)):
                    pool.append(self._start(ctx))
                for w in pool:
                    if w["task"] is None and queue:
                        w["task"] = queue.popleft()
                        w["conn"].send(w["task"][1])
                        started(w["task"][0])
                busy = [w for w in pool if w["task"]]
                ready = set(wait([w["conn"] for w in busy] + [w["process"].sentinel for w in busy], timeout=0.5))
                for w in busy:
                    if w["conn"] in ready or w["conn"].poll():
                        try:
                            outcome = w["conn"].recv()
                        except (EOFError, ConnectionError):
                            outcome = None
                        if outcome is not None and outcome.status != "interrupted":
                            task, w["task"] = w["task"], None
                            done(task[0], outcome)
                            continue
                        if outcome is not None:          # a signal to the worker: retired, its case again
                            w["process"].kill()
                            w["process"].join()
                    if w["process"].sentinel in ready or not w["process"].is_alive():
                        w["process"].join()
                        task, w["task"] = w["task"], None
                        pool.remove(w)
                        tries[task[0].key] += 1
                        how = f"its worker process (pid {w['process'].pid}) {_exit_text(w['process'].exitcode)}"
                        if tries[task[0].key] < self.attempts:
                            queue.appendleft(task)        # on another (fresh) worker
                        else:
                            done(task[0], _crashed(task, f"{how}, on each of {self.attempts} tries"))
        finally:
            for w in pool:
                if w["task"] is not None:                # stopped early: its case is dropped
                    w["process"].kill()
                try:
                    w["conn"].send(None)
                except (OSError, ValueError):
                    pass
            for w in pool:
                w["process"].join(timeout=5)
                if w["process"].is_alive():
                    w["process"].kill()
                    w["process"].join()


class Dask:
    """The cases as tasks of a Dask cluster: `scheduler` its address (its workers must have
    coupled_grate installed; its own configuration sets the retries: allowed-failures = 1 and
    worker-saturation = 1.0 give what the LocalCluster here does), or a LocalCluster of `workers`
    single-threaded worker processes started here, bound to `host` (loopback unless told
    otherwise) and closed at the end."""
    name = "dask"

    def __init__(self, scheduler: str | None = None, workers: int = 2, threads: int = 1, attempts: int = 2,
                 host: str = "127.0.0.1"):
        self.scheduler, self.workers, self.threads, self.attempts, self.host = scheduler, workers, threads, attempts, host

    def run(self, tasks, started, done, stop=lambda: False):
        import uuid
        try:
            import dask
            from distributed import Client, LocalCluster, as_completed
            from distributed.scheduler import KilledWorker
        except ImportError:
            from ..core.diagnostics import InputError
            raise InputError("--cluster and --scheduler run on Dask, which is not installed: "
                             "pip install 'coupled_grate[sweep]'") from None
        # one case per worker thread at a time (saturation 1.0; Dask's default 1.1 queues a second):
        # a worker that dies then takes down, and is blamed for, its own case only
        with dask.config.set({"distributed.scheduler.allowed-failures": self.attempts - 1,
                              "distributed.scheduler.worker-saturation": 1.0,
                              "distributed.worker.daemon": False}):
            cluster = None
            if self.scheduler is None:
                cluster = LocalCluster(n_workers=self.workers, threads_per_worker=1, processes=True, host=self.host,
                                       dashboard_address=None, silence_logs=50,
                                       env={"NUMBA_NUM_THREADS": str(self.threads)})
            client = Client(self.scheduler or cluster)
            try:
                run = uuid.uuid4().hex[:8]
                futures = {}
                for case, args in tasks:
                    futures[client.submit(evaluate, *args, key=f"case-{case.key}-{run}", pure=False)] = (case, args)
                    started(case)
                for future in as_completed(list(futures)):
                    if stop():
                        break
                    case, args = futures[future]
                    try:
                        outcome = future.result()
                    except KilledWorker as e:
                        outcome = _crashed((case, args), f"its worker process died on each of {self.attempts} "
                                                         f"tries (Dask: {e})")
                    except Exception as e:               # the cluster's own failure, reported per case
                        outcome = Outcome(case.key, "crashed", {}, f"Dask: {type(e).__name__}: {e}")
                    if outcome.status != "interrupted":  # (a signal to a Dask worker: it runs next time)
                        done(case, outcome)
            finally:
                client.close()
                if cluster is not None:
                    cluster.close()
