"""The head's second-order inertial forces (golf_env.dynamics.head_inertia) against the exact rigid-body
dynamics of the head on the model's second-order kinematics, and the energy they conserve."""

import dataclasses

import numpy as np
import pytest

from golf_env.club.catalog import get_club
from golf_env.club.head import address_rotation
from golf_env.dynamics.drive import drive_coefficients
from golf_env.dynamics.head_inertia import accelerations
from golf_env.dynamics.model import ClubModel, ModelOptions, assemble_raw
from golf_env.geometry import skew
from golf_env.motion.base import HeldGripMotion
from golf_env.simulate import simulate
from scipy.spatial.transform import Rotation


SECOND = ModelOptions(second_order_inertia=True)


def anisotropic_club():
    """driver-L with a strongly anisotropic head inertia turned off its axes (off-diagonal terms in C)."""
    club = get_club("driver-L")
    R = Rotation.from_rotvec([0.4, -0.7, 0.3]).as_matrix()
    head = dataclasses.replace(club.head, inertia=R @ np.diag([2.0e-4, 4.5e-4, 3.2e-4]) @ R.T)
    return dataclasses.replace(club, head=head)


class ExactHead:
    """d'Alembert's generalized force of the rigid head on the model's kinematics, by finite differences:
    CG at L e_x + P_tip q + 1/2 (q^T H_f q) e_x + c + phi x c + 1/2 phi1 x (phi1 x c) (phi = J q + 1/2 q^T H q,
    phi1 = J q), rotation exp(phi~) to second order, angular velocity phi' + 1/2 phi1 x J q'; the full
    (untruncated) absolute acceleration and inertial moment with the rotated inertia R I0 R^T."""

    def __init__(self, model):
        raw, Phi = model.raw, model.Phi
        self.m, self.c, self.I0, self.L = model.club.head.mass, raw["cC"], raw["IC"], raw["L"]
        self.Pt, self.J = raw["P_tip"] @ Phi, raw["J_tip"] @ Phi
        self.Hf = Phi.T @ raw["H_fore"] @ Phi
        self.Hp = np.einsum("ia,kij,jb->kab", Phi, raw["H_phi"], Phi)

    def phi(self, q):
        return self.J @ q + 0.5 * np.einsum("i,kij,j->k", q, self.Hp, q)

    def position(self, q):
        c, f1 = self.c, self.J @ q
        return (np.array([self.L + 0.5 * q @ self.Hf @ q, 0.0, 0.0]) + self.Pt @ q + c + np.cross(self.phi(q), c)
                + 0.5 * np.cross(f1, np.cross(f1, c)))

    def force(self, q, u, qdd, d):
        A, al, om = d[0:3], d[3:6], d[12:15]
        h, e = 1e-4, 1e-6
        path = [q + k * h * u + 0.5 * (k * h) ** 2 * qdd for k in (-1, 0, 1)]
        P = [self.position(x) for x in path]
        F = [self.phi(x) for x in path]
        p, pd, pdd = P[1], (P[2] - P[0]) / (2 * h), (P[2] - 2 * P[1] + P[0]) / h**2
        phid, phidd = (F[2] - F[0]) / (2 * h), (F[2] - 2 * F[1] + F[0]) / h**2
        f1, w1 = self.J @ q, self.J @ u
        w = phid + 0.5 * np.cross(f1, w1)
        wd = phidd + 0.5 * np.cross(f1, self.J @ qdd)
        K = skew(self.phi(q))
        R = np.eye(3) + K + 0.5 * K @ K
        IC = R @ self.I0 @ R.T
        a = A + np.cross(al, p) + np.cross(om, np.cross(om, p)) + 2 * np.cross(om, pd) + pdd
        Om, Omd = om + w, al + np.cross(om, w) + wd
        N = IC @ Omd + np.cross(Om, IC @ Om)
        n = q.size
        Jp, Jw = np.zeros((3, n)), np.zeros((3, n))
        for j in range(n):
            dq = np.zeros(n)
            dq[j] = e
            Jp[:, j] = (self.position(q + dq) - self.position(q - dq)) / (2 * e)
            Jw[:, j] = (self.phi(q + dq) - self.phi(q - dq)) / (2 * e) + 0.5 * np.cross(f1, self.J[:, j])
        return -(Jp.T @ (self.m * a) + Jw.T @ N)


def _drive(rng):
    """Drive coefficients of a swing-sized frame motion: acceleration, angular acceleration and velocity."""
    return drive_coefficients(rng.normal(size=3) * 300, rng.normal(size=3) * 100, rng.normal(size=3) * 30)


def _kernel_terms(model, q, u, d):
    """(dQ, dM) the kernel adds: its accelerations are (1 + dM)^-1 (f + dQ), affine in f."""
    n = q.size
    acc0 = accelerations(model, q, u, d, np.zeros(n))
    B = np.array([accelerations(model, q, u, d, e) - acc0 for e in np.eye(n)]).T
    M = np.linalg.inv(B)
    return M @ acc0, M - np.eye(n)


