"""The coupled bed-furnace loop on a tiny lab rig (continuum bed 20 x 10, freeboard 5 x 10, five
exchange segments, 30 s intervals after a 120 s igniter):
- the coupled system's mass balance and the exchange's gas close to round-off (the bed's gas is
  averaged after every conversion step, the remap and the flows are conservative); the elements
  to the freeboard's march tolerance; the energy to the one term the two sides disagree on, the
  radiation (what the bed absorbed against what the freeboard sent it: the lagged scheme's bed
  absorbs the previous interval's flux);
- a run restarted from its checkpoint ends bit for bit like the one that was not stopped, and
  the exchange through files gives the same records as in memory, as does the freeboard solved
  in a worker process; a worker killed mid-run stops the run at once, back at its last complete
  exchange, from which a new worker continues it to the same end;
- the iterated scheme converges in an interval, and its converged exchange does not depend on
  the flux's under-relaxation beyond the tolerance's reach; asked for a tolerance below the
  freeboard march's floor, it stops saying so."""
from __future__ import annotations

import numpy as np
import pytest

from coupled_grate.output.checkpoint import Checkpointer, load_checkpoint
from coupled_grate.scene.build import build_coupled
from tests.conftest import scene

TINY = dict(freeboard__furnace__nx=5, freeboard__furnace__ny=10, freeboard__march__dt=0.1,
            freeboard__march__tolerance=1e-3, bed__continuum__nx=20, bed__continuum__ny=10,
            coupling__segments=5, coupling__ignition=120.0, coupling__interval=30.0, time__end=210.0)


def tiny(**changes):
    return build_coupled(scene("lab_pellet_grate_coupled", **{**TINY, **changes}))


def _run(model, until, records):
    while model.time < until - 1e-9:
        model.advance(model.time + model.dt)
        records[round(model.time)] = model.outputs()


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    """The lagged tiny rig to 210 s, its records per interval, and its checkpoint at 150 s."""
    model, records = tiny(), {}
    _run(model, 150.0, records)
    path = tmp_path_factory.mktemp("coupled") / "at150.checkpoint.h5"
    Checkpointer(path, "").save(model)
    _run(model, 210.0, records)
    return model, records, path


def test_the_coupled_system_balances(uninterrupted):
    model, _, _ = uninterrupted
    b = model.coupled_balance()
    assert b["time"] == 90.0
    assert abs(b["mass"]) < 1e-12 and abs(b["gas"]) < 1e-12 and abs(b["gas_enthalpy"]) < 1e-12   # measured 1e-14
    assert max(abs(v) for v in b["elements"].values()) < 1e-3           # measured 3e-4: the march's tolerance 1e-3
    assert abs(b["energy"] + b["radiation"]) < 2e-4      # measured 2e-5: what the bed did not absorb of what was sent
    assert abs(b["energy"]) < 2e-3                       # the lag: the bed absorbs the last interval's flux
    flux = model.flux
    assert np.all(flux.q_rad_in > 2e4) and model.exchanges == 4         # a flame's radiation onto the bed
    from coupled_grate.coupling.stoichiometry import furnace_air_ratio
    air = furnace_air_ratio(model.freeboard)                            # the exit burnt out on paper: the inflow's O2
    assert 1.0 < air["lambda"] < 2.0 and abs(air["exit_X_O2_dry"] - air["X_O2_dry"]) < 1e-3


def test_a_restart_ends_bit_for_bit(uninterrupted):
    model, records, path = uninterrupted
    state, _ = load_checkpoint(path)
    again = tiny()
    again.restore(state)
    assert again.time == 150.0
    mine = {}
    _run(again, 210.0, mine)
    for name, value in records[210].items():
        assert np.array_equal(np.asarray(value), np.asarray(mine[210][name]), equal_nan=True), name


