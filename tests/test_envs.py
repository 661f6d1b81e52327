"""The Gymnasium environments (golf_env.envs): both checkers, registration, determinism, finite
observations under fuzzed and failing swings, pickling, the vector env against single envs, the
physics against the core's simulation of the same swing, and SB3 training on the batched env."""

import copy
import pickle
import subprocess
import sys
import warnings

import gymnasium as gym
import numpy as np
import pytest

import golf_env  # noqa: F401  (registers the environments)
from golf_env.club.catalog import get_club
from golf_env.envs.robot_swing import joint_actions
from golf_env.impact import find_impact
from golf_env.motion.robot import law_torques
from golf_env.robots import load_profile
from golf_env.simulate import simulate

ID = "golf_env/RobotSwing-v4"


def law_policy(env):
    """The profile's own torque law as a policy (the scripted robot, through the env's actions)."""
    u = env.unwrapped
    rig, drive = u.robot.rig, u.robot.drive
    params = drive.params(u.club, rig.plane, rig.arm_length)

    def act(obs):
        js, t = u.physics.joints.state[0], u.physics.time[0]
        hub, wrist = law_torques(params, t + 0.5 * u.dt, js)
        return joint_actions(hub, wrist, 0.0, u._scales).astype(np.float32)

    return act


def rollout(env, policy, seed=0, steps=400):
    obs, info = env.reset(seed=seed)
    out = [obs]
    for _ in range(steps):
        obs, r, term, trunc, info = env.step(policy(obs))
        out.append(obs)
        if term or trunc:
            break
    return np.array(out), r, term, trunc, info


@pytest.mark.parametrize("env_id", [ID, "golf_env/ClubFitting-v2", "golf_env/SwingTuning-v2"])
def test_gymnasium_and_sb3_checkers_pass_without_warnings(env_id):
    from gymnasium.utils.env_checker import check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check

    env = gym.make(env_id)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped)
        sb3_check(env.unwrapped, warn=True)
    assert [str(w.message) for w in caught] == []
    env.close()
    env.close()  # a second close does not raise
    assert meshcat_servers() == []  # the checker made each render mode ("human": a viewer) and closed it


def meshcat_servers() -> list:
    """pids of meshcat server processes this test process started and has not reaped."""
    import os
    from pathlib import Path

    out = []
    for d in Path("/proc").glob("[0-9]*"):
        try:
            cmd = (d / "cmdline").read_bytes().decode(errors="replace")
            ppid = int((d / "stat").read_text().rsplit(")", 1)[1].split()[1])
        except (OSError, ValueError, IndexError):
            continue
        if "golf_env.viz.meshcat_server" in cmd and ppid == os.getpid():
            out.append(int(d.name))
    return out


def test_rgb_array_frames_show_the_club_moving_and_the_vector_env_draws_each_member():
    pytest.importorskip("vtkmodules")
    env = gym.make(ID, render_mode="rgb_array", width=160, height=120)
    env.reset(seed=3)
    first = env.render()
    assert first.shape == (120, 160, 3) and first.dtype == np.uint8
    for _ in range(60):
        env.step(np.array([1.0, 0.0, 0.0], dtype=np.float32))
    later = env.render()
    assert (np.abs(first.astype(int) - later.astype(int)).sum(-1) > 30).sum() > 20  # the club swung down
    env.close()
    vec = gym.make_vec(ID, num_envs=2, vectorization_mode="vector_entry_point", render_mode="rgb_array", width=160,
                       height=120)
    vec.reset(seed=3)
    frames = vec.render()
    assert len(frames) == 2 and all(f.shape == (120, 160, 3) for f in frames)
    assert np.array_equal(frames[0], first)  # member 0 seeded 3 starts where the single env seeded 3 did
    vec.close()
    with pytest.raises(gym.error.Error, match="human"):
        gym.make_vec(ID, num_envs=2, vectorization_mode="vector_entry_point", render_mode="human")


def _orange(img) -> np.ndarray:
    """Pixels of the robot arm's colour (scene COLOURS["arm"], an orange nothing else in a frame has)."""
    r, g, b = (img[..., k].astype(int) for k in range(3))
    return (r > 120) & (r > g + 50) & (g > b + 30)


