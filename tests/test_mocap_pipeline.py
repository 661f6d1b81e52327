"""The recorded-swing pipeline end to end on synthetic captures with a known grip motion."""

import numpy as np
import pytest

from golf_env.club.catalog import get_club
from golf_env.errors import ConfigError
from golf_env.impact import find_impact
from golf_env.mocap.pipeline import recover_swing
from golf_env.mocap.synthetic import GRIP, HEAD, lab_frame, synthetic_calibration_trial, synthetic_capture
from golf_env.simulate import simulate

pytest.importorskip("ezc3d")
LAB = lab_frame(25.0, (1.0, -2.0, 0.3))  # a lab turned 25 deg about the vertical and shifted


def recovered(noise, seed=0, **kw):
    club = get_club()
    cap = synthetic_capture(club, noise_mm=noise, lab=LAB, seed=seed)
    rec = recover_swing(cap.captured, club, GRIP, HEAD, calibration=synthetic_calibration_trial(club, noise_mm=noise,
                                                                                               lab=LAB), **kw)
    return (club, cap, rec, *cap.pose_errors(rec.grip))


@pytest.fixture(scope="module")
def noisy():
    """The default synthetic capture: 0.5 mm RMS noise bounded at 1 mm, gaps, a swap, lab turned."""
    club, cap, rec, butt_rms, ang_rms = recovered(0.5)
    return club, cap, rec, butt_rms, ang_rms, find_impact(simulate(club, cap.known_over(rec.grip)))


def test_noise_free_capture_gives_back_the_known_grip_motion_and_impact():
    """Lab frame, calibration, frames and splines are exact: the only difference left is the
    capture's sampling (500 Hz) and the filter (its top cut-off at 30 Hz here)."""
    club, cap, rec, butt_rms, ang_rms = recovered(0.0, f_hi=30.0)
    assert butt_rms < 0.5e-3 and ang_rms < 0.05
    a = find_impact(simulate(club, cap.known_over(rec.grip)))
    b = find_impact(simulate(club, rec.grip))
    t0 = cap.motion.t_start  # the recovered motion runs on capture time
    assert b["time_s"] == pytest.approx(a["time_s"] - t0, abs=1e-3)
    assert b["club_speed_mps"] == pytest.approx(a["club_speed_mps"], abs=0.1)
    for k in ("face_angle_deg", "dynamic_loft_deg", "club_path_deg", "attack_angle_deg"):
        assert b[k] == pytest.approx(a[k], abs=0.06), k  # measured: loft 0.052, face 0.025, path 0.023 deg
    # starting at the still address, quasi-static equilibrium is the club's real state: the known
    # motion from there gives the full-history truth (waggle included); from the paper's trim point
    # (the takeaway's speed inflection, peak acceleration) it reads the club speed 1.8 m/s high
    truth = find_impact(cap.result)
    assert a["club_speed_mps"] == pytest.approx(truth["club_speed_mps"], abs=0.1)
    _, _, rec_i, _, _ = recovered(0.0, f_hi=30.0, start="inflection")
    late = find_impact(simulate(club, cap.known_over(rec_i.grip)))
    assert abs(late["club_speed_mps"] - truth["club_speed_mps"]) > 1.0
    # the measured head (head markers -> face) gives the known head's speed at impact within 1 %
    meas = rec.measured_impact()
    assert meas["club_speed_mps"] == pytest.approx(truth["club_speed_mps"], rel=0.01)
    assert meas["face_angle_deg"] == pytest.approx(truth["face_angle_deg"], abs=0.1)


def test_noisy_capture_meets_the_grip_pose_targets(noisy):
    """Noise, gaps, a swap: butt RMS < 2 mm, orientation RMS < 1 deg (issue 4 targets)."""
    _, _, rec, butt_rms, ang_rms, _ = noisy
    assert rec.log["swapped_frames_GRIP1"] == 20 and len(rec.log["gaps_patched"]) == 3
    assert butt_rms < 2e-3 and ang_rms < 1.0


def test_noisy_capture_gives_the_grip_angular_speed_at_impact_within_one_percent(noisy):
    club, cap, rec, _, _, ref = noisy
    known = cap.motion.kinematics(np.array([ref["time_s"]]))
    got = rec.grip.kinematics(np.array([ref["time_s"] - cap.motion.t_start]))
    assert np.linalg.norm(got.omega) == pytest.approx(np.linalg.norm(known.omega), rel=0.01)


