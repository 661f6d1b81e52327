"""Impact detection on the continuous solution, and the default club and swing at impact."""

import numpy as np
import pytest

from golf_env.club.catalog import get_club
from golf_env.dynamics import ClubModel, ModelOptions
from golf_env.impact import BALL_RADIUS, find_impact
from golf_env.motion import DefaultSwing, TranslatedGripMotion
from golf_env.motion.base import GripMotion
from golf_env.simulate import simulate

ANGLES = ["dynamic_loft_deg", "face_angle_deg", "attack_angle_deg", "club_path_deg", "loft_change_deg",
          "droop_deg", "closure_deg", "spin_loft_deg", "dynamic_lie_deg"]


@pytest.fixture(scope="module")
def default_report():
    r = simulate()
    return r, find_impact(r)


def test_default_club_and_swing_give_realistic_impact(default_report):
    """Reference numbers section 3: 40-55 m/s, bend loft +1-4 deg, toe-down 1-5 cm, lead/lag +-6 cm,
    grip angular speed 40-48 rad/s, downswing 0.25-0.3 s, hands slowing before impact."""
    r, rep = default_report
    assert rep.impact
    assert 40 < rep["club_speed_mps"] < 55
    assert 1.0 < rep["loft_change_deg"] < 4.0
    assert 0.01 < rep["toe_down_deflection_m"] < 0.05 and rep["droop_deg"] > 0
    assert abs(rep["lead_deflection_m"]) < 0.06
    assert 40 < rep["grip_angular_speed_radps"] < 48
    assert 0.25 < rep["downswing_time_s"] < 0.30
    hands = np.linalg.norm(r.kin.velocity, axis=1)
    assert rep["grip_speed_mps"] < 0.6 * hands[r.t < rep["time_s"]].max()
    # the club is still accelerating smoothly through impact: no switched-off drive
    assert np.all(np.isfinite(r.kin.alpha))
    assert abs(rep["impact_toe_offset_m"]) < 0.05 and abs(rep["impact_high_offset_m"]) < 0.05


def test_droop_comes_from_the_head_cg_offset(default_report):
    """The same swing with the head CG moved onto the shaft axis droops far less (reference numbers 6.4)."""
    from dataclasses import replace

    club = get_club()
    on_axis = replace(club, head=replace(club.head, cg=club.head.R_CH.T @ np.array([0.03, 0.0, 0.0])))
    r2 = simulate(on_axis, DefaultSwing(club))
    rep2 = find_impact(r2)
    _, rep = default_report
    assert rep2.impact
    assert abs(rep2["droop_deg"]) < 0.35 * rep["droop_deg"]


def test_impact_time_is_found_by_root_finding_not_sampling(default_report):
    r, rep = default_report
    s = r.at(rep["time_s"])
    assert s["face_center"][0] == pytest.approx(-BALL_RADIUS, abs=1e-9)
    fine = simulate(dt=1e-4)
    rep_f = find_impact(fine)
    assert rep["time_s"] == pytest.approx(rep_f["time_s"], abs=2e-6)
    assert rep["club_speed_mps"] == pytest.approx(rep_f["club_speed_mps"], abs=2e-3)


class Waggle(GripMotion):
    """A full swing with a forward waggle at address that pushes the face through the ball's plane."""

    def __init__(self, base, amplitude=0.035, t0=None, width=0.2):
        self.base, self.a, self.w = base, amplitude, width
        self.t0 = base.t_start + 0.02 if t0 is None else t0
        self.t_start, self.t_end, self.t_impact_hint = base.t_start, base.t_end, base.t_impact_hint
        self.name = "waggle+" + base.name

    def kinematics(self, t):
        k = self.base.kinematics(t)
        u = np.clip((k.t - self.t0) / self.w, 0, 1)
        s = np.sin(np.pi * u)
        x = self.a * s**2
        dx = self.a * 2 * s * np.cos(np.pi * u) * np.pi / self.w
        ddx = self.a * 2 * np.cos(2 * np.pi * u) * (np.pi / self.w) ** 2 * ((u > 0) & (u < 1))
        k.position[:, 0] += x
        k.velocity[:, 0] += dx
        k.acceleration[:, 0] += ddx
        return k


def test_full_swing_impact_is_the_downswing_strike_not_an_earlier_crossing():
    base = DefaultSwing(full_swing=True)
    motion = Waggle(base)
    r = simulate(motion=motion, dt=5e-4)
    x, v = r.face_center
    g = x[:, 0] + BALL_RADIUS
    near = np.all(np.abs(x[:-1, 1:]) < 0.1, axis=1)
    early = np.nonzero((g[:-1] < 0) & (g[1:] >= 0) & (v[:-1, 0] > 0) & (r.t[:-1] < 0) & near)[0]
    # the waggle really crosses the plane near the ball, moving toward the target, before the top
    assert early.size >= 1
    rep = find_impact(r)
    assert rep.impact
    assert rep["time_s"] == pytest.approx(base.t_impact_hint, abs=3e-3)
    assert 0.2 < rep["downswing_time_s"] < 0.35


