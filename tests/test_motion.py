"""Grip motion sources: sampled poses with rotation splines (rates in W), CSV files, the default swing."""

import numpy as np
import pytest

from golf_env.motion import DefaultSwing, SampledGripMotion, write_grip_csv
from golf_env.motion.euler import from_euler313, to_euler313


def Rz(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def Rx(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])


A, B = 3.0, 1.2  # R(t) = Rz(A t) Rx(B sin t)


def analytic(t):
    R = np.array([Rz(A * ti) @ Rx(B * np.sin(ti)) for ti in t])
    ex = np.array([Rz(A * ti) @ [1.0, 0, 0] for ti in t])
    z = np.array([0, 0, 1.0])
    w = A * z + (B * np.cos(t))[:, None] * ex
    al = -(B * np.sin(t))[:, None] * ex + (B * np.cos(t))[:, None] * np.cross(A * z, ex)
    return R, w, al


def test_rotation_spline_rates_are_world_frame_angular_velocity():
    t = np.linspace(0, 1.0, 501)
    R, _, _ = analytic(t)
    pos = np.stack([np.sin(t), t**2, np.cos(2 * t)], 1)
    m = SampledGripMotion(t, pos, R)
    tt = np.linspace(0.1, 0.9, 37)
    k = m.kinematics(tt)
    R_e, w_e, a_e = analytic(tt)
    assert np.allclose(k.R, R_e, atol=1e-9)
    assert np.allclose(k.omega, w_e, atol=1e-7 * np.abs(w_e).max())
    assert np.allclose(k.alpha, a_e, atol=1e-5 * np.abs(a_e).max())
    # body-frame rates would differ by R^T: make sure the test can tell them apart
    body = np.einsum("nji,nj->ni", R_e, w_e)
    assert not np.allclose(body, w_e, atol=0.1)
    assert np.allclose(k.velocity[:, 0], np.cos(tt), atol=1e-8)
    assert np.allclose(k.acceleration[:, 2], -4 * np.cos(2 * tt), atol=1e-5)


def test_euler_313_round_trip_through_theta_zero_region():
    psi = np.linspace(-3, 3, 50)
    theta = np.linspace(0.05, 3.0, 50)
    phi = np.linspace(2, -2, 50)
    R = from_euler313(psi, theta, phi)
    assert np.allclose(from_euler313(*to_euler313(R).T), R, atol=1e-12)
    assert np.allclose(R[10], Rz(psi[10]) @ Rx(theta[10]) @ Rz(phi[10]), atol=1e-12)


def test_sampled_csv_reproduces_the_motion_it_was_written_from(tmp_path):
    swing = DefaultSwing()
    kin = swing.sample(0.002)
    for deriv in (True, False):
        p = tmp_path / f"grip_{deriv}.csv"
        write_grip_csv(p, kin, derivatives=deriv)
        m = SampledGripMotion.from_csv(p)
        tt = np.linspace(swing.t_start + 0.01, swing.t_end - 0.01, 50)
        a, b = m.kinematics(tt), swing.kinematics(tt)
        assert np.allclose(a.position, b.position, atol=1e-6)
        assert np.allclose(a.R, b.R, atol=1e-6)
        assert np.allclose(a.omega, b.omega, atol=1e-3 * np.abs(b.omega).max())
        assert np.allclose(a.alpha, b.alpha, atol=1e-2 * np.abs(b.alpha).max())
        assert np.allclose(a.velocity, b.velocity, atol=1e-3 * np.abs(b.velocity).max())


def test_pose_only_csv_at_500_hz_gives_the_same_impact(tmp_path):
    """Poses sampled at 500 Hz (a motion-capture rate) carry the swing: the spline-derived rates
    reproduce the analytic swing's impact within 0.01 m/s and 0.01 deg."""
    from golf_env.impact import find_impact
    from golf_env.simulate import simulate

    swing = DefaultSwing()
    p = tmp_path / "grip.csv"
    write_grip_csv(p, swing.sample(0.002), derivatives=False)
    a, b = find_impact(simulate(motion=swing)), find_impact(simulate(motion=SampledGripMotion.from_csv(p)))
    assert b["club_speed_mps"] == pytest.approx(a["club_speed_mps"], abs=0.01)
    for k in ("dynamic_loft_deg", "face_angle_deg", "loft_change_deg", "droop_deg", "attack_angle_deg"):
        assert b[k] == pytest.approx(a[k], abs=0.01), k


@pytest.mark.parametrize("hand", ["right", "left"])
def test_a_batch_of_a_motion_is_the_motion_run_faster_later_and_moved(hand):
    """MotionBatch's packed frames (the compiled path from the base's packed frames, a robot's straight from
    its rig) against the definition written out from the base's FrameKinematics: member b at time t is
    the base at s_b (t - tau_b), moved by o_b, its rates times s_b and its accelerations times s_b^2 (the
    same path run s_b times faster); the rotation is unchanged. Also for a sampled (non-robot) base."""
    from golf_env.club.catalog import get_club
    from golf_env.dynamics.drive import pack_frames
    from golf_env.motion import MotionBatch
    from golf_env.motion.robot import PendulumDrive, SwingRobot

    robot = SwingRobot(get_club().for_hand(hand), PendulumDrive(), handedness=hand)
    sampled = SampledGripMotion.from_motion(robot, dt=0.002)
    s, tau = np.array([0.97, 1.0, 1.04]), np.array([0.0, 0.003, -0.002])
    off = np.array([[0.0, 0.0, 0.0], [0.01, -0.02, 0.005], [-0.003, 0.0, 0.02]])
    t = np.linspace(0.01, 0.27, 41)[None] * np.ones((3, 1))
    for base in (robot, sampled):
        tb = t[0]
        assert np.allclose(base.packed(tb), pack_frames(base.kinematics(tb).map(lambda a: a[None]))[:, 0],
                           rtol=0, atol=1e-13)
        got = MotionBatch(base, speed_scale=s, time_shift=tau, offset=off).frames(t)  # (S, B, 24)
        for b in range(3):
            k = base.kinematics(s[b] * (t[b] - tau[b]))
            want = np.concatenate([k.position + off[b], k.R.reshape(-1, 9), s[b] * k.velocity,
                                   s[b] ** 2 * k.acceleration, s[b] * k.omega, s[b] ** 2 * k.alpha], axis=1)
            assert np.allclose(got[:, b], want, rtol=1e-14, atol=1e-12), (base.name, b)
