"""simulate(club, motion) -> SwingResult: the one entry point from a club and a grip motion to a
dense, saved time series; ``simulate_batch`` for many swings of one club.

``simulate`` samples the grip motion at every RK4 stage time and steps a ``ClubPhysics`` (the same
object a Gymnasium environment steps one control interval at a time) from quasi-static
equilibrium (gravity and the initial frame acceleration). By default it stops a few steps after
the face centre's strike (the streaming impact detector of ``golf_env.dynamics.integrator``);
``full_history=True`` keeps the whole motion for viewers and plots. ``SwingResult`` derives every
output from the stored modal states, so outputs are consistent with the dynamics by construction.
"""

from __future__ import annotations

import csv
import json
from dataclasses import asdict, dataclass, fields
from functools import cached_property
from pathlib import Path

import numba
import numpy as np

from golf_env.club.catalog import load_club
from golf_env.club.spec import ClubSpec
from golf_env.dynamics.drive import N_DRIVE, FrameKinematics, n_steps, stage_times, unpack_frames
from golf_env.dynamics.model import ClubModel, ModelOptions
from golf_env.dynamics.outputs import club_energies, grip_wrench, head_point, head_rotation, head_state
from golf_env.dynamics.physics import DEFAULT_DT, DEFAULT_INTEGRATOR, DIVERGED, STOPPED, ClubPhysics
from golf_env.errors import ConfigError, SimulationError
from golf_env.files import MAX_NPZ_BYTES
from golf_env.motion import get_motion
from golf_env.motion.base import BatchMotion, GripMotion, MotionList
from golf_env.motion.splines import hermite_state

