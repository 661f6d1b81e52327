"""agents/train.py and agents/evaluate.py as a user runs them: a short PPO run writes its model, monitor,
learning curve and hyper-parameters; the evaluation sets the policy's strikes beside the scripted
profile's, and golf-env robot-test takes the saved model as a swing source."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def test_train_evaluate_and_robot_test_a_saved_policy(tmp_path):
    pytest.importorskip("stable_baselines3")
    run = tmp_path / "ppo"
    r = subprocess.run([sys.executable, str(ROOT / "agents/train.py"), "--algo", "ppo", "--steps", "12288", "--out",
                        str(run)], capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr
    assert {"model.zip", "monitor.csv", "learning_curve.png", "hyperparams.json"} <= {p.name for p in run.iterdir()}
    meta = json.loads((run / "hyperparams.json").read_text())
    assert meta["algo"] == "ppo" and meta["env"] == "golf_env/RobotSwing-v1"
    r = subprocess.run([sys.executable, str(ROOT / "agents/evaluate.py"), str(run), "--episodes", "3"],
                       capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr
    assert "of 3 episodes struck the ball" in r.stdout and "scripted iron-byron" in r.stdout
    r = subprocess.run([sys.executable, "-m", "golf_env.cli", "robot-test", "--policy", str(run / "model.zip"),
                        "--env", "golf_env/RobotSwing-v1", "--clubs", "driver-S,driver-X", "--repeats", "2",
                        "--no-plots", "--out", str(tmp_path / "rt")], capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr
    assert "policy:ppo" in r.stdout and "iron-byron" in r.stdout
