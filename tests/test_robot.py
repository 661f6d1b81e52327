"""Swing robots and their profiles: calibration to speed for every catalogue driver, forward
kinematics, the passive-wrist pendulum's energy, handedness, repeatability, bad profile files."""

from pathlib import Path

import numpy as np
import pytest
import yaml

from golf_env.club.catalog import get_club, list_clubs
from golf_env.errors import ConfigError
from golf_env.constants import MPH
from golf_env.impact import find_impact, find_impacts
from golf_env.robots import list_profiles, load_profile
from golf_env.motion.robot import PendulumDrive, ProgrammedDrive, SwingPlane, SwingRobot
from golf_env.simulate import simulate, simulate_batch

SHIPPED = ["amateur", "golflabs-draw", "golflabs-fade", "iron-byron", "slow-swing", "tour-average", "usga-ods"]
TARGET_MPH = {"iron-byron": 109, "usga-ods": 120, "tour-average": 113, "amateur": 93, "slow-swing": 80}


def test_shipped_profiles_are_found_by_name_with_published_targets():
    assert set(SHIPPED) <= set(list_profiles())
    for name, mph in TARGET_MPH.items():
        assert load_profile(name).target_speed == pytest.approx(mph * MPH)


@pytest.mark.parametrize("club", list_clubs(), ids=lambda c: c.name)
@pytest.mark.parametrize("name", SHIPPED)
def test_calibrated_profile_meets_its_promises(name, club):
    """Target speed within 0.5 %, struck within 10 mm of the face centre, 0.2-0.35 s downswing,
    and the path / face / attack signs the profile promises."""
    prof = load_profile(name)
    rep = find_impact(simulate(club, prof.motion(club)))
    assert rep.impact
    assert rep["club_speed_mps"] == pytest.approx(prof.target_speed, rel=1e-9)
    assert np.hypot(rep["impact_toe_offset_m"], rep["impact_high_offset_m"]) < prof.strike_tolerance
    assert 0.2 < rep["downswing_time_s"] < 0.35
    if abs(prof.attack_deg) >= 0.5:
        assert np.sign(rep["attack_angle_deg"]) == np.sign(prof.attack_deg)
    if name == "golflabs-draw":
        assert rep["club_path_deg"] > 1.0 and rep["face_to_path_deg"] < -0.5  # in-to-out, face closed to path
    if name == "golflabs-fade":
        assert rep["club_path_deg"] < -1.0 and rep["face_to_path_deg"] > 0.5  # out-to-in, face open to path
    if name == "tour-average":
        assert -3.0 < rep["attack_angle_deg"] < 3.0


def test_calibration_is_cached_per_profile_and_club():
    prof = load_profile("iron-byron")
    a = prof.calibrate(get_club("driver-R"))
    assert prof.calibrate(get_club("driver-R")) is a
    assert prof.calibrate(get_club("driver-X")) is not a


def test_forward_kinematics_matches_a_hand_computed_pose():
    club = get_club()
    lie = club.head.lie
    robot = SwingRobot(club, PendulumDrive(), arm_length=0.7)
    c, s = np.cos(lie), np.sin(lie)
    e1, e2 = np.array([1.0, 0, 0]), np.array([0.0, c, s])
    n = np.cross(e1, e2)
    # arm 30 deg forward, club pointing to the target (90 deg), forearm rolled 90 deg
    ta, tc, rho = np.radians(30.0), np.pi / 2, np.pi / 2
    z = np.zeros(1)
    k = robot.kinematics_from_joints(z, (np.array([ta]), z, z), (np.array([tc]), z, z), (np.array([rho]), z, z))
    butt = robot.hub + 0.7 * (np.sin(ta) * e1 - np.cos(ta) * e2)
    assert np.allclose(k.position[0], butt, atol=1e-12)
    # by hand: at square address y_C = -n and z_C = e1; turning the club 90 deg about n points the
    # shaft along e1 (to the target), keeps y_C = -n and turns z_C onto e2; rolling 90 deg about the
    # shaft then carries y_C -> z_C = e2 and z_C -> -y_C = n
    assert np.allclose(k.R[0], np.column_stack([e1, e2, n]), atol=1e-12)


