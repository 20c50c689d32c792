"""The run file's records written in blocks (output/runfile.py): what a reader gets back is every
record as it was recorded, across blocks, publishes in mid-block and particle records of changing
(and zero) size; the records are copies (the model changing its arrays afterwards changes none)."""
import numpy as np

from coupled_grate.output import runfile
from coupled_grate.output.read import read_run


class Model:
    """A model whose outputs and particles are known functions of its step."""

    def __init__(self):
        self.step, self.dt = 0, 0.5
        self.field = np.zeros(3)

    @property
    def time(self):
        return self.step * self.dt

    def outputs(self):
        self.field[:] = self.step + np.arange(3.0)          # the same array, changed in place
        return {"t_twice": 2.0 * self.time, "field": self.field}

    def particles(self):
        n = self.step % 5                                   # 0 to 4 particles
        return {"position": np.column_stack([np.arange(n) + self.step, -np.arange(n)]).astype(float),
                "id": np.arange(n, dtype=np.int64) + 100 * self.step}

    def logs(self):
        return {"outflow": np.full((self.step, 5), float(self.step))}


def test_records_written_in_blocks_read_back_as_recorded(tmp_path, monkeypatch):
    monkeypatch.setattr(runfile, "BLOCK", 16)
    path = tmp_path / "run.h5"
    w = runfile.RunFile(path, grid={"x": np.arange(4.0)}, attrs={"scene": "test"})
    m = Model()
    for step in range(70):                                  # 4 blocks and 6 records, a publish at 37
        m.step = step
        w.record(m)
        if step == 37:
            w.publish()
            assert len(read_run(path).time) == 38          # the published file holds all 38 so far
    w.close()
    run = read_run(path)
    assert np.array_equal(run.time, 0.5 * np.arange(70))
    assert np.array_equal(run.iteration, np.arange(70))
    assert np.array_equal(run.tasks["t_twice"], np.arange(70.0))
    assert np.array_equal(run.tasks["field"], np.arange(70.0)[:, None] + np.arange(3.0))
    for k in range(70):
        p = run.particles(k)
        n = k % 5
        assert p["id"].dtype == np.int64 and np.array_equal(p["id"], np.arange(n) + 100 * k)
        assert np.array_equal(p["position"][:, 0], np.arange(n) + k)
    assert run.logs["outflow"].shape == (69, 5) and (run.logs["outflow"] == 69.0).all()
