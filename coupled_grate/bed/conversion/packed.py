"""A packed bed of converting particles: the conversion step of all of them (model.py) with the heat
between them, their walls and the furnace above and the gas rising through them (bedgas.py), for
either bed model: the caller says where each particle is (its gas cell), what of the furnace it
sees and what it exchanges with its neighbours and walls (the DEM: its particles and contacts,
bedheat.py; the continuum bed: its elements as packets of particles, continuum/burning.py).

One step of dt [s] (`step`), operator-split:
1. exposure to the furnace (Eq. 3-6), the gas's pre-march (its cells' temperature, O2 and vapour
   against the particles, implicitly) and each particle's environment from its cell;
2. the exchanges between particles and with walls at the step's start temperatures (contact
   conduction, radiation between neighbours; Eq. 3-1 to 3-5): each particle's external heat
   q_ext [W];
3. the particles' conversion step (kernels.py), convection with their cells' gas in it, implicitly;
4. the gas's post-march with what the particles exchanged and its response (below): the gas
   leaving the bed's top.
The internal exchanges are antisymmetric (they sum to zero over the bed), the gas takes exactly
what the particles give; so the bed's balances close with: air and furnace radiation in, gas out,
wall conduction, and the change of what the bed holds (`balance`).

Stability: the exchanges between particles and with walls are explicit but limited so that no
particle overshoots at any step (bedheat.py); convection, the furnace's radiation and the
conduction inside each particle are implicit in the particle's step, against the gas its cell had
in the pre-march (marched on the particles' state at the step's start, in its exact enthalpy,
with the O2 and vapour it will exchange). What the step changed (the particles heating, their
pyrolysis and char gases) the post-march meets by the gas's response: each particle takes
beta (T - T0) more heat (beta = C (1 - exp(-h A dt / C)), its outer layer's exact response to a
gas that is T - T0 hotter), and the cell's temperature T balances that exactly. Without it a weak
air flow (its heat capacity flow small against its particles' films) took the particles' whole
change over the step, and its temperature left the range of its inlet and its particles by
hundreds of kelvin (tests/integration/test_fixed_bed.py); with it that range holds. The step's
error is first order; benchmarks/fixed_bed_pot.py measures it.
"""
from __future__ import annotations

import math

import numpy as np

from . import kernels as K
from .bedgas import GasColumns, collect_cells, prepare_cells
from .bedheat import SIGMA
from .transfer import film_groups


ELEMENTS = ("C", "H", "O", "N")


def profile(segments, x):
    """The values at x (array) [m] of a profile given as (x_end, value) pairs along the grate (the
    last value beyond the last end)."""
    ends = np.array([e for e, _ in segments])
    values = np.array([v for _, v in segments])
    return values[np.minimum(np.searchsorted(ends, np.asarray(x, float), side="left"), len(values) - 1)]


FRONT_SHARE = 0.01                  # a bin whose solid holds 1 % moisture (organic, char) is not dried (...)


def along_fronts(along, edges):
    """The fronts along x [m] from the bed's masses per bin along the grate (along_moisture,
    _organic, _char, _ash [kg] over the bins of `edges`): x_dried, x_pyrolysed, x_burnt, the
    downstream edge of the last bin whose solid still holds FRONT_SHARE of moisture, organic fuel
    or char (-1: none anywhere)."""
    held = sum(along[f"along_{n}"] for n in ("moisture", "organic", "char", "ash"))
    out = {}
    for name, part in (("dried", "moisture"), ("pyrolysed", "organic"), ("burnt", "char")):
        still = np.flatnonzero(along[f"along_{part}"] >= FRONT_SHARE * np.maximum(held, 1e-300))
        out[f"x_{name}"] = float(edges[still[-1] + 1]) if still.size else -1.0
    return out


