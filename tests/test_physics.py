"""ClubPhysics, the stateful batch of clubs: stepped interval by interval it is simulate; batch members
are single swings; a diverging member is masked while the others go on; simulate's early stop after
the strike leaves every report as the whole-motion one; the streaming detector agrees with the rule
applied in hindsight."""

import numpy as np
import pytest

from golf_env.dynamics import DIVERGED, RUNNING, STOPPED, ClubPhysics, n_steps, stage_times
from golf_env.impact import METRICS, find_impact, find_impacts
from golf_env.motion import DefaultSwing, MotionBatch, TranslatedGripMotion
from golf_env.simulate import DEFAULT_DT, simulate, simulate_batch


def stage_kinematics(motion, n=1):
    N = n_steps(motion.duration, DEFAULT_DT, motion.name)
    kin = motion.kinematics(stage_times(motion.t_start, N, DEFAULT_DT))
    return N, kin.map(lambda a: np.repeat(a[None], n, axis=0))


def assert_reports_equal(a, b, tol=1e-9):
    assert a.impact and b.impact
    for k in METRICS:
        assert a[k] == pytest.approx(b[k], abs=tol), k


def test_stepping_control_intervals_reproduces_simulate(default_model):
    """10 ms control intervals (an environment's steps) give the whole-swing states bit for bit, and the
    face-centre accessor is the face centre of the simulated swing at that node."""
    motion = DefaultSwing(default_model.club)
    N, kin = stage_kinematics(motion)
    whole = simulate(model=default_model, motion=motion, full_history=True)
    phys = ClubPhysics(default_model, 1, DEFAULT_DT)
    phys.reset(kin)
    k = 10
    for start in range(0, N - k + 1, k):
        phys.step(kin.select((slice(None), slice(2 * start, 2 * (start + k) + 1))))
        node = start + k
        assert np.array_equal(phys.q[0], whole.q[node]) and np.array_equal(phys.qd[0], whole.qd[node])
        assert phys.time[0] == pytest.approx(whole.t[node], abs=1e-12)
    assert np.allclose(phys.face_center()[0], whole.face_center[0][node], atol=1e-12)
    assert np.allclose(phys.face_velocity()[0], whole.face_center[1][node], atol=1e-10)
    assert phys.club_speed()[0] == pytest.approx(whole.club_speed[node], abs=1e-10)
    cg, _ = phys.cg()
    assert np.allclose(cg[0], whole.cg[0][node], atol=1e-12)
    assert np.allclose(phys.tip_deflection()[0], whole.tip_deflection[node], atol=1e-15)
    assert np.allclose(phys.face_normal()[0], whole.face_normal[node], atol=1e-12)
    assert phys.shaft_tension()[0] == pytest.approx(whole.shaft_tension[node], rel=1e-12)
    F, _ = phys.grip_wrench()
    assert np.allclose(F[0], whole.grip_wrench[0][node], rtol=1e-9, atol=1e-9)
    # the shaft centreline ends at the head's tip point (second order: bent, it is shorter along x_C)
    L = default_model.club.shaft.length
    tip = phys.shaft_centreline([L])[0, 0]
    tip_expected, _ = phys.point(default_model.point_map(np.zeros(3)))
    assert np.allclose(tip, tip_expected[0], atol=1e-12)
    R = phys.kinematics().R[0]
    first_order = phys.kinematics().position[0] + R @ np.array([L, *phys.tip_deflection()[0]])
    shortening = (first_order - tip) @ R[:, 0]
    bend = np.linalg.norm(phys.tip_deflection()[0])
    assert 0.0 < shortening < bend**2 / (L - default_model.club.shaft.clamp)  # ~ (3/5) delta^2 / l for a cantilever


def test_batch_members_equal_single_swings(default_model):
    base = DefaultSwing(default_model.club)
    mb = MotionBatch(base, speed_scale=[0.97, 1.0, 1.03] * 4, time_shift=[0.0, 0.001, -0.002] * 4,
                     offset=[[0, 0, 0], [0.002, -0.001, 0.0], [0.0, 0.0, 0.003]] * 4)
    for keep in ("impact", "report", "all"):
        reps = find_impacts(simulate_batch(model=default_model, motions=mb, keep=keep))  # 12 lanes: BLAS assembly
        for b in range(3):
            assert_reports_equal(reps[b], find_impact(simulate(model=default_model, motion=mb.member(b))))
    # a 3 % faster swing is ~3 % faster at impact (time scaling is a consistent kinematic change)
    assert reps[2]["club_speed_mps"] / reps[1]["club_speed_mps"] == pytest.approx(1.03, rel=0.01)


