"""The high-fidelity reference (geometrically exact beam elements on Exudyn) passes the analytic
checks the reduced model passes, agrees with the independent exact static rod, and runs the same
virtual frequency test as the reduced model (the guard against comparing different clubs)."""

from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from golf_env.club import ClubSpec
from golf_env.club.catalog import get_club, list_clubs
from golf_env.dynamics.model import ModelOptions
from golf_env.dynamics.verification import beam, tip_body
from golf_env.frequency import INCH, bending_frequencies_hz
from golf_env.validation.static_rod import solve_static

pytest.importorskip("exudyn")
from golf_env.validation.reference import build_clamped  # noqa: E402


def test_cantilever_bending_modes_match_the_analytic_roots():
    """Uniform Euler-Bernoulli cantilever: omega_n = (beta_n L)^2 sqrt(EI / (mu L^4)), beta_n L = 1.8751,
    4.6941, 7.8548; 32 elements within 1 % (measured 0.01, 0.2, 0.6 %)."""
    L, EI, mu = 1.0, 2.0, 0.5
    club = ClubSpec("uniform", beam(length=L, EI=EI, mu=mu, GJ=1.0, rhoJ=1e-6, EA=1e7), tip_body())
    f = build_clamped(club, 32, tip_mass=0.0).frequencies_hz(6)
    bend = np.unique(np.round(f, 3))[:3]  # the two planes of each mode
    analytic = np.array([1.8751, 4.6941, 7.8548]) ** 2 * np.sqrt(EI / (mu * L**4)) / (2 * np.pi)
    assert bend == pytest.approx(analytic, rel=1e-2)


def test_static_tip_load_matches_the_beam_formula():
    """A tip weight under a small lateral load field: deflection F L^3 / (3 EI) within 1 %."""
    L, EI, m, g = 1.0, 50.0, 0.2, -2.0
    club = ClubSpec("uniform", beam(length=L, EI=EI, mu=1e-4, GJ=10.0, rhoJ=1e-9, EA=1e8), tip_body())
    ref = build_clamped(club, 16, load_per_mass=[0.0, g, 0.0], tip_mass=m)
    ref.solve_static()
    assert ref.node_position(-1)[1] == pytest.approx(m * g * L**3 / (3 * EI), rel=1e-2)


@pytest.mark.parametrize("g", [(2300.0, -150.0, 400.0), (1000.0, -100.0, 150.0)])
def test_reference_and_exact_static_rod_agree(g):
    """Two independent geometrically exact models of the driver (beam elements with the head as a
    rigid body; a Kirchhoff rod by shooting) under swing-sized loads: the tip section's rotation
    within 0.02 deg (measured with 16 / 32 elements: 0.012-0.035 / 0.003-0.009 deg, converging as
    1/n^2), the tip within 0.5 mm (the elements' axial stretch, which the inextensible rod lacks)."""
    club = get_club("driver-S")
    ref = build_clamped(club, 32, load_per_mass=g)
    ref.solve_static()
    rod = solve_static(club, g, rtol=1e-9, steps=2)
    rel = np.degrees(Rotation.from_matrix(ref.node_rotation(-1).T @ rod.Q_tip).as_rotvec())
    assert np.linalg.norm(rel) < 0.02
    assert np.linalg.norm(ref.node_position(-1) - rod.tip) < 5e-4


@pytest.mark.parametrize("club", list_clubs(), ids=lambda c: c.name)
def test_both_models_run_the_same_virtual_frequency_test(club):
    """5 in butt clamp, 205 g tip weight: the first two bending frequencies of the reference (32
    elements) and the reduced model agree within 0.5 % (they model the same club)."""
    ref = build_clamped(club, 32, tip_mass=0.205, clamp=5 * INCH).frequencies_hz(8)
    bend = np.unique(np.round(ref, 4))[:2]
    reduced = np.unique(np.round(bending_frequencies_hz(club.shaft, 5 * INCH, 0.205), 4))[:2]
    assert bend == pytest.approx(reduced, rel=5e-3)


