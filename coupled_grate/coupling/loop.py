"""CoupledModel: a bed and a freeboard exchanging their profiles every coupling interval.

The bed side: the bed advances one interval on the last radiation it was sent, its gas averaged
over the interval (sampled after every conversion step, when its gas changes: flows.py), laid
onto the exchange segments (remap.py), under-relaxed and sent up. The freeboard side: it takes
the gas, marches to its steady state from its last one (a warm start) and sends back the
radiation onto each segment, which the bed side under-relaxes and lays onto its columns.

Schemes (the dissertation's DEM-Fluent coupling is the lagged one):
- lagged: one exchange per interval: the bed's interval runs on the previous interval's flux;
- iterated: the interval is repeated from the bed's state at its start until no exchanged field
  changes by more than `tolerance` between two iterations (a residual growing `diverged_factor`
  times its first value, or `max_iterations`, is a clear stop).
Before `ignition` [s] the bed runs alone on its own flux profile (the rig's igniter) and the
freeboard is not solved. With `steady_window` > 0 the run is `steady` when the exchange averaged
over the last window of intervals (its gas mass flow, the radiation onto the bed and the solid the
bed holds) differs from the window before by less than `steady_tolerance`.

The coupled system's balances (`coupled_balance`) are taken over the coupled time: the fuel, the
primary air and the nozzles' air in; the flue gas, the ash and unburnt solid, the wall losses out;
the change of what the bed holds. The bed's gas and the furnace's radiation are internal: where
the two sides disagree on them (a lagged bed absorbs the previous interval's flux), the system's
residual shows it.
"""
from __future__ import annotations

import numpy as np

from ..core.diagnostics import NumericalFailure
from .exchange import GasToBed
from .flows import change, flows_of, gas_of
from .remap import remap_bed_gas, remap_flux
from .transport import ExchangeError, Message

RESIDUALS = ("mass_flux", "species", "T_gas", "T_surface", "q_rad_in")
ELEMENTS = ("C", "H", "O", "N")
LEDGER = ("mass_in", "mass_out", "mass_stored", "energy_in", "energy_out", "energy_stored", "heating", "gas_bed",
          "gas_freeboard", "gas_enthalpy_bed", "gas_enthalpy_freeboard", "radiation_bed", "radiation_freeboard") + tuple(
    f"{e}_{way}" for e in ELEMENTS for way in ("in", "out", "stored"))


def answer(freeboard, transport, iteration, *, alive=None, producer="freeboard"):
    """The freeboard side of exchange `iteration`: take the bed's gas, march to the steady state
    from the last one (a warm start) and send back the radiation onto the bed, with, as the
    message's extra, the freeboard's records (`outputs/...`), its flows for the coupled balances
    (`flows/...`: freeboard_flows), its state (`state/...`: a checkpoint's) and the march's
    `steps`: the bed side keeps all it records from the message, so that one process and two
    give the same run file."""
    message = transport.receive("bed_to_gas", iteration, alive)
    freeboard.apply(message.payload)
    try:
        steps, _ = freeboard.solve_steady()
    except RuntimeError as e:
        raise NumericalFailure(f"coupling: the freeboard at t = {message.time:g} s: {e}") from None
    try:
        flux = freeboard.flux_to_bed()
    except ValueError as e:                      # a non-finite radiation field
        raise NumericalFailure(f"coupling: the freeboard's radiation onto the bed at t = {message.time:g} s: {e}") from None
    extra = {f"outputs/{k}": v for k, v in freeboard.outputs().items()}
    extra.update({f"flows/{k}": v for k, v in freeboard_flows(freeboard).items()})
    extra.update({f"state/{k}": v for k, v in freeboard.state().items()})
    extra["steps"] = steps
    transport.send(Message("gas_to_bed", iteration, message.time, producer, flux, extra))


