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
        self._c = (_BASIS @ data).T  # (segments, 6) monomial coefficients in u
        self._h = h
        d1 = self._c[:, 1:] * np.arange(1, 6)
        self._c1 = d1
        self._c2 = d1[:, 1:] * np.arange(1, 5)

    def __call__(self, t, der: int = 0) -> np.ndarray:
        t = np.asarray(t, dtype=float)
        i = np.clip(np.searchsorted(self.t, t, side="right") - 1, 0, len(self._h) - 1)
        h = self._h[i]
        u = (t - self.t[i]) / h
        c = (self._c, self._c1, self._c2)[der][i]
        out = c[..., -1]
        for k in range(c.shape[-1] - 2, -1, -1):
            out = out * u + c[..., k]
        return out / h**der if der else out