def test_early_stop_leaves_the_report_of_the_whole_motion(default_model):
    """simulate stops a few steps after the strike; the report equals the whole-motion one, the
    stopped swing is shorter, and a swing that misses runs to the end and still gets its miss report."""
    for motion in (DefaultSwing(default_model.club), DefaultSwing(default_model.club, full_swing=True)):
        short = simulate(model=default_model, motion=motion)
        whole = simulate(model=default_model, motion=motion, full_history=True)
        assert not short.complete and whole.complete and len(short.t) < len(whole.t)
        assert_reports_equal(find_impact(short), find_impact(whole))
    miss = TranslatedGripMotion(DefaultSwing(default_model.club), offset=(0.0, 0.0, 0.3))
    r = simulate(model=default_model, motion=miss)
    rep = find_impact(r)
    assert r.complete and not rep.impact
    assert rep.to_dict() == find_impact(simulate(model=default_model, motion=miss, full_history=True)).to_dict()


def test_streaming_detector_finds_the_crossing_of_the_rule_in_hindsight(default_model):
    base = DefaultSwing(default_model.club, full_swing=True)
    rng = np.random.default_rng(4)
    mb = MotionBatch(base, speed_scale=1 + 0.02 * rng.standard_normal(16), offset=0.01 * rng.standard_normal((16, 3)))
    res = simulate_batch(model=default_model, motions=mb, keep="report")
    from golf_env.impact import detect  # the rule on the whole face track

    top, cross = np.zeros(16, dtype=np.int64), np.zeros(16, dtype=np.int64)
    detect(res.face, res.n_done, 0.021335, 0.1, top, cross)
    assert np.all(cross >= 0) and np.array_equal(cross, res.crossing)
    assert np.all(res.status == STOPPED)
    # the strike is the downswing's (t > 0), not a crossing at address
    assert np.all(res.t[np.arange(16), cross] > 0)


def test_diverging_member_is_masked_while_the_others_go_on(default_model):
    """A member driven by a wildly accelerating grip diverges: it is flagged, its neighbours in the same
    chunk are integrated exactly as alone."""
    motion = DefaultSwing(default_model.club)
    calm = ClubPhysics(default_model, 3, DEFAULT_DT)  # the same chunk without the diverging member
    calm_kin = stage_kinematics(motion, 3)[1]
    calm.reset(calm_kin)
    calm.step(calm_kin)
    N, kin = stage_kinematics(motion, 3)
    kin.acceleration[1, 100:] *= 1e6  # member 1: 10^6 times the butt's acceleration from 50 ms on
    phys = ClubPhysics(default_model, 3, DEFAULT_DT)
    phys.reset(kin)
    phys.step(kin)
    assert list(phys.status) == [RUNNING, DIVERGED, RUNNING]
    alone = simulate(model=default_model, motion=motion, full_history=True)
    for b in (0, 2):
        assert np.array_equal(phys.q[b], calm.q[b])  # untouched by the neighbour, bit for bit
        assert np.allclose(phys.q[b], alone.q[-1], rtol=1e-12, atol=1e-15)  # and the single swing (summation order)
    assert np.all(np.isfinite(phys.face_center()))
    # a masked member stays as it diverged; a reset brings it back
    q1 = phys.q[1].copy()
    phys.step(kin.select((slice(None), slice(0, 3))))
    assert np.array_equal(phys.q[1], q1) and np.array_equal(phys.q[0], alone.q[-1]) is False
    phys.reset(kin, mask=np.array([False, True, False]))
    assert phys.status[1] == RUNNING and phys.time[1] == pytest.approx(motion.t_start)
    violent = MotionBatch(motion, speed_scale=np.array([5.0, 5.0]))  # 5x the speed: 25x the loads
    with pytest.raises(Exception, match="diverged"):
        simulate_batch(model=default_model, motions=violent, on_divergence="raise")
    masked = simulate_batch(model=default_model, motions=violent, on_divergence="mask")
    assert np.all(masked.diverged)
    assert all(not r.impact and "diverged" in r.reason for r in find_impacts(masked))


def test_physics_never_emits_nan_for_bad_input(default_model):
    motion = DefaultSwing(default_model.club)
    _, kin = stage_kinematics(motion, 2)
    kin.omega[0, 50] = np.nan
    phys = ClubPhysics(default_model, 2, DEFAULT_DT)
    phys.reset(kin)
    phys.step(kin)
    assert list(phys.status) == [DIVERGED, RUNNING]
    assert np.all(np.isfinite(phys.y))


