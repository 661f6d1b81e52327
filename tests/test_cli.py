"""The golf-env command: each subcommand does what the README shows."""

import json
import subprocess
import sys


def golf_env(*args, cwd=None):
    r = subprocess.run([sys.executable, "-m", "golf_env.cli", *args], capture_output=True, text=True, cwd=cwd,
                       timeout=600)
    assert r.returncode == 0, r.stderr
    return r.stdout


def test_simulate_writes_the_report_and_time_series(tmp_path):
    out = golf_env("simulate", "--out", str(tmp_path / "o"))
    rep = json.loads((tmp_path / "o" / "impact.json").read_text())
    assert rep["impact"] is True and 40 < rep["club_speed_mps"] < 55
    assert "club_speed" in out and "mph" in out
    header = (tmp_path / "o" / "swing.csv").read_text().splitlines()[0].split(",")
    assert {"t", "face_x", "face_v_x", "grip_F_z", "tip_toe_down", "energy_kinetic"} <= set(header)
    assert (tmp_path / "o" / "swing.npz").stat().st_size > 1000


def test_simulate_with_classic_rk4_takes_its_own_step_and_agrees(tmp_path):
    """--integrator rk4 without --dt runs at classic RK4's 1 ms (the default 2 ms is beyond its stability
    bound); the two integrators' impacts agree within the old step's own error (measured 1e-6 m/s,
    4e-6 deg on the default swing; the validation goals are 0.1)."""
    out = golf_env("simulate", "--integrator", "rk4", "--out", str(tmp_path / "rk4"))
    assert "dt = 1 ms (rk4)" in out
    golf_env("simulate", "--out", str(tmp_path / "etd"))
    a, b = (json.loads((tmp_path / d / "impact.json").read_text()) for d in ("rk4", "etd"))
    assert abs(a["club_speed_mps"] - b["club_speed_mps"]) < 1e-3
    for k in ("face_angle_deg", "dynamic_loft_deg", "club_path_deg", "droop_deg"):
        assert abs(a[k] - b[k]) < 1e-3, k


def test_simulate_with_a_robot_profile_hits_its_target_speed(tmp_path):
    golf_env("simulate", "--club", "driver-R", "--motion", "iron-byron", "--out", str(tmp_path / "ib"))
    rep = json.loads((tmp_path / "ib" / "impact.json").read_text())
    assert abs(rep["club_speed_mps"] / 0.44704 - 109.0) < 0.5


def test_profiles_lists_target_and_calibrated_speeds():
    out = golf_env("profiles")
    for name, mph in [("iron-byron", "109.0"), ("usga-ods", "120.0"), ("golflabs-draw", "100.0")]:
        line = next(ln for ln in out.splitlines() if ln.startswith(name))
        assert f"{mph} mph" in line and f"({mph}" in line  # target and calibrated


def test_clubs_and_frequency():
    assert golf_env("clubs").count("driver-") == 4
    assert "245.0 cpm" in golf_env("frequency", "--club", "driver-R")


def test_every_command_has_help():
    for cmd in ("simulate", "frequency", "clubs", "profiles"):
        assert "usage" in golf_env(cmd, "--help")


def test_a_closed_pipe_is_not_a_failure():
    """`golf-env clubs | head -1`: the reader goes away; no BrokenPipeError traceback, status 0."""
    r = subprocess.run(f"{sys.executable} -m golf_env.cli clubs | head -1", shell=True, capture_output=True, text=True,
                       timeout=600)
    assert r.stdout.startswith("name") and r.stderr == ""


def test_debug_shows_the_traceback_of_a_failure(tmp_path):
    r = subprocess.run([sys.executable, "-m", "golf_env.cli", "--debug", "simulate", "--dt", "1e-9", "--out",
                        str(tmp_path / "a" / "b")], capture_output=True, text=True, timeout=600)
    assert r.returncode != 0 and "Traceback" in r.stderr and "ConfigError" in r.stderr
    assert not (tmp_path / "a").exists()  # the parents made for the result are removed with it


def test_one_module_per_command():
    """The CLI is a package (issue 26): every subcommand of ``golf-env --help`` is the ``add_parser`` /
    ``run`` pair of its own module in ``golf_env.cli.commands``, and the package's top holds no command."""
    import argparse
    import ast
    from pathlib import Path

    from golf_env import cli
    from golf_env.cli.commands import COMMANDS

    sub = next(a for a in cli.build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    assert list(sub.choices) == [m.__name__.rsplit(".", 1)[1].replace("_", "-") for m in COMMANDS]
    for name, parser in sub.choices.items():
        module = COMMANDS[list(sub.choices).index(name)]
        assert parser.get_default("func") is module.run, name
    top = ast.parse(Path(cli.__file__).read_text())
    assert {n.name for n in top.body if isinstance(n, ast.FunctionDef)} == {"build_parser", "main"}
