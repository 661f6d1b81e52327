"""The exact head and shaft potential (golf_env.dynamics.exact_head) against an independent evaluation:
the tip frame by parallel transport along the Ritz tangent, Jacobians and the shaft's energy gradient
by finite differences; the energy it conserves; batches; and the beam elements on the default swing."""

import dataclasses

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from golf_env.club.catalog import get_club
from golf_env.club.head import address_rotation
from golf_env.dynamics.basis import ShapeBasis
from golf_env.dynamics.drive import drive_coefficients
from golf_env.dynamics.exact_head import (HB, HEAD_LANES, KEPT_REFINEMENTS, accelerations, exact_head_accel, exact_pack, scratch,
                                          unpack_exact)
from golf_env.dynamics.model import ClubModel, ModelOptions, assemble_raw
from golf_env.motion import DefaultSwing
from golf_env.motion.base import HeldGripMotion
from golf_env.simulate import simulate

EXACT = ModelOptions(exact_head=True)


def _vee(S):
    return 0.5 * np.array([S[2, 1] - S[1, 2], S[0, 2] - S[2, 0], S[1, 0] - S[0, 1]])


class Transported:
    """The head on the tip frame transported along the tangent at 2,001 stations, the shaft's exact potential
    by 40-point quadrature, all derivatives by central differences."""

    def __init__(self, model):
        self.m, club, opt = model, model.club, model.options
        self.Phi, self.nb = model.Phi, opt.n_bend
        sh = club.shaft
        self.sc, self.L = sh.clamp, sh.length
        B, T = ShapeBasis(opt.n_bend, 2, sh.clamp, sh.length), ShapeBasis(opt.n_torsion, 1, sh.clamp, sh.length)
        self.sf = np.linspace(sh.clamp, sh.length, 2001)
        self.b1f = B(self.sf, 1)
        self.bL, self.tL = B(np.array([sh.length]))[0], T(np.array([sh.length]))[0]
        bare = assemble_raw(sh, dataclasses.replace(club.head, mass=0.0, inertia=np.zeros((3, 3))), opt)
        self.Ms, self.N = self.Phi.T @ bare["M"] @ self.Phi, bare["tension"]
        self.s, self.wq = bare["s"], bare["wq"]
        self.d1, self.d2 = B(self.s, 1), B(self.s, 2)
        Dvv, Dww, _ = sh.bending_stiffness(self.s)
        self.EI = 0.5 * (Dvv + Dww)
        self.mh, self.c, self.I0 = club.head.mass, model.raw["cC"], model.raw["IC"]

    def fields(self, q):
        r = self.Phi @ q
        return r[: self.nb], r[self.nb: 2 * self.nb], r[2 * self.nb:]

    def pose(self, q):
        a, b, c3 = self.fields(q)
        vp, wp = self.b1f @ a, self.b1f @ b
        t = np.stack([np.sqrt(1 - vp**2 - wp**2), vp, wp], 1)
        ax = np.cross(t[:-1], t[1:])
        sn, cs = np.linalg.norm(ax, axis=1), np.einsum("ij,ij->i", t[:-1], t[1:])
        F = np.eye(3)
        for R in Rotation.from_rotvec(ax / np.maximum(sn, 1e-300)[:, None] * np.arctan2(sn, cs)[:, None]).as_matrix():
            F = R @ F
        F = F @ Rotation.from_rotvec([self.tL @ c3, 0.0, 0.0]).as_matrix()
        x = self.sc + np.sum(0.5 * (t[1:, 0] + t[:-1, 0]) * np.diff(self.sf))
        return np.array([x, self.bL @ a, self.bL @ b]) + F @ self.c, F

    def head(self, q, u, d):
        al, om, A = d[3:6], d[12:15], d[0:3]
        p, F = self.pose(q)
        n, h, hu = q.size, 1e-6, 1e-4
        Jp, Jw = np.zeros((3, n)), np.zeros((3, n))
        for j in range(n):
            e = np.zeros(n)
            e[j] = h
            (pp, Fp), (pm, Fm) = self.pose(q + e), self.pose(q - e)
            Jp[:, j], Jw[:, j] = (pp - pm) / (2 * h), _vee((Fp - Fm) / (2 * h) @ F.T)
        (pP, FP), (pM, FM) = self.pose(q + hu * u), self.pose(q - hu * u)

        def rate(qq, ff):
            return _vee((self.pose(qq + 1e-6 * u)[1] - self.pose(qq - 1e-6 * u)[1]) / 2e-6 @ ff.T)

        pdd = (pP - 2 * p + pM) / hu**2
        wdd = (rate(q + hu * u, FP) - rate(q - hu * u, FM)) / (2 * hu)
        w0, pd = Jw @ u, Jp @ u
        acc = A + np.cross(al, p) + np.cross(om, np.cross(om, p)) + 2 * np.cross(om, pd) + pdd
        IC = F @ self.I0 @ F.T
        Om = om + w0
        N = IC @ (al + np.cross(om, w0) + wdd) + np.cross(Om, IC @ Om)
        return -(Jp.T @ (self.mh * acc) + Jw.T @ N), self.mh * Jp.T @ Jp + Jw.T @ IC @ Jw

    def potential(self, q, d):
        """The shaft's exact potential beyond the linear model's."""
        a, b, _ = self.fields(q)
        vp, vpp, wp, wpp = self.d1 @ a, self.d2 @ a, self.d1 @ b, self.d2 @ b
        s2 = vp**2 + wp**2
        bend = (vp * vpp + wp * wpp) ** 2 / (1 - s2)  # |t'|^2 - v''^2 - w''^2
        return self.wq @ (0.5 * self.EI * bend + (d[:12] @ self.N) * (1 - 0.5 * s2 - np.sqrt(1 - s2)))

    def potential_force(self, q, d, h=1e-6):
        return -np.array([(self.potential(q + h * e, d) - self.potential(q - h * e, d)) / (2 * h)
                          for e in np.eye(q.size)])

    def accelerations(self, q, u, d, f):
        Q, Mh = self.head(q, u, d)
        return np.linalg.solve(self.Ms + Mh, f + Q + self.potential_force(q, d))