def test_the_default_swing_on_both_models():
    """The default downswing (driver-S, no damping in either model, both starting undeformed at rest),
    16 elements: the reduced model (its exact head) within a third of the goals of the beam elements
    (measured speed -0.007 m/s, face -0.007 deg, dynamic loft +0.024, path +0.003), asserted at 0.03 m/s
    and 0.05 deg. The head linear in the deflections misses speed by 0.11 m/s and path by 0.12 deg; with
    the first-order tip rotation of earlier versions too, face angle by 0.64 deg."""
    from golf_env.impact import find_impact
    from golf_env.motion import DefaultSwing
    from golf_env.simulate import simulate
    from golf_env.validation.compare import undamped
    from golf_env.validation.reference import simulate_reference

    club = undamped(get_club("driver-S"))
    ref = simulate_reference(club, DefaultSwing(), 16, 1e-4, t_end=0.29).impact(club)
    red = find_impact(simulate(club, DefaultSwing(), initial_state="rest"))
    linear = find_impact(simulate(club, DefaultSwing(), initial_state="rest", options=ModelOptions(exact_head=False)))
    first = find_impact(simulate(club, DefaultSwing(), initial_state="rest",
                                 options=ModelOptions(exact_head=False, second_order_rotation=False)))
    assert red["time_s"] == pytest.approx(ref["time_s"], abs=5e-4)
    for k, tol in (("club_speed_mps", 0.03), ("face_angle_deg", 0.05), ("dynamic_loft_deg", 0.05),
                   ("club_path_deg", 0.05), ("attack_angle_deg", 0.05)):
        assert red[k] == pytest.approx(ref[k], abs=tol), k
    assert abs(linear["club_speed_mps"] - ref["club_speed_mps"]) > 0.08
    assert abs(linear["club_path_deg"] - ref["club_path_deg"]) > 0.08
    assert abs(first["face_angle_deg"] - ref["face_angle_deg"]) > 0.5


def test_validate_command_writes_the_table_and_json(tmp_path):
    """The short CI case of ``golf-env validate``: one club, the default swing, 8 elements at 2e-4 s. The
    reduced model (its exact head, the default) meets every goal (16 elements: speed -0.007 m/s, face
    -0.007, loft change +0.019 deg, lead -0.10 mm); ``--inertia first-order`` (the head linear in the
    deflections) misses speed and path."""
    import json

    from golf_env.cli import main

    out = tmp_path / "v"
    assert main(["validate", "--elements", "8", "--dt", "2e-4", "--out", str(out)]) == 0
    rows = json.loads((out / "comparison.json").read_text())
    m = rows[0]["metrics"]
    assert rows[0]["reduced"]["exact_head"] is True
    for k, v in m.items():
        assert v["within_goal"], (k, v["difference"])
    assert rows[0]["speed_ratio"] > 100  # 8 coarse elements; 16 at 1e-4 s give ~1,400x
    assert max(abs(x) for x in rows[0]["frequency_test"]["relative_difference"]) < 5e-3
    assert "| face_angle_deg |" in (out / "table.md").read_text() and "| droop_deg |" in (out / "table.md").read_text()
    assert (out / "deformation-driver-S-default-swing.png").stat().st_size > 10_000
    # the head linear in the deflections: its head rotations at impact within a few tenths of a degree of
    # the beam elements', speed 0.1 m/s and path 0.1 deg off
    assert main(["validate", "--elements", "8", "--dt", "2e-4", "--inertia", "first-order", "--out",
                 str(tmp_path / "v1")]) == 0
    lin = json.loads((tmp_path / "v1" / "comparison.json").read_text())[0]
    assert lin["reduced"]["exact_head"] is False
    lm = lin["metrics"]
    for k in ("droop_deg", "closure_deg", "loft_change_deg"):
        assert abs(lm[k]["difference"]) < 0.3, k
    assert abs(lm["club_speed_mps"]["difference"]) > 0.08 and not lm["club_speed_mps"]["within_goal"]
    assert abs(lm["club_path_deg"]["difference"]) > 0.08


class SpinUp:
    """The club frame turned about Z_W from rest to Omega over T (a smooth ramp), then steadily."""

    def __init__(self, Omega, T, duration):
        self.Omega, self.T, self.t_start, self.t_end = Omega, T, 0.0, duration
        self.name, self.handedness, self.t_impact_hint = "spin-up", None, None

    def kinematics(self, t):
        from golf_env.dynamics.drive import FrameKinematics

        t = np.atleast_1d(np.asarray(t, dtype=float))
        W, T = self.Omega, self.T
        ramp = t < T
        th = np.where(ramp, 0.5 * W * (t - T / np.pi * np.sin(np.pi * t / T)), 0.5 * W * T + W * (t - T))
        om = np.where(ramp, 0.5 * W * (1 - np.cos(np.pi * t / T)), W)
        al = np.where(ramp, 0.5 * W * np.pi / T * np.sin(np.pi * t / T), 0.0)
        c, s = np.cos(th), np.sin(th)
        R = np.zeros((t.size, 3, 3))
        R[:, 0, 0], R[:, 0, 1], R[:, 1, 0], R[:, 1, 1], R[:, 2, 2] = c, -s, s, c, 1.0
        z = np.zeros((t.size, 3))
        return FrameKinematics(t=t, position=z, R=R, velocity=z, acceleration=z,
                               omega=np.stack([0 * t, 0 * t, om], axis=1), alpha=np.stack([0 * t, 0 * t, al], axis=1))


