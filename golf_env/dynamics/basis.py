"""Ritz shape functions of the clamped-free shaft.

The flexible part runs from the clamp ``s_c`` to the tip ``L``; ``xi = (s - s_c) / l`` with
``l = L - s_c``. Bending functions satisfy the clamp conditions (zero displacement and slope):
``psi_k(xi) = xi^2 P_{k-1}(2 xi - 1)``; torsion functions satisfy zero twist at the clamp:
``chi_k(xi) = xi P_{k-1}(2 xi - 1)``. Shifted Legendre factors keep the mass and stiffness matrices
well conditioned up to ~10 functions per field (plain monomials are not).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from numpy.polynomial import legendre as L
from numpy.polynomial import polynomial as P


def _shape_coeffs(k: int, power: int) -> np.ndarray:
    """Monomial coefficients (in xi) of xi^power * P_{k}(2 xi - 1)."""
    c = np.zeros(k + 1)
    c[k] = 1.0
    leg = L.leg2poly(c)  # in u = 2 xi - 1
    # substitute u = 2 xi - 1
    out = np.zeros(1)
    upow = np.array([1.0])
    for j, cj in enumerate(leg):
        out = P.polyadd(out, cj * upow)
        upow = P.polymul(upow, [-1.0, 2.0])
    return P.polymul(np.r_[np.zeros(power), 1.0], out)


class ShapeBasis:
    """Values and s-derivatives of the bending and torsion functions at given stations.

    Parameters
    ----------
    n : int
        Number of functions.
    power : int
        2 for bending (clamped), 1 for torsion (fixed twist at the clamp).
    s_clamp, length : float
        Clamp station and shaft length (m).
    """

    def __init__(self, n: int, power: int, s_clamp: float, length: float):
        self.n, self.power = n, power
        self.s_clamp, self.l = s_clamp, length - s_clamp
        self.coeffs = [_shape_coeffs(k, power) for k in range(n)]

    def __call__(self, s, der: int = 0) -> np.ndarray:
        """Array (len(s), n) of the ``der``-th derivative d^der/ds^der at stations s (m)."""
        xi = (np.asarray(s, dtype=float) - self.s_clamp) / self.l
        out = np.empty((xi.size, self.n))
        for k, c in enumerate(self.coeffs):
            out[:, k] = P.polyval(xi, P.polyder(c, der) if der else c) / self.l**der
        return out


def gauss(a: float, b: float, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes and weights on [a, b]."""
    x, w = _leggauss(n)
    return 0.5 * (b - a) * (x + 1.0) + a, 0.5 * (b - a) * w


@lru_cache(maxsize=None)
def _leggauss(n: int):
    """numpy's Legendre nodes and weights on [-1, 1], kept (2.5 ms for n = 64; read-only use)."""
    return L.leggauss(n)