def test_the_robot_arm_is_drawn_from_the_hub_to_the_butt():
    """Issue 25: RobotSwing's frames draw the robot's arm, hub to butt: arm-coloured pixels around the
    projection of the segment between them, moving as the arm swings down; a frame of the same club
    pose without a robot (a simulated swing's) has none."""
    pytest.importorskip("vtkmodules")
    from golf_env.viz.render import CAMERAS, Renderer
    from golf_env.viz.scene import club_geometry, physics_pose

    env = gym.make(ID, render_mode="rgb_array", width=320, height=240)
    env.reset(seed=0)
    top = env.render()
    for _ in range(60):
        env.step(np.array([1.0, 0.0, 0.0], dtype=np.float32))
    down = env.render()
    ph = env.unwrapped.physics
    pose = physics_pose(ph.club, club_geometry(ph.model)).frame(0)
    with Renderer(club_geometry(ph.model), 320, 240, trail=False) as r:
        bare = r.render(pose)
    env.close()
    assert _orange(top).sum() > 100 and _orange(down).sum() > 100
    assert _orange(bare).sum() == 0
    # the arm's pixels lie along the hub-butt segment as the camera projects it
    cam = CAMERAS["down-the-line"]
    hub, butt = ph.rig.hub_in_world, pose.butt[0]
    pos, focal = np.array(cam.position), np.array(cam.focal_point)
    fwd = (focal - pos) / np.linalg.norm(focal - pos)
    right = np.cross(fwd, cam.up)
    right /= np.linalg.norm(right)
    up = np.cross(right, fwd)
    f = 120 / np.tan(np.radians(cam.view_angle_deg) / 2)  # pixels per unit of tan, vertical view angle

    def pixel(x):
        d = x - pos
        return np.array([160 + f * (d @ right) / (d @ fwd), 120 - f * (d @ up) / (d @ fwd)])

    a, b = pixel(hub), pixel(butt)
    ys, xs = np.nonzero(_orange(down))
    pts = np.stack([xs, ys], 1).astype(float)
    u = np.clip((pts - a) @ (b - a) / ((b - a) @ (b - a)), 0, 1)
    dist = np.linalg.norm(pts - (a + u[:, None] * (b - a)), axis=1)
    assert np.median(dist) < 8  # pixels: within the drawn tube's width of the segment
    assert not np.array_equal(_orange(top), _orange(down))  # the arm swung


def test_human_mode_shows_a_live_viewer_and_close_stops_its_server():
    pytest.importorskip("meshcat")
    env = gym.make(ID, render_mode="human")
    env.reset(seed=0)
    for _ in range(5):
        assert env.step(np.zeros(3, dtype=np.float32))[0].dtype == np.float32
    assert env.render() is None
    assert len(meshcat_servers()) == 1
    env.close()
    assert meshcat_servers() == []


def test_registered_on_import_and_by_module_prefix():
    code = ("import golf_env, sys; assert 'gymnasium' not in sys.modules; import gymnasium as gym; "
            "e = gym.make('golf_env/RobotSwing-v4'); print(e.spec.max_episode_steps)")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout.strip() == "400", r.stderr
    code = "import gymnasium as gym; e = gym.make('golf_env:golf_env/RobotSwing-v4'); print(type(e.unwrapped).__name__)"
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout.strip() == "RobotSwingEnv", r.stderr


def test_the_scripted_law_through_the_env_is_the_profiles_swing():
    # the robot's own torque law fed through the actions (torques held over 2 ms control intervals)
    # swings the club as the core simulates the calibrated profile: the same strike within what the
    # zero-order hold of the torques changes
    env = gym.make(ID, reset_noise_scale=0.0)
    _, reward, term, trunc, info = rollout(env, law_policy(env))
    assert term and not trunc and "impact" in info
    club = get_club("driver-S")
    prof = load_profile("iron-byron")
    ref = find_impact(simulate(club, prof.motion(club)))
    got = info["impact"]
    assert got["club_speed_mps"] == pytest.approx(ref["club_speed_mps"], rel=0.005)
    assert got["face_angle_deg"] == pytest.approx(ref["face_angle_deg"], abs=0.1)
    assert got["club_path_deg"] == pytest.approx(ref["club_path_deg"], abs=0.1)
    assert abs(got["impact_toe_offset_m"]) < 0.003 and abs(got["impact_high_offset_m"]) < 0.003
    assert reward == pytest.approx(info["reward_speed"] + info["reward_face"] + info["reward_path"]
                                   + info["reward_strike"] + info["reward_shaping"])
    assert info["reward_shaping"] == 0.0  # off by default
    # with shaping on, the potential-based term hands back, at the end, the speed it paid out on the way
    env = gym.make(ID, reset_noise_scale=0.0, shaping_weight=1.0)
    _, _, _, _, info = rollout(env, law_policy(env))
    assert info["reward_shaping"] == pytest.approx(-info["club_speed_mps"] / prof.target_speed, rel=0.05)
    assert info["reward_speed"] == pytest.approx(got["club_speed_mps"] / prof.target_speed)


def test_v4s_one_2ms_step_strikes_as_v3s_two_1ms_steps():
    """RobotSwing-v4 steps the club once per 2 ms control step, v3 twice at 1 ms (and calibrates its robot
    at its own step): the scripted law's strike agrees within the step's error (measured: 0.004 m/s and
    0.005 deg on three profiles and two shafts), far inside the validation study's 0.1 deg / 0.1 m/s."""
    got = {}
    for env_id in (ID, "golf_env/RobotSwing-v3"):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DeprecationWarning)
            env = gym.make(env_id, reset_noise_scale=0.0, club="driver-X")
        got[env_id] = rollout(env, law_policy(env))[4]["impact"]
    a, b = got[ID], got["golf_env/RobotSwing-v3"]
    assert a["club_speed_mps"] == pytest.approx(b["club_speed_mps"], abs=0.01)
    for key in ("face_angle_deg", "club_path_deg", "attack_angle_deg", "dynamic_loft_deg"):
        assert a[key] == pytest.approx(b[key], abs=0.01), key
    assert a["face_angle_deg"] != b["face_angle_deg"]  # two integrations, not one