def test_files_carry_the_exchange_as_memory_does(uninterrupted, tmp_path):
    from coupled_grate.coupling.transport import FileTransport
    _, records, _ = uninterrupted
    model = build_coupled(scene("lab_pellet_grate_coupled", **TINY), transport=FileTransport(tmp_path, timeout=5.0))
    mine = {}
    _run(model, 180.0, mine)
    for name in ("exchange/mass_flux", "exchange/q_rad_in", "freeboard/T", "bed/element_T"):
        assert np.array_equal(records[180][name], mine[180][name], equal_nan=True), name
    assert sorted(p.name for p in tmp_path.glob("*.h5")) == ["bed_to_gas.h5", "gas_to_bed.h5"]


def test_a_freeboard_worker_gives_the_one_process_run(uninterrupted, tmp_path):
    from coupled_grate.coupling.loop import ExchangeLost
    from coupled_grate.coupling.transport import FileTransport
    from coupled_grate.coupling.worker import FreeboardWorker, prepare
    from coupled_grate.scene.load import load_scene_text
    from tests.conftest import scene_text
    _, records, _ = uninterrupted
    text = scene_text("lab_pellet_grate_coupled", **TINY, coupling__transport='"files"',
                      coupling__freeboard='"worker"')
    model = build_coupled(load_scene_text(text, "<rig>").scene, transport=FileTransport(tmp_path, timeout=60.0),
                          remote=True)

    def start():
        prepare(tmp_path, model, text, "")
        worker = FreeboardWorker(tmp_path)
        model.alive = worker.alive
        return worker
    worker, mine = start(), {}
    try:
        _run(model, 180.0, mine)
        worker.process.kill()                      # the worker dies between two exchanges
        worker.process.wait()
        with pytest.raises(ExchangeLost, match="exited with code -9.*back at t = 180 s"):
            model.advance(210.0)
        assert model.time == 180.0
        worker = start()                           # a new worker, from the last complete exchange
        _run(model, 210.0, mine)
    finally:
        worker.stop()
    assert worker.process.returncode == 0          # it stopped when told to
    for t in (180, 210):
        for name, value in records[t].items():
            assert np.array_equal(np.asarray(value), np.asarray(mine[t][name]), equal_nan=True), (t, name)


@pytest.mark.parametrize("relax", [1.0, 0.5])
def test_the_iterated_scheme_converges_whatever_the_relaxation(relax):
    model = tiny(coupling__scheme='"iterated"', coupling__relax_flux=relax, coupling__tolerance=1e-4,
                 time__end=150.0)
    model.advance(150.0)
    assert model.iterations >= 2 and max(model.residual.values()) < 1e-4
    q = model.flux.q_rad_in
    if relax == 1.0:
        test_the_iterated_scheme_converges_whatever_the_relaxation.q = q
    else:                                                     # the same fixed point, to the tolerance's reach
        assert np.allclose(q, test_the_iterated_scheme_converges_whatever_the_relaxation.q, rtol=2e-3)


def test_an_exchange_that_cannot_reach_its_tolerance_stops_clearly():
    """The freeboard's march to a relative change of 1e-3 leaves the exchange a floor of about
    1e-4 between iterations (docs/validation.md): 1e-9 cannot be reached, and the loop says so
    after its iterations, naming the field and the setting to change, instead of running on."""
    from coupled_grate.core.diagnostics import NumericalFailure
    model = tiny(coupling__scheme='"iterated"', coupling__tolerance=1e-9, coupling__max_iterations=2,
                 coupling__ignition=30.0, time__end=60.0)
    with pytest.raises(NumericalFailure, match=r"did not converge in the interval ending at t = 60 s: after 2 "
                                               r"iterations the exchange still changes by .*raise coupling.max_iterations"):
        model.advance(60.0)


