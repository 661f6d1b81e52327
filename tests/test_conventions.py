"""Sign conventions of the impact metrics on hand-made deflections, and the grip wrench."""

import numpy as np
import pytest

from golf_env.club.catalog import get_club
from golf_env.club.head import address_rotation
from golf_env.dynamics import ClubModel, ModelOptions
from golf_env.dynamics.drive import drive_coefficients
from golf_env.impact import impact_metrics
from golf_env.motion.base import HeldGripMotion
from golf_env.dynamics.outputs import head_point, head_state
from golf_env.simulate import simulate

LIE = np.radians(58.0)


@pytest.fixture(scope="module")
def full_model():
    return ClubModel.build(get_club(), ModelOptions(n_modes=None, gravity=0.0))


def swinging_kin(model):
    """Square address, rotating slowly about the swing-plane normal so the face moves to the target."""
    R = address_rotation(LIE)
    normal = np.cross([1.0, 0.0, 0.0], -R[:, 0])
    return HeldGripMotion(R, omega=1.0 * normal).kinematics(np.array([0.0]))


def metrics_for(model, q_modal):
    kin = swinging_kin(model)
    s = head_state(model, kin, q_modal, np.zeros_like(q_modal))
    return impact_metrics(s), s


def static_bend(model, accel_C):
    """Modal state of the club bent quasi-statically by a uniform frame acceleration (m/s^2, in C)."""
    return model.quasi_static(drive_coefficients(np.asarray(accel_C, float), np.zeros(3), np.zeros(3)))


def test_undeformed_club_at_square_address_reports_its_static_angles(full_model):
    m, s = metrics_for(full_model, np.zeros(full_model.n_modes))
    head = full_model.club.head
    assert m["dynamic_loft_deg"] == pytest.approx(head.loft_deg, abs=1e-9)
    assert m["face_angle_deg"] == pytest.approx(head.face_angle_deg, abs=1e-9)
    assert m["dynamic_lie_deg"] == pytest.approx(head.lie_deg, abs=1e-9)
    v = np.cross(s["kin"].omega[0], s["face_center"] - s["kin"].position[0])  # rigid rotation about the butt
    assert m["club_path_deg"] == pytest.approx(np.degrees(np.arctan2(-v[1], v[0])), abs=1e-9)
    assert m["attack_angle_deg"] == pytest.approx(np.degrees(np.arctan2(v[2], np.hypot(v[0], v[1]))), abs=1e-9)
    assert m["loft_change_deg"] == m["droop_deg"] == m["closure_deg"] == 0.0


def test_lead_bend_adds_loft(full_model):
    q = static_bend(full_model, [0.0, 0.0, -200.0])  # inertial load toward +z_C: the head leads
    m, _ = metrics_for(full_model, q)
    assert m["lead_deflection_m"] > 0.005
    assert m["loft_change_deg"] > 0
    # the tip rotates about y_C, which is inclined at the lie: sin(lie) of it is loft
    d_loft = m["dynamic_loft_deg"] - full_model.club.head.loft_deg
    assert d_loft == pytest.approx(np.sin(LIE) * m["loft_change_deg"], rel=0.08)


def test_toe_down_bend_gives_positive_droop_and_drops_the_toe(full_model):
    q = static_bend(full_model, [0.0, -200.0, 0.0])  # load toward +y_C (toward the golfer and down)
    m, s = metrics_for(full_model, q)
    assert m["toe_down_deflection_m"] > 0.005 and m["droop_deg"] > 0
    kin = swinging_kin(full_model)
    toe_H = full_model.club.head.face_center + np.array([0.0, -0.04, 0.0])
    s0 = head_state(full_model, kin, np.zeros_like(q), np.zeros_like(q))
    d = kin.drive(0.0)
    toe_bent = head_point(full_model, kin, q[None], 0 * q[None], d, toe_H)[0][0]
    toe_rest = head_point(full_model, kin, 0 * q[None], 0 * q[None], d, toe_H)[0][0]
    # the toe drops more than the face centre does
    assert (toe_bent[2] - toe_rest[2]) < (s["face_center"][2] - s0["face_center"][2]) - 1e-4


def test_twist_about_the_shaft_axis_opens_the_face_and_reads_as_negative_closure(full_model):
    raw = np.zeros(full_model.Phi.shape[0])
    nb = full_model.options.n_bend
    raw[2 * nb] = 0.02  # positive twist coordinate: rotation about +x_C
    q = np.linalg.solve(full_model.Phi, raw)
    m, _ = metrics_for(full_model, q)
    assert m["closure_deg"] < 0
    assert m["face_angle_deg"] > 0  # open
    assert m["face_angle_deg"] == pytest.approx(-np.sin(LIE) * m["closure_deg"], rel=0.03)


def test_grip_wrench_of_a_club_held_still_under_gravity():
    model = ClubModel.build(get_club())
    R = address_rotation(LIE)
    r = simulate(motion=HeldGripMotion(R, duration=0.01), model=model, dt=5e-4)
    F, M = r.grip_wrench
    club = model.club
    mass = club.mass
    g = 9.81
    assert F[0] == pytest.approx([0.0, 0.0, mass * g], abs=1e-3 * mass * g)
    # moment about the butt = r_cg x (m g z): rigid-club CG from the spec
    s = np.linspace(0, club.shaft.length, 2001)
    mu = club.shaft.mass_per_length(s)
    first = np.trapezoid(mu * s, s) * R[:, 0] + club.head.mass * (R @ (np.array([club.shaft.length, 0, 0])
                                                                       + club.head.R_CH @ club.head.cg))
    M_expected = np.cross(first, [0.0, 0.0, g])
    assert np.allclose(M[0], M_expected, atol=0.01 * np.linalg.norm(M_expected))


def test_grip_wrench_in_steady_rotation_is_the_centripetal_force():
    model = ClubModel.build(get_club(), ModelOptions(gravity=0.0))
    R = address_rotation(LIE)
    w = 10.0 * np.array([1.0, 0.0, 0.0])  # spin about the target line through the butt
    r = simulate(motion=HeldGripMotion(R, duration=0.01, omega=w), model=model, dt=5e-4)
    F, _ = r.grip_wrench
    club = model.club
    s = np.linspace(0, club.shaft.length, 2001)
    first_C = np.array([np.trapezoid(club.shaft.mass_per_length(s) * s, s), 0, 0]) + club.head.mass * (
        np.array([club.shaft.length, 0, 0]) + club.head.R_CH @ club.head.cg)
    first = R @ first_C
    F_expected = np.cross(w, np.cross(w, first))  # sum m a for the rigid club
    assert np.allclose(F[0], F_expected, atol=0.01 * np.linalg.norm(F_expected))