def test_head_model_selects_the_club_models_head():
    """``head_model``: the exact head by default; "first-order" (the head linear in the deflections) is the
    core's first-order model on the same scripted swing, each within the hold's 0.1 deg of the core's (the
    two heads differ by 0.09 m/s and 0.07 deg of face on driver-S: the first-order head's known errors);
    an unknown name is refused, naming it."""
    from golf_env.dynamics.model import ModelOptions

    club = get_club("driver-S")
    prof = load_profile("iron-byron")
    got = {}
    for head, exact in (("exact", True), ("first-order", False)):
        env = gym.make(ID, reset_noise_scale=0.0, head_model=head)
        assert env.unwrapped.physics.model.options.exact_head is exact
        got[head] = rollout(env, law_policy(env))[4]["impact"]
        ref = find_impact(simulate(club, prof.motion(club), options=ModelOptions(exact_head=exact)))
        assert got[head]["face_angle_deg"] == pytest.approx(ref["face_angle_deg"], abs=0.1)
    assert got["exact"]["club_speed_mps"] - got["first-order"]["club_speed_mps"] > 0.05
    assert gym.make(ID).unwrapped.physics.model.options.exact_head is True
    with pytest.raises(gym.error.Error, match="head_model.*'second-order'"):
        gym.make(ID, head_model="second-order")
    for env_id in (ID, "golf_env/ClubFitting-v2"):  # the club's integrator, named in the refusal
        with pytest.raises(gym.error.Error, match="integrator must be one of .*'etdrk4'.*got 'euler'"):
            gym.make(env_id, integrator="euler")


def test_same_seed_gives_identical_trajectories():
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, (300, 3)).astype(np.float32)
    runs = []
    for _ in range(2):
        env = gym.make(ID)
        it = iter(actions)
        runs.append(rollout(env, lambda obs: next(it), seed=42)[0])
    assert np.array_equal(runs[0], runs[1])
    env = gym.make(ID)
    it = iter(actions)
    assert not np.array_equal(rollout(env, lambda obs: next(it), seed=43)[0][0], runs[0][0])


@pytest.mark.parametrize("mode", ["torque", "acceleration"])
@pytest.mark.parametrize("kind", ["random", "extreme"])
def test_fuzzed_actions_never_give_nan(kind, mode):
    env = gym.make(ID, action_mode=mode)
    rng = np.random.default_rng(7)
    for episode in range(3):
        obs, _ = env.reset(seed=episode)
        for _ in range(300):
            if kind == "random":
                a = rng.uniform(-1, 1, 3)
            else:
                a = rng.choice([-1.0, 1.0], 3) * rng.choice([1.0, 1e6], 3)
            obs, r, term, trunc, info = env.step(a.astype(np.float32))
            assert obs.dtype == np.float32 and np.all(np.isfinite(obs)) and env.observation_space.contains(obs)
            assert isinstance(r, float) and np.isfinite(r)
            assert isinstance(term, bool) and isinstance(trunc, bool)
            if term or trunc:
                if term and "impact" not in info:
                    assert info["failure"] in ("ground", "missed", "overload", "overspeed", "timeout")  # never diverged
                    assert -1.0 - 1e-9 <= info["reward_miss"] <= -0.5
                break


def test_a_whipped_club_beyond_golf_speeds_is_a_failure_not_a_reward():
    # a strong hub on a free wrist (no wrist torque) whips the club past any golf swing's 90 m/s
    env = gym.make(ID, reset_noise_scale=0.0, hub_torque_max=400.0)
    *_, info = rollout(env, lambda obs: np.array([1.0, 0.0, 0.0], dtype=np.float32))
    assert "impact" not in info or info["impact"]["club_speed_mps"] <= 90.0


def test_pickle_and_deepcopy():
    env = gym.make(ID).unwrapped
    env.reset(seed=3)
    for obj in (pickle.loads(pickle.dumps(env)), copy.deepcopy(env)):
        obj.reset(seed=3)
        a = np.array([0.4, 0.1, 0.0], dtype=np.float32)
        env.reset(seed=3)
        assert np.array_equal(obj.step(a)[0], env.step(a)[0])
    vec = gym.make_vec(ID, num_envs=3)
    vec2 = pickle.loads(pickle.dumps(vec))
    assert vec2.num_envs == 3 and np.array_equal(vec2.reset(seed=1)[0], vec.reset(seed=1)[0])


