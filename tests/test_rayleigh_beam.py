"""Verification of section rotary inertia (Rayleigh beam) against the analytic uniform Rayleigh cantilever.

Rayleigh beam = Euler-Bernoulli beam + kinetic energy 1/2 rhoI (w'_dot^2 + v'_dot^2) of the section rotations.
Harmonic motion w(x) e^{i omega t} of a uniform beam satisfies

    EI w'''' + rhoI omega^2 w'' - rhoA omega^2 w = 0.

With a = rhoI omega^2 / EI and b = rhoA omega^2 / EI the characteristic roots are +-alpha, +-i beta,

    alpha^2 = (-a + sqrt(a^2 + 4 b)) / 2,    beta^2 = (a + sqrt(a^2 + 4 b)) / 2,

    w = C1 cosh(alpha x) + C2 sinh(alpha x) + C3 cos(beta x) + C4 sin(beta x).

Clamped at x = 0: w = w' = 0. Free at x = L: EI w'' = 0 (moment) and EI w''' + rhoI omega^2 w' = 0 (Rayleigh shear).
The natural frequencies are the roots omega of the 4x4 boundary-condition determinant.
"""

import numpy as np
import pytest
from scipy.optimize import brentq

from golf_env.dynamics.verification import beam, build, mode_families

BETA_L = [1.8751, 4.6941, 7.8548]  # Euler-Bernoulli uniform cantilever
L, EI, RHO_A = 1.0, 1.0, 1.0
SLENDERNESS = [0.02, 0.05]  # radius of gyration r / L, rhoI = rhoA r^2
N_BEND = 10  # converged: n_bend = 10 and 12 agree to ~1e-9 for the first three modes


def rayleigh_det(omega, length, EI, rhoA, rhoI):
    """Boundary-condition determinant of the clamped-free Rayleigh beam, rows scaled to O(1)."""
    a = rhoI * omega**2 / EI
    b = rhoA * omega**2 / EI
    root = np.sqrt(a * a + 4.0 * b)
    al = np.sqrt((-a + root) / 2.0)
    be = np.sqrt((a + root) / 2.0)
    ch, sh = np.cosh(al * length), np.sinh(al * length)
    c, s = np.cos(be * length), np.sin(be * length)
    M = np.array([
        [1.0, 0.0, 1.0, 0.0],                                              # w(0) = 0
        [0.0, al, 0.0, be],                                                # w'(0) = 0
        [al**2 * ch, al**2 * sh, -be**2 * c, -be**2 * s],                  # w''(L) = 0
        [(al**3 + a * al) * sh, (al**3 + a * al) * ch,                     # w'''(L) + a w'(L) = 0
         (be**3 - a * be) * s, (-be**3 + a * be) * c],
    ])
    # positive row scalings: the roots are unchanged, the entries stay O(1)
    M[1] /= be
    M[2] /= be**2 * ch
    M[3] /= be**3 * ch
    return np.linalg.det(M)


def rayleigh_frequencies(length, EI, rhoA, rhoI, n=3):
    """First n natural frequencies (rad/s): sign changes on a fine omega grid, refined with brentq."""
    scale = np.sqrt(EI / (rhoA * length**4))
    grid = np.linspace(0.5, 80.0, 20000) * scale  # EB mode 3 lies at 61.7 * scale; rotary inertia lowers it
    f = [rayleigh_det(w, length, EI, rhoA, rhoI) for w in grid]
    roots = [brentq(rayleigh_det, lo, hi, args=(length, EI, rhoA, rhoI), xtol=1e-13)
             for lo, hi, flo, fhi in zip(grid, grid[1:], f, f[1:]) if flo * fhi < 0]
    assert len(roots) >= n
    return np.array(roots[:n])


def model_bending_frequencies(rhoI, n_bend=N_BEND):
    """First three bending frequencies (rad/s) of one plane of the uniform clamped-free model shaft."""
    m = build(beam(length=L, EI=EI, mu=RHO_A, rhoI=rhoI, rhoJ=1e-6, GJ=1e3), None, n_bend=n_bend, n_torsion=2)
    bend, _ = mode_families(m)
    assert np.allclose(bend[0::2][:3], bend[1::2][:3], rtol=1e-9)  # the two identical planes pair up
    return bend[::2][:3]


def test_oracle_reduces_to_euler_bernoulli_without_rotary_inertia():
    """With rhoI = 0 the Rayleigh frequency equation is 1 + cos(beta L) cosh(beta L) = 0:
    beta_n L = 1.8751, 4.6941, 7.8548 with omega = (beta_n L)^2 sqrt(EI / (rhoA L^4))."""
    EI_, rhoA_, L_ = 2.0, 0.7, 1.3
    omega = rayleigh_frequencies(L_, EI_, rhoA_, 0.0)
    beta_L = np.sqrt(omega / np.sqrt(EI_ / (rhoA_ * L_**4)))
    assert np.allclose(beta_L, BETA_L, atol=1e-4), beta_L


@pytest.mark.parametrize("r_over_L", SLENDERNESS)
def test_model_bending_modes_match_rayleigh_cantilever(r_over_L):
    """Section rotary inertia rhoI = rhoA r^2 in the kinetic energy: the model's first three bending
    frequencies equal the roots of the Rayleigh clamped-free frequency equation within 0.5 %."""
    rhoI = RHO_A * (r_over_L * L) ** 2
    expected = rayleigh_frequencies(L, EI, RHO_A, rhoI)
    got = model_bending_frequencies(rhoI)
    assert np.allclose(got, expected, rtol=5e-3), (got, expected, got / expected - 1)


@pytest.mark.parametrize("r_over_L", SLENDERNESS)
def test_rotary_inertia_lowers_frequencies_more_for_higher_modes(r_over_L):
    """Rotary inertia adds kinetic energy without stiffness, so every frequency drops below the
    Euler-Bernoulli value; the section rotation grows with wavenumber, so the drop grows with mode
    number. The model's Rayleigh/EB ratios match the analytic ratios within 0.2 %."""
    rhoI = RHO_A * (r_over_L * L) ** 2
    ratio_model = model_bending_frequencies(rhoI) / model_bending_frequencies(0.0)
    ratio_oracle = rayleigh_frequencies(L, EI, RHO_A, rhoI) / rayleigh_frequencies(L, EI, RHO_A, 0.0)
    assert np.all(ratio_model < 1.0), ratio_model
    assert np.all(np.diff(ratio_model) < 0.0), ratio_model
    assert 1.0 - ratio_oracle[2] > 0.01  # the effect is well above the tolerances used here
    assert np.allclose(ratio_model, ratio_oracle, rtol=2e-3), (ratio_model, ratio_oracle)
