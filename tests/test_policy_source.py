"""A trained policy as a robot-test swing source (``golf-env robot-test --policy MODEL --env ID``): its
episodes are closed-loop swings measured by the environment's physics exactly as every swing is, so a
policy that adds nothing to SwingTuning's base law swings the robot profile's own swing."""

import csv

import gymnasium as gym
import numpy as np
import pytest

import golf_env  # noqa: F401
from golf_env.envs.rollout import policy_strikes
from golf_env.errors import ConfigError


class ZeroPolicy:
    """A stand-in for an SB3 model: no correction at all."""

    def __init__(self, env_id):
        env = gym.make(env_id)
        self.observation_space, self.action_space = env.observation_space, env.action_space
        env.close()

    def predict(self, obs, deterministic=True):
        return np.zeros(self.action_space.shape, dtype=np.float32), None


def test_a_policy_adding_nothing_to_the_law_swings_the_profile():
    from golf_env.club.catalog import load_club
    from golf_env.impact import impact_table
    from golf_env.robots import load_profile
    from golf_env.simulate import simulate

    tab = policy_strikes(ZeroPolicy("golf_env/SwingTuning-v2"), "golf_env/SwingTuning-v2", "driver-S", seeds=[1, 2],
                         env_kwargs={"reset_noise_scale": 0.0})
    assert tab.impact.all()
    prof = load_profile("iron-byron")
    club = prof.mounted(load_club("driver-S"))
    cal = prof.calibrate(club)
    core = impact_table(simulate(club, prof.robot(club, cal.scale, cal.placement, cal.attack_input_deg)))
    speed = tab.metrics["club_speed_mps"]
    assert speed[0] == speed[1]  # no start noise: the same swing
    assert speed[0] == pytest.approx(core.metrics["club_speed_mps"][0], rel=2e-3)  # the torques' zero-order hold
    assert tab.metrics["face_angle_deg"][0] == pytest.approx(core.metrics["face_angle_deg"][0], abs=0.1)
    assert np.isfinite(tab.head).all()


def test_seeded_episodes_repeat_and_differ():
    pol = ZeroPolicy("golf_env/SwingTuning-v2")
    a = policy_strikes(pol, "golf_env/SwingTuning-v2", "driver-S", seeds=[5, 6, 5])
    v = a.metrics["club_speed_mps"]
    assert v[0] == v[2] and v[0] != v[1]  # the start noise is the seed's


@pytest.fixture(scope="module")
def tiny_model(tmp_path_factory):
    pytest.importorskip("stable_baselines3")
    from stable_baselines3 import PPO

    env = gym.make("golf_env/RobotSwing-v4")
    model = PPO("MlpPolicy", env, n_steps=64, batch_size=64, n_epochs=1, seed=0, device="cpu")
    model.learn(64)
    path = tmp_path_factory.mktemp("policy") / "model.zip"
    model.save(path)
    env.close()
    return path


def test_robot_test_takes_a_trained_policy_as_a_source(tiny_model, tmp_path, capsys):
    from golf_env.cli import main
    from golf_env.envs.rollout import load_policy
    from golf_env.evaluation.campaign import Campaign, policy_source

    out = tmp_path / "rt"
    assert main(["robot-test", "--policy", str(tiny_model), "--env", "golf_env/RobotSwing-v4", "--clubs", "driver-S",
                 "--repeats", "3", "--processes", "1", "--no-plots", "--out", str(out)]) == 0
    rows = list(csv.DictReader((out / "results.csv").open()))
    assert sorted({r["source"] for r in rows}) == ["iron-byron", f"policy:{tiny_model.parent.name}"]  # + the env's profile
    pol = [r for r in rows if r["kind"] == "policy"]
    assert len(pol) == 3 and len([r for r in rows if r["kind"] == "profile"]) == 3
    assert "trained policy" in (out / "report.md").read_text()
    # the rows are the policy's own episodes with the campaign's seeds
    camp = Campaign(clubs=["driver-S"], sources=[policy_source(tiny_model, "golf_env/RobotSwing-v4")], repeats=3)
    seeds = [camp.seed_of(0, 0, r) for r in range(3)]
    assert [int(r["seed"]) for r in sorted(pol, key=lambda r: int(r["repeat"]))] == seeds
    tab = policy_strikes(load_policy(tiny_model, "golf_env/RobotSwing-v4"), "golf_env/RobotSwing-v4",
                         camp.club_specs[0], seeds)
    for r in pol:
        i = int(r["repeat"])
        assert int(r["impact"]) == int(tab.impact[i])
        if tab.impact[i]:
            assert float(r["club_speed_mps"]) == tab.metrics["club_speed_mps"][i]
        else:
            assert "without a strike" in r["reason"] and r["reason"] == tab.misses[i].reason