def freeboard_flows(fb) -> dict:
    """The freeboard's steady flows per m of depth: mass [kg/s] and enthalpy [W] in (all
    openings, backflow included), out, and from the bed; elements [kmol/s] likewise; heat into
    the walls and into the bed [W]."""
    from ..freeboard.gas import enthalpy
    from .stoichiometry import _atoms
    b, sol, bed = fb.balance(), fb.solution, fb.bed
    atoms, names = _atoms(sol)
    W = sol.atomic_weights
    m_bed = bed.mass_flux * np.diff(bed.x_edges)
    el_bed = ((m_bed[:, None] * bed.Y) / fb.mech.W).sum(axis=0) @ atoms
    pick = lambda e, i: b["elements"].get(e, (0.0, 0.0))[i] / W[names.index(e)] if e in names else 0.0  # noqa: E731
    return {"in": b["mass_in"], "out": b["mass_out"], "H_in": b["enthalpy_in"], "H_out": b["enthalpy_out"],
            "bed": float(m_bed.sum()), "H_bed": float(m_bed @ enthalpy(fb.mech, bed.T_gas, bed.Y)),
            "walls": sum(v for k, v in b["radiated"].items() if k != "bottom") + sum(b["convected"].values()),
            "to_bed": b["radiated"].get("bottom", 0.0),
            **{f"in_{e}": pick(e, 0) for e in ELEMENTS}, **{f"out_{e}": pick(e, 1) for e in ELEMENTS},
            **{f"bed_{e}": float(el_bed[names.index(e)]) if e in names else 0.0 for e in ELEMENTS}}


def _part(items, name):
    """{key: value} of the `name/...` entries of `items`, the prefix taken off."""
    return {k.split("/", 1)[1]: v for k, v in items.items() if k.startswith(name + "/")}


class ExchangeLost(NumericalFailure):
    """A remote freeboard that died or stalls; the model is back at its last complete exchange
    (`resumable`: a checkpoint of it continues the run)."""
    resumable = True


