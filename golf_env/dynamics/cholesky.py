"""Small in-place Cholesky factor and solve for the compiled kernels (one lane's m x m mass matrix)."""

from __future__ import annotations

try:
    import numba

    _HAVE_NUMBA = True
except ImportError:  # pragma: no cover
    _HAVE_NUMBA = False


def factor(A, rec, m):
    """Cholesky factor F (A = F F^T) in the lower triangle of A (m, m), in place; rec (m,) gets the
    reciprocal pivots. False when A is not positive definite."""
    for j in range(m):
        x = A[j, j]
        for k in range(j):
            x -= A[j, k] * A[j, k]
        if not x > 0.0:
            return False
        r = 1.0 / x ** 0.5
        rec[j] = r
        for i in range(j + 1, m):
            y = A[i, j]
            for k in range(j):
                y -= A[i, k] * A[j, k]
            A[i, j] = y * r
    return True


def solve(F, rec, b, m):
    """b <- (F F^T)^-1 b in place for a factor from ``factor``."""
    for i in range(m):
        x = b[i]
        for k in range(i):
            x -= F[i, k] * b[k]
        b[i] = x * rec[i]
    for i in range(m - 1, -1, -1):
        x = b[i]
        for k in range(i + 1, m):
            x -= F[k, i] * b[k]
        b[i] = x * rec[i]


if _HAVE_NUMBA:
    factor = numba.njit(cache=True, inline="always")(factor)
    solve = numba.njit(cache=True, inline="always")(solve)