def test_a_policy_source_is_refused_clearly(tiny_model, tmp_path, capsys):
    from golf_env.cli import main

    for argv, text in ((["--policy", str(tiny_model)], "--env"),
                       (["--policy", str(tiny_model), "--env", "golf_env/ClubFitting-v2"], "swing environment"),
                       (["--policy", str(tmp_path / "none.zip"), "--env", "golf_env/RobotSwing-v4"], "no such file")):
        assert main(["robot-test", *argv, "--out", str(tmp_path / "x")]) == 2
        assert text in capsys.readouterr().err
    bad = tmp_path / "bad.zip"
    bad.write_bytes(b"not a zip")
    with pytest.raises(ConfigError, match="not a stable-baselines3 model"):
        from golf_env.envs.rollout import load_policy

        load_policy(bad, "golf_env/RobotSwing-v4")


def test_a_policy_loads_as_data_and_acts_as_the_model_would(tiny_model):
    """The weights through torch.load(weights_only=True), the architecture from the zip's JSON, the spaces
    from the environment: the same deterministic actions as stable-baselines3's own load (of our file)."""
    from stable_baselines3 import PPO

    from golf_env.envs.rollout import load_policy

    ours = load_policy(tiny_model, "golf_env/RobotSwing-v4")
    theirs = PPO.load(tiny_model, device="cpu")
    obs = np.random.default_rng(0).uniform(-3, 3, (16, 19)).astype(np.float32)
    np.testing.assert_array_equal(ours.predict(obs, deterministic=True)[0], theirs.predict(obs, deterministic=True)[0])
    with pytest.raises(ConfigError, match=r"observation_space of shape \[19\]; golf_env/ClubFitting-v2's is"):
        load_policy(tiny_model, "golf_env/ClubFitting-v2")


class _Payload:
    """Pickled, this object would create the marker file when unpickled."""

    def __init__(self, marker):
        self.marker = str(marker)

    def __reduce__(self):
        return (open, (self.marker, "w"))


def _crafted(src, dst, marker, weights_too: bool):
    """A copy of the model zip with a pickle payload in its data's serialized entries (and, with
    ``weights_too``, as its policy.pth)."""
    import base64
    import json
    import pickle
    import zipfile

    import torch

    with zipfile.ZipFile(src) as z:
        files = {n: z.read(n) for n in z.namelist()}
    data = json.loads(files["data"])
    blob = base64.b64encode(pickle.dumps(_Payload(marker))).decode()
    for key in ("observation_space", "lr_schedule", "clip_range"):
        data[key] = {":type:": "<class 'object'>", ":serialized:": blob}
    files["data"] = json.dumps(data).encode()
    if weights_too:
        import io

        buf = io.BytesIO()
        torch.save({"weights": _Payload(marker)}, buf)
        files["policy.pth"] = buf.getvalue()
    with zipfile.ZipFile(dst, "w") as z:
        for n, b in files.items():
            z.writestr(n, b)