def _state(rng, scale=1.0):
    """A swing-sized state (modal q as at impact on a soft shaft, times scale), rates, drive and force."""
    q = scale * rng.normal(size=9) * np.array([0.06, 0.04, 0.001, 0.003, 0.001, 0.0006, 0.0006, 0.0001, 0.0001])
    d = drive_coefficients(rng.normal(size=3) * 300, rng.normal(size=3) * 100, rng.normal(size=3) * 30)
    return q, rng.normal(size=9), d, rng.normal(size=9) * 100


@pytest.fixture(scope="module")
def soft():
    club = get_club("driver-L")
    R = Rotation.from_rotvec([0.4, -0.7, 0.3]).as_matrix()  # an anisotropic head inertia off its axes
    club = dataclasses.replace(club, head=dataclasses.replace(club.head, inertia=R @ np.diag([2e-4, 4.5e-4, 3.2e-4]) @ R.T))
    return ClubModel.build(club, EXACT)


@pytest.mark.parametrize("scale", [0.5, 1.5])
def test_kernel_is_the_transported_head_and_exact_potential(soft, scale):
    """Accelerations at swing-sized states (up to ~15 deg of tip slope, the shaft's tension and the frame's
    full motion): the compiled closed form against the transported frame and differenced energy."""
    q, u, d, f = _state(np.random.default_rng(int(10 * scale)), scale)
    ref = Transported(soft).accelerations(q, u, d, f)
    got = accelerations(soft, q, u, d, f)
    assert np.abs(got - ref).max() < 1e-4 * np.abs(ref).max()


