"""`coupled-grate run`: a scene (or a checkpoint) -> a run file, with progress, checkpoints, failures."""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from . import __version__
from .core.diagnostics import InputError, NumericalFailure, SceneValueError
from .core.interrupt import StopOnSignal
from .output.checkpoint import Checkpointer, load_checkpoint
from .output.runfile import RunFile
from .scene.build import build_bed, build_coupled, build_freeboard, build_simulation
from .scene.load import SceneError, load_scene_text, resolve_scene
from .scene.verify import verify

DEFAULT_SCENE = "lab_pellet_grate_coupled"


def _progress_bar(total, initial, name, enabled):
    from tqdm import tqdm
    fmt = ("{desc}: {percentage:3.0f}%|{bar}| t = {n:.1f} / {total:.1f} s simulated "
           "[{elapsed} < {remaining}, {rate_fmt}{postfix}]")
    return tqdm(total=total, initial=initial, desc=name, unit="s", bar_format=fmt,
                disable=not enabled, dynamic_ncols=True)


def _scene_and_state(scene_arg, restart, changes=None):
    """The scene to run (with `changes`) and the checkpoint state to start from (None: afresh)."""
    state = None
    if restart is not None:
        state, attrs = load_checkpoint(restart)
    if scene_arg is None and restart is not None:
        if changes:
            raise InputError(f"{restart}: --set changes a scene, a restart continues the checkpoint's: give the scene too")
        folder = Path(str(attrs["scene_path"])).parent if attrs.get("scene_path") else None
        return load_scene_text(str(attrs["scene"]), f"{restart}[scene]", folder), state
    return resolve_scene(scene_arg or DEFAULT_SCENE, changes), state


def run_scene(scene_arg=None, *, out=None, restart=None, progress=True, command="", changes=None) -> int:
    """Run a scene to its end time, writing `out` (default <scene name>.h5) and its checkpoint
    `<out stem>.checkpoint.h5`. Returns the exit code: 0, or 128 + the signal's number when
    SIGTERM / SIGINT stopped it (after the current record, with a checkpoint to continue from).
    Raises SceneError / InputError for bad input (before anything is written) and
    NumericalFailure (message naming the last checkpoint) if the run diverges."""
    loaded, state = _scene_and_state(scene_arg, restart, changes)
    verified = verify(loaded)
    scene = loaded.scene
    out = Path(out or f"{scene.scene.name}.h5")
    with StopOnSignal("stopping at the end of the current record (signal again to stop at once)") as signals:
        if scene.coupling is not None:
            return _run_coupled(loaded, verified.freeboard, state, restart, out, signals, progress=progress,
                                command=command)
        if scene.freeboard is not None:
            return run_freeboard(loaded, out, verified.freeboard, signals, progress=progress, command=command,
                                 state=state, restart=restart)
        return _run_bed(loaded, build_bed(scene), state, restart, out, signals, progress=progress, command=command)


def _run_coupled(loaded, inputs, state, restart, out, signals, *, progress, command) -> int:
    """A coupled scene: the CoupledModel run by the same time loop as a bed, which stops early
    when the exchange is steady (coupling.steady_window)."""
    from .coupling.transport import FileTransport, MemoryTransport
    scene = loaded.scene
    c = scene.coupling
    transport, folder = MemoryTransport(), None
    if c.transport == "files":
        folder = Path(c.folder or out.with_name(out.stem + ".exchange"))
        transport = FileTransport(folder, timeout=c.timeout)
    bars = []                                   # the time loop's progress bar, once it exists

    def solved(m):                              # each freeboard solve: the exchange's state on the bar
        if bars:
            worst = max(m.residual, key=lambda k: m.residual[k]) if m.coupled and m.history else None
            bars[0].set_postfix_str(f"freeboard solve {m.exchanges} ({m.answered['steps']} steps)"
                                    + (f", largest change {worst} {m.residual[worst]:.2g}" if worst else ""))
    remote = c.freeboard != "in_process"
    try:
        model = build_coupled(scene, inputs, transport=transport, solved=solved, remote=remote)
    except SceneValueError as e:
        raise SceneError(loaded.path, e.key, e.message) from None

    def start_worker(model):                    # after a restart's restore: the worker starts from that state
        from .coupling.worker import FreeboardWorker, prepare
        prepare(folder, model, loaded.text, loaded.path)
        if c.freeboard == "external":
            print(f"{out}: waiting for a freeboard worker on {folder} (up to {c.timeout:g} s per message): start "
                  f"coupled-grate worker freeboard {folder}", file=sys.stderr)
            return lambda: (folder / "stop").touch()
        worker = FreeboardWorker(folder)
        model.alive = worker.alive
        return worker.stop
    return _run_bed(loaded, model, state, restart, out, signals, progress=progress, command=command,
                    finished=lambda m: m.steady, bar_made=bars.append, started=start_worker if remote else None)