def test_the_command_line_runs_plots_and_restarts_a_coupled_scene(write_scene, tmp_path):
    """`run` through exchange files, its summary and run file, `plot`; the freeboard in a worker
    process the run starts gives the same run file; a run stopped at 150 s and continued with
    `--restart` to 180 s ends with the uninterrupted run's records."""
    import h5py

    from tests.conftest import run_cli
    files = dict(TINY, coupling__transport='"files"', output__interval=30.0, output__checkpoint_interval=30.0)
    full = write_scene("lab_pellet_grate_coupled", "full.toml", **{**files, "time__end": 180.0})
    short = write_scene("lab_pellet_grate_coupled", "short.toml", **{**files, "time__end": 150.0})
    out = tmp_path / "rig.h5"
    r = run_cli("run", full, "--out", out, "--quiet")
    assert r.returncode == 0, r.stderr
    assert "coupled (lagged, interval 30 s, 3 freeboard solves)" in r.stdout and "air ratio" in r.stdout
    assert sorted(p.name for p in (tmp_path / "rig.exchange").iterdir()) == ["bed_to_gas.h5", "gas_to_bed.h5"]
    r = run_cli("plot", out, "--out", tmp_path / "figs")
    assert r.returncode == 0, r.stderr
    names = {p.name for p in (tmp_path / "figs").iterdir()}
    assert {"coupled_exchange.png", "coupled_loop.png", "freeboard_fields.png", "along_grate.png"} <= names
    part, apart = tmp_path / "part.h5", tmp_path / "apart.h5"
    assert run_cli("run", short, "--out", part, "--quiet").returncode == 0
    r = run_cli("run", short, "--out", apart, "--quiet", "--set", "coupling.freeboard=worker")
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "apart.exchange" / "stop").exists() and (tmp_path / "apart.exchange" / "job.h5").exists()
    with h5py.File(part) as f, h5py.File(apart) as g:
        for name in f["tasks"]["freeboard"]:
            assert np.array_equal(f["tasks/freeboard"][name][()], g["tasks/freeboard"][name][()], equal_nan=True), name
    r = run_cli("run", full, "--restart", tmp_path / "part.checkpoint.h5", "--out", part, "--quiet")
    assert r.returncode == 0, r.stderr
    with h5py.File(out) as f, h5py.File(part) as g:
        assert {"bed", "freeboard", "exchange", "coupling"} <= set(f["tasks"]) and f["logs/coupling_history"].shape == (2, 8)
        assert np.array_equal(f["scales/time"][()], g["scales/time"][()])
        for name in ("freeboard/T", "bed/element_T", "exchange/q_rad_in", "coupling/balance"):
            assert np.array_equal(f["tasks"][name][()], g["tasks"][name][()], equal_nan=True), name


@pytest.mark.parametrize("case", ["too_wet", "fuel_rich"])
def test_extremes_run_to_their_end_balanced(case):
    """Pellets of 65 % moisture, which the igniter does not light: the loop carries a cold bed
    and a furnace without a flame, balanced. Secondary air cut to a tenth: the furnace burns
    fuel-rich (its air ratio below one), CO and CmHn leave it, balanced."""
    from coupled_grate.coupling.stoichiometry import furnace_air_ratio
    changes = {"too_wet": dict(fuel__moisture=0.65),
               "fuel_rich": {"freeboard__nozzles[0]__velocity": 0.4, "freeboard__nozzles[1]__velocity": 0.4}}[case]
    model = tiny(time__end=180.0, **changes)
    model.advance(180.0)
    b, ex, air = model.coupled_balance(), model.freeboard.exit_state(), furnace_air_ratio(model.freeboard)
    assert abs(b["mass"]) < 1e-12 and max(abs(v) for v in b["elements"].values()) < 1e-3
    if case == "too_wet":
        assert ex["T_mixing_cup"] < 500.0 and model.bed.burning.balance()["heat_released"] < 0.0   # drying only
        assert ex["X"]["CO"] < 1e-4
    else:
        assert air["lambda"] < 1.0 and ex["X"]["CO"] + ex["X"]["CmHn"] > 0.01
        assert abs(air["exit_X_O2_dry"] - air["X_O2_dry"]) < 1e-3