def _assert_same_info(a: dict, b: dict, where: str = "info") -> None:
    """Two Gymnasium vector infos hold the same fields, masks and values (objects: None or equal)."""
    assert set(a) == set(b), (where, sorted(set(a) ^ set(b)))
    for k in a:
        x, y = a[k], b[k]
        if isinstance(x, dict):
            _assert_same_info(x, y, f"{where}.{k}")
        elif k.startswith("_"):
            assert x.dtype == bool and np.array_equal(x, y), (where, k, x, y)
        elif x.dtype == object:
            for i, (u, v) in enumerate(zip(x, y)):
                if u is None or v is None or isinstance(u, str):
                    assert u == v if not isinstance(u, np.ndarray) else v is not None, (where, k, i, u, v)
                else:
                    np.testing.assert_allclose(u, v, rtol=1e-5, atol=1e-5, err_msg=f"{where}.{k}[{i}]")
        else:
            assert x.dtype == y.dtype, (where, k, x.dtype, y.dtype)
            np.testing.assert_allclose(x, y, rtol=1e-5, atol=1e-6, err_msg=f"{where}.{k}")


@pytest.mark.parametrize("mode", [gym.vector.AutoresetMode.NEXT_STEP, gym.vector.AutoresetMode.SAME_STEP])
def test_vector_env_is_a_sync_vector_env_of_single_envs_step_for_step(mode):
    """Observations, rewards, terminations, truncations and the whole info (fields, masks, nested
    impact metrics, final observations and infos) as a SyncVectorEnv of 16 single envs in the same
    autoreset mode gives them, over 600 steps and many strikes (random actions, the hub at 0.6: the
    issue's case, where a strike once zeroed the other members' time_s and club_speed_mps)."""
    n = 16
    vec = gym.make_vec(ID, num_envs=n, autoreset_mode=mode)
    assert vec.metadata["autoreset_mode"] == mode
    sync = gym.vector.SyncVectorEnv([lambda: gym.make(ID) for _ in range(n)], autoreset_mode=mode)
    ov, iv = vec.reset(seed=0)
    os_, is_ = sync.reset(seed=0)
    np.testing.assert_allclose(ov, os_, rtol=1e-6, atol=1e-6)
    _assert_same_info(iv, is_)
    rng = np.random.default_rng(0)
    strikes = ends = 0
    reset_now = np.zeros(n, dtype=bool)
    for step in range(600):
        a = np.clip(rng.uniform(-1, 1, (n, 3)) * [0.3, 1.0, 1.0] + [0.6, 0.0, 0.0], -1, 1).astype(np.float32)
        rv = vec.step(a)
        rs = sync.step(a)
        np.testing.assert_allclose(rv[0], rs[0], rtol=1e-5, atol=1e-5, err_msg=f"obs at step {step}")
        np.testing.assert_allclose(rv[1], rs[1], rtol=1e-5, atol=1e-8, err_msg=f"reward at step {step}")
        assert np.array_equal(rv[2], rs[2]) and np.array_equal(rv[3], rs[3]), step
        _assert_same_info(rv[4], rs[4], f"info at step {step}")
        done = rv[2] | rv[3]
        ends += int(done.sum())
        struck = rv[4].get("final_info", rv[4]).get("_impact", np.zeros(n, bool))
        strikes += int(struck.sum())
        if np.any(done):  # the members running on keep their own per-step fields beside the others' ends
            going = ~done & ~reset_now
            assert np.all(rv[4]["_time_s"]) and np.all(rv[4]["time_s"][going] > 0)
            assert np.all(rv[4]["_club_speed_mps"][going]) and np.all(rv[4]["club_speed_mps"][going] > 0)
        reset_now = done if mode == gym.vector.AutoresetMode.NEXT_STEP else np.zeros(n, dtype=bool)
    assert strikes >= 5 and ends >= strikes, (strikes, ends)  # (v2's overloads end some episodes early)


def test_gymnasium_vector_wrappers_run_on_the_next_step_vector_env():
    from gymnasium.wrappers.vector import NormalizeObservation, RecordEpisodeStatistics

    vec = RecordEpisodeStatistics(NormalizeObservation(gym.make_vec(ID, num_envs=4)))
    obs, _ = vec.reset(seed=1)
    episodes = 0
    for _ in range(320):
        obs, r, term, trunc, info = vec.step(np.tile([0.6, 0.0, 0.0], (4, 1)).astype(np.float32))
        assert np.all(np.isfinite(obs))
        episodes += int(info.get("_episode", np.zeros(4, bool)).sum())
    assert episodes >= 4
    with pytest.raises(ValueError, match="same-step"):
        from golf_env.envs.sb3 import Sb3VecEnv

        Sb3VecEnv(gym.make_vec(ID, num_envs=2))
    with pytest.raises(gym.error.Error, match="autoreset_mode"):
        gym.make_vec(ID, num_envs=2, autoreset_mode="bogus")


def test_club_fitting_v1_terminates_its_one_step_without_a_truncation_and_passes_the_checker():
    from gymnasium.utils.env_checker import check_env

    env = gym.make("golf_env/ClubFitting-v2")
    check_env(env.unwrapped)
    env.reset(seed=0)
    _, _, terminated, truncated, _ = env.step(env.action_space.sample())
    assert terminated and not truncated