def test_energy_is_conserved_in_free_vibration():
    """Held still and let go from a 15 cm tip bend (no gravity, no damping): the kernel's equations are
    Lagrange's for 1/2 qd^T (M_s + M_head(q)) qd + 1/2 q^T Omega^2 q + the shaft's exact potential, which
    they conserve to the step's accuracy."""
    club = get_club("driver-S")
    club = dataclasses.replace(club, shaft=dataclasses.replace(club.shaft, damping_ratio=0.0))
    model = ClubModel.build(club, ModelOptions(gravity=0.0, exact_head=True))
    q0 = model.quasi_static(np.r_[0.0, 3.0, 2.0, np.zeros(12)])
    q0 *= 0.15 / np.linalg.norm(model.tip_displacement(q0)[0])
    r = simulate(model=model, motion=HeldGripMotion(address_rotation(club.head.lie), duration=0.12), dt=2e-5,
                 initial_state=np.r_[q0, np.zeros(model.n_modes)], full_history=True)
    oracle, z = Transported(model), np.zeros(15)
    E, linear = [], []
    for q, qd in zip(r.q[::300], r.qd[::300]):
        M = oracle.Ms + oracle.head(q, np.zeros_like(q), z)[1]
        strain = 0.5 * np.sum(model.omega2 * q**2)
        E.append(0.5 * qd @ M @ qd + strain + oracle.potential(q, z))
        linear.append(0.5 * qd @ qd + strain)
    E, linear = np.array(E), np.array(linear)
    assert np.ptp(E) < 1e-5 * E[0]
    assert np.ptp(linear) > 1e-2 * E[0]


def test_batch_members_equal_single_swings():
    from golf_env.impact import find_impact, find_impacts
    from golf_env.motion import DefaultSwing, MotionBatch
    from golf_env.simulate import simulate_batch

    model = ClubModel.build(get_club("driver-L"), EXACT)
    n = 2 * HEAD_LANES  # lanes abreast in the head (and BLAS assembly)
    mb = MotionBatch(DefaultSwing(model.club), speed_scale=([0.97, 1.0, 1.03] * n)[:n],
                     time_shift=([0.0, 0.001, -0.002] * n)[:n])
    reps = find_impacts(simulate_batch(model=model, motions=mb, parallel=False))
    for b in range(3):
        one = find_impact(simulate(model=model, motion=mb.member(b)))
        for key in ("club_speed_mps", "face_angle_deg", "lead_deflection_m"):
            assert reps[b][key] == pytest.approx(one[key], rel=1e-10, abs=1e-12)


@pytest.mark.parametrize("L", [HEAD_LANES, HB, HB + 7])
def test_lanes_abreast_are_the_lanes_one_at_a_time(L):
    """The head's kernel with the lanes abreast (SIMD blocks of HB, the last one partly used) against the
    same lanes one at a time, on states of a real swing (bent, twisting, at speed) with their drive: the
    fresh solve (mass formed and inverted) and the kept-inverse solve with its refinement, to 1e-12 of
    the accelerations; a lane past 90 deg of slope gets NaN and leaves its neighbours' bits untouched."""
    model = ClubModel.build(get_club("driver-S"), EXACT)
    r = simulate(model=model, motion=DefaultSwing(model.club), full_history=True)
    m = model.n_modes
    rng = np.random.default_rng(L)
    idx = rng.integers(0, r.q.shape[0], L)
    xv = unpack_exact(exact_pack(model), m)

    def lanes(a):  # (L, k) -> flat lane blocks (entry i of lane l at i L + l)
        return np.array(np.asarray(a).T).ravel()  # (a copy: the kernel writes its accelerations in place)

    q0, u0, d0 = r.q[idx], r.qd[idx], r.drive[idx]
    q1, u1 = q0 * (1 + 1e-3 * rng.standard_normal(q0.shape)), u0 * (1 + 1e-3 * rng.standard_normal(u0.shape))
    f0, f1 = rng.standard_normal((L, m)), rng.standard_normal((L, m))
    bad = L // 2
    q1[bad] *= 40.0  # far past the head model's range

    def run(n, lo):  # lanes lo .. lo + n together: fresh at state 0, then kept at state 1
        sl = slice(lo, lo + n)
        xs = scratch(xv, m, np.zeros((n, m, m)))
        a0 = lanes(f0[sl])
        exact_head_accel(n, lanes(q0[sl]), lanes(u0[sl]), lanes(d0[sl]), xv, a0, xs, True)
        a1 = lanes(f1[sl])
        exact_head_accel(n, lanes(q1[sl]), lanes(u1[sl]), lanes(d0[sl]), xv, a1, xs, False)
        return a0.reshape(m, n).T, a1.reshape(m, n).T, xs[4].copy()

    A0, A1, Minv = run(L, 0)
    for lo in range(L):
        b0, b1, mi = run(1, lo)
        assert np.allclose(A0[lo], b0[0], rtol=1e-12, atol=1e-12 * np.abs(b0).max()), lo
        assert np.allclose(Minv[lo], mi[0], rtol=1e-12, atol=1e-12 * np.abs(mi).max()), lo
        if lo == bad:
            assert np.all(np.isnan(A1[lo])) and np.all(np.isnan(b1[0]))
        else:
            assert np.allclose(A1[lo], b1[0], rtol=1e-12, atol=1e-12 * np.abs(b1).max()), lo
    q1[bad] = q0[bad]  # the neighbours without the bad lane: bit for bit
    _, A1_calm, _ = run(L, 0)
    others = np.arange(L) != bad
    assert np.array_equal(A1[others], A1_calm[others]) and np.all(np.isfinite(A1_calm))