def test_noisy_capture_drives_the_club_to_the_known_impact(noisy):
    """The flexible club simulated on the recovered motion and on the known motion (same span, both
    from quasi-static equilibrium at the still address) agree at impact within 0.3 m/s and 0.3 deg."""
    club, cap, rec, _, _, ref = noisy
    got = find_impact(simulate(club, rec.grip))
    assert got["club_speed_mps"] == pytest.approx(ref["club_speed_mps"], abs=0.3)
    for k in ("face_angle_deg", "dynamic_loft_deg"):
        assert got[k] == pytest.approx(ref[k], abs=0.3), k


def test_the_targets_hold_over_noise_seeds():
    """Five other noise draws: simulated impact within 0.3 m/s and 0.3 deg, grip angular speed
    at impact within 1 % (measured max over 10 seeds: 0.24 m/s, 0.13 deg, 0.74 %)."""
    for seed in range(1, 6):
        club, cap, rec, _, _ = recovered(0.5, seed=seed)
        ref = find_impact(simulate(club, cap.known_over(rec.grip)))
        got = find_impact(simulate(club, rec.grip))
        assert abs(got["club_speed_mps"] - ref["club_speed_mps"]) < 0.3, seed
        assert abs(got["face_angle_deg"] - ref["face_angle_deg"]) < 0.3, seed
        assert abs(got["dynamic_loft_deg"] - ref["dynamic_loft_deg"]) < 0.3, seed
        assert got["grip_angular_speed_radps"] == pytest.approx(ref["grip_angular_speed_radps"], rel=0.01), seed


def test_without_a_ball_marker_the_address_route_is_refused_and_the_capture_alone_calibrates():
    """No trial, no calibration markers, no marker-set file, no BALL marker: asked for, the address
    calibration refuses (it needs the ball to place the club); by default the capture alone calibrates."""
    club = get_club()
    cap = synthetic_capture(club, noise_mm=0.0, ball_markers=False)
    with pytest.raises(ConfigError, match=r"field 'BALL': the address calibration needs the ball's position"):
        recover_swing(cap.captured, club, GRIP, HEAD, address=True)
    rec = recover_swing(cap.captured, club, GRIP, HEAD)
    assert rec.log["calibration_route"]["method"] == "capture"


def test_ball_strike_does_not_smear_into_the_pre_impact_head_speed():
    """The head markers lose 30 % of their speed in one frame at impact: filtering up to the strike
    and after it separately keeps the measured pre-impact head speed within 1 % of the known one."""
    club = get_club()
    cap = synthetic_capture(club, lab=LAB, strike=0.3)
    trial = synthetic_calibration_trial(club, lab=LAB)
    rec = recover_swing(cap.captured, club, GRIP, HEAD, calibration=trial)
    assert rec.strike_frame is not None
    truth = find_impact(cap.result)
    meas = rec.measured_impact()
    assert meas["club_speed_mps"] == pytest.approx(truth["club_speed_mps"], rel=0.01)
    # the same capture filtered straight through the strike reads the speed low
    from golf_env.mocap import pipeline

    orig = pipeline.detect_strike
    try:
        pipeline.detect_strike = lambda ms, head, drop=0.15: None
        smeared = recover_swing(cap.captured, club, GRIP, HEAD, calibration=trial).measured_impact()
    finally:
        pipeline.detect_strike = orig
    assert abs(smeared["club_speed_mps"] - truth["club_speed_mps"]) > abs(meas["club_speed_mps"]
                                                                          - truth["club_speed_mps"])


def test_same_capture_in_mm_y_up_csv_m_z_up_csv_and_mm_z_up_c3d_gives_the_same_grip_motion(tmp_path):
    from pathlib import Path

    from golf_env.mocap import read_markers, write_marker_csv

    data = Path(__file__).parent.parent / "examples" / "data"
    club = get_club()
    trial = read_markers(data / "synthetic_calibration.c3d")
    c3d = read_markers(data / "synthetic_swing.c3d")  # mm, Z up
    write_marker_csv(tmp_path / "swing_m_z.csv", c3d, units="m", vertical="z")
    a = recover_swing(c3d, club, GRIP, HEAD, calibration=trial)
    t = a.grip._t
    ka = a.grip.kinematics(t)
    for path in (data / "synthetic_swing.csv", tmp_path / "swing_m_z.csv"):  # mm Y up (shipped); m Z up
        b = recover_swing(read_markers(path), club, GRIP, HEAD, calibration=trial)
        assert np.array_equal(b.grip._t, t)
        kb = b.grip.kinematics(t)
        assert np.allclose(ka.position, kb.position, atol=2e-5), path  # file precision: float32 C3D, 1e-6 m CSV
        assert np.allclose(ka.R, kb.R, atol=2e-4), path
