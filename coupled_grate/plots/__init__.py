"""PNG figures of a run file: `plot_run(run_path, out_dir)` writes those that suit the run.

Each figure family is a module (profiles, balance, velocity, fields; particles for DEM runs;
burning for beds that convert; particle for single particles; freeboard for freeboard runs; a
coupled run: its bed's and its freeboard's, and coupling's; a sweep's results: sweep); matplotlib is imported only
when a figure is drawn, on the Agg backend.
"""
from __future__ import annotations

from pathlib import Path

from .common import has_vibration


def _figures(run):
    """(plot function, applies) in the order the figures are written."""
    if run.grid_attrs.get("kind") == "coupled":                 # each part's figures on its records, then the loop's
        from .coupling import plot_coupling, plot_exchange
        parts = [(lambda r, out, f=f, p=p: f(r.part(p), out), a) for p in ("bed", "freeboard")
                 for f, a in _figures(run.part(p))]
        return parts + [(plot_exchange, True), (plot_coupling, True)]
    if run.grid_attrs.get("model") == "particle":
        from .particle import plot_particle_conversion, plot_tga
        return [(plot_particle_conversion, True), (plot_tga, float(run.grid_attrs["tga_rate"]) > 0.0)]
    if run.grid_attrs.get("kind") == "freeboard":
        from .freeboard import plot_flux_to_bed, plot_freeboard_fields
        return [(plot_freeboard_fields, True), (plot_flux_to_bed, True)]
    if run.has_particles and "front_height" in run.tasks:
        from .burning import plot_along_grate, plot_bed_gas, plot_front, plot_temperature_map
        return [(plot_temperature_map, True), (plot_front, True), (plot_bed_gas, True),
                (plot_along_grate, "along_moisture" in run.tasks)]
    if run.has_particles:
        from .mixing import plot_class_depths, plot_mixing_along_grate
        from .particles import plot_dem_history, plot_particle_snapshots
        several = len(run.time) >= 4
        return [(plot_particle_snapshots, True), (plot_dem_history, True),
                (plot_mixing_along_grate, several), (plot_class_depths, several and len(run.grid["classes"]) > 1)]
    from ..analysis.balance import cycle_balance
    from .balance import plot_bed_mass, plot_inlet_outlet_per_cycle
    from .fields import plot_fill_final
    from .profiles import plot_surface_during_vibration, plot_surface_profiles
    from .velocity import plot_velocity_vibration
    vib = has_vibration(run)
    feed = float(run.grid_attrs.get("feed_rate", 0.0)) > 0.0
    burning = []
    if "element_T" in run.tasks:                             # a burning continuum bed
        from .burning import plot_along_grate, plot_bed_gas, plot_element_temperature_map, plot_front
        burning = [(plot_element_temperature_map, True), (plot_front, True), (plot_bed_gas, True),
                   (plot_along_grate, True)]
    return burning + [
        (plot_surface_profiles, True),
        (plot_bed_mass, True),
        (plot_inlet_outlet_per_cycle, vib and feed and len(cycle_balance(run)[1]) > 0),
        (plot_velocity_vibration, vib),
        (plot_surface_during_vibration, vib),
        (plot_fill_final, True),
    ]


def _is_sweep(path) -> bool:
    import h5py
    try:
        with h5py.File(path, "r") as f:
            return f.attrs.get("kind") == "sweep"
    except OSError:
        return False


def plot_run(run_path, out_dir) -> list[Path]:
    """Write the figures that suit the run file `run_path` (or a sweep's results.h5 or folder)
    into `out_dir` (created if needed) and return their paths in a stable order. InputError if
    `run_path` is not a run file."""
    from ..output.read import read_run
    out_dir = Path(out_dir)
    if Path(run_path).is_dir():                      # a sweep's folder: its results table
        run_path = Path(run_path) / "results.h5"
    if _is_sweep(run_path):
        from .sweep import plot_sweep
        out_dir.mkdir(parents=True, exist_ok=True)
        return plot_sweep(run_path, out_dir)
    run = read_run(run_path)
    out_dir.mkdir(parents=True, exist_ok=True)
    return [plot(run, out_dir) for plot, applies in _figures(run) if applies]


__all__ = ["plot_run"]
