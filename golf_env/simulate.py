"""simulate(club, motion) -> SwingResult: the one entry point from a club and a grip motion to a
dense, saved time series.

``simulate`` samples the grip motion at every RK4 stage time, turns it into the model's drive
coefficients, starts from quasi-static equilibrium (gravity and the initial frame acceleration)
and advances the state with ``ClubStepper`` (the same stepper a Gymnasium environment drives one
control step at a time). ``SwingResult`` derives every output from the stored modal states, so
outputs are consistent with the dynamics by construction.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from golf_env.club.spec import ClubSpec, load_club
from golf_env.dynamics.integrator import ClubStepper
from golf_env.dynamics.model import N_DRIVE, ClubModel, ModelOptions, cross3
from golf_env.errors import ConfigError
from golf_env.motion.base import FrameKinematics, GripMotion
from golf_env.motion.splines import cubic_hermite_basis

DEFAULT_DT = 1e-3  # s


@dataclass
class SwingResult:
    """Time series of one simulated swing (SI, W frame unless noted; leading axis = time).

    Attributes
    ----------
    t : (N+1,) s
    q, qd, qdd : (N+1, m) modal coordinates, rates and accelerations
    kin : FrameKinematics of the club frame C at the nodes
    drive : (N+1, 15) drive coefficients at the nodes
    model, motion : the club model and the grip motion (for exact evaluation between nodes)
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    kin: FrameKinematics
    drive: np.ndarray
    model: ClubModel
    motion: GripMotion | None = None
    dt: float = DEFAULT_DT
    _cache: dict = field(default_factory=dict, repr=False)

    @property
    def club(self) -> ClubSpec:
        return self.model.club

    # ---- head, tip and face ---------------------------------------------------------------------
    @cached_property
    def tip_rotation(self) -> np.ndarray:
        """Rotation vector phi (N+1, 3) of the tip section relative to the undeformed club, in C."""
        return self.model.tip_displacement(self.q)[1]

    @cached_property
    def tip_deflection(self) -> np.ndarray:
        """Tip translation (N+1, 2) relative to the undeformed club: (toe-down along y_C, lead along z_C)."""
        return self.model.tip_displacement(self.q)[0]

    def head_point(self, offset_H):
        """Position and velocity in W (N+1, 3) of a head point given by its offset from the tip in H."""
        return _head_point(self.model, self.kin, self.q, self.qd, self.drive, offset_H)

    @cached_property
    def face_center(self):
        """(position, velocity) of the face centre in W, each (N+1, 3)."""
        return self.head_point(self.club.head.face_center)

    @cached_property
    def cg(self):
        """(position, velocity) of the head CG in W, each (N+1, 3)."""
        return self.head_point(self.club.head.cg)

    @cached_property
    def head_rotation(self) -> np.ndarray:
        """R_WH (N+1, 3, 3) of the head."""
        return _head_rotation(self.model, self.kin.R, self.tip_rotation)

    @cached_property
    def face_normal(self) -> np.ndarray:
        return self.head_rotation @ self.club.head.face_normal

    @property
    def club_speed(self) -> np.ndarray:
        return np.linalg.norm(self.face_center[1], axis=1)

    # ---- loads and energy --------------------------------------------------------------------
    @cached_property
    def grip_wrench(self):
        """(force, moment) the hands apply to the club, in W, moment about the butt point (N+1, 3)."""
        return grip_wrench(self.model, self.kin, self.q, self.qd, self.qdd)

    @cached_property
    def energies(self) -> dict:
        """Kinetic (absolute), strain and gravitational potential energy (J), each (N+1,)."""
        return club_energies(self.model, self.kin, self.q, self.qd)

    @cached_property
    def shaft_tension(self) -> np.ndarray:
        """Axial force at the clamp (N), positive in tension (quasi-static)."""
        return self.drive[:, :N_DRIVE] @ self.model.raw["tension"][:, 0]

    # ---- interpolation on the continuous solution ---------------------------------------------
    def state_at(self, t: float):
        """Modal (q, qd) at time t: cubic Hermite between nodes (q with qd, qd with qdd)."""
        i = int(np.clip(np.searchsorted(self.t, t, side="right") - 1, 0, len(self.t) - 2))
        h = self.t[i + 1] - self.t[i]
        u = (t - self.t[i]) / h
        h00, h10, h01, h11 = cubic_hermite_basis(u)
        q = h00 * self.q[i] + h10 * h * self.qd[i] + h01 * self.q[i + 1] + h11 * h * self.qd[i + 1]
        qd = h00 * self.qd[i] + h10 * h * self.qdd[i] + h01 * self.qd[i + 1] + h11 * h * self.qdd[i + 1]
        return q, qd

    def kinematics_at(self, t: float) -> FrameKinematics:
        if self.motion is not None:
            return self.motion.kinematics(np.array([t]))
        raise ValueError("no motion attached: cannot evaluate between nodes")

    def at(self, t: float) -> dict:
        """Every head output at time t on the continuous solution (dict; see ``head_state``)."""
        q, qd = self.state_at(t)
        return head_state(self.model, self.kinematics_at(t), q, qd, t)

    # ---- saving -------------------------------------------------------------------------------
    def columns(self) -> dict:
        """Named (N+1,) columns for CSV/NPZ output."""
        fc, fv = self.face_center
        cg, cv = self.cg
        F, M = self.grip_wrench
        e = self.energies
        cols = {"t": self.t}
        for name, arr in [("butt", self.kin.position), ("face", fc), ("face_v", fv), ("cg", cg), ("cg_v", cv),
                          ("face_n", self.face_normal), ("grip_F", F), ("grip_M", M),
                          ("tip_phi", self.tip_rotation)]:
            for j, ax in enumerate("xyz"):
                cols[f"{name}_{ax}"] = arr[:, j]
        cols["tip_toe_down"] = self.tip_deflection[:, 0]
        cols["tip_lead"] = self.tip_deflection[:, 1]
        cols["club_speed"] = self.club_speed
        cols["tension"] = self.shaft_tension
        for k, v in e.items():
            cols[f"energy_{k}"] = v
        return cols

    def save_npz(self, path) -> None:
        cols = self.columns()
        np.savez_compressed(path, q=self.q, qd=self.qd, qdd=self.qdd, R_WC=self.kin.R,
                            natural_frequencies_hz=self.model.natural_frequencies_hz, club=self.club.name,
                            **cols)

    def save_csv(self, path) -> None:
        """All ``columns()`` as CSV (SI units: s, m, m/s, N, N m, rad, J; W frame)."""
        cols = self.columns()
        with open(path, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(list(cols))
            for row in np.column_stack(list(cols.values())):
                w.writerow([f"{x:.9g}" for x in row])


# ---------------------------------------------------------------------------------------------
def head_states(model: ClubModel, kin: FrameKinematics, q, qd) -> dict:
    """Head outputs for n states: modal q, qd (n, m) with kinematics ``kin`` of length n.

    Keys (arrays with leading n): q, qd, kin, R_WC, face_center, face_velocity, cg, cg_velocity
    (W; m, m/s), tip_deflection (toe-down, lead; m), tip_rotation (phi in C, rad), head_rotation
    (R_WH), face_normal (W).
    """
    head = model.club.head
    d = kin.drive(model.options.gravity)
    q, qd = np.atleast_2d(q), np.atleast_2d(qd)
    fc = _head_point(model, kin, q, qd, d, head.face_center)
    cg = _head_point(model, kin, q, qd, d, head.cg)
    tip, phi = model.tip_displacement(q)
    Rh = _head_rotation(model, kin.R, phi)
    return dict(q=q, qd=qd, kin=kin, face_center=fc[0], face_velocity=fc[1], cg=cg[0], cg_velocity=cg[1],
                tip_deflection=tip, tip_rotation=phi, head_rotation=Rh, face_normal=Rh @ head.face_normal,
                R_WC=kin.R)


def head_state(model: ClubModel, kin: FrameKinematics, q, qd, t: float = 0.0) -> dict:
    """``head_states`` for a single state (kinematics of length 1), with scalar time ``t``."""
    s = head_states(model, kin, q, qd)
    out = {k: (v if k == "kin" else v[0]) for k, v in s.items()}
    out["t"] = t
    return out


def _head_point(model, kin, q, qd, drive, offset_H):
    p_C, _ = model.point_in_C(q, offset_H, drive)
    v_rel = model.point_velocity_in_C(q, qd, offset_H)
    r = kin.position + np.einsum("nij,nj->ni", kin.R, p_C)
    Rp = np.einsum("nij,nj->ni", kin.R, p_C)
    v = kin.velocity + cross3(kin.omega, Rp) + np.einsum("nij,nj->ni", kin.R, v_rel)
    return r, v


def _head_rotation(model, R_WC, phi):
    return R_WC @ Rotation.from_rotvec(phi).as_matrix() @ model.raw["R_CH"]


def _elements(model, q, qd, qdd=None):
    """Per-node element positions/velocities/accelerations in C (first order) for whole-club sums."""
    raw = model.raw
    Phi = model.Phi
    qr, qdr = q @ Phi.T, qd @ Phi.T
    P, J = raw["P_el"], raw["J_el"]
    p = raw["p0_el"][None] + np.einsum("eai,ni->nea", P, qr)
    pd = np.einsum("eai,ni->nea", P, qdr)
    phid = np.einsum("eai,ni->nea", J, qdr)
    out = dict(p=p, pd=pd, phid=phid)
    if qdd is not None:
        qddr = qdd @ Phi.T
        out["pdd"] = np.einsum("eai,ni->nea", P, qddr)
        out["phidd"] = np.einsum("eai,ni->nea", J, qddr)
    return out


def _all_masses(model):
    raw = model.raw
    m = np.concatenate([raw["m_el"], raw["m_clamp"]])
    inertia = np.concatenate([raw["I_el"], raw["I_clamp"]], axis=0)
    return m, inertia


def grip_wrench(model, kin, q, qd, qdd):
    """Force and moment (about the butt) the hands apply, in W: Newton-Euler over every element."""
    raw = model.raw
    g = np.array([0.0, 0.0, -model.options.gravity])
    el = _elements(model, q, qd, qdd)
    nc = raw["m_clamp"].size
    n = q.shape[0]
    z = np.zeros((n, nc, 3))
    p = np.concatenate([el["p"], np.broadcast_to(raw["p0_clamp"], (n, nc, 3))], axis=1)
    pd = np.concatenate([el["pd"], z], axis=1)
    pdd = np.concatenate([el["pdd"], z], axis=1)
    phid = np.concatenate([el["phid"], z], axis=1)
    phidd = np.concatenate([el["phidd"], z], axis=1)
    m, inertia = _all_masses(model)
    RT = np.swapaxes(kin.R, 1, 2)
    w = np.einsum("nij,nj->ni", RT, kin.omega)
    al = np.einsum("nij,nj->ni", RT, kin.alpha)
    A = np.einsum("nij,nj->ni", RT, kin.acceleration - g)
    # absolute acceleration minus gravity, in C
    acc = (A[:, None] + cross3(al[:, None], p) + cross3(w[:, None], cross3(w[:, None], p))
           + 2 * cross3(w[:, None], pd) + pdd)
    f = m[None, :, None] * acc
    F_C = f.sum(axis=1)
    Om = w[:, None] + phid
    Omd = al[:, None] + phidd + cross3(w[:, None], phid)
    IOm = np.einsum("eab,neb->nea", inertia, Om)
    M_C = (cross3(p, f).sum(axis=1) + np.einsum("eab,neb->na", inertia, Omd)
           + cross3(Om, IOm).sum(axis=1))
    return np.einsum("nij,nj->ni", kin.R, F_C), np.einsum("nij,nj->ni", kin.R, M_C)


def club_energies(model, kin, q, qd):
    """Absolute kinetic, strain and gravitational potential energy (J) at each node."""
    raw = model.raw
    el = _elements(model, q, qd)
    n = q.shape[0]
    nc = raw["m_clamp"].size
    p = np.concatenate([el["p"], np.broadcast_to(raw["p0_clamp"], (n, nc, 3))], axis=1)
    pd = np.concatenate([el["pd"], np.zeros((n, nc, 3))], axis=1)
    phid = np.concatenate([el["phid"], np.zeros((n, nc, 3))], axis=1)
    m, inertia = _all_masses(model)
    RT = np.swapaxes(kin.R, 1, 2)
    w = np.einsum("nij,nj->ni", RT, kin.omega)
    v0 = np.einsum("nij,nj->ni", RT, kin.velocity)
    v = v0[:, None] + cross3(w[:, None], p) + pd
    Om = w[:, None] + phid
    ke = 0.5 * np.einsum("e,nea,nea->n", m, v, v) + 0.5 * np.einsum("nea,eab,neb->n", Om, inertia, Om)
    # gravity potential to second order: first-order CG height + geometric term of the gravity load
    gz = model.options.gravity
    r = kin.position[:, None] + np.einsum("nij,nej->nei", kin.R, p)
    pe = gz * np.einsum("e,ne->n", m, r[..., 2])
    if gz:
        d_grav = np.zeros((n, N_DRIVE))
        d_grav[:, :3] = np.einsum("nij,j->ni", RT, np.array([0.0, 0.0, gz]))
        qr = q @ model.Phi.T
        Kg = np.einsum("nk,kij->nij", d_grav, raw["Kg"])
        pe = pe + 0.5 * np.einsum("ni,nij,nj->n", qr, Kg, qr)
    return {"kinetic": ke, "strain": model.strain_energy(q), "gravity": pe}


# ---------------------------------------------------------------------------------------------
def _as_model(club, options: ModelOptions | None, model: ClubModel | None) -> ClubModel:
    if model is not None:
        return model
    return ClubModel.build(load_club(club), options)


def _as_motion(motion, club: ClubSpec) -> GripMotion:
    if not isinstance(motion, GripMotion):
        from golf_env.motion import get_motion

        motion = get_motion(motion, club)
    _check_hand(motion, club)
    return motion


def _check_hand(motion, club: ClubSpec) -> None:
    """A motion (or batch) with a ``handedness`` must match the club's."""
    hand = getattr(motion, "handedness", None)
    if hand is not None and hand != club.head.handedness:
        raise ConfigError(f"a {hand}-handed swing needs a {hand}-handed club, got {club.name} "
                          f"({club.head.handedness}-handed); use club.mirrored()", motion.name, "handedness")


def _n_steps(duration: float, dt: float, source: str, what: str = "motion lasts") -> int:
    """Whole RK4 steps of ``dt`` in ``duration`` (s); an error when there is not one."""
    N = int(np.floor(duration / dt + 1e-9))
    if N < 1:
        raise ConfigError(f"{what} {duration:g} s, shorter than one step of {dt:g} s", source, "t")
    return N


def _stage_times(t_start, N: int, dt: float):
    """The 2N+1 RK4 stage times (nodes and half steps) from ``t_start`` (scalar or (B, 1))."""
    return t_start + 0.5 * dt * np.arange(2 * N + 1)


def _drive_grid(motion: GripMotion, dt: float, gravity: float, n_steps: int | None = None):
    N = _n_steps(motion.duration, dt, motion.name) if n_steps is None else n_steps
    kin = motion.kinematics(_stage_times(motion.t_start, N, dt))
    return N, kin, kin.drive(gravity)


def _initial(stepper: ClubStepper, drive0, initial_state):
    if initial_state is None or (isinstance(initial_state, str) and initial_state == "quasi-static"):
        return stepper.initial_state(drive0)
    if isinstance(initial_state, str) and initial_state == "rest":
        return np.zeros((np.atleast_2d(drive0).shape[0], stepper.n_state))
    y0 = np.atleast_2d(np.asarray(initial_state, dtype=float))
    if y0.shape[-1] != stepper.n_state:
        raise ValueError(f"initial_state needs {stepper.n_state} modal values [q, qd], got {y0.shape[-1]}")
    return y0


def simulate(club="driver-S", motion="default", *, dt: float = DEFAULT_DT, options: ModelOptions | None = None,
             model: ClubModel | None = None, initial_state=None) -> SwingResult:
    """Simulate one swing.

    Parameters
    ----------
    club : str, path or ClubSpec
        Catalogue name, club YAML, or a spec.
    motion : GripMotion or str
        A motion, or a name understood by ``golf_env.motion.get_motion`` ("default", a CSV path).
    dt : float
        RK4 step (s).
    options : ModelOptions, optional
        Discretisation and physics switches.
    model : ClubModel, optional
        A prebuilt model (skips assembly; ``club`` and ``options`` are then ignored).
    initial_state : None, "quasi-static", "rest" or array (2m,)
        Start in quasi-static equilibrium under gravity and the initial frame acceleration (default),
        undeformed at rest relative to C, or from given modal [q, qd].
    """
    mdl = _as_model(club, options, model)
    mot = _as_motion(motion, mdl.club)
    N, kin, drive = _drive_grid(mot, dt, mdl.options.gravity)
    stepper = ClubStepper(mdl, dt)
    y0 = _initial(stepper, drive[0], initial_state)
    Y, Ydd = stepper.advance(y0, drive[None], t0=mot.t_start, parallel=False)
    m = mdl.n_modes
    nodes = slice(0, 2 * N + 1, 2)
    return SwingResult(t=kin.t[nodes], q=Y[0, :, :m], qd=Y[0, :, m:], qdd=Ydd[0], kin=kin.select(nodes),
                       drive=drive[nodes], model=mdl, motion=mot, dt=dt)


@dataclass
class BatchResult:
    """Many swings of one club, integrated together: arrays with leading axis b (member).

    Attributes
    ----------
    t : (B, N+1) node times (s)
    Y : (B, N+1, 2m) modal states [q, qd]; Ydd : (B, N+1, m) modal accelerations
    drive : (B, 2N+1, 15) drive coefficients at the RK4 stage times
    motions : MotionBatch or list of GripMotion
    """

    t: np.ndarray
    Y: np.ndarray
    Ydd: np.ndarray
    drive: np.ndarray
    model: ClubModel
    motions: object
    dt: float

    def __len__(self) -> int:
        return self.Y.shape[0]

    def motion(self, b: int) -> GripMotion:
        m = self.motions
        return m.member(b) if hasattr(m, "member") else m[b]

    def result(self, b: int) -> SwingResult:
        """Member b as a SwingResult (all outputs, saving, single-swing impact)."""
        m = self.model.n_modes
        mot = self.motion(b)
        N = self.Y.shape[1] - 1
        kin = mot.kinematics(self.t[b])
        return SwingResult(t=self.t[b], q=self.Y[b, :, :m], qd=self.Y[b, :, m:], qdd=self.Ydd[b], kin=kin,
                           drive=self.drive[b, 0: 2 * N + 1: 2], model=self.model, motion=mot, dt=self.dt)

    def impacts(self) -> list:
        """ImpactReport of every member (see ``golf_env.impact.find_impacts``)."""
        from golf_env.impact import find_impacts

        return find_impacts(self)


def _batch_drive(motions, dt: float, gravity: float):
    """Stage times (B, 2N+1) and drive (B, 2N+1, 15) for a MotionBatch (one vectorised call) or a list."""
    if hasattr(motions, "member"):
        t0 = np.asarray(motions.t_start, dtype=float)
        dur = np.asarray(motions.t_end, dtype=float) - t0
        N = _n_steps(float(dur.min()), dt, motions.name, "motions last")
        t = _stage_times(t0[:, None], N, dt)
        return N, t, motions.kinematics(t).drive(gravity)
    shortest = min(motions, key=lambda m: m.duration)
    N = _n_steps(shortest.duration, dt, shortest.name)
    grids = [_drive_grid(m, dt, gravity, N) for m in motions]
    return N, np.stack([g[1].t for g in grids]), np.stack([g[2] for g in grids])


def simulate_batch(club="driver-S", motions=(), *, dt: float = DEFAULT_DT, options: ModelOptions | None = None,
                   model: ClubModel | None = None, parallel: bool = True, initial_state=None) -> BatchResult:
    """Simulate many swings of one club together (one RK4 kernel call over the batch).

    ``motions`` is a ``MotionBatch`` (evaluated in one vectorised call: the fast path) or a list of
    GripMotions. All members are integrated for the same number of steps, set by the shortest.
    """
    mdl = _as_model(club, options, model)
    if not hasattr(motions, "member"):
        motions = [_as_motion(m, mdl.club) for m in motions]
    else:
        _check_hand(motions if hasattr(motions, "handedness") else motions.base, mdl.club)
    if len(motions) == 0:
        raise ValueError("simulate_batch needs at least one motion")
    N, t, drive = _batch_drive(motions, dt, mdl.options.gravity)
    stepper = ClubStepper(mdl, dt)
    y0 = _initial(stepper, drive[:, 0], initial_state)
    Y, Ydd = stepper.advance(y0, drive, t0=float(t[0, 0]), parallel=parallel)
    return BatchResult(t=t[:, ::2], Y=Y, Ydd=Ydd, drive=drive, model=mdl, motions=motions, dt=dt)