class CoupledModel:
    """bed (a burning DEM or continuum bed), freeboard (FreeboardModel), transport (Memory- or
    FileTransport); segments: the exchange's edges in the freeboard's coordinate [m]; stretch:
    remap.Stretch of the bed's span onto the furnace's; the [coupling] keys (scene/coupling_schema.py).
    remote: the freeboard is solved by another process (a worker serving `answer` on the same
    transport; alive() says why it is gone, or None): `freeboard` is then this process's copy,
    built alike, for the run file's grid and the records before the first exchange."""
    name = "coupled"

    def __init__(self, bed, freeboard, transport, *, segments, stretch, interval, scheme="lagged", ignition=0.0,
                 relax_flux=1.0, relax_gas=1.0, tolerance=1e-3, max_iterations=30, steady_window=0,
                 steady_tolerance=0.01, diverged_factor=100.0, solved=None, remote=False, alive=None):
        from ..freeboard.gas import enthalpy, temperature
        self.bed, self.freeboard, self.transport = bed, freeboard, transport
        self.segments, self.stretch = np.asarray(segments, float), stretch
        self.dt, self.scheme, self.ignition = float(interval), scheme, float(ignition)
        self.relax_flux, self.relax_gas = relax_flux, relax_gas
        self.tolerance, self.max_iterations, self.diverged_factor = tolerance, max_iterations, diverged_factor
        self.steady_window, self.steady_tolerance = steady_window, steady_tolerance
        self.solved = solved                   # solved(model): told after each freeboard solve (progress)
        self.remote, self.alive = remote, alive
        self.answered = {}                     # the last answer's extra (answer): the freeboard's records, flows, state
        self._synced = True                    # whether the local freeboard holds the last answer's state
        mech = freeboard.mech
        self.enthalpy = lambda T, Y: enthalpy(mech, T, Y)                           # noqa: E731
        self.temperature = lambda h, Y, T: temperature(mech, h, Y, T)                # noqa: E731
        self.species, self.K = tuple(freeboard.species), len(freeboard.species)
        self.bed_edges = bed.sources().x_edges  # the bed's gas columns [m, its coordinate]
        self.step = 0                          # intervals done
        self.exchanges = 0                     # freeboard solves (the messages' iteration)
        self.gas = None                        # flows (n, 2K + 5) last sent up, on the segments
        self.flux = None                       # GasToBed last applied to the bed, on the segments
        self.residual = {k: np.nan for k in RESIDUALS}
        self.iterations = 0                    # of the last interval
        self.history = []                      # (interval, iteration, time, *RESIDUALS) per exchange
        self.means = []                        # (gas mass flow, q onto the bed, solid held) per coupled interval
        self.steady_change = np.nan
        self.seconds = self.dt                 # the bed's last interval [s] (whole conversion steps: _bed_end)
        self.ledger = []                       # LEDGER terms per coupled interval (balances)

    # -- time ---------------------------------------------------------------------------------

    @property
    def time(self) -> float:
        return self.step * self.dt

    @property
    def coupled(self) -> bool:
        return self.gas is not None

    @property
    def steady(self) -> bool:
        return bool(self.steady_window) and self.steady_change < self.steady_tolerance

    def advance(self, t_target: float) -> None:
        """Advance whole coupling intervals to the one nearest t_target [s]."""
        while self.step < int(round(t_target / self.dt)):
            self._interval()

    def _interval(self):
        """One coupling interval; a remote freeboard lost on the way leaves the model as it was."""
        before = self.state() if self.remote else None
        try:
            self._coupling_interval()
        except ExchangeError as e:
            if before is None:
                raise
            self.restore(before)
            raise ExchangeLost(f"coupling: the interval ending at t = {(self.step + 1) * self.dt:g} s: {e}; the run "
                               f"is back at t = {self.time:g} s, its last complete exchange") from None

    def _coupling_interval(self):
        t1 = (self.step + 1) * self.dt
        if not self.coupled and self.time >= self.ignition - 1e-9 * self.dt:
            self._first_exchange(self._to_segments(self.bed.sources()))     # the bed's gas as it is now
        if not self.coupled:                                                # the igniter's time: the bed alone
            self.bed.advance(self._bed_end(t1) * self.bed.dt)
            self.step += 1
            return
        start = self._bed_totals()
        if self.scheme == "lagged":
            self._exchange(self._advance_bed(t1), 0)
        else:
            self._iterate(t1)
        self.ledger.append(self._ledger_row(start))
        self.step += 1
        self._steady_test()

    def _iterate(self, t1):
        """Repeat the interval from the bed's state at its start until the exchange converges."""
        start, first = self.bed.state(), None
        for k in range(self.max_iterations):
            if k:                                   # the interval again, on the flux the last iteration returned
                self.bed.restore(start)
                self._apply_flux(self.flux)
            worst = max(self._exchange(self._advance_bed(t1), k).values())
            first = worst if first is None else first
            if not np.isfinite(worst) or worst > self.diverged_factor * first:
                raise NumericalFailure(f"coupling diverged in the interval ending at t = {t1:g} s: iteration {k}'s "
                                       f"largest change {worst:.3g} is {worst / first:.3g} x the first's "
                                       f"({self._worst()}): lower coupling.relax_flux or coupling.relax_gas")
            if worst < self.tolerance:
                return
        raise NumericalFailure(f"coupling did not converge in the interval ending at t = {t1:g} s: after "
                               f"{self.max_iterations} iterations the exchange still changes by {worst:.3g} "
                               f"({self._worst()}; tolerance {self.tolerance:g}): lower coupling.relax_flux, or "
                               "raise coupling.max_iterations")

    def _worst(self):
        name = max(self.residual, key=lambda k: self.residual[k])
        return f"{name} {self.residual[name]:.3g}"

    # -- the bed side ---------------------------------------------------------------------------

    def _to_segments(self, bed_gas):
        """A bed profile on the exchange's segments as flows (n, 2K + 5)."""
        gas = remap_bed_gas(self.stretch.to_freeboard(bed_gas), self.segments, self.enthalpy, self.temperature)
        return flows_of(gas, self.enthalpy)

    def _bed_end(self, t1):
        """The bed's step nearest t1 [s] that ends a conversion step (at least the next one): the
        gas of a conversion step is its release since the one before, so an interval of whole
        conversion steps averages exactly what the bed released in it. (In steps: a DEM's time
        is its own sum.)"""
        bed = self.bed
        every = max(1, int(round(bed.conversion_dt / bed.dt)))           # bed steps per conversion step
        steps = bed.step + (t1 - bed.time) / bed.dt
        return every * max(bed.step // every + 1, int(round(steps / every)))

    def _advance_bed(self, t1):
        """Advance the bed to t1 [s] (_bed_end); its gas over the interval, time-averaged, as
        flows; `self.seconds` [s] the bed advanced."""
        bed, t0 = self.bed, self.bed.time
        every = max(1, int(round(bed.conversion_dt / bed.dt)))
        end = self._bed_end(t1)
        total, seconds = 0.0, 0.0
        while bed.step < end:
            before, first = bed.time, bed.step
            bed.advance(min(end, (bed.step // every + 1) * every) * bed.dt)
            if bed.step <= first:
                raise NumericalFailure(f"coupling: the bed did not advance from its step {first} (t = {before:g} s)")
            dt = bed.time - before
            total = total + dt * flows_of(bed.sources(), self.enthalpy)
            seconds += dt
        if seconds <= 0.0:
            raise NumericalFailure(f"coupling: the bed did not advance from t = {t0:g} s to {t1:g} s")
        mean = gas_of(total / seconds, self.bed_edges, self.species, self.temperature)
        self.seconds = seconds
        return self._to_segments(mean)

    def _send_gas(self, flows, time):
        """Relax the interval's gas (its time [s]: the interval's end) against the last sent, send
        it, and take the freeboard's answer."""
        if self.gas is not None and self.relax_gas < 1.0:
            flows = self.gas + self.relax_gas * (flows - self.gas)
        try:
            gas = gas_of(flows, self.segments, self.species, self.temperature)
        except ValueError as e:                  # a non-finite or negative gas
            raise NumericalFailure(f"coupling: the bed's gas at t = {time:g} s: {e}") from None
        self.exchanges += 1
        self.transport.send(Message("bed_to_gas", self.exchanges, time, "bed", gas))
        if not self.remote:
            answer(self.freeboard, self.transport, self.exchanges)
        message = self.transport.receive("gas_to_bed", self.exchanges, self.alive)
        self.answered, self._synced = message.extra, not self.remote
        if self.solved is not None:
            self.solved(self)
        return flows, message.payload

    def _first_exchange(self, flows):
        """The freeboard's first solve on the bed's gas as it is; its flux onto the bed unrelaxed."""
        self.gas, flux = self._send_gas(flows, self.time)
        self._apply_flux(flux)

    def _exchange(self, flows, iteration):
        """One exchange: returns the residuals (relative changes against the last exchange)."""
        last_gas, last_flux = self.gas, self.flux
        self.gas, flux = self._send_gas(flows, self.time + self.dt)
        q = last_flux.q_rad_in + self.relax_flux * (flux.q_rad_in - last_flux.q_rad_in)
        net = last_flux.q_rad_net + self.relax_flux * (flux.q_rad_net - last_flux.q_rad_net)
        flux = GasToBed(flux.x_edges, q, net, flux.T_gas_above)
        w = np.diff(self.segments)
        self.residual = change(self.gas, last_gas, self.K)
        self.residual["q_rad_in"] = float(np.abs(q - last_flux.q_rad_in) @ w / max(float(np.abs(q) @ w), 1e-300))
        self.iterations = iteration + 1
        self.history.append((self.step, iteration, self.time + self.dt, *(self.residual[k] for k in RESIDUALS)))
        self._apply_flux(flux)
        return dict(self.residual)

    def _apply_flux(self, flux):
        """`flux` (on the segments) becomes the bed's, laid onto its columns keeping the power."""
        self.flux = flux
        self.bed.apply(remap_flux(self.stretch.to_bed(flux), self.bed_edges))

    # -- steady test, balances --------------------------------------------------------------------

    def _steady_test(self):
        """The interval's gas mass flow, radiation onto the bed and the solid the bed holds (the
        slowest of the three), and their change between the last two windows of intervals."""
        w = np.diff(self.segments)
        self.means.append((float(self.gas[:, 0].sum()), float(self.flux.q_rad_in @ w),
                           float(self.bed.burning.holdings()[0])))
        n = self.steady_window
        if n and len(self.means) >= 2 * n:
            a = np.mean(self.means[-2 * n:-n], axis=0)
            b = np.mean(self.means[-n:], axis=0)
            self.steady_change = float(np.max(np.abs(b - a) / np.maximum(np.abs(b), 1e-300)))

    def _bed_totals(self):
        """The bed's running totals and holdings, per m of depth (the bed's slice / its depth)."""
        b = self.bed.burning
        b.balance()                                 # (brings the totals up to date: the continuum counts its outflow then)
        mass, H, E = b.holdings()
        t = dict(b.bed.totals, held_mass=mass, held_enthalpy=H, **{f"held_{e}": v for e, v in zip("CHON", E)})
        return {k: v / b.bed.depth for k, v in t.items()}

    def _ledger_row(self, start):
        """The coupled system's flows over the interval just done (LEDGER): the bed's from its
        totals' change since `start`, the freeboard's from its last solve times the interval."""
        now, f, dt = self._bed_totals(), _part(self.answered, "flows"), self.seconds    # (the bed's interval)
        d = {k: now[k] - start[k] for k in now}
        fuel = self.bed.burning.fuel
        row = {"mass_in": d["fed_mass"] + d["air_mass"] + (f["in"] - f["bed"]) * dt,
               "mass_out": d["ash_mass"] + d["out_mass"] + f["out"] * dt, "mass_stored": d["held_mass"],
               "energy_in": d["fed_enthalpy"] + d["air_enthalpy"] + d["walls"] + (f["H_in"] - f["H_bed"]) * dt,
               "energy_out": d["ash_enthalpy"] + d["out_enthalpy"] + (f["H_out"] + f["walls"]) * dt,
               "energy_stored": d["held_enthalpy"], "heating": fuel.lhv_dry * d["fed_mass"] * (1.0 - fuel.moisture),
               "gas_bed": d["gas_mass"], "gas_freeboard": f["bed"] * dt,
               "gas_enthalpy_bed": d["gas_enthalpy"], "gas_enthalpy_freeboard": f["H_bed"] * dt,
               "radiation_bed": d["furnace"], "radiation_freeboard": f["to_bed"] * dt}
        for e in ELEMENTS:
            row[f"{e}_in"] = d[f"air_{e}"] + d[f"fed_{e}"] + (f[f"in_{e}"] - f[f"bed_{e}"]) * dt
            row[f"{e}_out"] = d[f"out_{e}"] + f[f"out_{e}"] * dt
            row[f"{e}_stored"] = d[f"held_{e}"]
        return np.array([row[k] for k in LEDGER])

    def coupled_balance(self, window=None) -> dict:
        """The coupled system's balances over the coupled intervals (the last `window` of them if
        given), per m of depth: `mass`, `energy` and `elements` ({C, H, O, N}) relative residuals
        (in - out - stored over the largest of in, out and stored: a short transient feeds little
        carbon while the bed gives off its own; energy over the largest of the fuel's heating
        value fed and the energy in and out) and the
        internal mismatches, where the two sides disagree on what passed between them: `gas`
        and `gas_enthalpy` (the bed's gas out less what the freeboard took, relative to it) and
        `radiation` (what the bed absorbed from the furnace less what the freeboard sent it,
        over the heating value; a lagged scheme's bed absorbs the previous interval's flux, so
        this is 0 only where the exchange is steady). `time` [s] they cover; {} before any."""
        if not self.ledger:
            return {}
        rows = np.array(self.ledger[-window:] if window else self.ledger)
        t = dict(zip(LEDGER, rows.sum(axis=0)))
        scale = max(t["heating"], abs(t["energy_in"]), abs(t["energy_out"]), 1e-300)
        rel = lambda a, b: (a - b) / max(abs(a), 1e-300)                             # noqa: E731
        of = lambda *v: max(max(abs(x) for x in v), 1e-300)                          # noqa: E731
        return {"mass": (t["mass_in"] - t["mass_out"] - t["mass_stored"]) / of(t["mass_in"], t["mass_out"]),
                "energy": (t["energy_in"] - t["energy_out"] - t["energy_stored"]) / scale,
                "elements": {e: (t[f"{e}_in"] - t[f"{e}_out"] - t[f"{e}_stored"])
                             / of(t[f"{e}_in"], t[f"{e}_out"], t[f"{e}_stored"]) for e in ELEMENTS},
                "gas": rel(t["gas_bed"], t["gas_freeboard"]),
                "gas_enthalpy": rel(t["gas_enthalpy_bed"], t["gas_enthalpy_freeboard"]),
                "radiation": (t["radiation_bed"] - t["radiation_freeboard"]) / scale,
                "heating_value": t["heating"], "time": len(rows) * self.dt}

    # -- the model contract: outputs, grid, balance, checkpoints -------------------------------

    def exchanged_gas(self):
        """The bed's gas last sent up (BedToGas on the segments), or None before the coupling."""
        return None if self.gas is None else gas_of(self.gas, self.segments, self.species, self.temperature)

    def outputs(self) -> dict:
        """Each part's record under its name (bed/..., freeboard/...), the exchanged profiles on
        the segments (exchange/...: NaN before the coupling starts) and the loop's figures
        (coupling/...)."""
        out = {f"bed/{k}": v for k, v in self.bed.outputs().items()}
        records = _part(self.answered, "outputs") or self.freeboard.outputs()
        out.update({f"freeboard/{k}": v for k, v in records.items()})
        n = len(self.segments) - 1
        nan = np.full(n, np.nan)
        gas, flux = self.exchanged_gas(), self.flux
        out.update({"exchange/mass_flux": gas.mass_flux if gas else nan, "exchange/T_gas": gas.T_gas if gas else nan,
                    "exchange/T_surface": gas.T_surface if gas else nan,
                    "exchange/Y": gas.Y if gas else np.full((n, self.K), np.nan),
                    "exchange/q_rad_in": flux.q_rad_in if flux else nan,
                    "exchange/q_rad_net": flux.q_rad_net if flux else nan,
                    "exchange/T_gas_above": flux.T_gas_above if flux else nan})
        b = self.coupled_balance()
        out.update({"coupling/coupled": float(self.coupled), "coupling/iterations": float(self.iterations),
                    "coupling/residual": np.array([self.residual[k] for k in RESIDUALS]),
                    "coupling/steady_change": self.steady_change,
                    "coupling/balance": np.array([b["mass"], b["energy"], max(abs(v) for v in b["elements"].values()),
                                                  b["gas"], b["radiation"]]) if b else np.full(5, np.nan)})
        return out

    def logs(self) -> dict:
        """coupling_history (exchanges, 3 + len(RESIDUALS)): interval, iteration, time [s] and each
        field's residual, one row per exchange."""
        return {"coupling_history": np.array(self.history, float).reshape(-1, 3 + len(RESIDUALS))}

    def grid_description(self) -> dict:
        """/grid of the run file: /grid/bed, /grid/freeboard, /grid/exchange (the segments)."""
        return {"bed": self.bed.grid_description(), "freeboard": self.freeboard.grid_description(),
                "exchange": {"x_edges": self.segments, "attrs": {"residuals": ",".join(RESIDUALS)}},
                "attrs": {"kind": "coupled", "scheme": self.scheme, "interval": self.dt, "ignition": self.ignition,
                          "stretch": self.stretch.ratio}}

    def balance(self) -> dict:
        """The bed's mass balance (Simulation checks it every record); the coupled system's is
        coupled_balance()."""
        return self.bed.balance()

    def state(self) -> dict:
        """Everything needed to continue bit for bit: each part's state and the loop's."""
        st = {f"bed/{k}": v for k, v in self.bed.state().items()}
        if self.coupled:
            fb = _part(self.answered, "state") or self.freeboard.state()
            st.update({f"freeboard/{k}": v for k, v in fb.items()})
            st["coupling/gas"] = self.gas
            st["coupling/flux"] = np.vstack([self.flux.q_rad_in, self.flux.q_rad_net, self.flux.T_gas_above])
        st["coupling/counters"] = np.array([self.step, self.exchanges, self.iterations, self.steady_change], float)
        st["coupling/residual"] = np.array([self.residual[k] for k in RESIDUALS])
        st["coupling/history"] = np.array(self.history, float).reshape(-1, 3 + len(RESIDUALS))
        st["coupling/means"] = np.array(self.means, float).reshape(-1, 3)
        st["coupling/ledger"] = np.array(self.ledger, float).reshape(-1, len(LEDGER))
        return st

    def restore(self, st: dict) -> None:
        """Continue from `state()`; ValueError if it does not fit this scene."""
        self.bed.restore(_part(st, "bed"))
        c = _part(st, "coupling")
        step, self.exchanges, self.iterations, self.steady_change = c["counters"]
        self.step, self.exchanges, self.iterations = int(step), int(self.exchanges), int(self.iterations)
        self.residual = dict(zip(RESIDUALS, map(float, c["residual"])))
        self.history = [tuple(r) for r in np.asarray(c["history"])]
        self.means = [tuple(r) for r in np.asarray(c["means"])]
        self.ledger = [np.array(r) for r in np.asarray(c["ledger"])]
        self.answered, self._synced = {}, True
        if "gas" not in c:
            return
        self.restore_freeboard(st)
        q, net, above = np.asarray(c["flux"])
        self._apply_flux(GasToBed(self.segments, q, net, above))

    def restore_freeboard(self, st: dict) -> None:
        """The freeboard (and the bed's gas last sent up) of `state()` (a worker's start)."""
        gas = np.asarray(st["coupling/gas"], float)
        if gas.shape != (len(self.segments) - 1, 2 * self.K + 5):
            raise ValueError(f"the checkpoint's exchange has shape {gas.shape}, this scene's "
                             f"({len(self.segments) - 1}, {2 * self.K + 5}): another segment layout or mechanism")
        self.gas = gas
        self.freeboard.apply(self.exchanged_gas())
        self.freeboard.restore(_part(st, "freeboard"))

    def synced_freeboard(self):
        """The freeboard as the last answer left it (a remote one's state restored into the local
        copy; its radiation fields are taken again from the state: the summary's figures)."""
        if not self._synced:
            self.freeboard.apply(self.exchanged_gas())
            self.freeboard.restore(_part(self.answered, "state"))
            self._synced = True
        return self.freeboard