def test_passive_wrist_arm_conserves_energy_without_drive_or_damping():
    club = get_club()
    plane = SwingPlane.through_shaft(club.head.lie)
    free = PendulumDrive(hub_torque=0.0, release_time=-10.0, release_torque=0.0, hold_damping=0.0)
    prm = free.params(club, plane, 0.62)
    from golf_env.motion.robot import pendulum_rk4

    Y, _ = pendulum_rk4(prm, np.array([-2.0, -3.2, 3.0, -4.0]), 1e-4, 3000)
    r, m2, l2, I2, m1, l1, I1, gp = prm[:8]
    th1, th2, w1, w2 = Y.T
    T = 0.5 * ((I1 + m2 * r * r) * w1**2 + 2 * m2 * r * l2 * np.cos(th1 - th2) * w1 * w2 + I2 * w2**2)
    V = -(m1 * l1 + m2 * r) * gp * np.cos(th1) - m2 * l2 * gp * np.cos(th2)
    E = T + V
    assert np.ptp(T) > 1.0  # a real exchange of energy between the links and gravity
    assert np.max(np.abs(E - E[0])) / np.max(T) < 1e-3


def test_left_handed_robot_is_the_exact_mirror_image():
    club = get_club()
    right = SwingRobot(club, PendulumDrive(), path_deg=2.0, attack_deg=-1.0, face_roll_deg=1.5)
    left = SwingRobot(club.mirrored(), PendulumDrive(), path_deg=2.0, attack_deg=-1.0, face_roll_deg=1.5,
                      handedness="left")
    t = np.linspace(0.0, right.t_end, 301)
    a, b = right.kinematics(t), left.kinematics(t)
    S = np.array([1.0, -1.0, 1.0])
    assert np.allclose(b.position, a.position * S, atol=1e-12)
    assert np.allclose(b.R, S[:, None] * a.R * S[None, :], atol=1e-12)
    assert np.allclose(b.omega, -S * a.omega, atol=1e-9)  # a pseudo-vector
    # the simulated heads mirror too, and the report reads the same for both hands
    ra, rb = simulate(club, right), simulate(club.mirrored(), left)
    assert np.allclose(rb.face_center[0], ra.face_center[0] * S, atol=1e-9)
    pa, pb = find_impact(ra), find_impact(rb)
    for k in ("club_speed_mps", "dynamic_loft_deg", "face_angle_deg", "club_path_deg", "droop_deg",
              "closure_deg", "toe_down_deflection_m", "impact_toe_offset_m"):
        assert pb[k] == pytest.approx(pa[k], abs=1e-7), k
    with pytest.raises(ConfigError, match="left-handed club"):
        simulate(club, left)


def test_repeat_swings_spread_like_the_profile_says():
    prof = load_profile("tour-average")
    club = get_club()
    batch = prof.sample(200, seed=7, club=club)
    speeds = np.array([r["club_speed_mps"] for r in find_impacts(simulate_batch(club, batch))])
    sd = speeds.std(ddof=1) / speeds.mean()
    assert sd == pytest.approx(prof.repeatability.speed_sd_pct / 100, rel=0.15)
    again = prof.sample(200, seed=7, club=club)
    assert np.array_equal(again.speed, batch.speed) and np.array_equal(again.offset, batch.offset)
    assert not np.array_equal(prof.sample(200, seed=8, club=club).speed, batch.speed)


def test_timing_jitter_changes_the_strike():
    """Releasing the wrist 2 ms early or late changes the strike (face, speed): the timing jitter is a
    real change of the swing, not a shift of the clock."""
    prof = load_profile("iron-byron")
    club = get_club()
    batch = prof.sample(3, seed=1, club=club)
    batch.speed[:] = 1.0
    batch.offset[:] = 0.0
    batch.aim[:] = 0.0
    batch.timing[:] = [-2e-3, 0.0, 2e-3]
    reps = find_impacts(simulate_batch(club, batch))
    face = [r["face_angle_deg"] for r in reps]
    speed = [r["club_speed_mps"] for r in reps]
    assert abs(face[2] - face[0]) > 0.05 or abs(speed[2] - speed[0]) > 0.05


def write_profile(tmp_path, mutate):
    from golf_env.robots.profile import profiles_dir

    d = yaml.safe_load((profiles_dir() / "iron-byron.yaml").read_text())
    mutate(d)
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(d))
    return p


BAD_PROFILES = [
    (lambda d: d["robot"].__setitem__("style", "hydraulic"), r"robot.style.*unknown drive style 'hydraulic'"),
    (lambda d: d["robot"].__setitem__("arm_length_m", -0.5), r"robot.arm_length_m.*positive link length"),
    (lambda d: d.pop("target"), r"field 'target'.*required"),
    (lambda d: d["target"].pop("club_speed_mph"), r"target.club_speed_mph.*required"),
    (lambda d: d["repeatability"].__setitem__("speed_sd_pct", -1), r"repeatability.speed_sd_pct.*>= 0"),
    (lambda d: d["setup"].__setitem__("handedness", "both"), r"setup.handedness"),
]


