"""Parameter sweeps: a base scene, the keys to vary, the outputs to collect (spec.py, cases.py,
extract.py), run on a process pool or a Dask cluster (backends.py, evaluate.py), resumably
(results.py, driver.py), with Morris and Sobol sensitivity analysis (sensitivity.py)."""
from .driver import backend_for, run_sweep
from .spec import load_sweep, parse_sweep

__all__ = ["backend_for", "load_sweep", "parse_sweep", "run_sweep"]
