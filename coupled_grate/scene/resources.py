"""The size of a run before it starts: peak memory, work (particle-, element-, cell- or
particle-shell-steps) and a rough wall time, from the scene alone (nothing is built).
`coupled-grate check` prints them and refuses a scene whose memory exceeds the machine's.

Memory [bytes] = the process's base (the interpreter with the libraries a scene of that kind
imports and the compiled kernels it loads, measured) + what grows with the scene:
- DEM: per particle, its 19 arrays (152 B), its cell-grid share (a few cells of 8 B) and its
  neighbour-list entries (72 B each: index, key, springs, damping and their saved copy; 2.6 per
  particle in the settled dem_settle2d bed, the arrays holding 4), 450 B in all there, and a
  checkpoint's and a record's copies: 900 B. The particles are the initial bed
  (a lattice's count, or a deposited bed's area at a packing of 0.8 over the mean disc area) plus
  everything the feeder brings over the run (an upper bound: nothing is assumed to leave).
- a burning DEM bed ([bed.conversion]): the DEM's, plus each particle's conversion state (per
  shell: its masses, volume and temperature; per particle: its environment, exchange and totals)
  and their copies in the particle system, a checkpoint and a record: 2.0 kB with 10 shells
  (fixed_bed_pot at 2,016 and 20,160 particles), over a base with Cantera and the gas columns.
- continuum: 40 arrays of the element grid (8 B each) and the overbed particles.
- freeboard: per cell, FiPy's mesh and equation arrays, the species, the LU factors of the
  transport matrix and the reactor's work arrays: 4 kB with 7 species (measured from 1,250 to
  80,000 cells: 3.7 to 4.3 kB, the LU's fill-in growing slowly), half of it taken to scale with
  the species; the discrete ordinates add their intensities (S_N has N (N + 2) / 2 in 2-D).
The constants were fitted to peak resident memory measured on this project's scenes
(`benchmarks/memory_estimate.py` prints estimate against measurement); they describe this code on
a 64-bit Linux machine, to within the factor 1.5 that test holds them to, with the kernels loaded
from numba's cache: the first run after installing compiles them and needs up to 0.2 GB more.

Wall time: work at a rate measured here (docs/validation.md's performance figures); a guide, not a
promise: machines and days differ by 2x.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass

MB = 1024.0 ** 2

# the process before the scene's data: measured peak RSS of the smallest runs of each kind
BASE = {"continuum": 175 * MB, "dem": 172 * MB, "freeboard": 216 * MB, "particle": 200 * MB, "burning": 204 * MB}
DEM_BYTES_PER_PARTICLE = 900.0
BURNING_BYTES_PER_PARTICLE = 600.0          # a burning particle's conversion arrays and their copies (fixed_bed_pot,
BURNING_BYTES_PER_SHELL = 50.0             # 2,016 and 20,160 particles: 2.0 kB each with 10 shells)
CONTINUUM_BYTES_PER_ELEMENT = 40 * 8.0
FREEBOARD_BYTES_PER_CELL = 4000.0           # measured with K = 7 species; K's share taken as half
FREEBOARD_BYTES_PER_ORDINATE_CELL = 8.0
DEM_PACKING = 0.8                           # area fraction of a deposited bed of discs
# rates measured here (docs/validation.md): DEM 40-50 ns per particle-step on the grate scenes,
# the continuum bed 26 ns per element-step (sousa_continuous), the freeboard march ~ 40 us per
# cell-step (lab scene, S4)
# a burning DEM bed's conversion step ~ 0.4 us per particle-shell (fixed_bed_pot: 2,016 particles x
# 10 shells x 7,500 steps in about 60 s: benchmarks/fixed_bed_pot.py time)
SECONDS_PER = {"particle-steps": 50e-9, "element-steps": 26e-9, "cell-steps": 40e-6, "shell-steps": 2e-6,
               "particle-shell-steps": 0.4e-6}


@dataclass(frozen=True)
class Estimate:
    """memory [bytes] (peak resident), `size` (particles, elements or cells), work (steps times
    size), `unit` of the work, `key`: the scene key that sets the size, `hint`: what to change to
    make it smaller; `size_bound`: the size is an upper bound (a DEM feeder's particles, some of
    which leave), `work_bound`: the work is (the freeboard's march of at most max_steps)."""
    memory: float
    size: int
    size_unit: str
    work: float
    unit: str
    key: str
    hint: str
    size_bound: bool = False
    work_bound: bool = False
    settle_work: float = 0.0          # particle-steps of a burning bed's settling before it converts
    bed: "Estimate | None" = None     # a coupled scene's bed (its work beside the freeboard's)

    @property
    def seconds(self) -> float:
        return self.work * SECONDS_PER[self.unit] + self.settle_work * SECONDS_PER["particle-steps"]

    def describe(self) -> str:
        """'memory about 212 MB; 10,000 particles, 2e+08 particle-steps (about 10 s of stepping)'."""
        size = f"up to {self.size:,}" if self.size_bound else f"{self.size:,}"
        work = "at most" if self.size_bound or self.work_bound else "about"
        settle = f" after {self.settle_work:.2g} particle-steps of settling" if self.settle_work else ""
        own = (f"memory {'up to' if self.size_bound else 'about'} {format_bytes(self.memory)}; {size} "
               f"{self.size_unit}, {work} {self.work:.2g} {self.unit}{settle} ({work} "
               f"{format_seconds(self.seconds)} of stepping)")
        if self.bed is None:
            return own
        b = self.bed
        return own.replace(" of stepping)", " of the freeboard's stepping)") + (
            f"; the bed {'up to ' if b.size_bound else ''}{b.size:,} {b.size_unit}, {b.work:.2g} {b.unit} (about "
            f"{format_seconds(b.seconds)} of its stepping)")


def format_bytes(b: float) -> str:
    for unit, size in (("TB", 1024.0 ** 4), ("GB", 1024.0 ** 3), ("MB", MB)):
        if b >= size:
            return f"{b / size:.3g} {unit}"
    return f"{b / 1024.0:.3g} kB"


def format_seconds(s: float) -> str:
    if s < 120.0:
        return f"{s:.2g} s"
    if s < 7200.0:
        return f"{s / 60.0:.2g} min"
    return f"{s / 3600.0:.3g} h"


def machine_memory() -> float:
    """Bytes this process may use: the physical memory, or a cgroup's limit if lower."""
    total = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    for path in ("/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"):
        try:
            text = open(path).read().strip()
        except OSError:
            continue
        if text.isdigit():
            total = min(total, int(text))
    return float(total)


def estimate(scene, n_species: int = 0) -> Estimate:
    """The Estimate of a validated Scene (n_species: the freeboard mechanism's species count)."""
    if scene.coupling is not None:
        return _coupled(scene, n_species)
    if scene.freeboard is not None:
        return _freeboard(scene.freeboard, n_species)
    if scene.particle is not None:
        steps = scene.time.end / scene.time.dt
        return Estimate(BASE["particle"], 1, "particle", steps * scene.particle.shells, "shell-steps",
                        "time.dt", "a longer step")
    if scene.bed.model == "dem":
        return _dem(scene)
    return _continuum(scene)


def _dem(scene) -> Estimate:
    from ..bed.dem.materials import particle_mass, shortest_burning_contact_time, shortest_contact_time
    bed = scene.bed
    particles, pp, pw = bed.materials()
    d = [float(x) for x in particles.diameters]
    masses = [particle_mass(particles, x) for x in d]
    f = [float(x) for x in particles.fractions]
    p = [fi / mi for fi, mi in zip(f, masses)] if particles.fraction_basis == "mass" else f
    total = sum(p)
    p = [pi / total for pi in p]
    mean_mass = sum(pi * mi for pi, mi in zip(p, masses))
    mean_area = sum(pi * math.pi * x * x / 4.0 for pi, x in zip(p, d))
    ini = bed.initial
    if ini.shape == "lattice":
        n0, key, hint = ini.columns * ini.rows, "bed.initial.columns", "fewer lattice columns or rows"
    elif ini.shape == "bed":
        area = max(ini.region[1] - ini.region[0], 0.0) * ini.thickness if len(ini.region) == 2 else 0.0
        n0, key, hint = DEM_PACKING * area / mean_area, "bed.initial.thickness", "a thinner or shorter initial bed"
    else:
        n0, key, hint = 0, "bed.feeder.rate", "a lower feed rate or a shorter run"
    fd = bed.feeder
    feeding = max(0.0, min(scene.time.end, fd.stop) - fd.start) if fd.slice_rate > 0.0 else 0.0
    fed = fd.slice_rate * feeding / mean_mass
    if fed > n0:
        key, hint = "bed.feeder.rate", "a lower feed rate or a shorter run (time.end)"
    n = int(round(n0 + fed))
    dt = scene.time.dt or bed.dt_safety * shortest_contact_time(particles, pp, pw)
    if bed.conversion is not None:
        from ..bed.conversion.model import bed_shells
        c = bed.conversion
        shells = bed_shells(c, scene.fuel, sum(pi * x for pi, x in zip(p, d)) / c.coarse_grain)
        memory = BASE["burning"] + (DEM_BYTES_PER_PARTICLE + BURNING_BYTES_PER_PARTICLE
                                    + BURNING_BYTES_PER_SHELL * shells) * n
        settle = n * ini.settle / dt if ini.shape != "empty" else 0.0
        hint = f"{hint}, fewer shells (bed.conversion.shells) or a longer step (bed.conversion.dt)"
        if c.mechanics == "moving":                    # the mechanics at the burning bed's step dominate
            dt_burning = scene.time.dt or bed.dt_safety * shortest_burning_contact_time(particles, pp, pw, c)
            return Estimate(memory, n, "particles", n * scene.time.end / dt_burning, "particle-steps", key, hint,
                            size_bound=fed > 0.0, settle_work=settle)
        return Estimate(memory, n, "particles", n * shells * scene.time.end / c.dt, "particle-shell-steps",
                        key, hint, size_bound=fed > 0.0, settle_work=settle)      # settled, then frozen
    steps = scene.time.end / dt
    return Estimate(BASE["dem"] + DEM_BYTES_PER_PARTICLE * n, n, "particles", n * steps, "particle-steps", key, hint,
                    size_bound=fed > 0.0)


def _continuum(scene) -> Estimate:
    b = scene.bed
    n = b.nx * b.ny
    steps = scene.time.end / scene.time.dt
    return Estimate(BASE["continuum"] + CONTINUUM_BYTES_PER_ELEMENT * n, n, "elements", n * steps,
                    "element-steps", "bed.nx", "fewer elements (bed.nx, bed.ny)")


def _freeboard(fb, n_species) -> Estimate:
    f = fb.furnace
    if f.outline:
        from ..freeboard.mesh import outline_points, polygon_area
        points, _ = outline_points(f.length, [(v.x, v.y) for v in f.outline], [v.side for v in f.outline])
        cells = int(2.3 * abs(polygon_area(points)) / f.cell_size ** 2)      # gmsh: ~2.3 per cell_size^2
        key, hint = "freeboard.furnace.cell_size", "larger triangles (cell_size)"
    else:
        cells = f.nx * f.ny
        key, hint = "freeboard.furnace.nx", "a coarser mesh (nx, ny)"
    per_cell = FREEBOARD_BYTES_PER_CELL * (8.0 + n_species) / 15.0
    method = fb.radiation.method
    if method.startswith("S"):
        order = int(method[1:])
        per_cell += FREEBOARD_BYTES_PER_ORDINATE_CELL * order * (order + 2) / 2
    return Estimate(BASE["freeboard"] + per_cell * cells, cells, "cells", cells * fb.march.max_steps,
                    "cell-steps", key, hint, work_bound=True)


def _coupled(scene, n_species) -> Estimate:
    """A coupled scene in one process: the bed's memory and the freeboard's beyond the shared
    interpreter; the work bound: the freeboard's march (max_steps) once per coupling interval,
    and the bed's own (its estimate, beside)."""
    from dataclasses import replace
    fb = _freeboard(scene.freeboard, n_species)
    bed = _dem(scene) if scene.bed.model == "dem" else _continuum(scene)
    c = scene.coupling
    solves = 1 + int(round((scene.time.end - c.ignition) / c.interval))
    shared = BASE["dem" if scene.bed.model == "dem" and scene.bed.conversion is None else
                  "burning" if scene.bed.model == "dem" else "continuum"]        # the bed's own estimate's base
    return replace(fb, memory=fb.memory + bed.memory - shared, work=fb.work * solves, bed=bed)


def too_big(est: Estimate, limit: float | None = None):
    """(key, message) if the run would not fit in the machine's memory, else None."""
    limit = machine_memory() if limit is None else limit
    if est.memory <= limit:
        return None
    return est.key, (f"the run needs about {format_bytes(est.memory)} of memory ({est.size:,} {est.size_unit}), "
                     f"more than this machine's {format_bytes(limit)}: {est.hint}")
