"""coupled-grate: run | check | plot | mixing | scenes | worker | sweep.

Exit codes: 0 success; 2 bad input (one line naming the file, the key and what is allowed);
1 numerical failure (what diverged, where, and the last checkpoint kept), or a sweep with a
failed case.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path


def _parser():
    p = argparse.ArgumentParser(prog="coupled-grate", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run a scene (default: the embedded sousa_continuous)")
    r.add_argument("scene", nargs="?", help="scene TOML file or embedded scene name")
    r.add_argument("--out", help="run file to write (default: <scene name>.h5)")
    r.add_argument("--restart", help="checkpoint to continue from")
    r.add_argument("--quiet", action="store_true", help="no progress bar")
    c = sub.add_parser("check", help="validate a scene without running it")
    c.add_argument("scene")
    for q in (r, c):
        q.add_argument("--set", action="append", metavar="KEY=VALUE", default=[],
                       help="change a scene key first (repeatable): --set bed.model=continuum --set time.end=60")
    pl = sub.add_parser("plot", help="write PNG figures of a run file (or a sweep's folder or results.h5)")
    pl.add_argument("run")
    pl.add_argument("--out", help="folder for the figures (default: <run>_plots)")
    m = sub.add_parser("mixing", help="mixing measures and residence times of a DEM run file")
    m.add_argument("run")
    m.add_argument("--from", dest="t1", type=float, help="first time of the window [s] (default: the first record)")
    m.add_argument("--to", dest="t2", type=float, help="last time of the window [s] (default: the last record)")
    m.add_argument("--out", help="HDF5 file for the arrays (default: <run>_mixing.h5)")
    sub.add_parser("scenes", help="list the embedded scenes and sweeps")
    sw = sub.add_parser("sweep", help="run a sweep file's cases (a base scene, the keys to vary, the outputs)")
    sw.add_argument("sweep", help="sweep TOML file or embedded sweep name")
    sw.add_argument("--out", help="the sweep's folder (default: the sweep's name); a rerun skips its finished cases")
    sw.add_argument("--workers", type=int, help="worker processes (default 2; 1: in this process)")
    sw.add_argument("--scheduler", help="a Dask scheduler's address (tcp://host:port): the cases run on its workers")
    sw.add_argument("--cluster", action="store_true", help="start a Dask LocalCluster of --workers processes")
    sw.add_argument("--host", default="127.0.0.1", help="the LocalCluster's address (default: loopback)")
    sw.add_argument("--retry-failed", action="store_true", help="run the failed and crashed cases again")
    sw.add_argument("--check", action="store_true", help="validate every case's scene and stop")
    sw.add_argument("--quiet", action="store_true", help="no progress bar")
    w = sub.add_parser("worker", help="solve a coupled run's freeboard in this process (coupling.freeboard = "
                                      "'worker' or 'external'); the bed runs in `coupled-grate run`")
    w.add_argument("side", choices=["freeboard"], help="the side this process takes")
    w.add_argument("folder", help="the run's exchange folder (it holds job.h5)")
    return p


def _cmd_check(args):
    from .scene.load import parse_changes, resolve_scene
    from .scene.resources import format_bytes, machine_memory
    from .scene.verify import verify
    loaded = resolve_scene(args.scene, parse_changes(args.set))
    verified = verify(loaded)
    s = loaded.scene
    if s.freeboard is not None:
        f = s.freeboard.furnace
        shape = (f"an outline of {len(f.outline) + 2} corners in {verified.freeboard.grid.n_cells} triangles "
                 f"of {f.cell_size} m" if f.outline else f"{f.length} x {f.height} m in {f.nx} x {f.ny} cells")
        gas = (f"{len(s.freeboard.segments)} bed segments" if s.coupling is None else
               f"the {s.bed.model} bed's gas ({s.fuel.name}) on "
               + (f"{s.coupling.segments} exchange segments" if s.coupling.segments else "the bed's columns"))
        what = (f"freeboard {shape}, {gas}, {len(s.freeboard.nozzles)} nozzles, "
                f"mechanism {s.freeboard.gas.mechanism} ({len(verified.freeboard.species)} species), "
                f"radiation {s.freeboard.radiation.method}, steady state (at most {s.freeboard.march.max_steps} steps"
                + (")" if s.coupling is None else
                   f" per solve) every {s.coupling.interval:g} s ({s.coupling.scheme}) from {s.coupling.ignition:g} "
                   f"to {s.time.end:g} s" + ("" if s.coupling.freeboard == "in_process" else
                                             (", the freeboard in a worker process the run starts" if s.coupling.freeboard == "worker" else
                                                 ", the freeboard in a worker process the user starts (coupled-grate worker)"))))
    elif s.particle is not None:
        p = s.particle
        what = (f"a {p.diameter * 1e3:g} mm particle of {s.fuel.name} ({p.model} temperature model) in gas at "
                f"{p.gas.T:g} K" + (f", TGA at {p.tga.heating_rate:g} K/min" if p.tga.heating_rate > 0 else "")
                + f", dt {s.time.dt} s to {s.time.end} s")
    elif s.bed.model == "dem":
        from .bed.dem.materials import shortest_contact_time
        t_n = shortest_contact_time(*s.bed.materials())
        dt = s.time.dt or s.bed.dt_safety * t_n
        what = f"dem bed ({s.bed.material} material), shortest contact time {t_n:.3g} s, dt {dt:.3g} s"
        if s.bed.conversion is not None:
            from .bed.conversion.model import bed_shells
            c = s.bed.conversion
            shells = bed_shells(c, s.fuel, float(s.bed.materials()[0].diameters[0]) / c.coarse_grain)
            kind = f"{'lumped' if shells == 1 else f'{shells} shells'}, conversion dt {c.dt:g} s"
            if c.coarse_grain != 1.0:
                kind += f", each particle a parcel of {c.coarse_grain ** 3:.4g} of 1/{c.coarse_grain:g} its size"
            if c.mechanics == "moving":
                from .bed.dem.materials import shortest_burning_contact_time
                dt_burning = s.time.dt or s.bed.dt_safety * shortest_burning_contact_time(*s.bed.materials(), c)
                what += (f" while it settles ({s.bed.initial.settle:g} s), then {dt_burning:.3g} s (its particles "
                         f"as light as {c.mass_floor:g} of their mass), burning {s.fuel.name} ({kind}) to {s.time.end} s")
            else:
                what += (f" while it settles ({s.bed.initial.settle:g} s), then frozen, burning {s.fuel.name} "
                         f"({kind}) to {s.time.end} s")
        else:
            what += f" to {s.time.end} s"
    else:
        what = f"{s.bed.model} bed {s.bed.nx} x {s.bed.ny}, dt {s.time.dt} s to {s.time.end} s"
        if s.bed.conversion is not None:
            what += (f", burning {s.fuel.name} (lumped particles: the elements mix their packets), conversion dt "
                     f"{s.bed.conversion.dt:g} s")
    print(f"{loaded.path}: ok: scene '{s.scene.name}', {what}; {verified.estimate.describe()}; "
          f"this machine has {format_bytes(machine_memory())}")
    return 0


def _cmd_scenes(args):
    from .scene.load import embedded_scenes, resolve_scene
    for name in sorted(embedded_scenes()):
        s = resolve_scene(name).scene.scene
        print(f"{name:28s} {s.description.splitlines()[0] if s.description else ''}")
    from .sweep.spec import embedded_sweeps, load_sweep
    for name in sorted(embedded_sweeps()):
        s = load_sweep(name)
        print(f"{name:28s} (sweep) {s.description.splitlines()[0] if s.description else ''}")
    return 0


def _cmd_sweep(args):
    from .sweep import backend_for, load_sweep, run_sweep
    from .sweep.cases import cases_to_check, validate
    if args.workers is not None and args.workers < 1:
        from .core.diagnostics import InputError
        raise InputError(f"--workers: got {args.workers}: give 1 or more")
    spec = load_sweep(args.sweep)
    if args.check:
        cases = cases_to_check(spec)
        if not spec.function:
            validate(spec, cases)
        count = (f"up to {spec.samples} evaluations of the fit (and {len(spec.keys)} cases per Jacobian)"
                 if spec.design == "calibration" else f"{len(cases)} cases")
        print(f"{spec.path}: ok: sweep '{spec.name}', {spec.design} design, {count} over "
              f"{', '.join(spec.keys)}" + (f" of scene {spec.scene}" if spec.scene else f" of {spec.function}")
              + f"; outputs {', '.join(spec.outputs)}")
        return 0
    backend = backend_for(workers=args.workers, scheduler=args.scheduler, cluster=args.cluster,
                          threads=spec.threads, host=args.host)
    from .sweep.driver import SweepStopped
    try:
        result = run_sweep(spec, folder=args.out, backend=backend, retry_failed=args.retry_failed,
                           progress=not args.quiet)
    except SweepStopped as e:
        print(e, file=sys.stderr)
        return e.exit_code
    return 0 if result.table.ok().all() else 1


def _cmd_run(args):
    from .run import run_scene
    from .scene.load import parse_changes
    return run_scene(args.scene, out=args.out, restart=args.restart, progress=not args.quiet,
                     command=" ".join(["coupled-grate"] + sys.argv[1:]), changes=parse_changes(args.set))


def _cmd_plot(args):
    from .plots import plot_run
    out = Path(args.out) if args.out else Path(args.run).with_name(Path(args.run).stem + "_plots")
    for path in plot_run(args.run, out):
        print(path)
    return 0


def _cmd_mixing(args):
    import h5py
    from .analysis.mixing import report, run_mixing
    from .output.read import read_run
    result = run_mixing(read_run(args.run), args.t1, args.t2)
    out = Path(args.out) if args.out else Path(args.run).with_name(Path(args.run).stem + "_mixing.h5")
    tmp = out.with_name(out.name + ".tmp")
    with h5py.File(tmp, "w") as f:
        for name, value in result.items():
            f[name] = value
    tmp.replace(out)
    print(report(result))
    print(out)
    return 0


def _cmd_worker(args):
    from .coupling.worker import serve
    return serve(args.folder)


def main(argv=None):
    args = _parser().parse_args(argv)
    from .core.diagnostics import InputError, NumericalFailure
    from .coupling.transport import ExchangeError
    from .scene.load import SceneError
    try:
        return {"run": _cmd_run, "check": _cmd_check, "plot": _cmd_plot, "mixing": _cmd_mixing,
                "scenes": _cmd_scenes, "worker": _cmd_worker, "sweep": _cmd_sweep}[args.command](args)
    except (SceneError, InputError) as e:
        print(e, file=sys.stderr)              # "FILE: key: what is allowed", one line
        return 2
    except NumericalFailure as e:
        print(f"numerical failure: {e}", file=sys.stderr)
        return 1
    except ExchangeError as e:                 # a worker whose run is gone or never wrote
        print(f"exchange: {e}", file=sys.stderr)
        return 1
    except OSError as e:                       # a file that cannot be written (disk full, rights)
        print(f"{e.filename or ''}: cannot write: {e.strerror or e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
