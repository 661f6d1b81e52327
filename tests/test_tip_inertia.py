"""The head's inertia enters the model in the right frame: tests with an anisotropic, rotated tip
body (a head inertia rotated the wrong way into the shaft frame moves the default swing's face
angle by 0.7 deg, and isotropic tip bodies cannot see it)."""

import numpy as np
import pytest

from golf_env.club.head import address_rotation
from golf_env.dynamics.verification import beam, build, mode_families, tip_body

LIE = 58.0
#: an anisotropic inertia about the CG in H (kg m^2): principal moments (2, 4, 5.5) x 1e-4 turned so
#: that the wrong turn of the tensor changes its moment about the shaft axis by 72 %
I_H = np.array([[4.02e-4, -0.10e-4, 0.13e-4], [-0.10e-4, 3.69e-4, -1.74e-4], [0.13e-4, -1.74e-4, 3.80e-4]])


def test_assembled_head_inertia_is_the_H_tensor_turned_into_C():
    """I_C = R I_H R^T with R = R_CH, the rotation from H to C: at square address H is parallel to W,
    so R_CH = R_WC(address)^T, written here from the address geometry of DESIGN section 3."""
    m = build(beam(length=1.0), tip_body(mass=0.2, inertia=I_H, lie_deg=LIE), n_bend=4, n_torsion=1)
    R_CH = address_rotation(np.radians(LIE)).T
    assert np.allclose(m.raw["IC"], R_CH @ I_H @ R_CH.T, rtol=1e-12, atol=1e-18)
    assert not np.allclose(m.raw["IC"], R_CH.T @ I_H @ R_CH, rtol=1e-2)  # the test can tell the wrong turn


def test_torsion_mode_of_a_rotated_anisotropic_tip_body():
    """A tip body on a torsion spring: omega^2 = k_t / I_axis with I_axis = n^T I_H n the moment about
    the shaft axis, n = (0, -cos lie, -sin lie) in H (the shaft's direction at address, grip to tip).
    Bending is made 10^4 times stiffer so the body's off-diagonal coupling to bending is negligible."""
    L, GJ = 1.0, 2.0
    n = np.array([0.0, -np.cos(np.radians(LIE)), -np.sin(np.radians(LIE))])
    I_axis = n @ I_H @ n
    m = build(beam(length=L, GJ=GJ, EI=2e4, mu=1e-4, rhoJ=1e-9), tip_body(mass=1e-6, inertia=I_H, lie_deg=LIE),
              n_bend=4, n_torsion=4)
    _, w_t = mode_families(m)
    assert w_t[0] ** 2 == pytest.approx(GJ / L / I_axis, rel=5e-3)
    # the moment about the axis the wrong turn of the tensor would give differs by far more
    R_CH = address_rotation(np.radians(LIE)).T
    wrong = (R_CH.T @ I_H @ R_CH)[0, 0]
    assert abs(wrong / I_axis - 1) > 0.5