@pytest.mark.parametrize("mutate,message", BAD_PROFILES, ids=[m for _, m in BAD_PROFILES])
def test_bad_profile_file_fails_naming_file_and_field(tmp_path, mutate, message):
    p = write_profile(tmp_path, mutate)
    with pytest.raises(ConfigError, match=message) as e:
        load_profile(p)
    assert str(p) in str(e.value)


def test_unknown_profile_name():
    with pytest.raises(ConfigError, match="unknown robot profile 'robo-byron'"):
        load_profile("robo-byron")


def test_programmed_drive_time_scaling_is_an_exactly_faster_swing():
    """Running the servo program k times faster gives the same poses at t/k with rates x k and
    accelerations x k^2 (the flexible club then adds its own, speed-dependent kick)."""
    club = get_club()
    prof = load_profile("usga-ods")
    assert isinstance(prof.drive, ProgrammedDrive)
    slow, fast = prof.robot(club, 1.0), prof.robot(club, 1.1)
    t = np.linspace(0.01, 0.3, 40)
    a, b = slow.kinematics(t), fast.kinematics(t / 1.1)
    assert np.allclose(b.R, a.R, atol=1e-9)
    assert np.allclose(b.omega, 1.1 * a.omega, atol=1e-6 * np.abs(a.omega).max())
    assert np.allclose(b.alpha, 1.21 * a.alpha, atol=1e-5 * np.abs(a.alpha).max())
    assert np.allclose(b.velocity, 1.1 * a.velocity, atol=1e-6 * np.abs(a.velocity).max())


@pytest.mark.parametrize("name", ["iron-byron", "golflabs-draw"])
def test_full_swing_from_address_with_backswing_is_calibrated_too(name):
    """Address, backswing, transition, downswing and follow-through: the strike is the downswing's."""
    club = get_club()
    prof = load_profile(name)
    motion = prof.motion(club, full_swing=True)
    assert motion.t_start < -1.0
    r = simulate(club, motion)
    rep = find_impact(r)
    assert rep["club_speed_mps"] == pytest.approx(prof.target_speed, rel=5e-3)
    assert 0.2 < rep["downswing_time_s"] < 0.35 and rep["time_s"] > 0
    hands = np.linalg.norm(r.kin.velocity, axis=1)
    assert rep["grip_speed_mps"] < 0.7 * hands[(r.t > 0) & (r.t < rep["time_s"])].max()  # hands slow first


def test_calibration_uses_the_callers_model_options_and_step():
    """A profile calibrated on a 6-mode model at 0.5 ms meets its target on that model and step, differs
    from the default calibration, and is cached per (options, dt)."""
    from golf_env.dynamics import ClubModel, ModelOptions

    prof, club = load_profile("iron-byron"), get_club()
    opts, dt = ModelOptions(n_modes=6), 5e-4
    cal = prof.calibrate(club, options=opts, dt=dt)
    default = prof.calibrate(club)
    assert cal is not default and cal.scale != default.scale
    robot = prof.robot(club, cal.scale, cal.placement, cal.attack_input_deg)
    on_model = find_impact(simulate(model=ClubModel.build(club, opts), motion=robot, dt=dt))
    # the scale is solved until the speed is on target to SPEED_RTOL (1e-10); 1e-9 leaves room for round-off
    assert on_model["club_speed_mps"] == pytest.approx(prof.target_speed, rel=1e-9)
    assert prof.calibrate(club, options=opts, dt=dt) is cal
    assert prof.motion(club, options=opts, dt=dt).placement.tolist() == list(cal.placement)


def test_calibration_cache_is_bounded():
    from golf_env.robots.calibration import BoundedCache

    cache = BoundedCache(3)
    for k in range(10):
        cache.put(k, k * k)
        cache.get(max(0, k - 2))  # recently used entries stay
    assert len(cache) == 3 and cache.get(9) == 81 and cache.get(0) is None


def test_rig_forward_kinematics_from_joint_states_is_the_robots():
    """A rig set up standalone for a robot's impact pose has that robot's hub, and its forward
    kinematics of the robot's joint paths are the robot's swing."""
    from golf_env.motion.robot import RobotRig

    club = get_club()
    robot = SwingRobot(club, PendulumDrive(), path_deg=1.5, attack_deg=-1.0, face_roll_deg=0.5)
    pose = robot.rig.impact_pose
    rig = RobotRig(club, robot.arm_length, 1.5, -1.0, 0.5, impact_arm=pose[0], impact_club=pose[1],
                   impact_roll=pose[2])
    assert np.allclose(rig.hub, robot.hub, atol=1e-15)
    t = np.linspace(0.0, robot.t_end, 50)
    a, b = rig.kinematics(t, *robot.joint_angles(t)), robot.kinematics(t)
    for f in ("position", "R", "velocity", "acceleration", "omega", "alpha"):
        assert np.array_equal(getattr(a, f), getattr(b, f)), f


