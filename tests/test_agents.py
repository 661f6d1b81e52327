"""agents/train.py and agents/evaluate.py as a user runs them: a short PPO run writes its model, monitor,
learning curve and hyper-parameters; the evaluation sets the policy's strikes beside the scripted
profile's, and golf-env robot-test takes the saved model as a swing source."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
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
    assert meta["algo"] == "ppo" and meta["env"] == "golf_env/RobotSwing-v4"
    r = subprocess.run([sys.executable, str(ROOT / "agents/evaluate.py"), str(run), "--episodes", "3"],
                       capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr
    assert "of 3 episodes struck the ball" in r.stdout and "scripted iron-byron" in r.stdout
    r = subprocess.run([sys.executable, "-m", "golf_env.cli", "robot-test", "--policy", str(run / "model.zip"),
                        "--env", "golf_env/RobotSwing-v4", "--clubs", "driver-S,driver-X", "--repeats", "2",
                        "--no-plots", "--out", str(tmp_path / "rt")], capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr
    assert "policy:ppo" in r.stdout and "iron-byron" in r.stdout
    # --init: a run starts from a saved model's weights (read as data), recorded in its hyperparams.json
    r = subprocess.run([sys.executable, str(ROOT / "agents/train.py"), "--algo", "ppo", "--steps", "0", "--init",
                        str(run / "model.zip"), "--out", str(tmp_path / "again")], capture_output=True, text=True,
                       timeout=900)
    assert r.returncode == 0, r.stderr
    assert json.loads((tmp_path / "again" / "hyperparams.json").read_text())["init"] == str(run / "model.zip")
    import io
    import zipfile

    import torch

    def weights(z):
        with zipfile.ZipFile(z) as f:
            return torch.load(io.BytesIO(f.read("policy.pth")), weights_only=True)

    a, b = weights(run / "model.zip"), weights(tmp_path / "again" / "model.zip")
    assert a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)


def test_evaluate_reads_the_shipped_layout_and_td3_trains(tmp_path):
    """agents/evaluate.py on agents/results (NAME.zip beside NAME.json): the shipped policy on the env it
    was trained on (RobotSwing-v0's first-order head) strikes at its recorded ~86 % of iron-byron's
    speed; agents/train.py trains TD3 too."""
    pytest.importorskip("stable_baselines3")
    shipped = ROOT / "agents/results/robotswing-ppo-8M.zip"
    r = subprocess.run([sys.executable, str(ROOT / "agents/evaluate.py"), str(shipped), "--episodes", "2"],
                       capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr
    assert "ppo policy on golf_env/RobotSwing-v0: 2 of 2 episodes struck the ball" in r.stdout
    share = float(r.stdout.split("club speed: ")[1].split(" %")[0])
    assert 84.0 < share < 89.0
    hp = tmp_path / "td3.yml"  # the shipped settings, starting to learn early enough for a short run
    hp.write_text((ROOT / "agents/hyperparams/td3.yml").read_text().replace("learning_starts: 5000",
                                                                            "learning_starts: 200"))
    run = tmp_path / "td3"
    r = subprocess.run([sys.executable, str(ROOT / "agents/train.py"), "--algo", "td3", "--steps", "800",
                        "--hyperparams", str(hp), "--out", str(run)], capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr
    assert json.loads((run / "hyperparams.json").read_text())["algo"] == "td3" and (run / "model.zip").is_file()
    r = subprocess.run([sys.executable, str(ROOT / "agents/evaluate.py"), str(run), "--episodes", "1"],
                       capture_output=True, text=True, timeout=900)
    assert r.returncode == 0 and "td3 policy on golf_env/RobotSwing-v4" in r.stdout, r.stderr


@pytest.mark.parametrize("algo, env_id, steps", [("ppo", "golf_env/ClubFitting-v2", 64),
                                                 ("sac", "golf_env/SwingTuning-v2", 200)])
def test_train_runs_on_the_one_step_and_residual_environments(algo, env_id, steps, tmp_path):
    # their vector entry points (golf_env.envs.vector: a SyncVectorEnv of single envs) give train.py the
    # batched env the SB3 adapter needs; the run records its environment for the mismatch check
    pytest.importorskip("stable_baselines3")
    run = tmp_path / algo
    r = subprocess.run([sys.executable, str(ROOT / "agents/train.py"), "--algo", algo, "--env", env_id, "--steps",
                        str(steps), "--out", str(run)], capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr
    meta = json.loads((run / "hyperparams.json").read_text())
    assert meta["env"] == env_id and meta["env_settings"]["id"] == env_id
    assert f"{algo} on {env_id}: {steps} steps" in r.stdout


def test_the_shipped_exact_head_policy_beats_iron_byron_with_the_face_square(tmp_path):
    """Issue 25, point 6: the shipped PPO policy trained on the exact head (SwingTuning-v1, a residual on
    iron-byron's torque law; agents/results/swingtuning-ppo-3M.*) through the robot test on driver-S:
    every swing strikes, at >= 90 % of iron-byron's club speed, the face within +-2 deg."""
    pytest.importorskip("stable_baselines3")
    r = subprocess.run([sys.executable, "-m", "golf_env.cli", "robot-test", "--policy",
                        str(ROOT / "agents/results/swingtuning-ppo-3M.zip"), "--env", "golf_env/SwingTuning-v1",
                        "--clubs", "driver-S", "--repeats", "5", "--no-plots", "--out", str(tmp_path / "rt")],
                       capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr
    rows = [ln.split(",") for ln in (tmp_path / "rt" / "results.csv").read_text().splitlines()]
    col = {k: i for i, k in enumerate(rows[0])}
    by = {}
    for row in rows[1:]:
        by.setdefault(row[col["source"]], []).append(row)
    scripted, policy = by["iron-byron"], by["policy:swingtuning-ppo-3M"]
    assert len(policy) == 5 and all(row[col["impact"]] == "1" for row in policy)
    speed = np.mean([float(row[col["club_speed_mps"]]) for row in scripted])
    assert all(float(row[col["club_speed_mps"]]) >= 0.9 * speed for row in policy)
    assert all(abs(float(row[col["face_angle_deg"]])) <= 2.0 for row in policy)