@pytest.mark.parametrize("L", [1, HB])
def test_the_kept_inverse_solve_converges_to_the_fresh_one_as_its_refinements_promise(L):
    """A solve with the inverse mass kept from another state, refined KEPT_REFINEMENTS times, against the
    fresh solve at its own state: each refinement multiplies the error by E = I - M_kept^-1 M, so it is
    at most ||E||^(K + 1) of the solution (2-norm), and it falls as the (K + 1)-th power of the states'
    distance. The states: a real swing's, and the same moved by 3 % and 30 % (a robot's bang-bang
    extremes change the mass by that much within a 2 ms step; one refinement, ||E||^2, diverged there)."""
    model = ClubModel.build(get_club("driver-S"), EXACT)
    r = simulate(model=model, motion=DefaultSwing(model.club), full_history=True)
    m, K = model.n_modes, KEPT_REFINEMENTS
    assert K == 2
    rng = np.random.default_rng(7)
    idx = rng.integers(r.q.shape[0] // 2, r.q.shape[0], L)  # the downswing: bent and at speed
    xv = unpack_exact(exact_pack(model), m)
    flat = lambda a: np.array(np.asarray(a).T).ravel()  # noqa: E731  (lanes' flat blocks)
    q0, u0, d0 = r.q[idx], r.qd[idx], r.drive[idx]
    f = rng.standard_normal((L, m))

    def solve(q, fresh, xs):
        a = flat(f)
        exact_head_accel(L, flat(q), flat(u0), flat(d0), xv, a, xs, fresh)
        return a.reshape(m, L).T

    errors = []
    for scale in (0.03, 0.3):
        q1 = q0 * (1.0 + scale * rng.uniform(-1.0, 1.0, q0.shape))
        xs = scratch(xv, m, np.zeros((L, m, m)))
        solve(q0, True, xs)
        M0inv = xs[4].copy()
        kept = solve(q1, False, xs)
        fresh = solve(q1, True, xs)
        M1 = np.linalg.inv(xs[4])
        err = np.linalg.norm(kept - fresh, axis=1) / np.linalg.norm(fresh, axis=1)
        E = np.array([np.linalg.norm(np.eye(m) - M0inv[b] @ M1[b], 2) for b in range(L)])
        assert np.all(E < 0.9) and E.max() > 1e-3 * scale
        assert np.all(err <= 1.01 * E ** (K + 1) + 1e-13), scale
        errors.append(err.max())
    assert errors[1] > 100 * errors[0]  # ~(0.3 / 0.03)^3 = 1,000: the third power, not the second's 100


def test_pack_is_none_when_off():
    model = ClubModel.build(get_club("driver-S"), ModelOptions(exact_head=False))
    assert exact_pack(model) is None
    f = np.arange(model.n_modes, dtype=float)
    assert np.array_equal(accelerations(model, np.ones(9), np.ones(9), np.ones(15), f), f)


def test_slope_beyond_ninety_degrees_is_a_divergence():
    from golf_env.errors import SimulationError

    model = ClubModel.build(get_club("driver-S"), ModelOptions(gravity=0.0, exact_head=True))
    q0 = model.quasi_static(np.r_[0.0, 3.0, 0.0, np.zeros(12)])
    q0 *= 1.5 / np.linalg.norm(model.tip_displacement(q0)[0])  # a 1.5 m "deflection" of a 1.1 m shaft
    with pytest.raises(SimulationError):
        simulate(model=model, motion=HeldGripMotion(address_rotation(model.club.head.lie), duration=0.02),
                 initial_state=np.r_[q0, np.zeros(model.n_modes)])
