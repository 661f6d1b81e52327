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

    tab = policy_strikes(ZeroPolicy("golf_env/SwingTuning-v1"), "golf_env/SwingTuning-v1", "driver-S", seeds=[1, 2],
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
    pol = ZeroPolicy("golf_env/SwingTuning-v1")
    a = policy_strikes(pol, "golf_env/SwingTuning-v1", "driver-S", seeds=[5, 6, 5])
    v = a.metrics["club_speed_mps"]
    assert v[0] == v[2] and v[0] != v[1]  # the start noise is the seed's


@pytest.fixture(scope="module")
def tiny_model(tmp_path_factory):
    pytest.importorskip("stable_baselines3")
    from stable_baselines3 import PPO

    env = gym.make("golf_env/RobotSwing-v1")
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
    assert main(["robot-test", "--policy", str(tiny_model), "--env", "golf_env/RobotSwing-v1", "--clubs", "driver-S",
                 "--repeats", "3", "--processes", "1", "--no-plots", "--out", str(out)]) == 0
    rows = list(csv.DictReader((out / "results.csv").open()))
    assert sorted({r["source"] for r in rows}) == ["iron-byron", f"policy:{tiny_model.parent.name}"]  # + the env's profile
    pol = [r for r in rows if r["kind"] == "policy"]
    assert len(pol) == 3 and len([r for r in rows if r["kind"] == "profile"]) == 3
    assert "trained policy" in (out / "report.md").read_text()
    # the rows are the policy's own episodes with the campaign's seeds
    camp = Campaign(clubs=["driver-S"], sources=[policy_source(tiny_model, "golf_env/RobotSwing-v1")], repeats=3)
    seeds = [camp.seed_of(0, 0, r) for r in range(3)]
    assert [int(r["seed"]) for r in sorted(pol, key=lambda r: int(r["repeat"]))] == seeds
    tab = policy_strikes(load_policy(tiny_model), "golf_env/RobotSwing-v1", camp.club_specs[0], seeds)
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
                       (["--policy", str(tiny_model), "--env", "golf_env/ClubFitting-v1"], "swing environment"),
                       (["--policy", str(tmp_path / "none.zip"), "--env", "golf_env/RobotSwing-v1"], "no such file")):
        assert main(["robot-test", *argv, "--out", str(tmp_path / "x")]) == 2
        assert text in capsys.readouterr().err
    bad = tmp_path / "bad.zip"
    bad.write_bytes(b"not a zip")
    with pytest.raises(ConfigError, match="not a stable-baselines3 model"):
        from golf_env.envs.rollout import load_policy

        load_policy(bad)
