"""Small dense linear algebra for the compiled kernels (one lane's m x m mass matrix)."""

from __future__ import annotations

try:
    from golf_env.jit import numba

    _HAVE_NUMBA = True
except ImportError:  # pragma: no cover
    _HAVE_NUMBA = False


def invert_spd(A, m):
    """A (m, m) symmetric <- its inverse, in place, by Gauss-Jordan elimination without pivoting (each
    step a rank-one update of whole rows: vectorised). Its pivots are the Schur complements' leading
    entries, all positive exactly when A is positive definite: returns False (A then garbage) at the
    first that is not."""
    for k in range(m):
        p = A[k, k]
        if not p > 0.0:
            return False
        r = 1.0 / p
        A[k, k] = 1.0
        for j in range(m):
            A[k, j] *= r
        for i in range(m):
            if i == k:
                continue
            f = A[i, k]
            A[i, k] = 0.0
            for j in range(m):
                A[i, j] -= f * A[k, j]
    return True


if _HAVE_NUMBA:
    invert_spd = numba.njit(cache=True, inline="always")(invert_spd)