#: steps simulated after the strike before ``simulate`` stops (the impact finder needs one)
STOP_AFTER = 2
#: members per chunk of ``simulate_batch`` (motion evaluated and integrated chunk by chunk: 64 keeps a
#: chunk's packed frames (7 MB) and lane blocks near the caches; measured best of 32-512)
CHUNK = 64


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
    face : (N+1, 6) face-centre position and velocity in W, from the integrator
    complete : False when the swing was stopped a few steps after impact (``simulate``'s default)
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
    face: np.ndarray | None = None
    complete: bool = True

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
        return head_point(self.model, self.kin, self.q, self.qd, self.drive, offset_H)

    @cached_property
    def face_center(self):
        """(position, velocity) of the face centre in W, each (N+1, 3)."""
        if self.face is not None:
            return self.face[:, :3], self.face[:, 3:]
        return self.head_point(self.club.head.face_center)

    @cached_property
    def cg(self):
        """(position, velocity) of the head CG in W, each (N+1, 3)."""
        return self.head_point(self.club.head.cg)

    @cached_property
    def head_rotation(self) -> np.ndarray:
        """R_WH (N+1, 3, 3) of the head."""
        return head_rotation(self.model, self.kin.R, self.tip_rotation)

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
        """Modal (q, qd) at time t: cubic Hermite between nodes (q with qd, qd with qdd); a ValueError
        outside the simulated interval (no extrapolation)."""
        if not self.t[0] - 1e-12 <= t <= self.t[-1] + 1e-12:
            raise ValueError(f"t = {float(t)!r} s is outside the simulated interval [{self.t[0]:.6g}, {self.t[-1]:.6g}] s")
        i = int(np.clip(np.searchsorted(self.t, t, side="right") - 1, 0, len(self.t) - 2))
        h = self.t[i + 1] - self.t[i]
        q, qd = hermite_state(self.q[i], self.qd[i], self.qdd[i], self.q[i + 1], self.qd[i + 1], self.qdd[i + 1],
                              h, (t - self.t[i]) / h)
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
        """Every ``columns()`` entry plus what :func:`load_result` needs to rebuild the result: the modal
        states, the club frame's kinematics (``kin_*``), the drive coefficients, the face track, the
        step and the model options (JSON); the club itself goes beside it as ``club.yaml``."""
        cols = self.columns()
        kin = {f"kin_{f.name}": getattr(self.kin, f.name) for f in fields(FrameKinematics)}
        np.savez_compressed(path, q=self.q, qd=self.qd, qdd=self.qdd, R_WC=self.kin.R, drive=self.drive,
                            face_track=np.hstack(self.face_center), dt=self.dt,
                            complete=self.complete, options=json.dumps(asdict(self.model.options)),
                            natural_frequencies_hz=self.model.natural_frequencies_hz, club=self.club.name,
                            **kin, **cols)

    def save(self, folder) -> None:
        """``swing.npz``, ``swing.csv`` and the club's ``club.yaml`` into ``folder`` (which exists)."""
        folder = Path(folder)
        self.save_npz(folder / "swing.npz")
        self.save_csv(folder / "swing.csv")
        self.club.to_yaml(folder / "club.yaml")

    def save_csv(self, path) -> None:
        """All ``columns()`` as CSV (SI units: s, m, m/s, N, N m, rad, J; W frame)."""
        cols = self.columns()
        with open(path, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(list(cols))
            for row in np.column_stack(list(cols.values())):
                w.writerow([f"{x:.9g}" for x in row])


#: the arrays of swing.npz that :func:`load_result` reads
_SAVED = ("q", "qd", "qdd", "drive", "face_track", "dt", "complete", "options") + tuple(
    f"kin_{f.name}" for f in fields(FrameKinematics))


def load_result(folder) -> SwingResult:
    """The ``SwingResult`` a result folder holds (``golf-env simulate --out DIR``: ``swing.npz`` and
    ``club.yaml``), its model rebuilt from the saved club and options; no motion is attached, so
    outputs come at the nodes only. Errors name the file and the missing or inconsistent field."""
    folder = Path(folder)
    npz, yml = folder / "swing.npz", folder / "club.yaml"
    for f, what in ((folder, "a result folder"), (npz, "the swing"), (yml, "the club")):
        if not f.exists():
            raise ConfigError(f"not found: expected {what} written by 'golf-env simulate --out {folder}'", str(f))
    try:
        data = np.load(npz, allow_pickle=False)
    except (OSError, ValueError) as exc:
        raise ConfigError(f"not a readable .npz archive ({exc})", str(npz)) from None
    with data:
        unpacked = sum(info.file_size for info in data.zip.infolist())
        if unpacked > MAX_NPZ_BYTES:  # a zip bomb, or not a swing: refused before anything is unpacked
            raise ConfigError(f"unpacks to {unpacked / (1 << 20):.0f} MiB, more than the "
                              f"{MAX_NPZ_BYTES >> 20} MiB a swing's arrays take", str(npz))
        missing = [k for k in _SAVED if k not in data.files]
        if missing:
            raise ConfigError(f"lacks {', '.join(missing)} (written by an older golf_env? simulate it again)",
                              str(npz), missing[0])
        arr = {}
        for k in _SAVED:
            try:
                arr[k] = data[k]
            except ValueError:  # an object array: Python objects, which a result file never holds
                raise ConfigError(f"holds Python objects in '{k}' (refused: a result is plain arrays, and files are "
                                  "never unpickled)", str(npz), k) from None
    try:
        saved = json.loads(str(arr["options"]))
        if not isinstance(saved, dict):
            raise ValueError("not a JSON object")
        if saved.pop("second_order_inertia", False):
            raise ValueError("second_order_inertia: that head model was removed; simulate it again")
        # written before the exact head existed, a swing was the first-order head's: read it as that one
        options = ModelOptions(**{"exact_head": False, **saved})
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"expected the model options as JSON, got {str(arr['options'])[:80]!r} ({exc})",
                          str(npz), "options") from None
    model = ClubModel.build(load_club(str(yml)), options)
    q = arr["q"]
    n = len(arr["kin_t"])
    if q.ndim != 2 or q.shape != (n, model.n_modes) or arr["qd"].shape != q.shape or arr["qdd"].shape != q.shape:
        raise ConfigError(f"expected q, qd, qdd of shape ({n}, {model.n_modes}) for the saved club and options, "
                          f"got {q.shape}", str(npz), "q")
    if not all(np.isfinite(arr[k]).all() for k in ("q", "qd", "qdd", "kin_position", "kin_R")):
        raise ConfigError("holds non-finite states", str(npz), "q")
    kin = FrameKinematics(*(arr[f"kin_{f.name}"] for f in fields(FrameKinematics)))
    return SwingResult(t=kin.t, q=q, qd=arr["qd"], qdd=arr["qdd"], kin=kin, drive=arr["drive"], model=model,
                       dt=float(arr["dt"]), face=arr["face_track"], complete=bool(arr["complete"]))


def _as_model(club, options: ModelOptions | None, model: ClubModel | None) -> ClubModel:
    if model is not None:
        return model
    return ClubModel.build(load_club(club), options)


def _as_motion(motion, club: ClubSpec) -> GripMotion:
    if not isinstance(motion, GripMotion):
        motion = get_motion(motion, club)
    check_hand(motion, club)
    return motion


def check_hand(motion, club: ClubSpec) -> None:
    """A motion (or batch) of a known hand must swing a club of that hand."""
    hand = motion.handedness
    if hand is not None and hand != club.head.handedness:
        raise ConfigError(f"a {hand}-handed swing needs a {hand}-handed club, got {club.name} "
                          f"({club.head.handedness}-handed); use club.mirrored()", motion.name, "handedness")


def _physics(model, n, dt, full_history: bool, parallel, integrator: str) -> ClubPhysics:
    phys = ClubPhysics(model, n, dt, parallel=parallel, integrator=integrator)
    phys.stop_after = -1 if full_history else STOP_AFTER
    return phys


def simulate(club="driver-S", motion="default", *, dt: float = DEFAULT_DT, options: ModelOptions | None = None,
             model: ClubModel | None = None, initial_state=None, full_history: bool = False,
             integrator: str = DEFAULT_INTEGRATOR) -> SwingResult:
    """Simulate one swing.

    Parameters
    ----------
    club : str, path or ClubSpec
        Catalogue name, club YAML, or a spec.
    motion : GripMotion or str
        A motion, or a name understood by ``golf_env.motion.get_motion`` ("default", a CSV path).
    dt : float
        Integrator step (s; default 3 ms, ``DEFAULT_DT``).
    options : ModelOptions, optional
        Discretisation and physics switches.
    model : ClubModel, optional
        A prebuilt model (skips assembly; ``club`` and ``options`` are then ignored).
    integrator : str
        ``"etdrk4"`` (default) or ``"rk4"`` (``ClubPhysics``).
    initial_state : None, "quasi-static", "rest" or array (2m,)
        Start in quasi-static equilibrium under gravity and the initial frame acceleration (default),
        undeformed at rest relative to C, or from given modal [q, qd].
    full_history : bool
        Integrate the whole motion (for viewers, plots and saved time series). By default the swing
        stops ``STOP_AFTER`` steps after the face centre's strike (the report is the same).
    """
    mdl = _as_model(club, options, model)
    mot = _as_motion(motion, mdl.club)
    N = n_steps(mot.duration, dt, mot.name)
    ts = stage_times(mot.t_start, N, dt)
    frames = mot.packed(ts)[:, None]  # (2N + 1, 1, 24): the kernel's packed club frames
    phys = _physics(mdl, 1, dt, full_history, False, integrator)
    hist = phys.start(frames, state=initial_state, t0=mot.t_start, history=True)
    phys.raise_if_diverged(f"club {mdl.club.name} on motion {mot.name}")
    n = int(hist.n_done[0])
    nodes = unpack_frames(frames[0:2 * n - 1:2], ts[None, 0:2 * n - 1:2]).select(0)
    m = mdl.n_modes
    return SwingResult(t=nodes.t, q=hist.Y[0, :n, :m], qd=hist.Y[0, :n, m:], qdd=hist.Ydd[0, :n], kin=nodes,
                       drive=hist.drive[0, :n], model=mdl, motion=mot, dt=dt, face=hist.face[0, :n],
                       complete=bool(phys.status[0] != STOPPED))


KEEP = ("impact", "all", "report")


@dataclass
class BatchResult:
    """Many swings of one club, integrated together: arrays with leading axis b (member).

    Attributes
    ----------
    t : (B, N+1) node times (s)
    Y : (B, N+1, 2m) modal states [q, qd]; Ydd : (B, N+1, m) modal accelerations; drive (B, N+1, 15)
        at the nodes. None with ``keep="report"``.
    face : (B, N+1, 6) face-centre position and velocity in W
    n_done : (B,) nodes integrated per member (fewer than N+1 when stopped after impact or diverged)
    status : (B,) ``ClubPhysics`` status (RUNNING = complete, STOPPED after impact, DIVERGED)
    crossing : (B,) the streaming detector's crossing node n (or -1); bracket (B, 4, 3m) the states
        [q, qd, qdd] at the nodes n - 1 .. n + 2
    motions : BatchMotion
    """

    t: np.ndarray
    Y: np.ndarray | None
    Ydd: np.ndarray | None
    drive: np.ndarray | None
    face: np.ndarray
    n_done: np.ndarray
    status: np.ndarray
    crossing: np.ndarray
    bracket: np.ndarray
    model: ClubModel
    motions: BatchMotion
    dt: float
    keep: str = "impact"

    def __len__(self) -> int:
        return self.t.shape[0]

    @property
    def diverged(self) -> np.ndarray:
        return self.status == DIVERGED

    def motion(self, b: int) -> GripMotion:
        return self.motions.member(b)

    def result(self, b: int) -> SwingResult:
        """Member b as a SwingResult (all outputs, saving, single-swing impact)."""
        if self.Y is None:
            raise ValueError("this batch kept only the impact reports (keep='report'); simulate with keep='impact'")
        m = self.model.n_modes
        n = int(self.n_done[b])
        mot = self.motion(b)
        kin = mot.kinematics(self.t[b, :n])
        return SwingResult(t=self.t[b, :n], q=self.Y[b, :n, :m], qd=self.Y[b, :n, m:], qdd=self.Ydd[b, :n], kin=kin,
                           drive=self.drive[b, :n], model=self.model, motion=mot, dt=self.dt, face=self.face[b, :n],
                           complete=bool(self.status[b] != STOPPED))


def as_batch(motions, club: ClubSpec) -> BatchMotion:
    """A BatchMotion from a BatchMotion or a list of GripMotions / names, checked against the club's hand."""
    if not isinstance(motions, BatchMotion):
        motions = MotionList([_as_motion(m, club) for m in motions])
    check_hand(motions, club)
    return motions


def simulate_batch(club="driver-S", motions=(), *, dt: float = DEFAULT_DT, options: ModelOptions | None = None,
                   model: ClubModel | None = None, parallel: bool = True, initial_state=None, keep: str = "impact",
                   on_divergence: str = "raise", chunk: int = CHUNK, threads: int | None = None,
                   integrator: str = DEFAULT_INTEGRATOR) -> BatchResult:
    """Simulate many swings of one club together.

    ``motions`` is a ``BatchMotion`` (``MotionBatch``, a robot's repeats: evaluated in one vectorised
    call per chunk) or a list of GripMotions; each member is integrated over its own duration (arrays
    are sized by the longest; ``n_done`` says how many nodes each member has). ``keep``: "impact"
    (default) stops each member a few steps after its strike and keeps its states; "all" integrates
    the whole motions; "report" stops after the strike and keeps only what the impact reports need
    (fastest, least memory). ``on_divergence``: "raise" (SimulationError) or "mask" (the member is
    flagged in ``status`` and the others go on). Members go in chunks of ``chunk`` (cache-sized: the
    motion is evaluated and integrated chunk by chunk) over ``threads`` workers (default: numba's
    thread count; ``parallel=False`` means one). ``dt`` and ``integrator`` as in ``simulate``.
    """
    if keep not in KEEP:
        raise ValueError(f"keep must be one of {KEEP}, got {keep!r}")
    if on_divergence not in ("raise", "mask"):
        raise ValueError(f"on_divergence must be 'raise' or 'mask', got {on_divergence!r}")
    mdl = _as_model(club, options, model)
    motions = as_batch(motions, mdl.club)
    B = len(motions)
    if B == 0:
        raise ValueError("simulate_batch needs at least one motion")
    t0 = np.asarray(motions.t_start, dtype=float)
    t_end = np.asarray(motions.t_end, dtype=float)
    duration = t_end - t0
    n_steps(float(duration.min()), dt, motions.name, "motions last")  # the error when one has no step
    n_steps(float(duration.max()), dt, motions.name, "motions last")  # ... or too many
    N_b = np.floor(duration / dt + 1e-9).astype(np.int64)  # n_steps of every member
    N = int(N_b.max())
    m = mdl.n_modes
    history = keep != "report"
    out = BatchResult(t=stage_times(t0[:, None], N, dt)[:, ::2], Y=np.empty((B, N + 1, 2 * m)) if history else None,
                      Ydd=np.empty((B, N + 1, m)) if history else None,
                      drive=np.empty((B, N + 1, 15)) if history else None, face=np.empty((B, N + 1, 6)),
                      n_done=np.zeros(B, dtype=np.int64), status=np.zeros(B, dtype=np.int64),
                      crossing=np.full(B, -1, dtype=np.int64), bracket=np.zeros((B, 4, 3 * m)), model=mdl,
                      motions=motions, dt=dt, keep=keep)
    if threads is None:
        threads = numba.get_num_threads() if parallel else 1
    parts = [np.arange(a, min(B, a + chunk)) for a in range(0, B, chunk)]

    def run(idx, inner_parallel):
        part = motions if idx.size == B else motions.subset(idx)
        frames = part.frames(np.minimum(stage_times(t0[idx, None], N, dt), t_end[idx, None]))
        phys = _physics(mdl, idx.size, dt, keep == "all", inner_parallel, integrator)
        phys.last_node[:] = N_b[idx]
        h = phys.start(frames, state=initial_state, t0=t0[idx], history=True if history else "face")
        if history:
            out.Y[idx], out.Ydd[idx], out.drive[idx] = h.Y, h.Ydd, h.drive
        out.face[idx], out.n_done[idx] = h.face, h.n_done
        out.status[idx], out.crossing[idx], out.bracket[idx] = phys.status, phys.impact_node, phys.bracket

    if threads > 1 and len(parts) > 1:
        from concurrent.futures import ThreadPoolExecutor

        with ThreadPoolExecutor(max_workers=threads) as pool:
            list(pool.map(lambda idx: run(idx, False), parts))
    else:
        for idx in parts:
            run(idx, threads > 1)
    if on_divergence == "raise" and np.any(out.status == DIVERGED):
        b = int(np.argmax(out.status == DIVERGED))
        raise SimulationError(f"integration diverged (member {b} of {B}, {motions.name}; step {dt:g} s; reduce dt "
                              "or n_modes)", float(out.t[b, 0] + dt * out.n_done[b]), float("nan"))
    return out