def bed_balance(t, holdings, initial, fuel, formation) -> dict:
    """A burning bed's balances over the run, all through the gas, from its totals `t`, what it
    holds now and held at the start ((mass [kg], enthalpy [J], elements (4,) [kmol]) each), its
    Fuel and its formation enthalpies (initial, held) [J]: mass (solid + fed + air in = solid + gas
    out + solid out: ash, and what left the box or the grate), each element C, H, O, N likewise,
    energy (formation enthalpies included, the furnace's radiation and the walls' conduction in);
    residuals relative to what came in (mass, elements) and to the heating value of the solid in
    (energy); with the heat released in the bed and the flows."""
    (mass, H, E), (m0, H0, E0) = holdings, initial
    solid_in = m0 + t["fed_mass"]
    mass_res = (solid_in + t["air_mass"] - mass - t["gas_mass"] - t["ash_mass"] - t["out_mass"]) / (
        solid_in + t["air_mass"])
    energy = (H0 + t["fed_enthalpy"] + t["air_enthalpy"] + t["furnace"] + t["walls"] - H - t["gas_enthalpy"]
              - t["ash_enthalpy"] - t["out_enthalpy"])
    scale = fuel.lhv_dry * solid_in * (1.0 - fuel.moisture)
    air = np.array([t[f"air_{e}"] + t[f"fed_{e}"] for e in ELEMENTS])
    gas = np.array([t[f"gas_{e}"] + t[f"out_{e}"] for e in ELEMENTS])
    return {"mass": mass_res, "energy": energy / max(scale, 1e-300),
            "elements": (E0 + air - E - gas) / np.maximum(E0 + air, 1e-300), "solid": mass,
            "heat_released": heat_released(t, *formation),
            "fed": t["fed_mass"], "solid_out": t["out_mass"] + t["ash_mass"], "unburnt_out": t["out_unburnt"],
            "gas_out": t["gas_mass"], "air_in": t["air_mass"], "furnace": t["furnace"], "walls": t["walls"]}


def heat_released(totals, initial, held) -> float:
    """The heat [J] the bed's reactions released over the run: the formation enthalpy that came in
    (the initial solid's, `initial`, the fed solid's and the air's) less what is held (`held`) and
    what left (the gas's and the solid's), all at 298.15 K (ConversionModel.formation)."""
    t = totals
    return initial + t["fed_formation"] + t["air_formation"] - held - t["gas_formation"] - t["out_formation"]


def summary_line(b, initial) -> str:
    """The end-of-run line of a burning bed from its balance() `b` and its initial solid [kg]: what
    came in, what the bed holds, what left (gas, ash, fuel not burnt out: a grate too short or a
    feed too high for its air), the balances."""
    fed = initial + b["fed"]
    unburnt = b["unburnt_out"]
    return (f"solid in {fed:.4g} kg (initial and fed), in the bed {b['solid']:.4g} kg; out: gas "
            f"{b['gas_out'] - b['air_in']:.4g} kg net of the air, solid {b['solid_out']:.4g} kg, of which not "
            f"burnt out {unburnt:.4g} kg ({100.0 * unburnt / max(fed, 1e-300):.2g} % of the solid in); heat released "
            f"in the bed {b['heat_released'] / 1e6:.4g} MJ; balances "
            f"mass {b['mass']:.1e}, energy {b['energy']:.1e}, elements {np.abs(b['elements']).max():.1e}")