def test_compiled_head_point_is_the_models_second_order_point(default_model):
    """The integrator's compiled head point (face centre, CG, any offset) equals the model's numpy
    definition (second-order position with the axial stretch and its second-order relative velocity)
    over a whole swing."""
    from golf_env.dynamics.outputs import head_point
    from golf_env.geometry import cross3

    r = simulate(model=default_model, full_history=True)
    for offset in (default_model.club.head.face_center, default_model.club.head.cg, np.array([0.01, -0.05, 0.02])):
        p_C, _ = default_model.point_in_C(r.q, offset, r.drive)
        v_rel = default_model.point_velocity_in_C(r.q, r.qd, offset)
        Rp = np.einsum("nij,nj->ni", r.kin.R, p_C)
        pos = r.kin.position + Rp
        vel = r.kin.velocity + cross3(r.kin.omega, Rp) + np.einsum("nij,nj->ni", r.kin.R, v_rel)
        got_r, got_v = head_point(default_model, r.kin, r.q, r.qd, r.drive, offset)
        assert np.allclose(got_r, pos, rtol=0, atol=1e-13) and np.allclose(got_v, vel, rtol=0, atol=1e-11)


def test_a_parallel_batch_steps_its_chunks_on_threads_as_a_serial_run(default_model):
    """A batch of 200 jittered swings over 3 chunks of lanes, spread over threads in whole chunks
    (``member_slices``), steps bit for bit as the same batch stepped serially: each chunk is integrated
    as in one run, with a member diverging in one chunk and others striking."""
    import numba

    motion = DefaultSwing(default_model.club)
    n = 200
    rng = np.random.default_rng(3)
    batch = MotionBatch(motion, speed_scale=1 + 0.02 * rng.standard_normal(n))
    N = n_steps(motion.duration, DEFAULT_DT, motion.name)
    frames = batch.frames(stage_times(np.zeros((n, 1)), N, DEFAULT_DT))
    frames[40:, 77, 15] = np.inf  # member 77 (the second chunk) meets a non-finite sample part way
    threads = numba.get_num_threads()
    states = []
    try:
        numba.set_num_threads(min(2, numba.config.NUMBA_NUM_THREADS))
        for parallel in (True, False):
            phys = ClubPhysics(default_model, n, DEFAULT_DT, parallel=parallel, lanes=64)
            if parallel:
                parts = phys.member_slices()
                assert all(p.start % 64 == 0 for p in parts) and parts[-1].stop == n
                assert len(parts) == min(2, numba.config.NUMBA_NUM_THREADS)
            phys.reset(frames[:1], t0=np.zeros(n))
            k = 20
            for s in range(0, N - k + 1, k):
                phys.step(np.ascontiguousarray(frames[2 * s: 2 * (s + k) + 1]))
            states.append((phys.y.copy(), phys.status.copy(), phys.impact_node.copy()))
    finally:
        numba.set_num_threads(threads)
    (ya, sa, ia), (yb, sb, ib) = states
    assert np.array_equal(ya, yb) and np.array_equal(sa, sb) and np.array_equal(ia, ib)
    assert sa[77] == DIVERGED and (sa == RUNNING).sum() + (sa == STOPPED).sum() == n - 1 and (ia >= 0).sum() > 150


def test_a_forked_child_steps_a_parallel_batch_on_its_own_threads(default_model):
    """The parent has used the thread pool; a child forked from it (as multiprocessing's fork start
    does) steps a parallel batch too, on a pool of its own (the parent's threads do not run in it),
    with the parent's numbers."""
    import multiprocessing

    import numba

    from golf_env.dynamics.physics import thread_pool

    if "fork" not in multiprocessing.get_all_start_methods():
        pytest.skip("no fork start method on this platform")
    motion = DefaultSwing(default_model.club)
    n = 130
    N = n_steps(motion.duration, DEFAULT_DT, motion.name)
    frames = MotionBatch(motion, speed_scale=np.linspace(0.95, 1.05, n)).frames(
        stage_times(np.zeros((n, 1)), N, DEFAULT_DT))

    def run():
        phys = ClubPhysics(default_model, n, DEFAULT_DT, parallel=True)
        phys.reset(frames[:1], t0=np.zeros(n))
        phys.step(np.ascontiguousarray(frames[:81]))
        return phys.y.copy()

    threads = numba.get_num_threads()
    try:
        numba.set_num_threads(min(2, numba.config.NUMBA_NUM_THREADS))
        parent = run()
        thread_pool()  # made in the parent
        ctx = multiprocessing.get_context("fork")
        recv, send = ctx.Pipe(duplex=False)
        child = ctx.Process(target=lambda: send.send(run()))  # (fork: the closure is not pickled)
        child.start()
        got = recv.recv() if recv.poll(120) else None  # a child stuck on its parent's pool never answers
        child.join(10)
        if child.is_alive():
            child.kill()
    finally:
        numba.set_num_threads(threads)
    assert got is not None and np.array_equal(parent, got)


