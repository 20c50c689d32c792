"""The [coupling] section of a coupled scene: a bed and a freeboard exchanging their profiles."""
from __future__ import annotations

from dataclasses import dataclass

from .params import param


@dataclass(frozen=True, kw_only=True)
class CouplingSection:
    """The bed-freeboard exchange loop (coupling/loop.py)."""
    scheme: str = param("lagged", choices=("lagged", "iterated"),
                        doc="lagged: the bed advances an interval on the last flux, then the freeboard is "
                            "solved on the interval's gas; iterated: the interval is repeated until the "
                            "exchange converges")
    interval: float = param(unit="s", lo=0.0, lo_open=True, hi=1e6,
                            doc="coupling interval: the bed's gas is averaged over it and the freeboard solved "
                                "once per interval (a whole number of time.dt)")
    ignition: float = param(0.0, unit="s", lo=0.0, hi=1e6,
                            doc="the rig's igniter: until this time the bed runs on its own "
                                "[[bed.conversion.flux]] and the freeboard is not solved (a whole number "
                                "of intervals)")
    segments: int = param(0, lo=0, hi=10_000,
                          doc="exchange segments, equal, over the furnace's bed (0: the bed's own columns)")
    relax_flux: float = param(1.0, unit="-", lo=0.0, hi=1.0, lo_open=True,
                              doc="under-relaxation of the radiation onto the bed (1: none)")
    relax_gas: float = param(1.0, unit="-", lo=0.0, hi=1.0, lo_open=True,
                             doc="under-relaxation of the bed's gas (its mass, species and enthalpy flows; 1: none)")
    tolerance: float = param(1e-3, unit="-", lo=1e-12, hi=1.0,
                             doc="iterated: the interval converges when no exchanged field changes by more "
                                 "than this (relative, between two iterations); keep it above the freeboard's "
                                 "reach: a march to freeboard.march.tolerance 1e-3 leaves the exchange changing "
                                 "by 1e-4 to 1e-3 between iterations however many are taken")
    max_iterations: int = param(30, lo=1, hi=10_000, doc="iterated: iterations per interval before a clear stop")
    steady_window: int = param(0, lo=0, hi=10_000,
                               doc="intervals averaged for the steady test (0: no steady stop, run to time.end)")
    steady_tolerance: float = param(0.01, unit="-", lo=1e-12, hi=1.0,
                                    doc="steady when the exchange (gas mass flow, radiation onto the bed) and the "
                                        "bed's solid, averaged over the last steady_window intervals, differ from "
                                        "those of the window before by less than this (relative)")
    diverged_factor: float = param(100.0, unit="-", lo=1.0, lo_open=True, hi=1e12,
                                   doc="iterated: a residual this many times its first value is a divergence")
    transport: str = param("memory", choices=("memory", "files"),
                           doc="how the profiles travel: in memory, or as files in `folder` (atomic, checked)")
    folder: str = param("", doc="the exchange folder (transport = 'files'; '' = <run file stem>.exchange)")
    freeboard: str = param("in_process", choices=("in_process", "worker", "external"),
                           doc="where the freeboard is solved: in the run's process; in a worker process the run "
                               "starts (`coupled-grate worker freeboard FOLDER`, transport = 'files'); or in one "
                               "the user starts on the folder the run names (another machine, a shared folder)")
    timeout: float = param(3600.0, unit="s", lo=0.0, lo_open=True, hi=1e7,
                           doc="transport = 'files': how long either side waits for the other's message before "
                               "it stops, naming the file (a worker the run started is watched: its end stops "
                               "the run at once)")

    def check(self, time):
        """(key, message) pairs against the scene's [time] (dt, end)."""
        if self.freeboard != "in_process" and self.transport != "files":
            yield "coupling.freeboard", (f"= {self.freeboard!r} exchanges through files: allowed with "
                                         "coupling.transport = 'files' only")
        steps = self.interval / time.dt if time.dt > 0.0 else 1.0
        if time.dt > 0.0 and abs(steps - round(steps)) > 1e-9 * steps:
            yield "coupling.interval", f"= {self.interval}: allowed a whole number of time.dt = {time.dt}"
        if self.interval > time.end:
            yield "coupling.interval", f"= {self.interval} is longer than the run (time.end = {time.end})"
        n = self.ignition / self.interval
        if abs(n - round(n)) > 1e-9 * max(n, 1.0):
            yield "coupling.ignition", f"= {self.ignition}: allowed a whole number of coupling.interval = {self.interval}"
        if self.ignition >= time.end:
            yield "coupling.ignition", f"= {self.ignition}: the run ends (time.end = {time.end}) before it couples"
