"""Tridiagonal solver (Thomas algorithm) for the element momentum balance (Sousa & Azevedo Eq. 5-7)."""
import numpy as np
from numba import njit


@njit(cache=True)
def solve_tridiagonal(lower, diag, upper, rhs, out, work):
    """Solve the n x n system  lower[k] x[k-1] + diag[k] x[k] + upper[k] x[k+1] = rhs[k].

    The Thomas algorithm (forward elimination, back substitution), O(n), no pivoting: stable for
    the diagonally dominant matrices of Eq. 5 + 7a/7b (diag = m + c_W + c_E >= |c_W| + |c_E|).
    lower[0] and upper[n-1] are ignored. `work` is scratch of length n; `out` receives x.
    """
    n = diag.shape[0]
    beta = diag[0]
    out[0] = rhs[0] / beta
    for k in range(1, n):
        work[k] = upper[k - 1] / beta
        beta = diag[k] - lower[k] * work[k]
        out[k] = (rhs[k] - lower[k] * out[k - 1]) / beta
    for k in range(n - 2, -1, -1):
        out[k] -= work[k + 1] * out[k + 1]
    return out


def solve(lower, diag, upper, rhs):
    """Convenience wrapper allocating the output (tests, small systems)."""
    n = len(diag)
    out = np.empty(n)
    return solve_tridiagonal(np.asarray(lower, float), np.asarray(diag, float),
                             np.asarray(upper, float), np.asarray(rhs, float), out, np.empty(n))
