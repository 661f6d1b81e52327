"""The shaft's bending strain and tip slope (ClubModel.bending_strain, tip_slope_deg) against beam
statics, scripted swings far below the break strain, and RobotSwing-v4 ending an overloaded shaft as a
physical failure instead of a divergence (issue 25, point 4)."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from golf_env.club.catalog import get_club
from golf_env.club.shaft import BREAK_STRAIN
from golf_env.constants import GRAVITY
from golf_env.dynamics import ClubModel, drive_coefficients
from golf_env.dynamics.model import MAX_TIP_SLOPE_DEG
from golf_env.robots import list_profiles, load_profile
from golf_env.simulate import simulate

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("club", ["driver-L", "driver-X"])
@pytest.mark.parametrize("axis", [1, 2])
def test_strain_and_slope_of_a_cantilever_under_its_own_weight(club, axis):
    # the club held still with gravity across the shaft: the moment at the clamp is g (m_h arm + int rho A
    # (s - clamp) ds), the outer fibre's strain M r / EI there; the tip slope int M(s) / EI(s) ds
    m = ClubModel.build(get_club(club))
    sh, g = m.club.shaft, GRAVITY
    A = np.zeros(3)
    A[axis] = g
    q = m.quasi_static(drive_coefficients(A, np.zeros(3), np.zeros(3)))
    s = np.linspace(sh.clamp, sh.length, 4001)
    tip = m.raw["L"] + m.raw["cC"][0]  # the head's CG along the shaft
    rho_a = np.asarray(sh.mass_per_length(s), dtype=float)
    tail = np.array([np.trapezoid(rho_a[k:] * (s[k:] - x), s[k:]) for k, x in enumerate(s)])
    M = g * (m.club.head.mass * (tip - s) + tail)
    EI = np.asarray((sh.EI_z if axis == 1 else sh.EI_y)(s), dtype=float)
    r0 = np.sqrt(2 * float(np.asarray(sh.rotary_inertia(sh.clamp))) / float(np.asarray(sh.mass_per_length(sh.clamp))))
    assert m.bending_strain(q) == pytest.approx(M[0] * r0 / EI[0], rel=0.02)
    assert m.tip_slope_deg(q) == pytest.approx(np.degrees(np.trapezoid(M / EI, s)), rel=0.02)


def test_scripted_swings_stay_far_below_the_break_strain():
    # every shipped profile on the soft and the stiff driver: <= 0.4 % strain (graphite breaks at 0.8 %)
    # and the tip within 20 deg (the model's range ends at 40)
    for club in ("driver-L", "driver-X"):
        model = ClubModel.build(get_club(club))
        for name in list_profiles():
            r = simulate(model=model, motion=load_profile(name).motion(model.club))
            assert np.max(model.bending_strain(r.q)) < 0.5 * BREAK_STRAIN, (club, name)
            assert np.max(model.tip_slope_deg(r.q)) < 0.5 * MAX_TIP_SLOPE_DEG, (club, name)


def test_a_full_brake_overloads_the_shaft_instead_of_diverging():
    # the arm braked throughout with the wrist free: the club whirls and its shaft bends without bound;
    # v2 ends it when it passes the break strain, v1 (no limit) went on until the model diverged
    import gymnasium as gym

    ends = {}
    for env_id in ("golf_env/RobotSwing-v4", "golf_env/RobotSwing-v1"):
        env = gym.make(env_id)
        env.reset(seed=0)
        for _ in range(400):
            obs, reward, term, trunc, info = env.step(np.array([-1.0, 0.0, 0.0], np.float32))
            if term or trunc:
                break
        model, q = env.unwrapped.physics.model, env.unwrapped.physics.club.q
        load = max(model.bending_strain(q)[0] / BREAK_STRAIN, model.tip_slope_deg(q)[0] / MAX_TIP_SLOPE_DEG)
        ends[env_id] = (info.get("failure"), reward, bool(np.all(np.isfinite(obs))), load)
        env.close()
    failure, reward, finite, load = ends["golf_env/RobotSwing-v4"]
    assert failure == "overload" and reward == -1.0 and finite
    assert 1.0 < load < 1.2  # caught on the step it passed a limit (strain or tip slope)
    assert ends["golf_env/RobotSwing-v1"][0] == "diverged"


def test_fuzzed_episodes_never_diverge():
    # random, constant and bang-bang actions over 1,000 episodes (the benchmark runs 10,000)
    r = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "fuzz_robot_swing.py"), "--episodes", "1000",
                        "--envs", "256", "--seed", "3"], capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr
    assert "diverged: 0 of " in r.stdout, r.stdout
    assert "overload" in r.stdout  # the limit is what ends the violent ones
