"""The stepping interface: control-interval stepping (as an environment does) equals one whole-swing
call, and batch members equal single swings."""

import numpy as np
import pytest

from golf_env.dynamics import ClubStepper
from golf_env.impact import find_impact
from golf_env.motion import DefaultSwing, MotionBatch
from golf_env.simulate import DEFAULT_DT, _drive_grid, simulate, simulate_batch


def test_stepping_control_intervals_reproduces_the_whole_swing(default_model):
    motion = DefaultSwing(default_model.club)
    N, _, drive = _drive_grid(motion, DEFAULT_DT, default_model.options.gravity)
    st = ClubStepper(default_model, DEFAULT_DT)
    y0 = st.initial_state(drive[0])
    Y_all, _ = st.advance(y0, drive)
    k = 10  # 10 ms control steps
    y = y0
    states = [y0[0]]
    for start in range(0, N - k + 1, k):
        Y, _ = st.advance(y, drive[2 * start: 2 * (start + k) + 1])
        y = Y[:, -1]
        states.append(y[0])
    n_done = (len(states) - 1) * k
    assert np.array_equal(states[-1], Y_all[0, n_done])


def test_batch_members_equal_single_swings(default_model):
    base = DefaultSwing(default_model.club)
    mb = MotionBatch(base, speed_scale=[0.97, 1.0, 1.03], time_shift=[0.0, 0.001, -0.002],
                     offset=[[0, 0, 0], [0.002, -0.001, 0.0], [0.0, 0.0, 0.003]])
    batch = simulate_batch(model=default_model, motions=mb)
    reps = batch.impacts()
    for b in range(3):
        single = find_impact(simulate(model=default_model, motion=mb.member(b)))
        assert reps[b]["club_speed_mps"] == pytest.approx(single["club_speed_mps"], abs=1e-9)
        assert reps[b]["loft_change_deg"] == pytest.approx(single["loft_change_deg"], abs=1e-9)
    # a 3 % faster swing is ~3 % faster at impact (time scaling is a consistent kinematic change)
    assert reps[2]["club_speed_mps"] / reps[1]["club_speed_mps"] == pytest.approx(1.03, rel=0.01)