def test_clean_miss_is_reported_as_a_miss_with_the_closest_approach():
    motion = TranslatedGripMotion(DefaultSwing(), offset=(0.0, 0.0, 0.30))
    rep = find_impact(simulate(motion=motion))
    assert not rep.impact
    d = rep.to_dict()
    assert d["impact"] is None and "window" in d["reason"]
    assert 0.25 < d["closest_approach"]["distance_to_ball_center_m"] < 0.4
    assert "NO IMPACT" in rep.table()


def test_impact_metrics_converge_with_modes_and_time_resolution(default_report):
    """Doubling the modes (and the Ritz basis) and refining the step 20x changes no impact angle by
    more than 0.02 deg and the speed by less than 0.02 m/s (DESIGN section 4)."""
    _, rep = default_report
    ref_model = ClubModel.build(get_club(), ModelOptions(n_bend=8, n_torsion=4, n_modes=18))
    ref = find_impact(simulate(model=ref_model, dt=5e-5))
    for k in ANGLES:
        assert rep[k] == pytest.approx(ref[k], abs=0.02), k
    assert rep["club_speed_mps"] == pytest.approx(ref["club_speed_mps"], abs=0.02)
    assert rep["lead_deflection_m"] == pytest.approx(ref["lead_deflection_m"], abs=5e-4)


class Reversed(GripMotion):
    """A motion played backwards in time: the head passes the ball moving away from the target."""

    def __init__(self, base):
        self.base, self.t_start, self.t_end = base, base.t_start, base.t_end
        self.t_impact_hint, self.handedness, self.name = None, base.handedness, f"{base.name}-reversed"

    def kinematics(self, t):
        k = self.base.kinematics(self.t_start + self.t_end - np.atleast_1d(np.asarray(t, dtype=float)))
        return type(k)(t=np.atleast_1d(np.asarray(t, dtype=float)), position=k.position, R=k.R, velocity=-k.velocity,
                       acceleration=k.acceleration, omega=-k.omega, alpha=k.alpha)


def test_a_face_crossing_the_ball_plane_away_from_the_target_is_no_impact():
    """The default swing backwards sweeps the face through the ball's plane, near the ball and fast,
    but moving away from the target: that is no strike (the same swing forwards is)."""
    r = simulate(motion=Reversed(DefaultSwing()), full_history=True)
    x, v = r.face_center
    g = x[:, 0] + BALL_RADIUS
    near = np.all(np.abs(x[:, 1:]) < 0.1, axis=1)
    back = np.nonzero((g[:-1] >= 0) & (g[1:] < 0) & near[:-1])[0]
    assert back.size >= 1 and np.all(v[back, 0] < -20.0)  # it does cross, fast, toward -X
    rep = find_impact(r)
    assert not rep.impact and "NO IMPACT" in rep.table()
    assert find_impact(simulate(motion=DefaultSwing())).impact


def test_the_crossing_detector_and_its_unpolished_root_on_a_track_with_a_known_crossing():
    """A face track whose x is an exact cubic in time crossing -R_b at a known instant between two
    nodes: the detector names the node before the crossing, and the Hermite root (before any Newton
    polish, which would hide an off-by-one node) is the crossing to rounding."""
    from golf_env.constants import BALL_RADIUS
    from golf_env.impact import WINDOW, _roots, detect

    dt, t_cross = 1e-3, 0.23737
    t = np.arange(0.0, 0.3, dt)
    a, b = 45.0, 300.0  # x(t) = -R_b + a (t - tc) + b (t - tc)^3: a crossing toward the target at tc
    x = -BALL_RADIUS + a * (t - t_cross) + b * (t - t_cross) ** 3
    v = a + 3 * b * (t - t_cross) ** 2
    face = np.zeros((1, t.size, 6))
    face[0, :, 0], face[0, :, 3] = x, v
    face[0, :, 1] = 0.001  # near the ball
    # a backswing before: moving away first, so the top is found before the crossing
    back = t < 0.05
    face[0, back, 0] = -1.0 - 5.0 * t[back]
    face[0, back, 3] = -5.0
    top, cross = np.zeros(1, dtype=np.int64), np.zeros(1, dtype=np.int64)
    detect(face, np.array([t.size]), BALL_RADIUS, WINDOW, top, cross)
    k = int(cross[0])
    assert t[k] < t_cross <= t[k + 1] and k == int(np.floor(t_cross / dt))
    t_root = np.array([t[k]])
    _roots(face, cross, t[None], BALL_RADIUS, t_root)
    assert t_root[0] == pytest.approx(t_cross, abs=1e-12)