def test_joint_stepper_with_torque_inputs_swings_the_flexible_club_like_the_robot():
    """An environment's loop: the pendulum's joints stepped 1 ms at a time under the passive-wrist law's
    torques (held over each step), the rig's forward kinematics at the RK4 stage times, ClubPhysics
    stepped on them. The strike matches the robot's own continuous-law swing: the same node, the
    club speed there within 0.2 %. Without torques or gravity the joints conserve their energy."""
    from golf_env.dynamics import ClubModel, ClubPhysics
    from golf_env.motion.robot import PendulumJoints, law_torques

    club = get_club()
    drive = PendulumDrive()
    robot = SwingRobot(club, drive)
    model = ClubModel.build(club)
    joints = PendulumJoints(club, robot.plane, robot.arm_length)
    prm = drive.params(club, robot.plane, robot.arm_length)
    joints.reset([drive.arm_top, drive.arm_top + drive.beta0, 0.0, 0.0])
    phys = ClubPhysics(model, 1, 1e-3)

    def kin(t, ang, rate, acc):
        z = np.zeros(t.size)
        return robot.rig.kinematics(t, (ang[:, 0], rate[:, 0], acc[:, 0]), (ang[:, 1], rate[:, 1], acc[:, 1]),
                                    (z, z, z)).map(lambda a: a[None])

    t0, first, speed_at = 0.0, True, None
    for _ in range(400):
        tau_h, tau_w = law_torques(prm, t0, joints.state[0])
        start = joints.state.copy()
        ang, rate, acc = joints.step(tau_h, tau_w, 1e-3, 2)
        k = kin(t0 + np.array([0.0, 5e-4, 1e-3]), ang[0], rate[0], acc[0])
        if first:
            phys.reset(k)
            first = False
        phys.step(k)
        t0 += 1e-3
        if phys.impact_node[0] >= 0:
            speed_at, node = phys.club_speed()[0], int(phys.node[0])
            break
        assert np.all(np.isfinite(start))
    ref = simulate(model=model, motion=robot, full_history=True, dt=1e-3)
    ref_node = int(np.searchsorted(ref.t, find_impact(ref)["time_s"]))  # the node just after the strike
    assert node == ref_node
    assert speed_at == pytest.approx(ref.club_speed[node], rel=2e-3)  # measured 0.03 %
    free = PendulumJoints(club, robot.plane, robot.arm_length, n=2)
    free.params[7] = 0.0  # no gravity in the plane: the energy is the kinetic energy
    free.reset(np.array([[-2.0, -3.2, 3.0, -4.0], [-1.0, -1.5, 8.0, 12.0]]))
    ang, rate, _ = free.step(0.0, 0.0, 0.3, 300)
    r, m2, l2, I2, m1, l1, I1 = free.params[:7]
    T = 0.5 * ((I1 + m2 * r * r) * rate[..., 0] ** 2 + 2 * m2 * r * l2 * np.cos(ang[..., 0] - ang[..., 1])
               * rate[..., 0] * rate[..., 1] + I2 * rate[..., 1] ** 2)
    assert np.max(np.abs(T - T[:, :1]) / T[:, :1]) < 1e-9


def test_a_profile_in_mph_and_the_same_in_m_per_s_ask_for_the_same_speed(tmp_path):
    """target.club_speed_mph and target.club_speed_mps are one target: 109 mph is 48.727 m/s (the mph
    is exactly 0.44704 m/s); read as the other unit, the target would be 2.24x off."""
    from golf_env.robots.profile import load_profile

    root = Path(__file__).resolve().parents[1] / "robot_profiles"
    text = (root / "iron-byron.yaml").read_text()
    assert "club_speed_mph: 109.0" in text
    p_mps = tmp_path / "iron-byron-mps.yaml"
    p_mps.write_text(text.replace("club_speed_mph: 109.0", "club_speed_mps: 48.72736"))
    a, b = load_profile("iron-byron"), load_profile(p_mps)
    assert a.target_speed == pytest.approx(48.72736, rel=1e-9)
    assert b.target_speed == pytest.approx(a.target_speed, rel=1e-9)
    assert a.target_speed_mph == pytest.approx(109.0, rel=1e-12)
