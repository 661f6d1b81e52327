"""The high-fidelity reference (geometrically exact beam elements on Exudyn) passes the analytic
checks the reduced model passes, agrees with the independent exact static rod, and runs the same
virtual frequency test as the reduced model (the guard against comparing different clubs)."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from golf_env.club import ClubSpec
from golf_env.club.catalog import get_club, list_clubs
from golf_env.dynamics.model import ClubModel, ModelOptions
from golf_env.dynamics.verification import beam, mode_families, tip_body
from golf_env.frequency import INCH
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


def _reduced_frequency_test(club, clamp, tip_mass):
    from dataclasses import replace

    from golf_env.club import HeadSpec

    weight = HeadSpec(mass=tip_mass, cg=np.zeros(3), inertia=np.zeros((3, 3)), face_center=np.zeros(3),
                      loft_deg=0.0, lie_deg=45.0)
    test = ClubSpec("frequency-test", replace(club.shaft, clamp=clamp, damping_ratio=0.0), weight)
    m = ClubModel.build(test, ModelOptions(n_bend=8, n_torsion=2, n_modes=None, gravity=0.0))
    bend, _ = mode_families(m)
    return np.unique(np.round(bend / (2 * np.pi), 4))[:2]


@pytest.mark.parametrize("club", list_clubs(), ids=lambda c: c.name)
def test_both_models_run_the_same_virtual_frequency_test(club):
    """5 in butt clamp, 205 g tip weight: the first two bending frequencies of the reference (32
    elements) and the reduced model agree within 0.5 % (they model the same club)."""
    ref = build_clamped(club, 32, tip_mass=0.205, clamp=5 * INCH).frequencies_hz(8)
    bend = np.unique(np.round(ref, 4))[:2]
    assert bend == pytest.approx(_reduced_frequency_test(club, 5 * INCH, 0.205), rel=5e-3)


def test_the_default_swing_on_both_models():
    """The default downswing (driver-S, no damping in either model, both starting undeformed at rest):
    the reduced model's face angle is within 0.05 deg of the beam elements' (measured 0.018 deg with
    16 elements, 0.024 with 32) and its dynamic loft within 0.15 deg (0.08 / 0.10); the first-order tip
    rotation of earlier versions missed the face angle by 0.64 deg. Speed is 0.11 m/s low and path
    0.12 deg off (the second-order dynamics still to add), asserted at 0.15 m/s and 0.2 deg."""
    from dataclasses import replace

    from golf_env.impact import find_impact
    from golf_env.motion import DefaultSwing
    from golf_env.simulate import simulate
    from golf_env.validation.reference import simulate_reference

    club = get_club("driver-S")
    club = ClubSpec(club.name, replace(club.shaft, damping_ratio=0.0), club.head)
    ref = simulate_reference(club, DefaultSwing(), 16, 1e-4, t_end=0.29).impact(club)
    red = find_impact(simulate(club, DefaultSwing(), initial_state="rest"))
    first = find_impact(simulate(club, DefaultSwing(), initial_state="rest",
                                 options=ModelOptions(second_order_rotation=False)))
    assert red["time_s"] == pytest.approx(ref["time_s"], abs=5e-4)
    assert red["face_angle_deg"] == pytest.approx(ref["face_angle_deg"], abs=0.05)
    assert red["dynamic_loft_deg"] == pytest.approx(ref["dynamic_loft_deg"], abs=0.15)
    assert red["club_speed_mps"] == pytest.approx(ref["club_speed_mps"], abs=0.15)
    assert red["club_path_deg"] == pytest.approx(ref["club_path_deg"], abs=0.2)
    assert abs(first["face_angle_deg"] - ref["face_angle_deg"]) > 0.5


def test_validate_command_writes_the_table_and_json(tmp_path):
    """The short CI case of ``golf-env validate``: one club, the default swing, 8 elements at 2e-4 s."""
    import json

    from golf_env.cli import main

    out = tmp_path / "v"
    assert main(["validate", "--elements", "8", "--dt", "2e-4", "--out", str(out)]) == 0
    rows = json.loads((out / "comparison.json").read_text())
    m = rows[0]["metrics"]
    assert abs(m["face_angle_deg"]["difference"]) < 0.1 and abs(m["club_speed_mps"]["difference"]) < 0.2
    assert rows[0]["speed_ratio"] > 100  # 8 coarse elements; 16 at 1e-4 s give ~3,500x
    assert max(abs(x) for x in rows[0]["frequency_test"]["relative_difference"]) < 5e-3
    assert "| face_angle_deg |" in (out / "table.md").read_text()