@pytest.mark.parametrize("env_id, n", [(ID, 3), ("golf_env/SwingTuning-v2", 3), ("golf_env/ClubFitting-v2", 3)])
def test_bad_actions_finished_episodes_and_unknown_reset_options_are_refused(env_id, n):
    """Non-finite actions raise ValueError naming the entries; a wrong shape names the expected one;
    stepping a finished episode raises ResetNeeded until reset; unknown reset options are refused."""
    env = gym.make(env_id).unwrapped
    with pytest.raises(gym.error.ResetNeeded):
        env.step(np.zeros(n, dtype=np.float32))
    with pytest.raises(ValueError, match=r"unknown reset options \['bogus'\]"):
        env.reset(seed=0, options={"bogus": 1})
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"non-finite entries at \[\[1\]\]"):
        env.step(np.array([0.5, np.nan, 0.0][:n], dtype=np.float32))
    with pytest.raises(ValueError, match=rf"expected an action of shape \({n},\), got shape \({n + 1},\)"):
        env.step(np.zeros(n + 1, dtype=np.float32))
    done = False
    for i in range(400):
        *_, term, trunc, _ = env.step(np.full(n, 0.6 if n == 3 else 0.0, dtype=np.float32))
        if term or trunc:
            done = True
            break
        if i == 3 and env_id != "golf_env/ClubFitting-v2":  # mid-swing (RobotSwing's compiled step): the same
            t = env.physics.time.copy()
            with pytest.raises(ValueError, match=r"non-finite entries at \[\[2\]\]"):
                env.step(np.array([0.5, 0.0, np.inf], dtype=np.float32))
            assert np.array_equal(env.physics.time, t)  # refused before anything moved
    assert done
    with pytest.raises(gym.error.ResetNeeded):
        env.step(np.zeros(n, dtype=np.float32))
    env.reset(seed=1)
    env.step(np.zeros(n, dtype=np.float32))  # runs again after reset


def test_the_vector_env_refuses_bad_actions_with_the_expected_shape():
    vec = gym.make_vec(ID, num_envs=2)
    with pytest.raises(gym.error.ResetNeeded):
        vec.step(np.zeros((2, 3), dtype=np.float32))
    vec.reset(seed=0)
    with pytest.raises(ValueError, match=r"expected an action of shape \(2, 3\), got shape \(6,\)"):
        vec.step(np.zeros(6, dtype=np.float32))
    with pytest.raises(ValueError, match=r"non-finite entries at \[\[1, 0\]\]"):
        vec.step(np.array([[0.5, 0, 0], [np.inf, 0, 0]], dtype=np.float32))
    with pytest.raises(ValueError, match="unknown reset options"):
        vec.reset(options={"x": 1})
    vec.step(np.zeros((2, 3), dtype=np.float32))


def test_the_sb3_adapter_renders_the_members_frames():
    from golf_env.envs.sb3 import Sb3VecEnv

    venv = Sb3VecEnv(gym.make_vec(ID, num_envs=2, autoreset_mode=gym.vector.AutoresetMode.SAME_STEP,
                                  render_mode="rgb_array", width=160, height=120))
    venv.reset()
    frames = venv.get_images()
    assert len(frames) == 2 and all(f.shape == (120, 160, 3) and f.dtype == np.uint8 for f in frames)
    big = venv.render()
    assert big.dtype == np.uint8 and big.shape[2] == 3 and big.size >= 2 * frames[0].size
    venv.close()


def test_the_sb3_adapter_reaches_the_batch_per_member_and_refuses_a_subset():
    # SB3's attribute and method calls: a (num_envs,) result split per member, a subset refused (the members
    # are one batch, so acting on "member 1" would act on all), the vector wrapper chain seen by env_is_wrapped
    from golf_env.envs.sb3 import Sb3VecEnv

    class Tag(gym.vector.VectorWrapper):
        pass

    base = gym.make_vec(ID, num_envs=3, autoreset_mode=gym.vector.AutoresetMode.SAME_STEP)
    venv = Sb3VecEnv(Tag(base))
    venv.reset()
    assert venv.get_attr("num_envs") == [3, 3, 3] and venv.get_attr("dt", indices=1) == [0.002]
    venv.set_attr("probe", np.array([10.0, 11.0, 12.0]))
    assert venv.get_attr("probe", indices=[2, 0]) == [12.0, 10.0]
    obs = venv.env_method("reset", seed=4)  # (obs (3, 19), info): a tuple of two, repeated
    assert len(obs) == 3
    with pytest.raises(NotImplementedError, match=r"env_method\('reset'\) on members \[1\] of 3"):
        venv.env_method("reset", indices=[1])
    with pytest.raises(NotImplementedError, match="set_attr"):
        venv.set_attr("probe", 0.0, indices=[0, 1])
    assert venv.env_is_wrapped(Tag) == [True, True, True]
    assert venv.env_is_wrapped(gym.wrappers.TimeLimit, indices=[0]) == [False]
    venv.close()