def _run_bed(loaded, model, state, restart, out, signals, *, progress, command, finished=None, bar_made=None,
             started=None) -> int:
    """A bed's (or a coupled model's) time loop, from the checkpoint `state` of file `restart` if
    given; bar_made(bar): told of the progress bar (a coupled run writes its exchange on it);
    started(model): called once the model is restored, returns what to call when the loop ends
    (a coupled run's freeboard worker). A failure the model is `resumable` from (a lost worker:
    the model back at its last complete exchange) is checkpointed before it is reported."""
    scene = loaded.scene
    if state is not None:
        try:
            model.restore(state)
        except (ValueError, KeyError) as e:
            raise InputError(f"{restart}: checkpoint does not fit scene {loaded.path}: {e}") from None
    attrs = dict(scene=loaded.text, scene_path=loaded.path, version=__version__, command=command)
    writer = RunFile(out, grid=model.grid_description(), attrs=attrs,
                     resume_time=model.time if state is not None else None)
    checkpointer = Checkpointer(out.with_name(out.stem + ".checkpoint.h5"), loaded.text, loaded.path)
    if state is not None:
        checkpointer.last_path, checkpointer.last_time = Path(restart), model.time
    bar = _progress_bar(scene.time.end, model.time, scene.scene.name, progress)
    if bar_made is not None:
        bar_made(bar)

    def advanced(dt):                  # a step count times dt may pass time.end by round-off: no more than the end
        bar.update(max(0.0, min(dt, bar.total - bar.n)))

    sim = build_simulation(scene, model, writer=writer, checkpointer=checkpointer, progress=advanced,
                           stop_requested=lambda: signals.requested, finished=finished)
    ended = started(model) if started is not None else None
    try:
        sim.run()
    except NumericalFailure as e:
        if getattr(e, "resumable", False):
            checkpointer.save(model)
            writer.publish()
        last = (f"last checkpoint {checkpointer.last_path} (t = {checkpointer.last_time:g} s)"
                if checkpointer.last_path is not None else "no checkpoint was written yet")
        again = (f"; continue with: coupled-grate run --restart {checkpointer.last_path} --out {out}"
                 if getattr(e, "resumable", False) else "")
        raise NumericalFailure(f"{e}; records up to then are in {out}; {last}{again}") from None
    finally:                              # on failure or interruption too: keep what was recorded
        if ended is not None:
            ended()
        bar.close()
        writer.close()
    if sim.stopped:
        print(f"{out}: stopped by {signals.name} at t = {model.time:g} s; records up to then are in {out}, "
              f"checkpoint {checkpointer.path}; continue with: coupled-grate run --restart {checkpointer.path} "
              f"--out {out}", file=sys.stderr)
        return signals.exit_code
    if model.name == "coupled":
        print(coupled_summary(model, out, model.steady) + f"\n  checkpoint {checkpointer.path}")
        return 0
    if hasattr(model, "summary"):
        print(f"{out}: {model.summary()}; checkpoint {checkpointer.path}")
        return 0
    if getattr(model, "burning", None) is not None:
        print(f"{out}: t = {model.time:g} s, {model.burning.summary()}; checkpoint {checkpointer.path}")
        return 0
    b = model.balance()
    print(f"{out}: t = {model.time:g} s, bed {b['bed']:.4g} kg, fed {b['fed']:.4g} kg, "
          f"out {b['out']:.4g} kg, balance residual {b['residual']:.2e} kg; "
          f"checkpoint {checkpointer.path}")
    return 0