@pytest.mark.parametrize("n", [1, 20])
def test_start_is_reset_then_step_bit_for_bit(default_model, n):
    """``ClubPhysics.start`` (a whole swing in one kernel call, as simulate and simulate_batch run it) leaves
    the members' histories and states exactly as ``reset`` at sample 0 followed by ``step`` through the
    rest: one member (scalar head) and a chunk of lanes (the lanes head), a full swing stopped after
    its strike."""
    motion = DefaultSwing(default_model.club, full_swing=True)
    mb = MotionBatch(motion, speed_scale=np.linspace(0.97, 1.03, n))
    N = n_steps(float(np.max(mb.t_end - mb.t_start)), DEFAULT_DT, motion.name)
    frames = mb.frames(np.minimum(stage_times(mb.t_start[:, None], N, DEFAULT_DT), mb.t_end[:, None]))
    runs = []
    for fused in (False, True):
        phys = ClubPhysics(default_model, n, DEFAULT_DT)
        phys.stop_after = 3
        if fused:
            h = phys.start(frames, t0=mb.t_start, history=True)
        else:
            phys.reset(frames, t0=mb.t_start)
            h = phys.step(frames, history=True)
        runs.append((h, phys))
    (h0, p0), (h1, p1) = runs
    assert np.array_equal(h0.n_done, h1.n_done) and np.all(p0.status == STOPPED)
    for b in range(n):
        k = h0.n_done[b]
        for a0, a1 in ((h0.Y, h1.Y), (h0.Ydd, h1.Ydd), (h0.drive, h1.drive), (h0.face, h1.face)):
            assert np.array_equal(a0[b, :k], a1[b, :k])
    for name in ("y", "ydd", "node", "status", "bracket", "_di", "_df", "_minv", "_dcur", "_kcur"):
        assert np.array_equal(getattr(p0, name), getattr(p1, name)), name


def test_a_masked_reset_starts_each_member_as_a_lone_club(default_model):
    """``reset(mask=...)`` runs each member it resets as its own one-lane chunk: a member of a 70-member
    batch (two chunks of lanes) starts exactly as a ClubPhysics of that member alone (the scalar head's
    numbers, whichever chunk it sits in), and the members outside the mask keep their state and status."""
    motion = DefaultSwing(default_model.club)
    n = 70
    mb = MotionBatch(motion, speed_scale=np.linspace(0.95, 1.05, n))
    N = n_steps(float(np.max(mb.t_end - mb.t_start)), DEFAULT_DT, motion.name)
    frames = mb.frames(np.minimum(stage_times(mb.t_start[:, None], N, DEFAULT_DT), mb.t_end[:, None]))
    batch = ClubPhysics(default_model, n, DEFAULT_DT)
    batch.reset(frames, t0=mb.t_start)  # every member, in chunks
    batch.step(frames[:21])
    before = {name: getattr(batch, name).copy() for name in ("y", "ydd", "node", "status", "_minv")}
    for b in (5, 66):  # one in each chunk: the lanes head would have run 64 and 6 lanes
        mask = np.zeros(n, dtype=bool)
        mask[b] = True
        batch.reset(frames, mask=mask, t0=mb.t_start)
        lone = ClubPhysics(default_model, 1, DEFAULT_DT)
        lone.reset(np.ascontiguousarray(frames[:, b:b + 1]), t0=mb.t_start[b:b + 1])
        for name in ("y", "ydd", "_minv", "_di", "_df", "_dcur", "_kcur"):
            assert np.array_equal(getattr(batch, name)[b], getattr(lone, name)[0]), (b, name)
        assert batch.status[b] == RUNNING and batch.node[b] == 0
    others = np.ones(n, dtype=bool)
    others[[5, 66]] = False
    for name, value in before.items():
        assert np.array_equal(getattr(batch, name)[others], value[others]), name
