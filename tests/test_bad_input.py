"""Bad input fails with a clear message naming the file and the field (DESIGN section 7)."""

import subprocess
import sys

import numpy as np
import pytest
import yaml

from golf_env.club import load_club, load_club_yaml
from golf_env.club.catalog import get_club
from golf_env.errors import ConfigError, SimulationError
from golf_env.motion import SampledGripMotion
from golf_env.simulate import simulate


def club_dict():
    return get_club("driver-R").to_dict()


def write(tmp_path, d, name="club.yaml"):
    p = tmp_path / name
    p.write_text(yaml.safe_dump(d))
    return p


def test_club_yaml_round_trip(tmp_path):
    p = write(tmp_path, club_dict())
    c = load_club_yaml(p)
    assert c.name == "driver-R"
    assert c.shaft.EI_y(0.5) == pytest.approx(get_club("driver-R").shaft.EI_y(0.5))


def test_negative_EI_is_rejected_with_file_and_field(tmp_path):
    d = club_dict()
    d["shaft"]["EI"] = {"table": [[0.0, 60.0], [0.6, 20.0], [1.143, -5.0]]}
    p = write(tmp_path, d)
    with pytest.raises(ConfigError) as e:
        load_club_yaml(p)
    msg = str(e.value)
    assert str(p) in msg and "shaft.EI" in msg and "positive" in msg


def test_missing_EI_is_rejected(tmp_path):
    d = club_dict()
    del d["shaft"]["EI"]
    with pytest.raises(ConfigError, match=r"shaft.EI.*required"):
        load_club_yaml(write(tmp_path, d))


BAD_CLUB_FIELDS = [  # (section, field, bad value, what the message must say)
    ("shaft", "clamp", 1.5, r"shaft.clamp.*beyond its tip"),
    ("head", "inertia", [[1e-4, 0, 0], [0, -2e-4, 0], [0, 0, 3e-4]], r"head.inertia.*positive definite"),
    ("head", "inertia", [[1e-4, 0, 0], [0, 1e-4, 0], [0, 0, 3e-4]], r"head.inertia.*triangle inequality"),
    ("shaft", "EI", {"table": [[0.4, 60.0], [1.143, 20.0]]}, r"shaft.EI.*covers"),
    ("shaft", "stiffness", 3, r"unknown field.*stiffness"),
    ("shaft", "GJ", "stiff", r"shaft.GJ.*expected a number"),
]


@pytest.mark.parametrize("section,field,value,message", BAD_CLUB_FIELDS,
                         ids=[f"{s}.{f}-{i}" for i, (s, f, _, _) in enumerate(BAD_CLUB_FIELDS)])
def test_bad_club_field_is_rejected_with_file_and_field(tmp_path, section, field, value, message):
    d = club_dict()
    d[section][field] = value
    p = write(tmp_path, d)
    with pytest.raises(ConfigError, match=message) as e:
        load_club_yaml(p)
    assert str(p) in str(e.value)


def test_yaml_exponent_without_dot_is_a_number(tmp_path):
    """PyYAML reads 2.5e6 as a string; a club file may still write it that way."""
    d = club_dict()
    d["shaft"]["EA"] = "2.5e6"
    assert load_club_yaml(write(tmp_path, d)).shaft.EA(0.5) == pytest.approx(2.5e6)


def test_unknown_club_name():
    with pytest.raises(ConfigError, match=r"unknown club 'driver-Q'"):
        load_club("driver-Q")


def grip_csv(tmp_path, rows, name="grip.csv"):
    p = tmp_path / name
    lines = ["t,x,y,z,psi,theta,phi"] + [",".join(str(v) for v in r) for r in rows]
    p.write_text("\n".join(lines) + "\n")
    return p


def good_rows(n=20):
    t = np.linspace(0, 0.1, n)
    return [[ti, 0.1 * ti, 0.0, 1.0, 0.0, 1.0 + ti, 0.0] for ti in t]


def test_csv_with_nan_is_rejected_with_row_and_column(tmp_path):
    rows = good_rows()
    rows[5][3] = float("nan")
    p = grip_csv(tmp_path, rows)
    with pytest.raises(ConfigError) as e:
        SampledGripMotion.from_csv(p)
    assert str(p) in str(e.value) and "'z'" in str(e.value) and "row 7" in str(e.value)


def test_csv_with_non_monotonic_time_is_rejected(tmp_path):
    rows = good_rows()
    rows[8][0] = rows[7][0]
    p = grip_csv(tmp_path, rows)
    with pytest.raises(ConfigError, match=r"field 't'.*increase strictly.*rows 9 and 10"):
        SampledGripMotion.from_csv(p)


def test_csv_missing_columns_is_rejected(tmp_path):
    p = tmp_path / "g.csv"
    p.write_text("t,x,y,z\n0,0,0,0\n")
    with pytest.raises(ConfigError, match=r"missing column.*psi"):
        SampledGripMotion.from_csv(p)


def violent_swing():
    """The default downswing at 5x its speed (25x its loads): the club model diverges."""
    from golf_env.motion import DefaultSwing, MotionBatch
    from golf_env.motion.base import BatchMember

    return BatchMember(MotionBatch(DefaultSwing(), speed_scale=np.array([5.0])), 0)


def test_diverging_integration_raises_simulation_error():
    with pytest.raises(SimulationError) as e:
        simulate("driver-S", violent_swing())
    assert e.value.time > 0 and "diverged" in str(e.value)


