"""The tip section's rotation to second order in the deflections (the face's twist, so face angle).

A model linear in the deflections misses the head's twist at second order: the kinematic twist
``1/2 int (v' w'' - w' v'') ds`` of a shaft bent in two planes, and the work of the head's large
load moment through it (the moment x slope coupling). Checked against an independent geometrically
exact static rod (``golf_env.validation.static_rod``: Kirchhoff rod by shooting) under uniform load
fields of swing size, where the two must agree to third order in the deflection.
"""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from golf_env.club.catalog import get_club
from golf_env.dynamics.model import ClubModel, ModelOptions
from golf_env.validation.static_rod import solve_static

#: load fields per unit mass in C (m/s^2): the centrifugal pull along the shaft with lateral loads
#: (droop / lead) of a swing, giving 4-11 deg of tip bend in two planes
FIELDS = [(2300.0, -150.0, 400.0), (1500.0, -300.0, -600.0), (2000.0, 250.0, -250.0), (1000.0, -100.0, 150.0)]


def _reduced_tip_rotation(model, g):
    d = np.zeros(12)
    d[:3] = -np.asarray(g)  # the frame's acceleration minus gravity is minus the load per mass
    qr = model.Phi @ model.quasi_static(d)
    return Rotation.from_rotvec(model.tip_rotation_vector(qr)).as_matrix()


@pytest.fixture(scope="module")
def models():
    club = get_club("driver-S")
    opts = dict(n_bend=10, n_torsion=4, n_modes=None, gravity=0.0, n_quad=60)
    return club, {so: ClubModel.build(club, ModelOptions(second_order_rotation=so, **opts)) for so in (True, False)}


@pytest.mark.parametrize("g", FIELDS)
def test_twist_matches_a_geometrically_exact_rod(models, g):
    """The tip section's twist (and whole rotation) agrees with the exact rod: within 0.03 deg of
    twist, 0.5 deg overall at up to 11 deg of bend; the first-order rotation misses the twist by
    0.1-2.4 deg on the same loads."""
    club, m = models
    ref = solve_static(club, g, rtol=1e-9, steps=2)
    assert ref.residual < 1e-6  # N, N m
    err = {}
    for so, model in m.items():
        rel = Rotation.from_matrix(_reduced_tip_rotation(model, g).T @ ref.Q_tip).as_rotvec()
        err[so] = np.degrees(rel)
    bend = np.degrees(np.linalg.norm(Rotation.from_matrix(ref.Q_tip).as_rotvec()[1:]))
    assert 3.0 < bend < 17.0
    assert abs(err[True][0]) < 0.03, err  # measured 0.004-0.024 deg
    assert np.linalg.norm(err[True]) < 0.5  # third-order bending, 0.48 deg at 15 deg of bend
    assert abs(err[False][0]) > 4 * abs(err[True][0]) and abs(err[False][0]) > 0.05, err


def test_a_planar_bend_does_not_twist(models):
    """A shaft bent in one plane (any plane through its axis) keeps its sections untwisted: the
    second-order twist of equal deflection shapes in y and z vanishes; of unequal ones it does not."""
    _, m = models
    model = m[True]
    nb = model.options.n_bend
    H = model.raw["H_phi"][0]
    rng = np.random.default_rng(7)
    shape = rng.normal(size=nb) * 1e-2
    q = np.zeros(model.raw["n"])
    q[:nb], q[nb:2 * nb] = shape, 0.6 * shape  # the same curve in both planes: a plane at 31 deg
    assert 0.5 * q @ H @ q == pytest.approx(0.0, abs=1e-15)
    q[nb:2 * nb] = rng.normal(size=nb) * 1e-2  # a space curve
    assert abs(0.5 * q @ H @ q) > 1e-6


def test_the_second_order_terms_are_off_when_asked(models):
    club, m = models
    assert np.all(m[False].raw["H_phi"] == 0.0) and np.any(m[True].raw["H_phi"] != 0.0)