@pytest.fixture(scope="module")
def model():
    return ClubModel.build(anisotropic_club(), SECOND)


def test_linear_part_is_the_models_head(model):
    """The exact head's force at first order is the head's part of the linear model (M, K, G, F): the
    model without the head's mass and inertia, plus this, is the whole linear model."""
    club = model.club
    bare = assemble_raw(club.shaft, dataclasses.replace(club.head, mass=0.0, inertia=np.zeros((3, 3))), model.options)
    Phi, n = model.Phi, model.n_modes
    d = _drive(np.random.default_rng(3))
    exact = ExactHead(model)
    z = np.zeros(n)
    k = 1e-5  # central differences (the force has cubic parts: a unit modal deflection is a large one)
    Kh = -np.array([(exact.force(k * e, z, z, d) - exact.force(-k * e, z, z, d)) / (2 * k) for e in np.eye(n)]).T
    Gh = -np.array([(exact.force(z, k * e, z, d) - exact.force(z, -k * e, z, d)) / (2 * k) for e in np.eye(n)]).T
    Mh = -np.array([(exact.force(z, z, e, d) - exact.force(z, z, -e, d)) / 2 for e in np.eye(n)]).T
    K = np.einsum("k,kij->ij", d[:12], model.K - np.einsum("ia,kij,jb->kab", Phi, bare["K"], Phi))
    G = np.einsum("k,kij->ij", d[12:], model.G - np.einsum("ia,kij,jb->kab", Phi, bare["G"], Phi))
    F = d[:12] @ (model.F - np.einsum("ia,ki->ka", Phi, bare["F"]))
    assert np.allclose(Mh, np.eye(n) - Phi.T @ bare["M"] @ Phi, atol=1e-6)
    assert np.allclose(exact.force(z, z, z, d), F, rtol=0, atol=1e-8 * np.abs(F).max())
    assert np.abs(Kh - K).max() < 1e-5 * np.abs(K).max()
    assert np.abs(Gh - G).max() < 1e-5 * np.abs(G).max()


@pytest.mark.parametrize("scale", [0.1, 0.05])
def test_second_order_terms_are_the_exact_heads(model, scale):
    """What the kernel adds, dQ - dM qdd, is the exact head force's second-order Taylor coefficient
    (the velocity-quadratic, the deflection-quadratic and the mass terms), at swing-sized states."""
    rng = np.random.default_rng(1)
    n = model.n_modes
    d = _drive(rng)
    q, u, qdd = scale * rng.normal(size=n) * 0.02, rng.normal(size=n), rng.normal(size=n) * 50
    exact = ExactHead(model)
    k = 1e-2
    Q0 = exact.force(0 * q, 0 * u, 0 * qdd, d)
    Q2 = (exact.force(k * q, k * u, k * qdd, d) + exact.force(-k * q, -k * u, -k * qdd, d) - 2 * Q0) / (2 * k * k)
    dQ, dM = _kernel_terms(model, q, u, d)
    assert np.linalg.norm(dM, 2) > 0.1 * scale / 0.1  # the mass really changes with the deflection
    assert np.abs(dQ - dM @ qdd - Q2).max() < 1e-4 * np.abs(Q2).max()  # the finite differences: ~1e-5


def test_energy_is_conserved_in_free_vibration():
    """A club held still and let go from a 6 cm tip deflection (no gravity, no damping): the equations
    are Lagrange's for the kinetic energy 1/2 qd^T (1 + dM(q)) qd, which they conserve to the step's
    accuracy; the first-order energy 1/2 |qd|^2 misses the head's mass change by far more."""
    club = anisotropic_club()
    club = dataclasses.replace(club, shaft=dataclasses.replace(club.shaft, damping_ratio=0.0))
    model = ClubModel.build(club, ModelOptions(gravity=0.0, second_order_inertia=True))
    n = model.n_modes
    q0 = model.quasi_static(np.r_[0.0, 3.0, 2.0, np.zeros(12)])  # bent by a lateral load field ...
    q0 *= 0.06 / np.linalg.norm(model.tip_displacement(q0)[0])  # ... to 6 cm at the tip
    r = simulate(model=model, motion=HeldGripMotion(address_rotation(club.head.lie), duration=0.3), dt=2e-5,
                 initial_state=np.r_[q0, np.zeros(n)], full_history=True)
    z = np.zeros(15)
    kinetic = np.array([0.5 * qd @ (np.eye(n) + _kernel_terms(model, q, qd, z)[1]) @ qd
                        for q, qd in zip(r.q[::50], r.qd[::50])])
    strain = model.strain_energy(r.q[::50])
    first_order = 0.5 * np.sum(r.qd[::50] ** 2, axis=1) + strain
    energy = kinetic + strain
    assert np.ptp(energy) < 1e-6 * energy[0]
    assert np.ptp(first_order) > 1e-3 * energy[0]


def test_switch_off_is_the_linear_model():
    """second_order_inertia=False (the default) is the first-order model: the kernel adds nothing."""
    club = get_club("driver-S")
    off = ClubModel.build(club)  # the default
    d = _drive(np.random.default_rng(0))
    f = np.arange(off.n_modes, dtype=float)
    assert np.array_equal(accelerations(off, np.full(off.n_modes, 0.01), np.ones(off.n_modes), d, f), f)


