"""Failures a run can end with, and the checks that detect them."""
import numpy as np


class NumericalFailure(RuntimeError):
    """The model diverged or produced a non-finite value; the message says what and where."""


class InputError(RuntimeError):
    """A file given on the command line (other than a scene) that cannot be used."""


def check_balance(balance: dict, rel_tol: float = 1e-9) -> None:
    """Stop if mass was created or destroyed beyond round-off: `residual` against the mass handled."""
    scale = max(balance["initial"] + balance["fed"], 1e-30)
    if not abs(balance["residual"]) <= rel_tol * scale:
        raise NumericalFailure(f"mass balance broken: initial + fed - bed - out - airborne = "
                               f"{balance['residual']:.3e} kg ({balance['residual'] / scale:.2e} relative)")


def check_nonnegative(name: str, values: np.ndarray, tol: float) -> None:
    """Stop on a negative mass beyond round-off (it is never clipped away)."""
    k = int(np.argmin(values))
    if values.flat[k] < -tol:
        raise NumericalFailure(f"negative {name} {values.flat[k]:.3e} at index {k}")
