"""Verification of the Ritz beam against analytic beam theory (DESIGN section 4)."""

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq

from golf_env.club import Property
from golf_env.dynamics.drive import drive_coefficients
from golf_env.dynamics.verification import beam, build, mode_families, rotating_frequencies, tip_body

BETA_L = [1.8751, 4.6941, 7.8548]  # uniform cantilever, reference-numbers section 6


def test_uniform_cantilever_bending_modes_1_to_3_within_half_percent():
    EI, mu, L = 30.0, 0.06, 1.2
    m = build(beam(length=L, EI=EI, mu=mu), n_bend=8)
    bend, _ = mode_families(m)
    scale = np.sqrt(EI / (mu * L**4))
    # both bending planes carry the same three modes
    for k, bl in enumerate(BETA_L):
        expected = bl**2 * scale
        got = bend[2 * k: 2 * k + 2]
        assert np.allclose(got, expected, rtol=5e-3), (k, got, expected)


def test_clamp_length_shortens_the_beam():
    """Clamping 0.3 m of a 1.3 m beam gives the modes of a 1.0 m cantilever."""
    m = build(beam(length=1.3, clamp=0.3), n_bend=8)
    bend, _ = mode_families(m)
    assert bend[0] == pytest.approx(BETA_L[0] ** 2, rel=1e-3)


def tip_mass_equation(lam, mu, j):
    c, s, ch, sh = np.cos(lam), np.sin(lam), np.cosh(lam), np.sinh(lam)
    return (1 + c * ch + mu * lam * (c * sh - s * ch) - j * lam**3 * (ch * s + sh * c)
            + mu * j * lam**4 * (1 - c * ch))


def equation_roots(mu, j, n=3):
    grid = np.linspace(0.05, 12, 4000)
    f = tip_mass_equation(grid, mu, j)
    roots = [brentq(tip_mass_equation, a, b, args=(mu, j)) for a, b, fa, fb in zip(grid, grid[1:], f, f[1:])
             if fa * fb < 0]
    return roots[:n]


TIP_TABLE = [  # (mu, j): lambda_1..3 from reference-numbers section 6
    (0.5, 0.0, [1.4200, 4.1111, 7.1903]),
    (1.0, 0.0, [1.2479, 4.0311, 7.1341]),
    (2.0, 0.0, [1.0762, 3.9826, 7.1027]),
    (5.0, 0.0, [0.8700, 3.9500, 7.0825]),
    (1.0, 0.01, [1.2424, 3.6386, 5.6630]),
    (1.0, 0.1, [1.1957, 2.5051, 4.9751]),
]


@pytest.mark.parametrize("mu,j,table", TIP_TABLE)
def test_cantilever_with_tip_mass_and_rotary_inertia(mu, j, table):
    # the oracle itself: the frequency equation's roots reproduce the published table
    assert np.allclose(equation_roots(mu, j), table, atol=2e-4)
    EI, rhoA, L = 1.0, 1.0, 1.0
    J = j * rhoA * L**3
    head = tip_body(mass=mu * rhoA * L, inertia=np.eye(3) * J if J > 0 else None)
    if J == 0:
        head = tip_body(mass=mu * rhoA * L, inertia=np.eye(3) * 1e-12)
    m = build(beam(length=L, EI=EI, mu=rhoA, GJ=1e3), head, n_bend=10)
    bend, _ = mode_families(m)
    lam = np.sqrt(bend[::2][:3])
    assert np.allclose(lam, table, rtol=5e-3), (lam, table)


def test_torsion_with_tip_inertia_x_tan_x():
    """Clamped shaft with tip polar inertia: x tan x = 1/mu, mu = I_tip / (rho I_p L) = 1."""
    GJ, rhoJ, L = 2.0, 0.5, 1.0
    roots = [brentq(lambda x: x * np.tan(x) - 1.0, a, b) for a, b in [(0.1, 1.5), (3.2, 4.6), (6.3, 7.8)]]
    assert np.allclose(roots, [0.86033, 3.4256, 6.4373], atol=1e-4)
    I_tip = 1.0 * rhoJ * L
    head = tip_body(mass=1e-9, inertia=np.eye(3) * I_tip)  # isotropic: I_tip about the shaft axis
    m = build(beam(length=L, GJ=GJ, rhoJ=rhoJ, EI=1e4, mu=1.0), head, n_bend=3, n_torsion=6)
    _, tors = mode_families(m)
    x = tors[:3] * L * np.sqrt(rhoJ / GJ)
    assert np.allclose(x, roots, rtol=5e-3), (x, roots)


def _tapered():
    """EI 80 N m^2 at the clamp (s = 0.1 m) falling linearly to 20 at the tip (s = 1.1 m)."""
    from dataclasses import replace

    sh = beam(length=1.1, clamp=0.1, mu=0.06)
    EI = Property.poly([80.0 + 60.0 * 0.1 / 1.0, -60.0 / 1.0])  # 80 at s = 0.1, 20 at s = 1.1
    return replace(sh, EI_y=EI, EI_z=EI)