def test_a_crafted_model_file_runs_nothing(tiny_model, tmp_path, capsys):
    """A model zip whose data entries and weights hold pickle payloads: the payload in data is never
    unpickled (the policy loads and acts, nothing is run); a payload in policy.pth is refused in one line
    naming the file and policy.pth. The marker file the payload would create never appears."""
    from golf_env.cli import main
    from golf_env.envs.rollout import load_policy

    marker = tmp_path / "pwned"
    _crafted(tiny_model, tmp_path / "data_payload.zip", marker, weights_too=False)
    policy = load_policy(tmp_path / "data_payload.zip", "golf_env/RobotSwing-v4")
    assert policy.predict(np.zeros((1, 19), np.float32), deterministic=True)[0].shape == (1, 3)
    assert not marker.exists()
    _crafted(tiny_model, tmp_path / "both_payload.zip", marker, weights_too=True)
    with pytest.raises(ConfigError, match=r"both_payload\.zip: field 'policy\.pth': its policy\.pth is not plain tensors"):
        load_policy(tmp_path / "both_payload.zip", "golf_env/RobotSwing-v4")
    rc = main(["robot-test", "--policy", str(tmp_path / "both_payload.zip"), "--env", "golf_env/RobotSwing-v4",
               "--clubs", "driver-S", "--repeats", "1", "--processes", "1", "--no-plots", "--out", str(tmp_path / "rt")])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and "policy.pth" in err
    assert not marker.exists()


def test_a_policy_trained_on_another_version_or_setting_is_refused(tiny_model, tmp_path, capsys):
    # the config beside a model records its environment (agents/train.py's env_settings); loading it for
    # another id (another version: other dynamics) or with a keyword of other value is refused by name
    import json
    import shutil

    from golf_env.cli import main
    from golf_env.envs.rollout import env_settings, load_policy

    from pathlib import Path

    shipped = str(Path(__file__).resolve().parents[1] / "agents" / "results" / "robotswing-ppo-8M.zip")  # on v0
    assert main(["robot-test", "--policy", shipped, "--env", "golf_env/RobotSwing-v4", "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert "robotswing-ppo-8M.json: field 'env'" in err and "trained on golf_env/RobotSwing-v0" in err
    assert err.count("\n") == 1 and not (tmp_path / "x").exists()
    run = tmp_path / "run"
    run.mkdir()
    shutil.copy(tiny_model, run / "model.zip")
    rec = {"algo": "ppo", "env": "golf_env/RobotSwing-v4", "env_settings": env_settings("golf_env/RobotSwing-v4")}
    (run / "hyperparams.json").write_text(json.dumps(rec))
    load_policy(run / "model.zip", "golf_env/RobotSwing-v4")  # as trained: loads
    load_policy(run / "model.zip", "golf_env/RobotSwing-v4", env_kwargs={"club": "driver-X"})  # another club: the point
    rec["env_settings"]["kwargs"]["miss_penalty"] = 2.0
    (run / "hyperparams.json").write_text(json.dumps(rec))
    with pytest.raises(ConfigError, match=r"env_settings.kwargs.miss_penalty.*trained with miss_penalty=2.0"):
        load_policy(run / "model.zip", "golf_env/RobotSwing-v4")
    with pytest.raises(ConfigError, match="field 'env'.*not golf_env/RobotSwing-v1"):
        load_policy(run / "model.zip", "golf_env/RobotSwing-v1")


def test_the_profile_beside_a_policy_is_its_environments_own():
    """``golf-env robot-test --policy`` sets the scripted profile the environment drives beside the
    policy: RobotSwing's ``profile`` default, and for SwingTuning-v2 (a factory choosing the per-step
    env or the recorded one) the profile of the env it builds by default (before: KeyError 'profile')."""
    from golf_env.envs.rollout import env_profile

    assert env_profile("golf_env/RobotSwing-v4") == "iron-byron"
    assert env_profile("golf_env/SwingTuning-v2") == "iron-byron"
