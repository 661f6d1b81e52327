"""SwingTuning-v2 on a grip-motion base (a grip CSV or a recorded swing): the corrections' kinematics
are consistent (analytic derivatives against finite differences), zero correction is the base swing
exactly, the tempo speeds the club up and the roll opens the face, and both checkers pass."""

import warnings

import gymnasium as gym
import numpy as np
import pytest

import golf_env  # noqa: F401
from golf_env.club.catalog import get_club
from golf_env.envs.physics import STRIKE_SIM_DT
from golf_env.impact import find_impact
from golf_env.motion import get_motion
from golf_env.motion.corrections import CorrectedMotion
from golf_env.simulate import simulate


def test_corrected_kinematics_are_the_derivatives_of_the_corrected_pose():
    base = get_motion("default-full", get_club())
    m = CorrectedMotion(base, t_top=0.0, t_impact=0.275, tempo=1.08, rotation_deg=(3.0, -4.0, 2.0))
    t = np.linspace(m.t_start + 0.01, m.t_end - 0.01, 3001)
    h = 1e-6
    k, kp, km = m.kinematics(t), m.kinematics(t + h), m.kinematics(t - h)
    assert np.abs((kp.position - km.position) / (2 * h) - k.velocity).max() < 1e-6
    assert np.abs((kp.velocity - km.velocity) / (2 * h) - k.acceleration).max() < 1e-3
    W = ((kp.R - km.R) / (2 * h)) @ k.R.transpose(0, 2, 1)
    assert np.abs(np.stack([W[:, 2, 1], W[:, 0, 2], W[:, 1, 0]], 1) - k.omega).max() < 1e-6
    assert np.abs((kp.omega - km.omega) / (2 * h) - k.alpha).max() < 1e-3
    # the full rotation is reached at the base's impact (on the corrected clock) and held after it
    from scipy.spatial.transform import Rotation

    ti = m.t_impact_hint
    extra = Rotation.from_matrix(base.kinematics(m._clock(np.array([ti]))[0]).R[0].T @ m.kinematics(ti).R[0])
    assert np.degrees(extra.as_rotvec()) == pytest.approx([3.0, -4.0, 2.0], abs=1e-9)
    zero = CorrectedMotion(base, 0.0, 0.275)
    kb, kz = base.kinematics(t[t < base.t_end]), zero.kinematics(t[t < base.t_end])
    for f in ("position", "R", "velocity", "acceleration", "omega", "alpha"):
        assert np.array_equal(getattr(kb, f), getattr(kz, f)), f


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    """A 'golf-env mocap' result folder of the shipped capture, and its grip CSV."""
    pytest.importorskip("ezc3d")
    from pathlib import Path

    from golf_env.mocap.pipeline import process_capture, write_recording
    from golf_env.mocap.synthetic import GRIP, HEAD

    data = Path(__file__).resolve().parents[1] / "examples" / "data"
    folder = tmp_path_factory.mktemp("rec") / "swing"
    folder.mkdir()
    rec, cmp = process_capture(data / "synthetic_swing.c3d", get_club(), GRIP, HEAD, data / "synthetic_calibration.c3d")
    write_recording(folder, rec, cmp)
    return folder


def test_zero_correction_is_the_recorded_swing_and_the_knobs_move_it_the_right_way(recorded):
    env = gym.make("golf_env/SwingTuning-v2", base=str(recorded)).unwrapped
    obs, _ = env.reset(seed=0)
    ref = find_impact(simulate(env.club, env.motion, dt=STRIKE_SIM_DT))  # the env's club step (2 ms)
    _, r0, term, trunc, info = env.step(np.zeros(4, dtype=np.float32))
    assert term and not trunc and "impact" in info
    for k in ("club_speed_mps", "face_angle_deg", "club_path_deg", "dynamic_loft_deg"):
        assert info["impact"][k] == pytest.approx(ref[k], abs=1e-9), k
    assert r0 == pytest.approx(np.exp(-0.03 * abs(ref["face_angle_deg"])) * np.exp(-0.03 * abs(ref["club_path_deg"]))
                               * np.exp(-0.03 * 1e3 * np.hypot(ref["impact_toe_offset_m"], ref["impact_high_offset_m"])),
                               rel=1e-9)  # speed on target, attack on target: only the face, path, offset factors
    env.reset(seed=0)
    _, _, _, _, fast = env.step(np.array([1.0, 0, 0, 0], dtype=np.float32))
    ratio = fast["impact"]["club_speed_mps"] / ref["club_speed_mps"]
    # 10 % more tempo: the rigid club's speed at impact scales by exactly 1.1; the shaft's kick (its
    # deflection rate, driven by accelerations 1.21x larger) adds a few per cent more
    assert 1.09 < ratio < 1.15
    env.reset(seed=0)
    _, _, _, _, open_ = env.step(np.array([0, 1.0, 0, 0], dtype=np.float32))
    opened = open_["impact"]["face_angle_deg"] - ref["face_angle_deg"]
    assert 3.0 < opened < 7.0  # 5 deg of roll about the shaft opens the face by about as much
    env.close()


def test_motion_base_passes_both_checkers(recorded):
    from gymnasium.utils.env_checker import check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check

    env = gym.make("golf_env/SwingTuning-v2", base=str(recorded / "grip.csv"))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped, skip_render_check=True)
        sb3_check(env.unwrapped, warn=True)
    assert [str(w.message) for w in caught] == []
    rng = np.random.default_rng(3)
    for a in (rng.uniform(-1, 1, 4), np.array([-1e9, 1e9, -1.0, 1e9])):
        env.unwrapped.reset(seed=0)
        obs, r, term, _, info = env.unwrapped.step(a.astype(np.float32))
        assert np.all(np.isfinite(obs)) and np.isfinite(r) and term
    env.unwrapped.reset(seed=0)
    with pytest.raises(ValueError, match="non-finite entries"):
        env.unwrapped.step(np.array([np.nan, np.inf, -np.inf, 1.0], dtype=np.float32))
    with pytest.raises(Exception, match="grip CSV or a 'golf-env mocap' result folder"):
        gym.make("golf_env/SwingTuning-v2", base=str(recorded / "none.csv"))