def run_freeboard(loaded, out, inputs=None, signals=None, *, progress=True, command="", state=None,
                  restart=None) -> int:
    """March a freeboard scene to its steady state: the run file holds the initial and the steady
    record (fields, profiles along the grate); prints the summary (exit gas, openings, walls,
    balances). A checkpoint `<out stem>.checkpoint.h5` is written every march.checkpoint_interval
    of wall time and when the march stops or fails; `state` (of checkpoint file `restart`)
    continues a run bit for bit. NumericalFailure if the march does not converge (the records so
    far and a checkpoint are kept). `signals` (StopOnSignal) requested: the march stops after its
    current step, checkpointed; exit 128 + the signal's number."""
    import time

    from tqdm import tqdm
    scene = loaded.scene
    flow_bar = None
    if scene.freeboard.gas.flow == "navier_stokes":
        flow_bar = tqdm(total=scene.freeboard.gas.flow_max_iterations, desc=f"{scene.scene.name} flow (SIMPLE)",
                        unit="it", disable=not progress, dynamic_ncols=True,
                        bar_format="{desc}: iteration {n} [{elapsed}, {rate_fmt}] {postfix}")

    def flow_progress(k, change):
        flow_bar.update(1)
        if k % 10 == 0:
            flow_bar.set_postfix_str(f"velocity change {change:.3g} (steady below {scene.freeboard.gas.flow_tolerance:g})")
    try:
        model = build_freeboard(scene, inputs, flow_progress if flow_bar is not None else None)
    except (SceneValueError, RuntimeError) as e:
        if flow_bar is not None:
            flow_bar.close()
        if isinstance(e, SceneValueError):
            raise SceneError(loaded.path, e.key, e.message) from None
        raise NumericalFailure(str(e)) from None
    if state is not None:
        try:
            model.restore(state)
        except (ValueError, KeyError) as e:
            raise InputError(f"{restart}: checkpoint does not fit scene {loaded.path}: {e}") from None
    attrs = dict(scene=loaded.text, scene_path=loaded.path, version=__version__, command=command)
    writer = RunFile(out, grid=model.grid_description(), attrs=attrs,
                     resume_time=model.time if state is not None else None)
    checkpointer = Checkpointer(out.with_name(out.stem + ".checkpoint.h5"), loaded.text, loaded.path)
    march = scene.freeboard.march
    bar = tqdm(total=march.max_steps, initial=model.step, desc=scene.scene.name, unit="step", disable=not progress,
               bar_format="{desc}: step {n} [{elapsed}, {rate_fmt}] {postfix}", dynamic_ncols=True)
    saved = [time.monotonic()]

    def report(step, residual):
        bar.update(1)
        flow = f", flow change {model.flow_change:.3g}" if model.follows_density and np.isfinite(model.flow_change) else ""
        bar.set_postfix_str(f"residual {residual:.3g} (steady below {march.tolerance:g}){flow}")
        if time.monotonic() - saved[0] >= march.checkpoint_interval:
            checkpointer.save(model)
            saved[0] = time.monotonic()

    stop = (lambda: signals.requested) if signals is not None else None
    try:
        if state is None:
            writer.record(model)
        model.solve_steady(report, stop)
        writer.record(model)
    except RuntimeError as e:
        writer.record(model)
        checkpointer.save(model)
        raise NumericalFailure(f"{e}; the records up to then are in {out}, checkpoint {checkpointer.path} (continue "
                               f"with more steps: coupled-grate run SCENE --restart {checkpointer.path})") from None
    finally:
        bar.close()
        if flow_bar is not None:                # SIMPLE iterates between the marches: its bar stays
            flow_bar.close()
        writer.close()
    checkpointer.save(model)
    if stop is not None and stop() and not model.residual < march.tolerance:
        print(f"{out}: stopped by {signals.name} after {model.step} steps (residual {model.residual:.3g}, "
              f"steady below {march.tolerance:g}); the initial and the last state are in {out}, checkpoint "
              f"{checkpointer.path}; continue with: coupled-grate run --restart {checkpointer.path} --out {out}",
              file=sys.stderr)
        return signals.exit_code
    print(summary(model, out))
    return 0