def test_static_tip_load_on_tapered_shaft_matches_unit_load_integral():
    sh = _tapered()
    P, m_tip = 30.0, 0.2  # N applied to the head along y_C through a uniform frame acceleration
    m = build(sh, tip_body(mass=m_tip, inertia=np.eye(3) * 1e-9), n_bend=8)
    d = drive_coefficients(np.array([0.0, -P / m_tip, 0.0]), np.zeros(3), np.zeros(3))
    # the shaft's own inertia under this acceleration is a distributed load; remove it analytically
    q = m.quasi_static(d)
    tip, phi = m.tip_displacement(q)
    L, sc = sh.length, sh.clamp
    EI = sh.EI_z
    a = P / m_tip
    # moment at s from the tip force and the distributed inertial load mu*a of the shaft beyond s
    M = lambda s: P * (L - s) + sh.mass_per_length(s) * a * (L - s) ** 2 / 2  # noqa: E731
    v_tip = quad(lambda s: M(s) * (L - s) / EI(s), sc, L)[0]
    slope = quad(lambda s: M(s) / EI(s), sc, L)[0]
    assert tip[0] == pytest.approx(v_tip, rel=2e-3)
    assert phi[2] == pytest.approx(slope, rel=2e-3)


def test_gravity_sag_of_tapered_shaft_matches_moment_integral():
    sh = _tapered()
    g = 9.81
    m = build(sh, None, n_bend=8)
    # shaft horizontal with y_C pointing up: gravity along -y_C, i.e. A = -g_C = (0, +g, 0)
    d = drive_coefficients(np.array([0.0, g, 0.0]), np.zeros(3), np.zeros(3))
    tip, _ = m.tip_displacement(m.quasi_static(d))
    L, sc, mu = sh.length, sh.clamp, 0.06
    M = lambda s: -mu * g * (L - s) ** 2 / 2  # noqa: E731
    v_tip = quad(lambda s: M(s) * (L - s) / sh.EI_z(s), sc, L)[0]
    assert tip[0] == pytest.approx(v_tip, rel=2e-3)
    assert tip[0] < 0  # sags down


# rotating cantilever, zero hub radius: Hamza-Cherif & Houmat (reference-numbers section 6)
FLAP = {2: 4.1373, 4: 5.5850, 6: 7.3603, 8: 9.2568, 10: 11.2023, 50: 51.0805}
CHORD = {2: 3.6195, 4: 3.888}


@pytest.mark.parametrize("mu", sorted(FLAP))
def test_rotating_cantilever_flapwise_centrifugal_stiffening(mu):
    m = build(beam(), None, n_bend=8, n_torsion=1)
    w = rotating_frequencies(m, drive_coefficients(np.zeros(3), np.zeros(3), np.array([0.0, 0.0, float(mu)])))
    flap = w[np.argmin(np.abs(w - FLAP[mu]))]
    assert flap == pytest.approx(FLAP[mu], rel=1e-2)
    # and the stiffening is real: far above the non-rotating 3.516
    assert flap > 3.516 * 1.15


@pytest.mark.parametrize("mu", sorted(CHORD))
def test_rotating_cantilever_chordwise_softening(mu):
    """In-plane: stiffening minus the -Omega^2 softening. The table also carries the Coriolis
    coupling to axial stretch, which our quasi-static axial model omits; it is below 0.3 % for mu <= 4
    (at mu = 10 it reaches 1.6 %, documented in the README)."""
    m = build(beam(), None, n_bend=8, n_torsion=1)
    w = rotating_frequencies(m, drive_coefficients(np.zeros(3), np.zeros(3), np.array([0.0, 0.0, float(mu)])))
    assert w[0] == pytest.approx(CHORD[mu], rel=1e-2)


def test_geometric_stiffening_switch_removes_flapwise_stiffening():
    m = build(beam(), None, n_bend=8, n_torsion=1, geometric_stiffening=False)
    w = rotating_frequencies(m, drive_coefficients(np.zeros(3), np.zeros(3), np.array([0.0, 0.0, 4.0])))
    # without the tension stiffness the flapwise mode stays at the non-rotating value
    assert np.min(np.abs(w - 3.516)) < 0.01


def test_quasi_static_axial_stretch_under_centrifugal_tension():
    """Uniform shaft + tip mass spinning at Omega: u_tip = int N/EA with
    N(s) = rhoA Omega^2 (L^2 - s^2)/2 + M Omega^2 L."""
    L, rhoA, EA, M, W = 1.0, 0.06, 3.0e6, 0.2, 40.0
    m = build(beam(length=L, mu=rhoA, EA=EA, EI=50.0), tip_body(mass=M, inertia=np.eye(3) * 1e-9), n_bend=6)
    d = drive_coefficients(np.zeros(3), np.zeros(3), np.array([0.0, 0.0, W]))
    p, _ = m.point_in_C(np.zeros((1, m.n_modes)), np.zeros(3), d[None])
    u = quad(lambda s: (rhoA * W**2 * (L**2 - s**2) / 2 + M * W**2 * L) / EA, 0, L)[0]
    assert p[0, 0] - L == pytest.approx(u, rel=1e-6)
    assert u > 0  # the shaft stretches under tension