class PackedBed:
    """model: ConversionModel of the bed's particles; x0, x1 [m]: the bed's extent along x; y_floor
    [m]: the grate's height; height [m]: the domain's; section: [bed.conversion]; depth [m]: the
    slice's thickness; mechanism species and Transport for the gas; columns, cell [m], layers: the gas
    columns, the cells' height and their number (None: the section's, and as many as fill the height)."""

    def __init__(self, model, section, x0, x1, y_floor, height, depth, columns=None, cell=None, layers=None):
        from ...chemistry.properties import Transport
        from ...chemistry.thermo import nasa_table
        from ...freeboard.inputs import composition
        self.model, self.section, self.depth = model, section, depth
        sol = model.solution
        self.W = np.asarray(sol.molecular_weights, float)
        self.nasa = np.ascontiguousarray(nasa_table(sol))
        self.species = list(sol.species_names)
        self.transport = Transport(sol)
        air = []
        for i, z in enumerate(section.air):
            X = composition(z.mole_fractions, self.species, f"bed.conversion.air[{i}].mole_fractions")
            sol.TPX = z.T, section.pressure, X
            air.append((z.x_end, z.mass_flux, z.T, sol.Y.copy()))
        dz = cell or section.gas_cell
        nz = layers or max(1, int(math.ceil((height - y_floor) / dz)))
        self.gas = GasColumns(x0, x1, columns or section.columns, y_floor, dz, nz, depth, self.species, self.W,
                              self.nasa, air, section.pressure)
        self.flux = [(f.x_end, f.q) for f in section.flux]
        self.k_wall = 1.0
        self.T_wall = section.wall_temperature
        self.props = self._cell_properties()
        self.emission = None                 # [W] per column: what its exposed particles emitted in the last step
        self.grate_heat = np.zeros(self.gas.ncol)   # [W] per column: the furnace's flux the grate gave the air
        self.totals = {"furnace": 0.0, "walls": 0.0, "air_mass": 0.0, "air_enthalpy": 0.0, "gas_mass": 0.0,
                       "gas_enthalpy": 0.0, "ash_mass": 0.0, "ash_enthalpy": 0.0}
        self.totals.update({f"{way}_{e}": 0.0 for way in ("air", "gas") for e in ELEMENTS})
        self.atoms = np.array([[sol.n_atoms(k, e) for e in ELEMENTS] for k in self.species]) / self.W[:, None]
        import cantera as ct
        sol.TP = 298.15, ct.one_atm
        self.hf = np.asarray(sol.partial_molar_enthalpies, float) / self.W     # J/kg at 298.15 K
        self.totals.update(air_formation=0.0, gas_formation=0.0, fed_formation=0.0, out_formation=0.0, o2_taken=0.0)

    # ---------------------------------------------------------------- the gas cells' properties
    def _cell_properties(self):
        """(rho, mu, k, Pr^1/3, Sc^1/3 of O2, H2O, CO2, D of O2, H2O, CO2) per cell (ncol, nz), at the
        cells' last state (mixture-averaged)."""
        g = self.gas
        T = g.T_cell.ravel()
        Y = g.Y_cell.reshape(-1, len(self.species))
        X = Y / self.W
        X = np.maximum(X / X.sum(axis=1, keepdims=True), 1e-12)
        X /= X.sum(axis=1, keepdims=True)
        mu, lam, D = self.transport.mixture(T, np.full(T.size, g.P), X)
        from ...chemistry.thermo import mixture_thermo
        cp, h = np.empty(T.size), np.empty(T.size)
        mixture_thermo(self.nasa, self.W, T.copy(), np.ascontiguousarray(Y), cp, h)
        rho = g.P * (X @ self.W) / (8314.46261815324 * T)
        k = [self.species.index(s) for s in ("O2", "H2O", "CO2")]
        groups = film_groups(rho, mu, lam, cp, D[:, k[0]], D[:, k[1]], D[:, k[2]])
        shape = g.T_cell.shape
        return {"rho": rho.reshape(shape), "mu": mu.reshape(shape), "k": lam.reshape(shape),
                "groups": [x.reshape(shape) for x in groups], "D": [D[:, j].reshape(shape) for j in k],
                "Y": g.Y_cell.copy()}

    # ---------------------------------------------------------------- one step
    def step(self, dt, col, cell, power, sky, exchange, weight=None):
        """Advance the bed dt [s]. Per particle (n,): its gas column and cell (`col`, `cell`), the
        furnace's power it intercepts [W] and the share of its surface that sees the furnace (`sky`);
        `exchange(T_out, k_out, C_out)` -> (q, q_wall) [W]: what each receives from its neighbours
        and from the walls over the step (its outer shell's temperature [K], conductivity
        [W/(m K)] and capacity [J/K] given). `weight` (n,): the particles each one stands for (a
        continuum element's packet; None: 1), in what the gas exchanges with them."""
        m, g, p = self.model, self.gas, self.props
        k_out, C_out = np.zeros(m.n), np.zeros(m.n)
        K.outer_shell(m.mw, m.mf, m.mc, m.ma, m.T, m.par, k_out, C_out)
        w = np.ones(m.n) if weight is None else weight
        exposed = np.flatnonzero(sky > 0.0)
        e = m.env
        e[:, K.ENV_RHO], e[:, K.ENV_MU], e[:, K.ENV_K] = p["rho"][col, cell], p["mu"][col, cell], p["k"][col, cell]
        e[:, K.ENV_PR3], e[:, K.ENV_SC3_O2], e[:, K.ENV_SC3_H2O], e[:, K.ENV_SC3_CO2] = (gr[col, cell] for gr in p["groups"])
        e[:, K.ENV_DO2], e[:, K.ENV_DH2O], e[:, K.ENV_DCO2] = (D[col, cell] for D in p["D"])
        width = np.diff(g.edges)[col]
        e[:, K.ENV_U] = g.G_cell[col, cell] / (p["rho"][col, cell] * width * self.depth)
        e[:, K.ENV_H], e[:, K.ENV_TFIX] = 0.0, 0.0
        e[:, K.ENV_TRAD], e[:, K.ENV_FRAD] = 0.0, 1.0
        r = 0.5 * m.diameter()
        e[exposed, K.ENV_FRAD] = sky[exposed]                # the furnace: its power as a radiation temperature
        e[exposed, K.ENV_TRAD] = np.where(power[exposed] > 0.0, (np.maximum(power[exposed], 0.0) / (
            SIGMA * sky[exposed] * 4.0 * math.pi * r[exposed] ** 2)) ** 0.25, 1e-3)   # (a cold furnace: 1e-3 K)
        hA = np.zeros(m.n)
        K.film_heat(m.V, e, hA)
        Gc = np.zeros((m.n, 2))
        K.o2_conductances(m.mc, m.V, m.T, e, m.par, Gc)
        T_surf = np.where(m.out[:, K.OUT_T_SURF] > 0.0, m.out[:, K.OUT_T_SURF], m.T[:, -1])
        if m.S == 1:                                         # a wet lumped particle past boiling exchanges at
            wet = m.mw[:, 0] > 0.0                           # T_b (kernels.py; a thick one's surface, behind
            T_surf[wet] = np.minimum(T_surf[wet], m.par[K.T_BOIL])   # its film, may be hotter than its node)
        Gw = np.zeros((m.n, 2))
        K.h2o_conductances(m.mw, m.V, m.T, e, m.par, dt, Gw)
        C_H2O = np.zeros_like(g.C_O2)
        T_in = self._air_over_the_grate(col, exposed, w, power)
        prepare_cells(col, cell, g.ncol, g.nz, g.G_in, g.Y_in, T_in, g.P, self.W, self.nasa, g.idx, w * hA, T_surf,
                      np.ascontiguousarray(m.T[:, -1]), np.ascontiguousarray(w * Gc[:, 0]),
                      np.ascontiguousarray(w * Gw[:, 0]), np.ascontiguousarray(Gw[:, 1]), g.T_cell, g.C_O2, C_H2O)
        e[:, K.ENV_TG] = g.T_cell[col, cell]
        q, q_wall = exchange(np.ascontiguousarray(m.T[:, -1]), k_out, C_out)
        e[:, K.ENV_QEXT] = q + q_wall
        e[:, K.ENV_CO2_O2] = g.C_O2[col, cell]
        e[:, K.ENV_C_H2O] = C_H2O[col, cell]
        c_tot = g.P / (8314.46261815324 * e[:, K.ENV_TG])
        Y = p["Y"][col, cell]
        X = Y / self.W
        X /= X.sum(axis=1, keepdims=True)
        e[:, K.ENV_C_CO2] = c_tot * X[:, self.species.index("CO2")]
        boiling = (m.mw[:, -1] > 0.0) & (m.T[:, -1] >= m.par[K.T_BOIL] * (1.0 - 1e-12))
        beta = np.where(boiling, 0.0, C_out * -np.expm1(-hA * dt / C_out))   # dq/dT_gas of the step [J/K]
        out = m.advance(dt)
        self.totals["furnace"] += float(w[exposed] @ out[exposed, K.OUT_Q_RAD]) + self.grate_heat.sum() * dt
        emitted = w[exposed] * (m.par[K.EPS] * power[exposed] * dt - out[exposed, K.OUT_Q_RAD])   # [J]: absorbed less net
        self.emission = np.bincount(col[exposed], emitted, minlength=g.ncol) / dt
        self.totals["o2_taken"] -= float(w @ out[:, K.OUT_KMOL])               # kmol of O2 the char took
        self.totals["walls"] += float(w @ q_wall * dt)
        status = np.zeros(3, np.int64)
        excess = np.zeros((g.ncol, g.nz))
        T_pre = g.T_cell.copy()
        collect_cells(col, cell, g.ncol, g.nz, dt, g.G_in, g.Y_in, T_in, g.P, self.W, self.nasa, g.idx,
                      np.ascontiguousarray(w[:, None] * out[:, K.OUT_KMOL:K.OUT_KMOL + 6]),
                      np.ascontiguousarray(w * out[:, K.OUT_H_GAS]), np.ascontiguousarray(w * out[:, K.OUT_Q_CONV]),
                      w * beta, g.G_cell, g.Y_cell, g.T_cell, excess, status)
        if status[0]:
            from ...core.diagnostics import NumericalFailure
            c, z = int(status[1]), int(status[2])
            raise NumericalFailure(
                f"bed gas: the cell of column {c} at {g.y_floor + z * g.dz:.3g}-{g.y_floor + (z + 1) * g.dz:.3g} m "
                f"took more heat from its particles in a step than its flow ({g.G_cell[c, z]:.3g} kg/s) can hold: its "
                "heat capacity flow is small against their films' (the gas is marched on the particles' state at "
                "the step's start); more primary air (bed.conversion.air) or a shorter bed.conversion.dt")
        dq = beta * (g.T_cell - T_pre)[col, cell]              # the gas's response, which the particles take
        if excess.any():                                     # and what a trickle could not hold, by films
            film = np.zeros((g.ncol, g.nz))
            np.add.at(film, (col, cell), w * hA)
            share = np.where(film[col, cell] > 0.0, hA / np.maximum(film[col, cell], 1e-300), 0.0)
            lost = excess * dt * (film <= 0.0)
            if np.any(lost != 0.0):
                from ...core.diagnostics import NumericalFailure
                raise NumericalFailure("bed gas: a cell with no particles and no air took heat it cannot hold")
            dq += excess[col, cell] * dt * share
        K.take_heat(m.mw, m.mf, m.mc, m.ma, m.V, m.T, m.par, dq, out)
        m.check(dt)
        m.heat[:, 0] += dq
        self.totals["air_mass"] += float(g.G_in.sum() * dt)
        self.totals["air_enthalpy"] += g.inflow_enthalpy() * dt
        top = g.G_cell[:, -1]
        from ...chemistry.thermo import mixture_thermo
        cp, h = np.empty(g.ncol), np.empty(g.ncol)
        mixture_thermo(self.nasa, self.W, g.T_cell[:, -1].copy(), np.ascontiguousarray(g.Y_cell[:, -1]), cp, h)
        self.totals["gas_mass"] += float(top.sum() * dt)
        self.totals["gas_enthalpy"] += float(top @ h * dt)
        self.totals["gas_formation"] += float(top @ (g.Y_cell[:, -1] @ self.hf) * dt)
        self.totals["air_formation"] += float(g.G_in @ (g.Y_in @ self.hf) * dt)
        for j, el in enumerate(ELEMENTS):                    # kmol of each element in and out
            self.totals[f"air_{el}"] += float(g.G_in @ (g.Y_in @ self.atoms[:, j]) * dt)
            self.totals[f"gas_{el}"] += float(top @ (g.Y_cell[:, -1] @ self.atoms[:, j]) * dt)
        self.props = self._cell_properties()

    def _air_over_the_grate(self, col, exposed, w, power):
        """The primary air's temperature per column as it leaves the grate into the bed [K]: the
        furnace's flux that no particle intercepts (a thin or empty layer) falls on the grate,
        which absorbs eps of it (the bed's gray plane, as the freeboard sees it; the rest is
        reflected) and gives it to the air passing through: G (h(T_in') - h(T_in)) = eps (q A -
        intercepted) per column (`grate_heat` [W]); a column without air keeps none (the radiation
        passes onto nothing there, as before: what a freeboard sends it, the coupled balances show)."""
        from ...chemistry.thermo import mixture_temperature, mixture_thermo
        g = self.gas
        area = np.diff(g.edges) * self.depth
        q = profile(self.flux, 0.5 * (g.edges[1:] + g.edges[:-1]))
        intercepted = np.bincount(col[exposed], w[exposed] * power[exposed], minlength=g.ncol)
        aired = g.G_in > 0.0
        self.grate_heat = np.where(aired, self.model.par[K.EPS] * np.maximum(q * area - intercepted, 0.0), 0.0)
        if not np.any(self.grate_heat > 0.0):
            return g.T_in
        cp, h = np.empty(g.ncol), np.empty(g.ncol)
        mixture_thermo(self.nasa, self.W, g.T_in.copy(), g.Y_in.copy(), cp, h)
        h[aired] += self.grate_heat[aired] / g.G_in[aired]
        T = g.T_in.copy()
        if mixture_temperature(self.nasa, self.W, h, np.ascontiguousarray(g.Y_in), T):
            raise ValueError("bed gas: no temperature for the primary air heated by the grate")
        return T

    def radiating_temperature(self):
        """(ncol,) [K] per column: the T of a gray plane of the particles' emissivity over the
        column that emits what its exposed particles emitted to the furnace in the last step
        (eps sigma T^4 (width x depth) = their emission: what they absorbed, eps times the power
        they intercepted, less their net gain), so that a freeboard treating the bed as such a
        plane exchanges with it what the bed itself does; NaN where none emitted (before the
        first step, an empty column). The particles emit from their exposed upper halves, pi/2
        of the area they intercept for a full surface layer, so a layer at T radiates as a plane
        at (pi/2)^(1/4) T = 1.12 T."""
        if self.emission is None:
            return np.full(self.gas.ncol, np.nan)
        area = np.diff(self.gas.edges) * self.depth
        flux = self.emission / (self.model.par[K.EPS] * SIGMA * area)
        return np.where(flux > 0.0, np.maximum(flux, 1e-300) ** 0.25, np.nan)

    def bed_to_gas(self, T_surface, height):
        """The gas leaving the bed's top per column, as coupling.exchange.BedToGas: the top cells'
        mass flux [kg/(m2 s)], Y and T; each column's surface temperature: its radiating
        temperature (radiating_temperature), or before the bed has stepped `T_surface` [K] (its
        exposed particles', NaN where none), or else the gas's; the bed's height there above the
        grate [m] (ncol,), as the bed model sees them."""
        from ...coupling.exchange import BedToGas
        g = self.gas
        width = np.diff(g.edges)
        T_s = self.radiating_temperature()
        T_s = np.where(np.isfinite(T_s), T_s, T_surface)
        T_s = np.where(np.isfinite(T_s), T_s, g.T_cell[:, -1])
        Y = g.Y_cell[:, -1]
        return BedToGas(x_edges=g.edges.copy(), mass_flux=g.G_cell[:, -1] / (width * self.depth),
                        species=tuple(self.species), Y=Y / Y.sum(axis=1, keepdims=True), T_gas=g.T_cell[:, -1].copy(),
                        T_surface=T_s, surface_height=np.asarray(height, float).copy())