class TiltedSpinUp(SpinUp):
    """The same spin-up with the club frame turned 36.9 deg about its axis (x_C stays across the spin
    axis): the drive's Tait-Bryan offsets then start away from the frame Exudyn's solver failed on."""

    Q = np.array([[1.0, 0.0, 0.0], [0.0, 0.8, -0.6], [0.0, 0.6, 0.8]])

    def kinematics(self, t):
        k = super().kinematics(t)
        return type(k)(t=k.t, position=k.position, R=k.R @ self.Q, velocity=k.velocity, acceleration=k.acceleration,
                       omega=k.omega, alpha=k.alpha)


def _ring_frequency(t, z):
    zc = z - z.mean()
    up = t[1:][(zc[:-1] < 0) & (zc[1:] >= 0)]
    return (len(up) - 1) / (up[-1] - up[0])


def test_rotating_cantilever_stiffening_on_the_reference():
    """A uniform cantilever (first frequency 5.59 Hz) spun up smoothly about an axis through its clamp,
    across the beam, to 30 rad/s, with gravity along the spin axis: started undeformed, it rings about
    its sag in the out-of-plane (flapwise) mode, which the centrifugal tension stiffens to 7.63 Hz
    (Southwell). The beam elements' ring frequency agrees with the reduced model's linearised rotating
    frequency (``verification.rotating_frequencies``, checked against the Hamza-Cherif tables in
    tests/test_rotating_base.py) within 1 % (measured 0.09 % still, 0.14 % spinning), and the mean sag
    (shrunk to 54 % by the spin) within 3 % (the ringing biases the mean: 1.5 %, 2.6 %)."""
    from golf_env.dynamics.verification import build, rotating_frequencies
    from golf_env.validation.reference import simulate_reference

    club = ClubSpec("uniform", beam(length=1.0, EI=100.0, mu=1.0, GJ=50.0, rhoJ=1e-3, rhoI=5e-4, EA=1e6), tip_body())
    model = build(club.shaft, n_bend=8, n_torsion=2, gravity=9.81)
    sag = {}
    for W in (0.0, 30.0):
        motion = TiltedSpinUp(W, T=0.6, duration=1.6)
        ref = simulate_reference(club, motion, 8, 1e-3, head=False, gravity=9.81, spectral_radius=0.6)
        tail = ref.t > 0.8
        f_ref = _ring_frequency(ref.t[tail], ref.face_center[tail, 2])
        k = motion.kinematics(np.array([1.2]))
        d = k.drive(9.81)[0]
        v, w = model.tip_displacement(model.quasi_static(d))[0]
        z_red = (k.R[0] @ np.array([1.0, v, w]))[2]
        f_red = rotating_frequencies(model, d)[:3] / (2 * np.pi)
        flap = f_red[0] if W == 0 else f_red[1]  # spinning: the in-plane mode softens below the flapwise one
        assert f_ref == pytest.approx(flap, rel=1e-2), (W, f_ref, f_red)
        sag[W] = float(np.mean(ref.face_center[tail, 2]))
        assert sag[W] == pytest.approx(z_red, rel=3e-2)
    assert sag[30.0] / sag[0.0] < 0.6  # the spin really stiffens it


def test_a_moving_start_moves_every_node_rigidly_with_the_clamp(tmp_path):
    """A grip CSV cut 0.12 s into the default downswing (the butt at 8 m/s, the club turning at 6
    rad/s): the reference starts undeformed with the club frame's rigid-body velocity field, as the
    reduced model's rest start does, so its head's velocity at the start is the rigid one exactly;
    the two models then strike at the same speed within 0.15 m/s (both ring alike)."""
    from golf_env.motion import get_motion
    from golf_env.motion.sampled import SampledGripMotion, write_grip_csv
    from golf_env.validation.compare import compare_swing, undamped
    from golf_env.validation.reference import simulate_reference

    club = undamped(get_club("driver-S"))
    base = get_motion("default", club)
    write_grip_csv(tmp_path / "moving.csv", base.kinematics(np.arange(0.12, base.t_end, 0.002)))
    moving = SampledGripMotion.from_csv(tmp_path / "moving.csv")
    k0 = moving.kinematics(np.array([moving.t_start]))
    assert np.linalg.norm(k0.velocity[0]) > 5.0 and np.linalg.norm(k0.omega[0]) > 5.0
    ref = simulate_reference(club, moving, 8, 2e-4, t_end=moving.t_start + 1e-3)
    face = club.head.R_CH @ np.asarray(club.head.face_center) + np.array([club.shaft.length, 0.0, 0.0])
    rigid = k0.velocity[0] + np.cross(k0.omega[0], k0.R[0] @ face)
    assert np.allclose(ref.face_velocity[0], rigid, atol=1e-9)
    r = compare_swing(club, moving, n_elements=8, dt=2e-4)
    assert abs(r["metrics"]["club_speed_mps"]["difference"]) < 0.15