def summary(model, out) -> str:
    """The steady freeboard: the exit gas (T flow-weighted and mixing-cup; every species as mass
    fraction, wet and dry mole fraction), the heat released, the flows through each opening, the
    losses per wall, radiation onto the bed (only with radiation on), the balances."""
    b, f, ex, op = model.balance(), model.flux_to_bed(), model.exit_state(), model.openings()
    d = model.depth
    kg = lambda v: f"{v * d * 1e3:.4g} g/s"                      # noqa: E731  (per m of depth -> the furnace)
    kw = lambda v: f"{v * d / 1e3:.4g} kW"                       # noqa: E731
    lines = [f"{out}: steady after {model.step} steps (residual {model.residual:.2g}); exit T {ex['T']:.1f} K "
             f"flow-weighted, {ex['T_mixing_cup']:.1f} K mixing-cup; heat released in the furnace "
             f"{kw(model.heat_released())}",
             f"  {'exit gas':10s} {'Y':>10s} {'X wet':>10s} {'X dry':>10s}"]
    for s_ in model.species:
        dry = f"{ex['X_dry'][s_]:10.4g}" if s_ in ex["X_dry"] else f"{'':10s}"
        lines.append(f"  {s_:10s} {ex['Y'][s_]:10.4g} {ex['X'][s_]:10.4g} {dry}")
    nozzles = ", ".join(f"nozzle {i} {kg(m)} at {T:.0f} K" for i, (m, T) in enumerate(op["nozzles"]))
    lines.append(f"  in: bed {kg(op['bed'])} at {op['T_bed']:.0f} K (mean)" + (f", {nozzles}" if nozzles else "")
                 + f"; out: {kg(op['outlet_out'])} through the outlet"
                 + (f", of which {kg(op['backflow'])} re-entered it over {int((model.outlet_mass_flux() < 0.0).sum())} "
                    f"of its {len(model.outlet_faces)} faces (backflow through the outlet, "
                    f"{'the gas leaving' if model.backflow == 'outflow' else 'the given state'})" if op["backflow"] > 0 else ""))
    if model.flow_model == "navier_stokes":
        turbulence = {"none": "laminar nu + turbulent_viscosity", "k_epsilon": "k-epsilon",
                      "k_omega_sst": "k-omega SST"}[model.turbulence_model]
        buoyancy = "with buoyancy" if model.gas_settings.buoyancy else "no buoyancy"
        lines.append(f"  flow: SIMPLE ({turbulence}, {buoyancy}) on the gas's density, {model.flow_iterations} "
                     f"iterations in {model.flow_seconds:.1f} s, last change of the flow {model.flow_change:.2g} "
                     f"(flow_tolerance {model.flow_tolerance:g})")
    walls = []
    for side, (rad, conv) in model.wall_losses().items():
        how = getattr(model.walls, side).heat_transfer
        parts = ([f"radiation {kw(rad)}"] if rad is not None else []) + (
            [f"convection {kw(conv)} ({how.replace('_', ' ')})"] if how != "adiabatic" else ["adiabatic to convection"])
        walls.append(f"{side} " + ", ".join(parts))
    lines.append("  walls (heat into them): " + "; ".join(walls))
    if model.radiation_settings.method != "none":
        line = f"  radiation: net into the bed {model.heat_to_bed() / 1e3:.4g} kW ({model.radiation_settings.method})"
        if not np.all(f.q_rad_in >= 0.0):
            line += (f"; P1's incident flux is negative on segment(s) {np.flatnonzero(f.q_rad_in < 0.0).tolist()} "
                     "(its truncated intensity over a bed far hotter than the gas): "
                     + ("use S4 for the flux to the bed" if model.grid.structured else
                        "the discrete ordinates need the rectangular furnace"))
        lines.append(line)
    else:
        lines.append("  radiation: off (method 'none'): no heat exchanged by radiation with the walls or the bed")
    lines.append(f"  balances: mass {b['mass_residual']:.1e}, elements {b['element_residual']:.1e}, energy "
                 f"{b['energy_residual']:.1e}"
                 + (f"; the stiff reactor took {model.reactor.retried_total} cell-step(s) in sub-steps of the march's dt"
                    if getattr(model.reactor, "retried_total", 0) else ""))
    return "\n".join(lines)


