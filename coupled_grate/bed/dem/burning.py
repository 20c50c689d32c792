"""Conversion on the DEM bed ([bed.conversion] with a [fuel]): every particle carries its fuel
state (bed/conversion/model.py), registered with the particle system so that it follows the
particles; the packed-bed step (bed/conversion/packed.py) takes the positions, radii and
neighbour lists of the DEM; radii and masses follow the conversion.

`mechanics = "frozen"` (a fixed bed, the pot): the bed settled in preparation stays where it is
while it converts; the particles shrink in place (their contacts loosen: the bed does not
re-settle as it shrinks — the conduction between them falls with their overlaps, and the
furnace's radiation reaches deeper through the gaps), and a particle burnt out to its ash leaves
the bed (counted as ash out: the thin ash layer over a burning pot, 0.5 % of a pellet's mass, is
not kept, nor its insulation). The conversion step is the model's step.

`mechanics = "moving"` (a grate): the DEM steps, and every `dt` of the conversion (a whole
number of DEM steps) the conversion steps once on the particles where they are (operator
splitting: the conversion sees the bed's geometry at its step's end). Fed particles enter with
the fuel's fresh state (`ConversionModel.fresh`); a particle burnt out stays in the bed as its ash
(its shells at the ash's density) until it leaves the box; whatever leaves the box (ash, or fuel
not burnt out) carries its mass, enthalpy and elements out (`balance`). The DEM's masses are the
conversion's, but never below `mass_floor` of the particle's initial mass: a burnt-out pellet keeps
0.5 % of its mass, and its contact time, pi sqrt(m / k_n), would need a DEM step 14 times shorter;
with the floor (0.1 by default) the step stays within 1/sqrt(0.1) = 3.2 times the fresh fuel's
(DemBed sets it so). The floor is mechanics only: what is burnt, released and balanced is the
conversion's true mass.

Coarse-graining (`coarse_grain` = g > 1; a plant-deep bed's particles would be too many to run
until steady): each DEM particle of radius R is a parcel of g^3 particles of radius R / g (the
conversion's), all in one state, as a continuum element is a packet of particles. The parcel's
mass is g^3 of its particles' (the same density), its heat, gas and holdings g^3 of each
particle's (PackedBed's weights). Of the furnace's power a surface parcel intercepts, each of its
particles takes 1 / g^3, and a share of its surface sees the furnace that is 1 / g of the parcel's:
the g^2 of its g^3 particles that face the sky (so the radiation temperature a particle meets is
the uncoarsened bed's); but the layer the furnace heats is a parcel deep, g particles: that, the
parcels' mixing (that of spheres g times larger) and the parcel's one state for its particles are
the approximation's errors (docs/validation.md measures them against the particles themselves).
The exchanges between parcels: bedheat.py's module docstring.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..conversion import kernels as K
from ..conversion.model import ConversionModel, bed_shells, fuel_mechanism
from ..conversion.bedheat import bed_exchange, sky_view
from ..conversion.packed import ELEMENTS, PackedBed, along_fronts, bed_balance, profile, summary_line
from .walls import wall_gap, wall_row

STATE = ("mw", "mf", "mc", "ma", "V", "T", "out", "released", "heat", "gas_enthalpy")


@njit(cache=True)
def list_pairs(n, x, y, r, start, nidx, walls, pi, pj, gap, wi, wgap):
    """The neighbour lists' entries as pairs: (pi, pj, gap [m]) of particles, (wi, wgap) of walls
    (gap < 0: overlapping); returns the counts (particle pairs, wall pairs)."""
    a = 0
    b = 0
    for i in range(n):
        for e in range(start[i], start[i + 1]):
            j = nidx[e]
            if j >= 0:
                pi[a], pj[a] = i, j
                gap[a] = math.sqrt((x[i] - x[j]) ** 2 + (y[i] - y[j]) ** 2) - r[i] - r[j]
                a += 1
            else:
                wi[b] = i
                wgap[b] = -wall_gap(x[i], y[i], r[i], wall_row(walls, -j - 1))[0]
                b += 1
    return a, b


class DemConversion:
    """system: the ParticleSystem (settled); section: BedConversionSection; fuel: FuelSection;
    box (x0, y0, x1, y1) [m]."""

    def __init__(self, system, section, fuel, box, d_fed=None):
        """d_fed [m]: the diameters the feeder brings (for the shells' choice of an empty bed)."""
        self.system, self.section = system, section
        self.moving = section.mechanics == "moving"
        self.solution, self.fuel = fuel_mechanism(fuel, section.mechanism)
        self.grain = section.coarse_grain
        self.w = self.grain ** 3                             # particles per DEM particle (a parcel)
        d = 2.0 * system.r
        d_mean = float(np.mean(d)) if d.size else float(np.mean(d_fed)) if d_fed is not None else 0.0
        self.shells = bed_shells(section, fuel, d_mean / self.grain)
        model = ConversionModel(fuel, self.solution, self.fuel, d / self.grain, section.temperature, self.shells,
                                section.pressure)
        for name in STATE:                                  # the model's arrays travel with the particles
            system.add_field(f"conv_{name}", getattr(model, name), np.zeros(getattr(model, name).shape[1:]))
        system.add_field("conv_m0", model.mass(), 0.0)      # a particle's initial mass (the mechanics' floor)
        self.model = model
        self.depth = section.depth or (d_mean or 0.01)
        self.bed = PackedBed(model, section, box[0], box[2], box[1], box[3], self.depth)
        self.bed.totals.update({f"{way}_{q}": 0.0 for way in ("fed", "out") for q in ("mass", "enthalpy") + ELEMENTS})
        self.bed.totals["out_unburnt"] = 0.0                # moisture, organic and char that left the box
        self._set_sizes(model.mass(), check_step=False)
        if self.moving:
            system.spawn, system.on_remove = self._spawn, self._leaving
        self.steps = 0
        self.initial = self.holdings()
        self.initial_formation = self.w * float(self.model.formation().sum())
        self.released_before = np.zeros(6)

    def _mechanical_mass(self, m):
        """The DEM's masses for the conversion's particles' m (n,) [kg]: their parcels' (w m), the
        floor of a moving bed below them."""
        return self.w * (np.maximum(m, self.section.mass_floor * self.system.conv_m0) if self.moving else m)

    def _set_sizes(self, m, check_step):
        self.system.set_sizes(0.5 * self.grain * self.model.diameter(), self._mechanical_mass(m), check_step=check_step)

    def _spawn(self, r):
        """The registered fields of fed DEM particles of radii r (k,) [m]: the fresh fuel (and the
        masses the DEM gives them); their holdings count as fed."""
        model, t, w = self.model, self.bed.totals, self.w
        state = model.fresh(2.0 * r / self.grain, self.section.temperature)
        m = model.mass(state)
        t["fed_mass"] += w * float(m.sum())
        t["fed_enthalpy"] += w * float(model.enthalpy(state).sum())
        t["fed_formation"] += w * float(model.formation(state).sum())
        for e, v in zip(ELEMENTS, model.elements(state).sum(axis=0)):
            t[f"fed_{e}"] += w * float(v)
        fields = {f"conv_{name}": value for name, value in state.items()}
        fields.update(conv_m0=m, m=w * m)
        return fields

    def _leaving(self, mask):
        """Particles of `mask` about to leave the system: what they hold goes out with them."""
        self._sync()
        m, t, w = self.model, self.bed.totals, self.w
        rows = {k: getattr(m, k)[mask] for k in ("mw", "mf", "mc", "ma", "T")}
        t["out_mass"] += w * float(m.mass(rows).sum())
        t["out_unburnt"] += w * float((rows["mw"] + rows["mf"] + rows["mc"]).sum())
        t["out_enthalpy"] += w * float(m.enthalpy(rows).sum())
        t["out_formation"] += w * float(m.formation(rows).sum())
        for e, v in zip(ELEMENTS, m.elements(rows).sum(axis=0)):
            t[f"out_{e}"] += w * float(v)
        self.released_before += w * m.released[mask].sum(axis=0)

    def _sync(self):
        s, m = self.system, self.model
        for name in STATE:
            setattr(m, name, getattr(s, f"conv_{name}"))
        m.env = np.zeros((s.n, K.N_ENV)) if m.env.shape[0] != s.n else m.env

    def holdings(self):
        """(mass [kg], enthalpy [J], elements (4,) [kmol]) the particles hold."""
        self._sync()
        m, w = self.model, self.w
        return w * float(m.mass().sum()), w * float(m.enthalpy().sum()), w * m.elements().sum(axis=0)

    def released(self):
        """kmol of each exchange species the bed's particles released over the run (O2 < 0),
        those that have left included."""
        return self.w * self.model.released.sum(axis=0) + self.released_before

    def pairs(self):
        s = self.system
        c = int(s.start[s.n])
        pi, pj, gap = np.zeros(c, np.int64), np.zeros(c, np.int64), np.zeros(c)
        wi, wgap = np.zeros(c, np.int64), np.zeros(c)
        a, b = list_pairs(s.n, s.x, s.y, s.r, s.start, s.nidx, s.walls, pi, pj, gap, wi, wgap)
        return (pi[:a], pj[:a], gap[:a]), (wi[:b], wgap[:b])

    def step(self, dt):
        """One conversion step of dt [s]; the particles' radii and masses follow."""
        s = self.system
        self._sync()
        pairs, walls = self.pairs()
        m, g = self.model, self.bed.gas
        seen = np.zeros(m.n)
        if m.n:                                              # (an empty bed: the air passes through)
            sky_view(s.x, s.y, s.r, g.x0, g.x1, 0.05 * float(np.median(s.r)), seen)
        sky = 0.25 * seen / s.r                              # the share of the surface seeing the furnace
        power = profile(self.bed.flux, s.x) * seen * self.depth
        col, cell = g.locate(s.x, s.y)
        w, grain = self.w, self.grain

        def exchange(T, k, C):                               # (a parcel's: its particles' times w)
            q, q_wall = np.zeros(m.n), np.zeros(m.n)
            bed_exchange(pairs[0], pairs[1], pairs[2], walls[0], walls[1], s.r, T, k, np.full(m.n, m.par[K.EPS]),
                         sky, self.bed.k_wall, self.bed.T_wall, w * C, dt, q, q_wall, grain)
            return q / w, q_wall / w
        self.bed.step(dt, col, cell, power / w, sky / grain, exchange, None if w == 1.0 else np.full(m.n, w))
        m = self.model
        ash = (m.mw + m.mf + m.mc).sum(axis=1) == 0.0
        if ash.any() and not self.moving:                    # burnt out in a fixed bed: its ash leaves
            t = self.bed.totals
            t["ash_mass"] += w * float(m.mass()[ash].sum())
            t["ash_enthalpy"] += w * float(m.enthalpy()[ash].sum())
            self.released_before += w * m.released[ash].sum(axis=0)
            s.remove(ash, check_step=False)
            self._sync()
            m = self.model
        r_new = 0.5 * grain * m.diameter()
        if np.any(np.abs(r_new - s.r) > 0.005 * s.r):       # a list rebuild when any radius moved by 0.5 %
            self._set_sizes(m.mass(), check_step=self.moving)
        else:
            s.m[:] = self._mechanical_mass(m.mass())
            s.inertia[:] = (0.4 if s.shape == "sphere" else 0.5) * s.m * s.r ** 2
        self.steps += 1

    # ---------------------------------------------------------------- results
    def balance(self) -> dict:
        """The bed's balances over the run, all through the gas (packed.bed_balance)."""
        self._sync()
        return bed_balance(self.bed.totals, self.holdings(), self.initial, self.fuel,
                           (self.initial_formation, self.w * float(self.model.formation().sum())))

    def summary(self) -> str:
        """One line for the end of a run: what came in, what the bed holds, what left (gas, ash,
        fuel not burnt out: a grate too short or a feed too high for its air), the balances."""
        return summary_line(self.balance(), self.initial[0])

    def outputs(self, balance=None) -> dict:
        """The burning bed's records; `balance`: its balance() if at hand."""
        self._sync()
        m, g = self.model, self.bed.gas
        T_hot = m.T.max(axis=1)
        burning = T_hot >= self.section.front_temperature
        b = balance if balance is not None else self.balance()
        top = self.bed_to_gas()
        w = self.w
        return {"moisture_mass": w * m.mw.sum(), "organic_mass": w * m.mf.sum(), "char_mass": w * m.mc.sum(),
                "ash_mass": w * m.ma.sum(), "T_max": float(T_hot.max()) if m.n else 0.0,
                "front_height": float(self.system.y[burning].min()) if burning.any() else -1.0,
                "gas_T": g.T_cell.copy(), "gas_O2": g.Y_cell[:, :, self.bed.species.index("O2")].copy(),
                "gas_mass_flux": top.mass_flux, "gas_T_out": top.T_gas, "gas_Y_out": top.Y,
                "surface_T": top.T_surface,
                "heat_furnace": b["furnace"], "heat_released": b["heat_released"], "unburnt_out": b["unburnt_out"],
                "balance_mass": b["mass"],
                "balance_energy": b["energy"],
                "balance_elements": b["elements"]}

    def along(self, edges) -> dict:
        """The bed along x in the bins of `edges` (m+1,) [m]: the mass of moisture, organic fuel,
        char and ash per bin [kg] (where the fuel dries, pyrolyses and burns out along a grate),
        and the mass-weighted mean particle temperature [K] (0 where empty); the fronts along x
        [m]: x_dried, x_pyrolysed, x_burnt, the downstream edge of the last bin whose solid still
        holds packed.FRONT_SHARE of moisture, organic fuel or char (-1: none anywhere)."""
        self._sync()
        m, s = self.model, self.system
        k = np.clip(np.searchsorted(edges, s.x, side="right") - 1, 0, len(edges) - 2)
        out = {}
        for name, a in (("moisture", m.mw), ("organic", m.mf), ("char", m.mc), ("ash", m.ma)):
            out[f"along_{name}"] = self.w * np.bincount(k, a.sum(axis=1), minlength=len(edges) - 1)
        shell = m.mw + m.mf + m.mc + m.ma
        held = np.bincount(k, shell.sum(axis=1), minlength=len(edges) - 1)
        heat = np.bincount(k, (m.T * shell).sum(axis=1), minlength=len(edges) - 1)
        out["along_T"] = np.where(held > 0.0, heat / np.maximum(held, 1e-300), 0.0)
        out.update(along_fronts(out, edges))
        return out

    def particles(self) -> dict:
        self._sync()
        m = self.model
        total = np.maximum(m.mass(), 1e-300)
        return {"T_surface": np.where(m.out[:, K.OUT_T_SURF] > 0.0, m.out[:, K.OUT_T_SURF], m.T[:, -1]),
                "T_centre": m.T[:, 0].copy(), "moisture_fraction": m.mw.sum(axis=1) / total,
                "organic_fraction": m.mf.sum(axis=1) / total, "char_fraction": m.mc.sum(axis=1) / total}

    def grid_description(self) -> dict:
        """The gas columns' cell edges [m] and the front's temperature [K], for the run file."""
        g = self.bed.gas
        return {"gas_x_edges": g.edges.copy(), "gas_y_edges": g.y_floor + g.dz * np.arange(g.nz + 1),
                "attrs": dict(front_temperature=self.section.front_temperature, depth=self.depth,
                              coarse_grain=self.grain)}

    def bed_to_gas(self):
        """The gas leaving the bed's top per gas column (coupling.exchange.BedToGas): each column's
        surface temperature from its exposed particles' surfaces (the T whose sigma T^4 is their
        mean, weighted by the width each intercepts); its height the highest particle top."""
        s, g = self.system, self.bed.gas
        T_surface = self.particles()["T_surface"]
        col, _ = g.locate(s.x, s.y)
        seen = np.zeros(s.n)
        if s.n:
            sky_view(s.x, s.y, s.r, g.x0, g.x1, 0.05 * float(np.median(s.r)), seen)
        T_s, height = np.full(g.ncol, np.nan), np.zeros(g.ncol)
        for c in range(g.ncol):
            mine = (col == c) & (seen > 0.0)
            if mine.any():                                   # sigma T^4 weighted by what each intercepts
                T_s[c] = float(T_surface[mine] ** 4 @ seen[mine] / seen[mine].sum()) ** 0.25
            mine = col == c
            if mine.any():
                height[c] = float(np.max(s.y[mine] + s.r[mine])) - g.y_floor
        return self.bed.bed_to_gas(T_s, height)

    def apply(self, flux) -> None:
        """The furnace's radiation from now on (coupling.exchange.GasToBed): q_rad_in [W/m2] per
        segment in place of the scene's profile; its segments must cover the bed."""
        x0, x1 = self.bed.gas.x0, self.bed.gas.x1
        edges = flux.x_edges
        if edges[0] > x0 + 1e-12 or edges[-1] < x1 - 1e-12:
            raise ValueError(f"GasToBed: its segments span x {edges[0]:.4g}..{edges[-1]:.4g} m, the bed "
                             f"{x0:.4g}..{x1:.4g} m: they must cover it")
        self.bed.flux = [(float(e), float(q)) for e, q in zip(edges[1:], flux.q_rad_in)]

    def state(self) -> dict:
        g, t = self.bed.gas, self.bed.totals
        st = {"gas_T": g.T_cell.copy(), "gas_Y": g.Y_cell.copy(), "gas_G": g.G_cell.copy(),
              "flux": np.array(self.bed.flux, float).reshape(-1, 2),
              "released_before": self.released_before.copy(),
              "totals": np.array([t[k] for k in sorted(t)]), "steps": np.int64(self.steps),
              "emission": np.zeros(0) if self.bed.emission is None else self.bed.emission.copy(),
              "initial": np.concatenate([[self.initial[0], self.initial[1]], self.initial[2]]),
              "initial_formation": np.float64(self.initial_formation)}
        return st

    def restore(self, st: dict) -> None:
        g, t = self.bed.gas, self.bed.totals
        g.T_cell[...], g.Y_cell[...], g.G_cell[...] = st["gas_T"], st["gas_Y"], st["gas_G"]
        self.bed.flux = [(float(e), float(q)) for e, q in np.asarray(st["flux"]).reshape(-1, 2)]
        if len(st["totals"]) != len(t):
            raise ValueError(f"the checkpoint's burning bed keeps {len(st['totals'])} totals, this version "
                             f"{len(t)}: it was written by another version; start the run afresh")
        for k, v in zip(sorted(t), st["totals"]):
            t[k] = float(v)
        self.steps = int(st["steps"])
        emission = np.asarray(st.get("emission", np.zeros(0)), float)
        self.bed.emission = emission.copy() if emission.size else None
        self.released_before = np.array(st["released_before"])
        ini = np.asarray(st["initial"])
        self.initial = (float(ini[0]), float(ini[1]), ini[2:].copy())
        self.initial_formation = float(st["initial_formation"])
        self.bed.props = self.bed._cell_properties()
        self._sync()
