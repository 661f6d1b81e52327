"""Piecewise quintic Hermite curves: C2 joint trajectories through keyframes.

Each knot fixes value, rate and acceleration, so a trajectory is smooth through every phase
(address, backswing, transition, downswing, follow-through) with exact analytic derivatives.
"""

from __future__ import annotations

import numpy as np

# monomial coefficients (rows: powers u^0..u^5) of the quintic Hermite basis on [0, 1], in the
# order y0, h*v0, h^2*a0, h^2*a1, h*v1, y1
_BASIS = np.array([
    [1, 0, 0, -10, 15, -6],
    [0, 1, 0, -6, 8, -3],
    [0, 0, 0.5, -1.5, 1.5, -0.5],
    [0, 0, 0, 0.5, -1, 0.5],
    [0, 0, 0, -4, 7, -3],
    [0, 0, 0, 10, -15, 6],
], dtype=float).T


def _cubic_hermite_basis(u):
    """The cubic Hermite basis (h00, h10, h01, h11) at u in [0, 1]: a curve with values y0, y1 and
    rates y0', y1' over a step h is h00 y0 + h10 h y0' + h01 y1 + h11 h y1'."""
    return 2 * u**3 - 3 * u**2 + 1, u**3 - 2 * u**2 + u, -2 * u**3 + 3 * u**2, u**3 - u**2


def _hermite_state(q0, qd0, qdd0, q1, qd1, qdd1, h, u):
    """Club state between two nodes a step h apart, at fraction u: q from the cubic Hermite of (q, qd),
    qd from that of (qd, qdd) (arrays broadcast; u scalar or with a trailing axis)."""
    h00, h10, h01, h11 = cubic_hermite_basis(u)
    q = h00 * q0 + h10 * h * qd0 + h01 * q1 + h11 * h * qd1
    qd = h00 * qd0 + h10 * h * qdd0 + h01 * qd1 + h11 * h * qdd1
    return q, qd


def _cubic_hermite_root(y0, d0, y1, d1, iterations=60):
    """u in [0, 1] where the cubic Hermite with values y0 < 0 <= y1 and scaled rates d0 = h y0',
    d1 = h y1' crosses zero (bisection, 2^-60)."""
    lo, hi = 0.0, 1.0
    for _ in range(iterations):
        u = 0.5 * (lo + hi)
        h00, h10, h01, h11 = cubic_hermite_basis(u)
        if h00 * y0 + h10 * d0 + h01 * y1 + h11 * d1 < 0:
            lo = u
        else:
            hi = u
    return 0.5 * (lo + hi)


try:  # compiled, and callable from Python: the one Hermite basis, state and root of the package
    from golf_env.jit import numba as _nb

    cubic_hermite_basis = _nb.njit(cache=True)(_cubic_hermite_basis)
    hermite_state = _nb.njit(cache=True)(_hermite_state)
    cubic_hermite_root = _nb.njit(cache=True)(_cubic_hermite_root)
except ImportError:  # pragma: no cover
    cubic_hermite_basis, hermite_state, cubic_hermite_root = _cubic_hermite_basis, _hermite_state, _cubic_hermite_root


def quintic_hermite_state(y0, v0, a0, y1, v1, a1, h, u):
    """Value, rate and acceleration at fraction u in [0, 1] of the quintic Hermite through values y,
    rates v and accelerations a at both ends of a step of length h (the basis ``QuinticHermite``
    uses; arrays broadcast)."""
    data = (y0, h * v0, h * h * a0, h * h * a1, h * v1, y1)
    c = [sum(_BASIS[p, k] * data[k] for k in range(6)) for p in range(6)]  # monomial coefficients in u
    y = c[0] + u * (c[1] + u * (c[2] + u * (c[3] + u * (c[4] + u * c[5]))))
    dy = (c[1] + u * (2 * c[2] + u * (3 * c[3] + u * (4 * c[4] + u * 5 * c[5])))) / h
    ddy = (2 * c[2] + u * (6 * c[3] + u * (12 * c[4] + u * 20 * c[5]))) / (h * h)
    return y, dy, ddy


class QuinticHermite:
    """Scalar trajectory through knots ``t`` with values ``y``, rates ``dy`` and accelerations ``ddy``.

    Outside [t[0], t[-1]] the end segment's polynomial is continued.
    """

    def __init__(self, t, y, dy, ddy):
        self.t = np.asarray(t, dtype=float)
        if np.any(np.diff(self.t) <= 0):
            raise ValueError("knot times must increase strictly")
        y, dy, ddy = (np.asarray(a, dtype=float) for a in (y, dy, ddy))
        h = np.diff(self.t)
        data = np.stack([y[:-1], h * dy[:-1], h * h * ddy[:-1], h * h * ddy[1:], h * dy[1:], y[1:]], axis=0)
        self._c = np.ascontiguousarray((_BASIS @ data).T)  # (segments, 6) monomial coefficients in u
        self._h = h
        self._uniform = bool(np.allclose(h, h[0], rtol=1e-9, atol=0.0))

    def __call__(self, t, der: int = 0) -> np.ndarray:
        return self.evaluate(t)[der]

    def evaluate(self, t):
        """(value, rate, acceleration) at times t, in one pass."""
        t = np.asarray(t, dtype=float)
        flat = np.ascontiguousarray(t.ravel())
        y, dy, ddy = _eval3(self.t, self._h, self._c, self._uniform, flat)
        return y.reshape(t.shape), dy.reshape(t.shape), ddy.reshape(t.shape)


def _eval3_py(knots, h, c, uniform, t):
    """Value, first and second derivative of the segment quintics at t (Horner in u)."""
    n = t.size
    y, dy, ddy = np.empty(n), np.empty(n), np.empty(n)
    nseg = h.size
    for p in range(n):
        if uniform:
            i = int(np.floor((t[p] - knots[0]) / h[0]))
        else:
            i = np.searchsorted(knots, t[p], side="right") - 1
        i = min(max(i, 0), nseg - 1)
        hi = h[i]
        u = (t[p] - knots[i]) / hi
        a0, a1, a2, a3, a4, a5 = c[i, 0], c[i, 1], c[i, 2], c[i, 3], c[i, 4], c[i, 5]
        y[p] = a0 + u * (a1 + u * (a2 + u * (a3 + u * (a4 + u * a5))))
        dy[p] = (a1 + u * (2 * a2 + u * (3 * a3 + u * (4 * a4 + u * 5 * a5)))) / hi
        ddy[p] = (2 * a2 + u * (6 * a3 + u * (12 * a4 + u * 20 * a5))) / (hi * hi)
    return y, dy, ddy


try:
    from golf_env.jit import numba

    _eval3 = numba.njit(cache=True, nogil=True)(_eval3_py)
except ImportError:  # pragma: no cover
    _eval3 = _eval3_py