def coupled_summary(model, out, steady) -> str:
    """A coupled run's end: how it ended, the bed's line, the freeboard's summary, the last
    exchange's residuals and the coupled system's balances."""
    from .coupling.loop import RESIDUALS
    from .coupling.stoichiometry import furnace_air_ratio
    ended = (f"steady after {model.step} intervals (the exchange's {model.steady_window}-interval means changed "
             f"{model.steady_change:.2g} < {model.steady_tolerance:g})" if steady else
             f"t = {model.time:g} s, {model.step} intervals" + (
                 f", not steady (last change of the {model.steady_window}-interval means {model.steady_change:.2g}, "
                 f"steady below {model.steady_tolerance:g})" if model.steady_window else ""))
    lines = [f"{out}: coupled ({model.scheme}, interval {model.dt:g} s, {model.exchanges} freeboard solves): {ended}",
             f"  bed: {model.bed.burning.summary()}"]
    if not model.coupled:
        return "\n".join(lines + ["  the coupling never started (coupling.ignition beyond the run)"])
    freeboard = model.synced_freeboard()
    lines += ["  furnace: " + summary(freeboard, "last solve").split(": ", 1)[1]]
    air, ex = furnace_air_ratio(freeboard), freeboard.exit_state()
    lines.append(f"  air: what enters the furnace (the bed's gas and the nozzles' air) has an air ratio of "
                 f"{air['lambda']:.3f} by its elements; burnt out it would leave {100 * air['X_O2_dry']:.2f} % O2 (dry): "
                 f"the exit holds {100 * ex['X_dry'].get('O2', 0.0):.2f} %, the exit burnt out "
                 f"{100 * air['exit_X_O2_dry']:.2f} %")
    lines.append("  last exchange's changes: " + ", ".join(f"{k} {model.residual[k]:.2g}" for k in RESIDUALS)
                 + f" ({model.iterations} iteration(s))")
    windows = [None] + ([model.steady_window] if model.steady_window and len(model.ledger) > model.steady_window else [])
    for window in windows:
        b = model.coupled_balance(window)
        lines.append(f"  coupled system's balances over {'the last ' if window else ''}{b['time']:g} s: mass "
                     f"{b['mass']:.1e}, energy {b['energy']:.1e} of the heating value fed (or of the energy through, "
                     f"if larger), elements "
                     f"{max(abs(v) for v in b['elements'].values()):.1e}; between the two sides: the bed's gas less "
                     f"the furnace's {b['gas']:.1e} (mass), {b['gas_enthalpy']:.1e} (enthalpy), the radiation the bed "
                     f"absorbed less the furnace sent {b['radiation']:.1e} of the heating value")
    return "\n".join(lines)