def test_versions_keep_their_head_and_integrator_and_name_the_newest_for_the_removed_ones():
    v0 = gym.make("golf_env/RobotSwing-v0").unwrapped
    v4 = gym.make(ID).unwrapped
    assert v0.spec.kwargs["head_model"] == "first-order"
    assert v0.physics.model.options.exact_head is False and v4.physics.model.options.exact_head is True
    assert gym.make_vec("golf_env/RobotSwing-v0", num_envs=2).metadata["autoreset_mode"] == \
        gym.vector.AutoresetMode.SAME_STEP
    # v4 steps the club once per control step by exponential RK4, v3 twice; the older versions by classic RK4
    assert (v4.physics.k, v4.physics.club.integrator, v4.physics.club.dt) == (1, "etdrk4", 2e-3)
    with pytest.warns(DeprecationWarning, match="out of date"):
        v3 = gym.make("golf_env/RobotSwing-v3").unwrapped.physics
    assert (v3.k, v3.club.integrator, v3.club.dt) == (2, "etdrk4", 1e-3)
    for old in ("golf_env/RobotSwing-v0", "golf_env/RobotSwing-v1", "golf_env/RobotSwing-v2"):
        with pytest.warns(DeprecationWarning, match="out of date"):
            ph = gym.make(old).unwrapped.physics
        assert (ph.k, ph.club.integrator, ph.club.dt) == (2, "rk4", 1e-3), old
    for old, new in (("golf_env/SwingTuning-v0", "-v2"), ("golf_env/ClubFitting-v0", "-v2")):
        with pytest.raises(gym.error.DeprecatedEnv, match=old.replace("-v0", new)):
            gym.make(old)


def test_ppo_trains_on_the_batched_env():
    from stable_baselines3 import PPO

    from golf_env.envs.sb3 import Sb3VecEnv

    venv = Sb3VecEnv(gym.make_vec(ID, num_envs=8, autoreset_mode=gym.vector.AutoresetMode.SAME_STEP))
    model = PPO("MlpPolicy", venv, n_steps=128, batch_size=256, n_epochs=2, seed=0, verbose=0, device="cpu")
    model.learn(total_timesteps=3072)
    assert model.num_timesteps >= 3072
    obs = venv.reset()
    action, _ = model.predict(obs, deterministic=True)
    assert action.shape == (8, 3) and np.all(np.abs(action) <= 1.0 + 1e-6)
    ep = list(model.ep_info_buffer)
    assert ep and all(np.isfinite(e["r"]) for e in ep)


# ---- ClubFitting-v2 -----------------------------------------------------------------------------------
FIT = "golf_env/ClubFitting-v2"


def test_club_fitting_rewards_follow_club_physics():
    env = gym.make(FIT).unwrapped
    env.reset(seed=0)
    base = env.base_result

    def fit(**p):
        env.reset(seed=0)  # one swing an episode
        _, r, term, trunc, info = env.step(env.action_for(**{"ei_scale": 1.0, "cg_depth_mm": 0.0, "loft_deg": 10.5, **p}))
        assert term and not trunc and "failure" not in info
        return r, info

    # the base club's own parameters: its carry, so the carry term is 1
    r, info = fit()
    assert info["carry_yd"] == pytest.approx(base["carry_yd"], rel=1e-9)
    assert r == pytest.approx(1.0 - env.offline_weight * abs(base["offline_m"]), rel=1e-9)
    # more loft launches higher; a stiffer shaft delivers less dynamic loft; a deeper CG launches higher
    lo, hi = fit(loft_deg=8.0)[1], fit(loft_deg=13.0)[1]
    assert hi["launch_angle_deg"] > lo["launch_angle_deg"] + 3.0
    soft, stiff = fit(ei_scale=0.75)[1], fit(ei_scale=1.35)[1]
    assert stiff["dynamic_loft_deg"] < soft["dynamic_loft_deg"] - 0.5
    fwd, back = fit(cg_depth_mm=-6.0)[1], fit(cg_depth_mm=6.0)[1]
    assert back["launch_angle_deg"] > fwd["launch_angle_deg"] and back["back_spin_rpm"] > fwd["back_spin_rpm"]
    # a non-finite action is refused, naming its entries
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"non-finite entries at \[\[0\], \[1\], \[2\]\]"):
        env.step(np.array([np.nan, np.inf, -np.inf], dtype=np.float32))


# ---- SwingTuning-v2 -----------------------------------------------------------------------------------
def test_swing_tuning_with_no_correction_is_the_profiles_swing():
    tune = gym.make("golf_env/SwingTuning-v2", reset_noise_scale=0.0)
    *_, r_t, term, _, info_t = rollout(tune, lambda obs: np.zeros(3, dtype=np.float32))
    with warnings.catch_warnings():  # SwingTuning-v2 steps the club as RobotSwing-v3 (two 1 ms steps)
        warnings.simplefilter("ignore", DeprecationWarning)
        law = gym.make("golf_env/RobotSwing-v3", reset_noise_scale=0.0)
    *_, info_l = rollout(law, law_policy(law))
    assert term and info_t["impact"]["club_speed_mps"] == pytest.approx(info_l["impact"]["club_speed_mps"], rel=1e-6)  # float32 actions there
    # the delivery target includes the profile's attack angle: its factor is in the reward's terms
    assert tune.unwrapped.task.target_attack_deg == load_profile("iron-byron").attack_deg
    assert info_t["reward_attack"] <= 0.0
    # a correction changes the swing, within the robot's limits, and the episode still ends finite
    *_, r2, _, _, info2 = rollout(tune, lambda obs: np.array([1.0, 0.0, 0.0], dtype=np.float32))
    assert np.isfinite(r2) and ("impact" not in info2 or
                                info2["impact"]["club_speed_mps"] != info_t["impact"]["club_speed_mps"])
    clone = pickle.loads(pickle.dumps(tune.unwrapped))
    assert clone.residual_scale == tune.unwrapped.residual_scale