def test_jacobi_integral_conserved_in_steady_rotation():
    """Steady spin at 40 rad/s about the swing-plane normal (no gravity, no damping): the second-order
    equations are Lagrange's for the Lagrangian truncated after its cubic terms, whose Jacobi integral
    1/2 qd^T (1 + dM) qd + 1/2 q^T K q - F^T q + V3(q), with the cubic potential V3 = -1/3 dQ(q, 0) . q
    (dQ(q, 0) is homogeneous quadratic), they conserve; the linear model's integral misses V3 and dM."""
    club = get_club()
    club = dataclasses.replace(club, shaft=dataclasses.replace(club.shaft, damping_ratio=0.0))
    model = ClubModel.build(club, ModelOptions(gravity=0.0, second_order_inertia=True))
    R = address_rotation(np.radians(58.0))
    r = simulate(motion=HeldGripMotion(R, duration=0.3, omega=-40.0 * R[:, 1]), model=model, dt=1e-4,
                 initial_state="rest", full_history=True)
    K, G, F = model.system_matrices(r.drive[0])
    n = model.n_modes
    J, linear = [], []
    for q, qd, d in zip(r.q[::20], r.qd[::20], r.drive[::20]):
        dQ0 = _kernel_terms(model, q, np.zeros(n), d)[0]
        dM = _kernel_terms(model, q, qd, d)[1]
        base = 0.5 * q @ K @ q - F @ q
        J.append(0.5 * qd @ (np.eye(n) + dM) @ qd + base - dQ0 @ q / 3.0)
        linear.append(0.5 * qd @ qd + base)
    J, linear = np.array(J), np.array(linear)
    swing = np.max(0.5 * np.sum(r.qd**2, 1))
    assert swing > 1e-2
    assert np.max(np.abs(J - J[0])) / swing < 1e-3  # measured 2.7e-4 (RK4, 1e-4 s)
    assert np.max(np.abs(linear - linear[0])) / swing > 0.1  # measured 0.22


def test_simulate_inertia_option_round_trips(tmp_path):
    """``golf-env simulate --inertia second-order`` runs the second-order model, and its result folder
    reloads with the option: on the default swing the head's second-order forces add 0.15 m/s of club
    speed on driver-S (the beam elements' measure of what the first-order model misses: 0.11-0.2)."""
    import json

    from golf_env.cli import main
    from golf_env.impact import find_impact
    from golf_env.simulate import load_result

    assert main(["simulate", "--inertia", "second-order", "--out", str(tmp_path / "so")]) == 0
    assert load_result(tmp_path / "so").model.options.second_order_inertia is True
    second = json.loads((tmp_path / "so" / "impact.json").read_text())["club_speed_mps"]
    gain = second - find_impact(simulate(get_club("driver-S"), "default"))["club_speed_mps"]
    assert 0.1 < gain < 0.2


def test_beyond_range_is_a_divergence_naming_the_model():
    """A deflection far beyond the second-order model's range (a 0.6 m tip bend) loses the mass matrix's
    positive definiteness: the swing raises, its message naming the option, and never returns NaN."""
    from golf_env.errors import SimulationError

    model = ClubModel.build(get_club("driver-S"), ModelOptions(gravity=0.0, second_order_inertia=True))
    q0 = model.quasi_static(np.r_[0.0, 3.0, 2.0, np.zeros(12)])
    q0 *= 0.6 / np.linalg.norm(model.tip_displacement(q0)[0])
    with pytest.raises(SimulationError, match="second_order_inertia"):
        simulate(model=model, motion=HeldGripMotion(address_rotation(model.club.head.lie), duration=0.05),
                 initial_state=np.r_[q0, np.zeros(model.n_modes)])


@pytest.mark.parametrize("n", [3, 12])
def test_batch_members_equal_single_swings(n):
    """The second-order terms per lane: members of a batch (3 lanes: loops; 12: BLAS assembly) strike
    exactly as the same swings one at a time."""
    from golf_env.impact import find_impact, find_impacts
    from golf_env.motion import DefaultSwing, MotionBatch
    from golf_env.simulate import simulate_batch

    model = ClubModel.build(get_club("driver-L"), SECOND)
    base = DefaultSwing(model.club)
    k = n // 3
    mb = MotionBatch(base, speed_scale=[0.97, 1.0, 1.03] * k, time_shift=[0.0, 0.001, -0.002] * k,
                     offset=[[0, 0, 0], [0.002, -0.001, 0.0], [0.0, 0.0, 0.003]] * k)
    reps = find_impacts(simulate_batch(model=model, motions=mb, parallel=False))
    for b in range(3):
        one = find_impact(simulate(model=model, motion=mb.member(b)))
        for key in ("club_speed_mps", "face_angle_deg", "dynamic_loft_deg", "lead_deflection_m"):
            assert reps[b][key] == pytest.approx(one[key], rel=1e-10, abs=1e-12), key
