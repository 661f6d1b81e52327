"""The club's integrators (``golf_env.dynamics.integrator``): exponential RK4 integrates each mode's damped
oscillator exactly (a free club at rest rings as the closed-form solution says, at a step where classic RK4
is refused as unstable), converges at fourth order, and agrees with a fine classic-RK4 solution of the
swing within a small fraction of the validation goals (0.1 deg, 0.1 m/s); the environments' versions keep
their integrators."""

import numpy as np
import pytest
from scipy.linalg import expm

from golf_env.dynamics import ClubModel, ClubPhysics, ModelOptions
from golf_env.dynamics.drive import FrameKinematics, pack_frames
from golf_env.club.catalog import get_club
from golf_env.dynamics import integrator as ig
from golf_env.dynamics.integrator import RK4_LIMIT, etd_coefficients
from golf_env.errors import ConfigError
from golf_env.impact import METRICS, find_impact
from golf_env.simulate import simulate

ANGLES = [k for k in METRICS if k.endswith("_deg")]


def still_frames(steps: int, dt: float):
    """Packed club frames (2 steps + 1, 1, 24) of a club frame at rest at the origin."""
    S = 2 * steps + 1
    z = np.zeros((1, S, 3))
    kin = FrameKinematics(t=0.5 * dt * np.arange(S)[None], position=z, R=np.broadcast_to(np.eye(3), (1, S, 3, 3)).copy(),
                          velocity=z, acceleration=z, omega=z, alpha=z)
    return pack_frames(kin)


def test_a_free_damped_club_rings_as_the_closed_form_solution():
    """Without gravity and with the grip at rest, the first-order head's modal system is m uncoupled damped
    oscillators: exponential RK4 at 5 ms (3 steps per period of the top mode, where classic RK4 is
    refused) gives exp(t L) y0 to round-off after 0.2 s."""
    model = ClubModel.build(get_club(), ModelOptions(exact_head=False, gravity=0.0))
    m, dt, steps = model.n_modes, 5e-3, 40
    assert dt * np.sqrt(model.omega2.max()) > RK4_LIMIT  # beyond classic RK4's stability
    y0 = np.concatenate([1e-3 * np.ones(m), 0.05 * np.ones(m)])
    phys = ClubPhysics(model, 1, dt)
    frames = still_frames(steps, dt)
    phys.reset(frames, state=y0[None], t0=np.zeros(1))
    phys.step(frames)
    t = steps * dt
    for i in range(m):
        A = np.array([[0.0, 1.0], [-model.omega2[i], -model.damping[i]]])
        q, qd = expm(t * A) @ y0[[i, m + i]]
        assert phys.q[0, i] == pytest.approx(q, rel=1e-9, abs=1e-14)
        assert phys.qd[0, i] == pytest.approx(qd, rel=1e-9, abs=1e-12)
    with pytest.raises(ConfigError, match="unstable.*dt"):
        ClubPhysics(model, 1, dt, integrator="rk4")


def test_etd_coefficients_reduce_to_rk4_weights_for_a_slow_mode():
    """For h omega -> 0 the exponential weights become RK4's: E = 1 + hL, phi1 = 1, W1 = W3 = 1/6,
    W2 = 1/3 (times h on the velocity row)."""
    c = etd_coefficients(np.array([1e-6]), np.array([0.0]), 1e-3)[0]
    assert c[ig.ETD_E:ig.ETD_E + 4] == pytest.approx([1.0, 1e-3, 0.0, 1.0], abs=1e-9)
    v = [c[col + 1] for col in (ig.ETD_P1H, ig.ETD_P2H, ig.ETD_P1, ig.ETD_P2, ig.ETD_W1, ig.ETD_W2, ig.ETD_W3)]
    assert v == pytest.approx([1.0, 0.5, 1.0, 0.5, 1 / 6, 1 / 3, 1 / 6], rel=1e-6)


def test_swing_converges_at_fourth_order_and_matches_fine_rk4(default_model):
    """The default swing (exact head, quasi-static start): at the default step (3 ms; 2.7e-4 deg and
    3.6e-5 m/s measured, 8.8e-5 and 5.5e-6 at 2 ms) the impact metrics agree with classic RK4 at 0.125 ms
    within 5e-4 deg and 5e-5 m/s (the validation goals are 0.1), and the modal state's error falls by at
    least 12x from 2 ms to 1 ms (fourth order: 16x)."""
    ref = simulate(model=default_model, dt=1.25e-4, integrator="rk4", full_history=True)
    r_ref = find_impact(ref)
    r = find_impact(simulate(model=default_model))
    for k in ANGLES:
        assert r[k] == pytest.approx(r_ref[k], abs=5e-4), k
    assert r["club_speed_mps"] == pytest.approx(r_ref["club_speed_mps"], abs=5e-5)
    err = {}
    for dt in (1e-3, 2e-3):
        res = simulate(model=default_model, dt=dt, full_history=True)
        k = int(round(0.2 / dt))
        err[dt] = np.abs(res.q[k] - ref.q[int(round(0.2 / 1.25e-4))]).max()
    assert err[1e-3] * 12 < err[2e-3] < 1e-6