def test_acceleration_actions_drive_ideal_servos():
    """action_mode="acceleration": a held action is a constant angular acceleration of each joint, so
    from rest at the top the joint angles are exact quadratics in time (no dynamics, no torque limit)."""
    from golf_env.envs.robot_swing import ACCELERATION_MAX

    env = gym.make(ID, action_mode="acceleration", reset_noise_scale=0.0).unwrapped
    env.reset(seed=0)
    ph = env.physics
    top = ph.joints.state[0].copy()
    a = np.array([0.5, -0.2, 0.1])
    for _ in range(20):
        env.step(a.astype(np.float32))
    t = 20 * env.dt
    acc = np.asarray(ACCELERATION_MAX) * a.astype(np.float32)
    arm, club = top[0] + 0.5 * acc[0] * t**2, top[1] + 0.5 * (acc[0] + acc[1]) * t**2
    assert ph.joints.state[0, 0] == pytest.approx(arm, abs=1e-12)
    assert ph.joints.state[0, 1] == pytest.approx(club, abs=1e-12)
    assert ph.joints.state[0, 3] == pytest.approx((acc[0] + acc[1]) * t, abs=1e-12)
    assert ph.roll_rate[0] == pytest.approx(acc[2] * t, abs=1e-12) and ph.roll[0] == pytest.approx(0.5 * acc[2] * t**2)
    from gymnasium.utils.env_checker import check_env

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(gym.make(ID, action_mode="acceleration").unwrapped, skip_render_check=True)
    assert [str(w.message) for w in caught] == []


def test_the_torque_laws_joint_accelerations_replay_its_swing():
    """The profile's torque-law swing (SwingTuning with no correction), its joints' interval-mean
    accelerations fed back as acceleration actions: the same strike (the rates agree at every
    control instant, the angles to O(h^2) within each interval). Measured: 0.034 deg of dynamic loft
    and 0.016 m/s apart at the 1 ms club step (0.068 deg, 0.035 m/s at 2 ms)."""
    from golf_env.envs.robot_swing import ACCELERATION_MAX

    law = gym.make("golf_env/SwingTuning-v2", reset_noise_scale=0.0).unwrapped
    law.reset(seed=0)
    states = [law.physics.joints.state[0].copy()]
    while True:
        *_, term, trunc, info = law.step(np.zeros(3, dtype=np.float32))
        states.append(law.physics.joints.state[0].copy())
        if term or trunc:
            break
    S = np.array(states)
    arm, club = np.diff(S[:, 2]) / law.dt, np.diff(S[:, 3]) / law.dt
    acts = np.column_stack([arm, club - arm, np.zeros_like(arm)]) / np.asarray(ACCELERATION_MAX)
    assert np.abs(acts).max() < 1.0  # inside the action range
    servo = gym.make(ID, action_mode="acceleration", reset_noise_scale=0.0, sim_dt=1e-3).unwrapped  # SwingTuning's
    servo.reset(seed=0)
    for act in acts:
        *_, term, trunc, info2 = servo.step(act.astype(np.float32))
        if term or trunc:
            break
    a, b = info["impact"], info2["impact"]
    assert b["club_speed_mps"] == pytest.approx(a["club_speed_mps"], rel=1e-3)
    for k in ("face_angle_deg", "club_path_deg", "attack_angle_deg", "dynamic_loft_deg"):
        assert b[k] == pytest.approx(a[k], abs=0.05), k