def test_a_whole_recorded_swing_strikes_in_the_downswing_on_both_models():
    """The shipped capture's grip motion from the still address through the backswing: the face passes
    the ball's plane at address too, so the reference takes golf_env.impact's rule (the first crossing
    after the top, near the ball); both models then strike at the same time and speed."""
    pytest.importorskip("ezc3d")
    from pathlib import Path

    from golf_env.mocap.pipeline import process_capture
    from golf_env.mocap.synthetic import GRIP, HEAD
    from golf_env.validation.compare import compare_swing

    data = Path(__file__).resolve().parents[1] / "examples" / "data"
    rec, _ = process_capture(data / "synthetic_swing.c3d", get_club("driver-S"), GRIP, HEAD,
                             data / "synthetic_calibration.c3d")
    r = compare_swing(get_club("driver-S"), rec.grip, n_elements=8, dt=2e-4)
    m = r["metrics"]
    assert abs(m["time_s"]["difference"]) < 1e-3
    assert abs(m["club_speed_mps"]["difference"]) < 0.3 and abs(m["face_angle_deg"]["difference"]) < 0.15


def _strongly_spined():
    """The shipped spined driver with its spine made strong: EI_z 30 % below EI_y, 35 deg off y_C."""
    import yaml

    d = yaml.safe_load((Path(__file__).resolve().parents[1] / "examples" / "data" / "driver-spined.yaml").read_text())
    d["shaft"]["EI_z"] = {"table": [[s, 0.7 * v] for s, v in d["shaft"]["EI_y"]["table"]]}
    d["shaft"]["spine_angle_deg"] = 35.0
    return ClubSpec.from_dict(d, "<strong spine>")


def test_a_spined_shaft_on_the_reference_bends_as_the_exact_rod_and_rings_as_the_reduced_model():
    """Exudyn's beam takes no coupled bending block, so a spine turns the section frames by the spine
    angle: under an off-axis load the spined driver's tip agrees with the exact rod (coupled bending)
    within 0.02 deg and 0.5 mm, and the frequency test's two split frequencies with the reduced model's
    within 0.5 %."""
    from golf_env.validation.compare import frequency_test

    club = _strongly_spined()
    g = (2300.0, -150.0, 400.0)
    ref = build_clamped(club, 32, load_per_mass=g)
    ref.solve_static()
    rod = solve_static(club, g, rtol=1e-9, steps=2)
    rel = np.degrees(Rotation.from_matrix(ref.node_rotation(-1).T @ rod.Q_tip).as_rotvec())
    assert np.linalg.norm(rel) < 0.02 and np.linalg.norm(ref.node_position(-1) - rod.tip) < 5e-4
    iso = solve_static(ClubSpec.from_dict({**club.to_dict(), "shaft": {**club.shaft.to_dict(), "spine_angle_deg": 0.0}},
                                          "<no spine angle>"), g, rtol=1e-9, steps=2)
    assert np.linalg.norm(iso.tip - rod.tip) > 5e-3  # the spine's direction matters: the test can see it
    f = frequency_test(club)
    assert f["reduced_hz"][1] / f["reduced_hz"][0] > 1.1  # the spine splits the two bending modes
    assert max(abs(x) for x in f["relative_difference"]) < 5e-3


def test_a_quasi_static_start_of_a_moving_motion_brings_the_models_together():
    """The default swing cut 0.12 s in: started undeformed, the hard ringing parts the models by ~0.6
    deg of droop; started bent in quasi-static equilibrium under gravity and the frame's acceleration
    (the reference by static solves under the rigid-body acceleration field at the bent positions, as
    the reduced model's inertial stiffness takes it), they agree on club speed within 0.01 m/s (8
    coarse elements: measured 0.0004; the loads of the straight club left 0.1 m/s), face within 0.05
    deg, droop within 0.1 deg and lead within 0.5 mm (measured -0.041, +0.069 deg, -0.33 mm)."""
    from golf_env.motion.sampled import SampledGripMotion
    from golf_env.validation.compare import compare_swing

    moving = SampledGripMotion.from_csv(Path(__file__).resolve().parents[1] / "examples" / "data" /
                                        "default-from-0.12s.csv")
    r = compare_swing(get_club("driver-S"), moving, n_elements=8, dt=2e-4, start="quasi-static")
    m = r["metrics"]
    assert abs(m["droop_deg"]["difference"]) < 0.1 and abs(m["face_angle_deg"]["difference"]) < 0.05
    assert abs(m["club_speed_mps"]["difference"]) < 0.01 and abs(m["lead_deflection_m"]["difference"]) < 5e-4