def test_classic_rk4_beyond_its_stability_bound_is_refused():
    # a 2 ms step puts the 9th mode (296 Hz) at dt omega = 3.7, beyond classic RK4's 2.83
    with pytest.raises(ConfigError, match=r"driver-S: field 'dt': classic RK4 is unstable.*expected dt < 1.5"):
        simulate("driver-S", "default", dt=2e-3, integrator="rk4")


def run_cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "golf_env.cli", *args], capture_output=True, text=True, cwd=cwd)


def test_cli_reports_bad_input_without_traceback(tmp_path):
    r = run_cli("simulate", "--club", "driver-Q", "--out", str(tmp_path / "o"))
    assert r.returncode == 2
    assert "unknown club 'driver-Q'" in r.stderr and "Traceback" not in r.stderr
    d = club_dict()
    d["shaft"]["EI"] = -3.0
    p = write(tmp_path, d)
    r = run_cli("frequency", "--club", str(p))
    assert r.returncode == 2 and "shaft.EI" in r.stderr and "Traceback" not in r.stderr
    rows = good_rows()
    rows[3][1] = "nan"
    r = run_cli("simulate", "--motion", str(grip_csv(tmp_path, rows)), "--out", str(tmp_path / "o"))
    assert r.returncode == 2 and "non-finite" in r.stderr and "Traceback" not in r.stderr


def test_sampled_motion_refuses_matrices_that_are_not_rotations():
    t = np.linspace(0.0, 0.3, 20)
    R = np.repeat(np.eye(3)[None], 20, axis=0)
    R[7] = np.diag([1.0, 1.0, -1.0])  # a reflection
    with pytest.raises(ConfigError, match=r"field 'R'.*sample 7 is not a rotation"):
        SampledGripMotion(t, np.zeros((20, 3)), R)
    R[7] = 1.01 * np.eye(3)  # not orthonormal
    with pytest.raises(ConfigError, match=r"sample 7 is not a rotation"):
        SampledGripMotion(t, np.zeros((20, 3)), R)


def test_swing_result_does_not_extrapolate_past_its_end():
    r = simulate()
    r.at(float(r.t[-1]))
    with pytest.raises(ValueError, match="outside the simulated interval"):
        r.at(float(r.t[-1]) + 0.01)
    with pytest.raises(ValueError, match="outside the simulated interval"):
        r.at(float(r.t[0]) - 0.01)


def test_more_modes_than_the_model_has_is_refused_not_clipped():
    from golf_env.dynamics.model import ClubModel, ModelOptions

    with pytest.raises(ConfigError, match=r"n_modes = 30.*12 Ritz functions"):
        ClubModel.build(get_club(), ModelOptions(n_modes=30))


def test_a_diverging_swing_names_the_club_and_the_motion():
    from golf_env.dynamics.model import ModelOptions
    from golf_env.simulate import DEFAULT_DT

    with pytest.raises(SimulationError, match=rf"club driver-S on motion default-swing x1\[0\]; step {DEFAULT_DT:g} s"):
        simulate("driver-S", violent_swing(), options=ModelOptions(n_modes=12))


def test_every_printed_number_is_finite_or_the_command_fails(tmp_path):
    """Issue 26, point 5: an impact.json holding NaN is refused naming the metric (view and plot print
    from it); the robot test's terminal table shows a source that never struck as "n/a", not "nan"; the
    mocap command fails, before writing, on a comparison holding a non-finite number it would print."""
    import json
    import math
    from types import SimpleNamespace

    from golf_env.cli.commands.mocap import _check_finite
    from golf_env.errors import SimulationError
    from golf_env.evaluation.report import headline_table
    from golf_env.evaluation.stats import summary
    from golf_env.impact import METRICS, ImpactReport

    path = tmp_path / "impact.json"
    path.write_text(json.dumps({"impact": True, **{k: 1.0 for k in METRICS}, "face_angle_deg": math.nan}))
    with pytest.raises(ConfigError, match="face_angle_deg.*finite"):
        ImpactReport.load(path)

    keys = ("club_speed_mps", "ball_speed_mps", "smash_factor", "launch_angle_deg", "back_spin_rpm", "carry_yd",
            "offline_m", "face_angle_deg")
    struck = {k: summary([40.0, 41.0]) for k in keys} | {"impacts": 2, "swings": 2}
    missed = {k: summary([math.nan, math.nan]) for k in keys} | {"impacts": 0, "swings": 2}
    campaign = SimpleNamespace(club_specs=[SimpleNamespace(name="driver-S")],
                               sources=[SimpleNamespace(name="good"), SimpleNamespace(name="missing")])
    text = headline_table({"driver-S": {"good": struck, "missing": missed}}, campaign)
    assert "nan" not in text.lower().replace("n/a", "")
    assert text.splitlines()[2].split()[2:] == ["0"] + ["n/a"] * 8

    ok = {"club_speed_mps": 45.0, "face_angle_deg": 0.1, "club_path_deg": 0.2, "attack_angle_deg": -1.0,
          "dynamic_loft_deg": 12.0}
    cmp = {"calibration": {"residuals": {"grip_rms_m": 1e-3, "head_rms_m": 1e-3}}, "start": {"butt_speed_mps": 0.1},
           "rms_head_trajectory_last_50ms_m": 2e-3, "measured": dict(ok), "simulated": dict(ok)}
    _check_finite(cmp, "swing.c3d")
    cmp["simulated"]["club_path_deg"] = math.inf
    with pytest.raises(SimulationError, match=r"swing.c3d: the comparison's simulated.club_path_deg is inf"):
        _check_finite(cmp, "swing.c3d")