def test_each_observation_entry_is_its_quantity_over_its_scale():
    """Every named entry of the RobotSwing observation, from the physics' own state by an independent
    route (the model's tip map, the club's face point), over the scale the docstring tables: a swapped
    pair or a wrong scale fails here."""
    env = gym.make(ID).unwrapped
    env.reset(seed=4)
    for _ in range(90):  # well into the downswing: every quantity is moving
        obs, *_ = env.step(np.array([0.6, 0.1, 0.05], dtype=np.float32))
    ph = env.physics
    arm, club, w_arm, w_club = ph.joints.state[0]
    tip, _ = ph.model.tip_displacement(ph.club.q[:1])
    tip_rate, _ = ph.model.tip_displacement(ph.club.qd[:1])  # linear in q: the rate map is the same
    want = {0: (np.sin(arm), 1), 1: (np.cos(arm), 1), 2: (np.sin(club - arm), 1), 3: (np.cos(club - arm), 1),
            4: (ph.roll[0], 2), 5: (w_arm, 20), 6: (w_club, 50), 7: (ph.roll_rate[0], 20),
            8: (tip[0, 0], 0.05), 9: (tip[0, 1], 0.05), 10: (tip_rate[0, 0], 2), 11: (tip_rate[0, 1], 2),
            18: (ph.time[0] / env.task.time_limit, 1)}
    fc, fv = ph.club.face_center()[0], ph.club.face_velocity()[0]
    want.update({12 + a: (fc[a], 1) for a in range(3)})
    want.update({15 + a: (fv[a], 30) for a in range(3)})
    assert set(want) == set(range(env.observation_space.shape[0]))
    for k, (value, scale) in want.items():
        assert obs[k] == pytest.approx(np.clip(value / scale, -10, 10), rel=1e-5, abs=1e-6), k
    assert 30 * np.linalg.norm(obs[15:18]) > 10.0 and abs(obs[5]) > 0.2  # moving fast: not a check of zeros


def test_the_compiled_step_gives_the_same_numbers_as_the_kernels_one_by_one():
    """RobotSwing's compiled interval (``SwingRobotPhysics.compiled_step``, one call past the first
    interval) against the same kernels called one by one from Python, and its compiled outcome and
    observation (``SwingTask.finish``) against ``_outcome`` on the overload computed in numpy and
    ``observation``: 3,000 random steps through several episodes, every observation, reward and end
    bit for bit."""
    from golf_env.dynamics.model import MAX_TIP_SLOPE_DEG
    from golf_env.envs.robot_swing import TERMS, _outcome

    def trace(compiled: bool) -> np.ndarray:
        env = gym.make(ID)
        env.unwrapped.physics.compiled_step = compiled
        rng = np.random.default_rng(5)
        obs, _ = env.reset(seed=5)
        out, ends = [obs], 0
        for _ in range(3000):
            a = rng.uniform(-1, 1, 3).astype(np.float32)
            a[0] = abs(a[0])
            obs, r, term, trunc, info = env.step(a)
            out.append(np.concatenate([obs, [r, term, trunc]]))
            # the step's one compiled outcome-and-observation call against the kernels it fuses, the overload
            # from the shaft's loads in numpy
            u = env.unwrapped
            ph = u.physics
            strain, sine = ph.model.shaft_loads(ph.club.q)
            over = np.maximum(strain / u.task.break_strain, sine / np.sin(np.radians(MAX_TIP_SLOPE_DEG)))
            reward, done = np.empty(1), np.empty(1, dtype=np.bool_)
            _outcome(ph.strike, ph.club.face_center(), ph.club.face_velocity(), ph.club.status, over, ph.struck,
                     ph.measured, ph.time, np.zeros(1), np.zeros(1), u.task.params, reward, done,
                     np.empty(1, dtype=np.int64), np.empty((1, len(TERMS))))
            assert np.array_equal(u.task.observation(ph)[0], obs) and reward[0] == r and done[0] == term
            if term or trunc:
                ends += 1
                obs, _ = env.reset()
                out.append(obs)
        assert (env.unwrapped._compiled is not None) == compiled  # the path under test was taken
        env.close()
        assert ends >= 5
        return np.concatenate([np.ravel(x) for x in out])

    assert np.array_equal(trace(True), trace(False))


def test_a_vector_env_of_several_chunks_steps_its_members_on_threads_as_the_python_path():
    """130 members (three chunks of lanes) on two threads: the compiled interval per range of members
    (``SwingRobotPhysics.interval_args(members)``, members starting episodes getting their club's start
    first) gives the observations, rewards, ends and strikes of the kernels called one by one from Python,
    bit for bit, through autoresets."""
    import numba

    n = 130
    threads = numba.get_num_threads()

    def trace(compiled: bool):
        vec = gym.make_vec(ID, num_envs=n)
        vec.unwrapped.physics.compiled_step = compiled
        rng = np.random.default_rng(11)
        obs, _ = vec.reset(seed=3)
        out, strikes = [obs], 0
        for _ in range(260):
            a = (np.array([0.2, 0.3, 0.0]) + 0.1 * rng.standard_normal((n, 3))).astype(np.float32)  # strikes
            obs, r, term, trunc, info = vec.step(a)
            out += [obs, r, term, trunc]
            strikes += int(info.get("_impact", np.zeros(n, dtype=bool)).sum())
        ph = vec.unwrapped.physics
        parts = ph.club.member_slices()
        vec.close()
        return out, strikes, parts

    try:
        numba.set_num_threads(min(2, numba.config.NUMBA_NUM_THREADS))
        (a, strikes, parts), (b, _, _) = trace(True), trace(False)
    finally:
        numba.set_num_threads(threads)
    assert len(parts) == min(2, numba.config.NUMBA_NUM_THREADS) and parts[0].stop % 64 == 0
    assert strikes >= n and all(np.array_equal(x, y) for x, y in zip(a, b))
