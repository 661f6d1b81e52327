"""A high-fidelity reference of the club: geometrically exact 3-D beam finite elements (Exudyn's
``ObjectBeamGeometricallyExact``, Simo-Reissner) with the shaft's varying properties, the rigid head
with its full inertia tensor, and the clamp, clamped (modes, statics) or driven by a grip motion
(:func:`simulate_reference`). It shares only the club spec and the motion interface with
``golf_env.dynamics``.

Needs the ``validation`` extra (``pip install golf_env[validation]``, Exudyn >= 1.9).

Geometry (C frame, DESIGN section 3): the flexible shaft runs from the clamp ``s_c`` to the tip ``L``
along ``x_C`` in ``n_elements`` equal elements, each with the section properties at its midpoint;
shear stiffness is made high (``SHEAR_FACTOR`` x EA) so the element behaves as the Rayleigh beam of
the reduced model. The stiffness matrix of the section is, in Exudyn's order
``[EA, GA_y, GA_z, GJ, (bending about y, z)]`` with the bending block ``[[D_ww, -D_vw], [-D_vw, D_vv]]``
of the club spec's ``EI_y``, ``EI_z`` and spine angle. The head is a rigid body at its CG (axes of C
at rest, inertia ``R_CH I R_CH^T``) fixed to the tip node by a rigid joint.

Driven swing (:func:`simulate_reference`): the model is built in W at the motion's first pose; a
fully constrained generic joint moves the clamp node along the grip motion (the butt's path plus
``R s_c x_C``, and ``R_WC``), with index-3 generalized-alpha (Exudyn ignores the joint's offset
function with index-2 constraints). The joint's rotation offset is intrinsic XYZ Tait-Bryan angles
relative to a reference frame whose first axis is the motion's mean rotation axis, so the middle
angle stays near zero (a swing turns about one axis). Gravity acts on every element and the head.
The club starts undeformed and at rest at t_start (as the reduced model's ``initial_state="rest"``),
which is the state of a motion that starts at rest.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from golf_env.errors import ConfigError

#: shear stiffness GA as a multiple of EA (a stiff-shear Timoshenko element is a Rayleigh beam)
SHEAR_FACTOR = 1.0
#: least radius of gyration of a section (m): an Euler-Bernoulli test beam (no rotary inertia) gets
#: this much, which moves its frequencies by ~(r / L)^2 = 1e-6
MIN_GYRATION = 1e-3


def available() -> bool:
    """Whether Exudyn (the ``validation`` extra) can be imported."""
    try:
        _exudyn()
    except ImportError:
        return False
    return True


def _exudyn():
    try:
        import exudyn as exu
        from exudyn import utilities as eu
    except ImportError as exc:  # pragma: no cover
        raise ImportError("the reference model needs the 'validation' extra: pip install golf_env[validation]") from exc
    return exu, eu


def section_stiffness(shaft, s: float) -> np.ndarray:
    """Exudyn's 6x6 section stiffness at s: EA, GA (stiff), GJ and the bending stiffnesses (curvatures
    about y and z) in the section frame, which is the spine's principal frame (``spine_frame``): EI_y
    about y, EI_z about z; Exudyn's beam takes no coupled bending block, so a spine turns the frame."""
    GJ, EA = float(shaft.GJ(s)), float(shaft.EA(s))
    K = np.zeros((6, 6))
    K[0, 0] = EA
    K[1, 1] = K[2, 2] = SHEAR_FACTOR * EA
    K[3, 3] = GJ
    K[4, 4], K[5, 5] = float(shaft.EI_y(s)), float(shaft.EI_z(s))
    return K


def spine_frame(shaft) -> np.ndarray:
    """The section frame in C (3, 3): turned about x_C by the spine angle, so its y axis is the direction
    of the displacements that bend against EI_z (``ShaftSpec.bending_stiffness``)."""
    b = np.radians(shaft.spine_angle_deg)
    c, s = np.cos(b), np.sin(b)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _section(shaft, s: float):
    """Exudyn's BeamSection at s: stiffness, mass per length and section inertia (floored, see
    MIN_GYRATION)."""
    exu, _ = _exudyn()
    sec = exu.BeamSection()
    sec.stiffnessMatrix = section_stiffness(shaft, s)
    rhoJ, rhoI, mu = (float(f(s)) for f in (shaft.polar_inertia, shaft.rotary_inertia, shaft.mass_per_length))
    floor = mu * MIN_GYRATION**2  # a section without rotary inertia leaves the node rotations massless
    sec.inertia = np.diag([max(rhoJ, 2 * floor), max(rhoI, floor), max(rhoI, floor)])
    sec.massPerLength = mu
    return sec


def _rigid_velocity(R0, v0, w0, offset_C):
    """Velocity (W) of the point ``offset_C`` (in C, from the butt) of a club moving rigidly with
    butt velocity v0 and angular velocity w0 (W)."""
    return np.asarray(v0, float) + np.cross(w0, R0 @ np.asarray(offset_C, float))


def _add_shaft(mbs, shaft, clamp: float, n_elements: int, R0, r0, load=None, v0=(0.0, 0.0, 0.0),
               w0=(0.0, 0.0, 0.0)) -> list:
    """Nodes and beam elements of the flexible shaft from ``clamp`` to the tip, laid out along x_C of
    the pose (R0, r0) in W, each element with the section at its midpoint and, if given, the
    mass-proportional ``load`` (3,) in W; the nodes start moving rigidly with the club frame's
    velocity ``v0`` (the butt's) and angular velocity ``w0`` (W). Returns the node numbers, clamp first."""
    from scipy.spatial.transform import Rotation

    _, eu = _exudyn()
    Rn = R0 @ spine_frame(shaft)  # the nodes' frames are the sections' principal frames
    rv0 = list(Rotation.from_matrix(Rn).as_rotvec())
    s_nodes = np.linspace(clamp, shaft.length, n_elements + 1)
    w_local = list(Rn.T @ np.asarray(w0, float))  # a Lie-group node's rotation velocities: local angular velocity
    nodes = [mbs.AddNode(eu.NodeRigidBodyRotVecLG(referenceCoordinates=list(r0 + R0 @ [s, 0.0, 0.0]) + rv0,
                                                  initialVelocities=list(_rigid_velocity(R0, v0, w0, [s, 0.0, 0.0]))
                                                  + w_local))
             for s in s_nodes]
    for i in range(n_elements):
        beam = mbs.AddObject(eu.ObjectBeamGeometricallyExact(nodeNumbers=[nodes[i], nodes[i + 1]],
                                                             length=float(s_nodes[i + 1] - s_nodes[i]),
                                                             sectionData=_section(shaft, 0.5 * (s_nodes[i] + s_nodes[i + 1]))))
        if load is not None:
            mbs.AddLoad(eu.LoadMassProportional(markerNumber=mbs.AddMarker(eu.MarkerBodyMass(bodyNumber=beam)),
                                                loadVector=list(map(float, load))))
    return nodes


def _add_head(mbs, head, shaft, tip_node: int, L: float, R0, r0, load=None, v0=(0.0, 0.0, 0.0),
              w0=(0.0, 0.0, 0.0)) -> int:
    """The head as a rigid body at its CG (body axes = C of the pose (R0, r0), inertia R_CH I R_CH^T)
    on a rigid joint to the tip node, with the mass-proportional ``load`` (3,) in W, moving rigidly
    with the club frame (``v0``, ``w0``) at the start. Returns the body."""
    exu, eu = _exudyn()
    c = head.R_CH @ head.cg
    IC = _inertia_C(head)
    d = mbs.CreateRigidBody(inertia=eu.RigidBodyInertia(mass=float(head.mass), inertiaTensor=IC),
                            nodeType=exu.NodeType.RotationEulerParameters,
                            referencePosition=list(r0 + R0 @ (np.array([L, 0.0, 0.0]) + c)), referenceRotationMatrix=R0,
                            initialVelocity=list(_rigid_velocity(R0, v0, w0, np.array([L, 0.0, 0.0]) + c)),
                            initialAngularVelocity=list(map(float, w0)),
                            gravity=[0.0, 0.0, 0.0] if load is None else list(map(float, load)), returnDict=True)
    body = d["bodyNumber"]
    mbs.AddObject(eu.GenericJoint(markerNumbers=[mbs.AddMarker(eu.MarkerNodeRigid(nodeNumber=tip_node, localHT=exu.HT(
                                                     rotation=spine_frame(shaft).T))),
                                                 mbs.AddMarker(eu.MarkerBodyRigid(bodyNumber=body, localPosition=list(-c)))]))
    return body


@dataclass
class ReferenceClub:
    """The Exudyn system of one club, clamped at ``s_c`` (build with :func:`build_clamped`)."""

    SC: object
    mbs: object
    nodes: list
    n_elements: int
    club: object

    def node_position(self, i: int) -> np.ndarray:
        exu, _ = _exudyn()
        return np.asarray(self.mbs.GetNodeOutput(self.nodes[i], exu.OutputVariableType.Position))

    def node_rotation(self, i: int) -> np.ndarray:
        exu, _ = _exudyn()
        R = np.asarray(self.mbs.GetNodeOutput(self.nodes[i], exu.OutputVariableType.RotationMatrix)).reshape(3, 3)
        return R @ spine_frame(self.club.shaft).T  # the section's frame turned back to C's axes

    def frequencies_hz(self, n: int = 8) -> np.ndarray:
        """The lowest n natural frequencies (Hz) of the clamped club (ODE2 eigenvalues)."""
        ev, _ = self.mbs.ComputeODE2Eigenvalues(computeComplexEigenvalues=False, useAbsoluteValues=True)
        w = np.sqrt(np.abs(np.sort(np.asarray(ev))))
        return w[w > 1e-3][:n] / (2 * np.pi)

    def solve_static(self) -> None:
        """Static equilibrium under the load field (Newton; with 10 load steps if one step fails)."""
        exu, _ = _exudyn()
        for steps in (1, 10):
            ss = exu.SimulationSettings()
            ss.solutionSettings.writeSolutionToFile = False  # Exudyn's default writes solution/ into the cwd
            ss.staticSolver.verboseMode = 0
            ss.staticSolver.numberOfLoadSteps = steps
            try:
                self.mbs.SolveStatic(ss)
                return
            except exu.SolverError:
                self.mbs.systemData.SetODE2Coordinates(np.zeros(self.mbs.systemData.ODE2Size()),
                                                       exu.ConfigurationType.Initial)
        raise RuntimeError("reference: the static solve did not converge")


def build_clamped(club, n_elements: int = 16, load_per_mass=None, tip_mass: float | None = None,
                  clamp: float | None = None) -> ReferenceClub:
    """The club clamped at ``clamp`` (default the spec's) in the C frame of its rest pose, with the
    uniform load field ``load_per_mass`` (3,) in C (m/s^2, optional) on the shaft and the head. With
    ``tip_mass`` (kg) a point mass at the tip replaces the head (the frequency analyser's tip weight;
    0 leaves the shaft bare)."""
    exu, eu = _exudyn()
    shaft = club.shaft
    sc = shaft.clamp if clamp is None else float(clamp)
    L = shaft.length
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    nodes = _add_shaft(mbs, shaft, sc, n_elements, np.eye(3), np.zeros(3), load_per_mass)
    ground = mbs.AddNode(eu.NodePointGround(referenceCoordinates=[float(sc), 0.0, 0.0]))  # at the clamp node
    mbs.AddObject(eu.GenericJoint(markerNumbers=[mbs.AddMarker(eu.MarkerNodeRigid(nodeNumber=ground)),
                                                 mbs.AddMarker(eu.MarkerNodeRigid(nodeNumber=nodes[0], localHT=exu.HT(
                                                     rotation=spine_frame(shaft).T)))]))
    tip = nodes[-1]
    if tip_mass is None:
        _add_head(mbs, club.head, shaft, tip, L, np.eye(3), np.zeros(3), load_per_mass)
    elif tip_mass > 0.0:  # a point tip weight (0: a bare shaft)
        weight = mbs.AddObject(eu.MassPoint(mass=float(tip_mass),
                                            nodeNumber=mbs.AddNode(eu.NodePoint(referenceCoordinates=[L, 0, 0]))))
        mbs.AddObject(eu.SphericalJoint(markerNumbers=[mbs.AddMarker(eu.MarkerNodePosition(nodeNumber=tip)),
                                                       mbs.AddMarker(eu.MarkerBodyPosition(bodyNumber=weight))]))
        if load_per_mass is not None:
            mbs.AddLoad(eu.LoadMassProportional(markerNumber=mbs.AddMarker(eu.MarkerBodyMass(bodyNumber=weight)),
                                                loadVector=list(map(float, load_per_mass))))
    mbs.Assemble()
    return ReferenceClub(SC=SC, mbs=mbs, nodes=nodes, n_elements=n_elements, club=club)


@dataclass
class ReferenceSwing:
    """Head of the reference over a swing: times (n,), face centre position and velocity (n, 3) in W,
    the head's rotation R_W,body (n, 3, 3) (body axes = C at rest), and the wall-clock time (s)."""

    t: np.ndarray
    face_center: np.ndarray
    face_velocity: np.ndarray
    R_body: np.ndarray
    wall_s: float
    n_elements: int
    dt: float

    def impact(self, club, ball_radius: float | None = None) -> dict:
        """The face metrics at the strike, the first crossing of x = -R_b toward the target in the
        downswing near the ball (``golf_env.impact``'s rule and metric definitions; linear in the step),
        with the crossing time."""
        from golf_env.constants import BALL_RADIUS
        from golf_env.impact import face_metrics

        from golf_env.constants import IMPACT_WINDOW
        from golf_env.impact import downswing_start

        rb = BALL_RADIUS if ball_radius is None else ball_radius
        x, v = self.face_center, self.face_velocity
        g = x[:, 0] + rb
        # the rule of golf_env.impact: the first crossing in the downswing (after the top of the
        # backswing), near the ball; a recorded swing's address and takeaway pass the plane too
        near = np.all(np.abs(x[:-1, 1:]) < IMPACT_WINDOW, axis=1)
        after_top = np.arange(len(g) - 1) >= downswing_start(v)
        idx = np.nonzero((g[:-1] < 0) & (g[1:] >= 0) & (v[:-1, 0] > 0) & near & after_top)[0]
        if not idx.size:
            raise RuntimeError("reference: the face never crosses the ball's plane toward the target")
        i = int(idx[0])
        u = -g[i] / (g[i + 1] - g[i])
        nH = club.head.R_CH @ club.head.face_normal
        n = (1 - u) * (self.R_body[i] @ nH) + u * (self.R_body[i + 1] @ nH)
        vv = (1 - u) * v[i] + u * v[i + 1]
        t = (1 - u) * self.t[i] + u * self.t[i + 1]
        return {"time_s": float(t), **face_metrics(n / np.linalg.norm(n), vv)}


#: the clamp's Tait-Bryan middle angle (deg) beyond which the reference's rotation offset is too near
#: its singularity at 90 deg to follow the motion
MAX_MIDDLE_ANGLE_DEG = 80.0


def _check_clamp_angles(motion, t0: float, t1: float, R_ref, P) -> None:
    """A ConfigError when the clamp's rotation, as the joint's intrinsic XYZ offset from ``R_ref``, comes
    near the singular middle angle somewhere in [t0, t1] (a whole swing, backswing and downswing, turns
    the club too far from any one reference; cut the motion to the downswing)."""
    from scipy.spatial.transform import Rotation

    tt = np.linspace(t0, t1, 800)
    R = np.einsum("ji,njk,kl->nil", R_ref, motion.kinematics(tt).R, P)
    middle = np.degrees(np.abs(Rotation.from_matrix(R).as_euler("XYZ")[:, 1]))
    if middle.max() > MAX_MIDDLE_ANGLE_DEG:
        i = int(np.argmax(middle))
        raise ConfigError(f"turns the club too far for the beam-element reference's clamp (its rotation offset's "
                          f"middle angle reaches {middle[i]:.0f} deg at t = {tt[i]:.3f} s, singular at 90 deg): give "
                          "the downswing alone, from the top", motion.name, "motion")


def _inertia_C(head) -> np.ndarray:
    """The head's inertia tensor about its CG in the club frame's axes (kg m^2): R_CH I R_CH^T."""
    return head.R_CH @ head.inertia @ head.R_CH.T


def _field_acceleration(k0, r):
    """Acceleration (W) of the point at ``r`` (W, from the frame's origin) moving rigidly with the club
    frame (k0: its kinematics at one instant): a + alpha x r + omega x (omega x r)."""
    w = k0.omega[0]
    return k0.acceleration[0] + np.cross(k0.alpha[0], r) + np.cross(w, np.cross(w, r))


def _rigid_acceleration(k0, offset_C):
    """``_field_acceleration`` of the point ``offset_C`` (in C) of the club frame."""
    return _field_acceleration(k0, k0.R[0] @ np.asarray(offset_C, float))


def _head_moment(k0, I_W):
    """The head's d'Alembert moment (W) about its CG, turning with the frame: -(I alpha + omega x I omega)."""
    w = k0.omega[0]
    return -(I_W @ k0.alpha[0] + np.cross(w, I_W @ w))


def _inertial_loads(mbs, club, k0, nodes, body, n_elements) -> list:
    """The inertial (d'Alembert) loads of the club frame's motion at the start, for the static solve:
    each beam element's mass times minus the rigid acceleration at its midpoint, and the head's force
    at its CG and moment -(I alpha + omega x I omega). Returns the load numbers (zeroed after it)."""
    _, eu = _exudyn()
    shaft = club.shaft
    s_nodes = np.linspace(shaft.clamp, shaft.length, n_elements + 1)
    out = []
    for i, beam in enumerate(_beam_objects(mbs)):  # the elements in the order they were added, clamp first
        a = -_rigid_acceleration(k0, [0.5 * (s_nodes[i] + s_nodes[i + 1]), 0.0, 0.0])
        marker = mbs.AddMarker(eu.MarkerBodyMass(bodyNumber=beam))
        out.append(mbs.AddLoad(eu.LoadMassProportional(markerNumber=marker, loadVector=list(map(float, a)))))
    if body is not None:
        head = club.head
        c = head.R_CH @ head.cg
        marker = mbs.AddMarker(eu.MarkerBodyMass(bodyNumber=body))
        a = -_rigid_acceleration(k0, np.array([shaft.length, 0.0, 0.0]) + c)
        out.append(mbs.AddLoad(eu.LoadMassProportional(markerNumber=marker, loadVector=list(map(float, a)))))
        moment = _head_moment(k0, k0.R[0] @ _inertia_C(head) @ k0.R[0].T)
        rigid = mbs.AddMarker(eu.MarkerBodyRigid(bodyNumber=body, localPosition=[0.0, 0.0, 0.0]))
        out.append(mbs.AddLoad(eu.LoadTorqueVector(markerNumber=rigid, loadVector=list(map(float, moment)),
                                                   bodyFixed=False)))
    return out


def _beam_objects(mbs) -> list:
    """The geometrically exact beam elements of the system, in the order they were added."""
    out = []
    for i in range(mbs.systemData.NumberOfObjects()):
        if str(mbs.GetObject(i)["objectType"]).startswith("BeamGeometricallyExact"):
            out.append(i)
    return out


def _bent_loads(exu, mbs, k0, nodes, body, loads, head) -> np.ndarray:
    """Set the inertial loads to the frame's rigid acceleration field at the current (bent) positions:
    each element's at the mean of its end nodes, the head's force at its CG and its moment with its
    current orientation. Returns the positions (the nodes', then the head's CG) the loads were taken at."""
    OV = exu.OutputVariableType
    r0 = k0.position[0]
    P = np.array([mbs.GetNodeOutput(nd, OV.Position) for nd in nodes])
    for i in range(len(nodes) - 1):
        a = -_field_acceleration(k0, 0.5 * (P[i] + P[i + 1]) - r0)
        mbs.SetLoadParameter(loads[i], "loadVector", list(map(float, a)))
    if body is not None:
        nd = mbs.GetObjectParameter(body, "nodeNumber")
        cg = np.asarray(mbs.GetNodeOutput(nd, OV.Position))
        R = np.asarray(mbs.GetNodeOutput(nd, OV.RotationMatrix)).reshape(3, 3)
        mbs.SetLoadParameter(loads[len(nodes) - 1], "loadVector", list(map(float, -_field_acceleration(k0, cg - r0))))
        moment = _head_moment(k0, R @ _inertia_C(head) @ R.T)
        mbs.SetLoadParameter(loads[len(nodes)], "loadVector", list(map(float, moment)))
        P = np.vstack([P, cg])
    return P


def _quasi_static_start(exu, mbs, ss, nodes, body, k0, loads, head) -> None:
    """Solve the static equilibrium under the loads (the clamp held at its start pose), zero the
    inertial loads, and start the dynamics from it: the static coordinates, every node moving
    rigidly with the club frame at its bent position.

    The frame's acceleration field depends on position (alpha x r, omega x (omega x r)), so the loads
    of the bent club are not those of the straight one: the solve is repeated with the loads at the
    bent positions (and the head's moment with its bent orientation) until no node moves by more than
    1e-6 m, as the reduced model's quasi-static state takes them (its inertial stiffness). Held at the
    straight club's loads, the start of the default swing cut 0.12 s in (72 mm of lead bend) differed
    from the reduced model's and rang: 0.1 m/s of club speed at impact (now 0.002)."""
    ss.staticSolver.newton.relativeTolerance = 1e-4  # the start to 1e-8 m as at 1e-6, in 1.5 s instead of 6
    ss.staticSolver.numberOfLoadSteps = 10
    ss.staticSolver.verboseMode = 0
    mbs.SolveStatic(ss)
    P = _bent_loads(exu, mbs, k0, nodes, body, loads, head)
    for _ in range(8):  # (each solve from the straight club again: Exudyn's static solver starts there)
        mbs.SolveStatic(ss)
        P, before = _bent_loads(exu, mbs, k0, nodes, body, loads, head), P
        if np.abs(P - before).max() < 1e-6:
            break
    else:
        raise RuntimeError("reference: the quasi-static start's loads at the bent positions did not converge")
    q = mbs.systemData.GetODE2Coordinates()
    v = np.array(mbs.systemData.GetODE2Coordinates_t(configuration=exu.ConfigurationType.Initial))
    OV = exu.OutputVariableType
    w0, r0, v0 = k0.omega[0], k0.position[0], k0.velocity[0]
    for nd in nodes:
        idx = mbs.systemData.GetNodeLTGODE2(nd)
        pos = np.asarray(mbs.GetNodeOutput(nd, OV.Position))
        R = np.asarray(mbs.GetNodeOutput(nd, OV.RotationMatrix)).reshape(3, 3)
        v[idx[0]: idx[0] + 3] = v0 + np.cross(w0, pos - r0)
        v[idx[3]: idx[3] + 3] = R.T @ w0  # a Lie-group node's rotation velocities: local angular velocity
    if body is not None:
        from exudyn.rigidBodyUtilities import AngularVelocity2EulerParameters_t

        nd = mbs.GetObjectParameter(body, "nodeNumber")
        idx = mbs.systemData.GetNodeLTGODE2(nd)
        pos = np.asarray(mbs.GetNodeOutput(nd, OV.Position))
        ep = np.asarray(mbs.GetNodeOutput(nd, OV.Coordinates))[3:7] + np.asarray(mbs.GetNodeParameter(nd, "referenceCoordinates"))[3:7]
        v[idx[0]: idx[0] + 3] = v0 + np.cross(w0, pos - r0)
        v[idx[3]: idx[3] + 4] = AngularVelocity2EulerParameters_t(w0, ep)
    for ld in loads:
        mbs.SetLoadParameter(ld, "loadVector", [0.0, 0.0, 0.0])
    mbs.systemData.SetODE2Coordinates(q, configuration=exu.ConfigurationType.Initial)
    mbs.systemData.SetODE2Coordinates_t(list(v), configuration=exu.ConfigurationType.Initial)


def _axis_frame(motion, t0: float, t1: float, R0) -> np.ndarray:
    """A rotation P (columns: the motion's mean rotation axis in C at t0, and two axes across it)."""
    tt = np.linspace(t0, t1, 400)
    n = R0.T @ np.trapezoid(motion.kinematics(tt).omega, tt, axis=0)
    n = n / np.linalg.norm(n) if np.linalg.norm(n) > 1e-9 else np.array([1.0, 0.0, 0.0])
    a = np.cross(n, [1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.cross(n, [0.0, 1.0, 0.0])
    a /= np.linalg.norm(a)
    return np.column_stack([n, a, np.cross(n, a)])


def simulate_reference(club, motion, n_elements: int = 16, dt: float = 1e-4, t_end: float | None = None,
                       gravity: float | None = None, spectral_radius: float = 0.9, head: bool = True,
                       start: str = "rest") -> ReferenceSwing:
    """The club driven at the grip by ``motion`` from its t_start to ``t_end`` (default its end):
    geometrically exact beam elements with index-3 generalized-alpha at step ``dt`` (see the module
    docstring). Returns the head's track (:class:`ReferenceSwing`); with ``head=False`` the shaft is
    bare and the track is the tip node's (position, velocity, section rotation).

    ``start``: ``"rest"`` undeformed, every node moving rigidly with the club frame; ``"quasi-static"``
    bent first by a static solve under gravity and the frame's rigid-body acceleration field at the
    start (each element's inertial load at its midpoint, the head's force and moment), then moving
    rigidly with the frame (the reduced model's ``simulate`` default)."""
    import time

    from golf_env.constants import GRAVITY

    exu, eu = _exudyn()
    g = GRAVITY if gravity is None else float(gravity)
    shaft = club.shaft
    sc, L = shaft.clamp, shaft.length
    t0 = motion.t_start
    T = (motion.t_end if t_end is None else t_end) - t0
    k0 = motion.kinematics(np.array([t0]))
    R0, r0 = k0.R[0], k0.position[0]
    P = _axis_frame(motion, t0, t0 + T, R0)
    _check_clamp_angles(motion, t0, t0 + T, R0 @ P, P)
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    v0, w0 = k0.velocity[0], k0.omega[0]  # a motion that starts moving: every node moves rigidly with C
    nodes = _add_shaft(mbs, shaft, sc, n_elements, R0, r0, [0.0, 0.0, -g], v0, w0)
    OV = exu.OutputVariableType
    if head:
        spec = club.head
        body = _add_head(mbs, spec, shaft, nodes[-1], L, R0, r0, [0.0, 0.0, -g], v0, w0)
        fc = list(spec.R_CH @ (spec.face_center - spec.cg))
        sensors = [mbs.AddSensor(eu.SensorBody(bodyNumber=body, localPosition=fc, outputVariableType=ov,
                                               storeInternal=True)) for ov in (OV.Position, OV.Velocity)]
        sensors.append(mbs.AddSensor(eu.SensorBody(bodyNumber=body, outputVariableType=OV.RotationMatrix,
                                                   storeInternal=True)))
    else:
        sensors = [mbs.AddSensor(eu.SensorNode(nodeNumber=nodes[-1], outputVariableType=ov, storeInternal=True))
                   for ov in (OV.Position, OV.Velocity, OV.RotationMatrix)]
    ground = mbs.AddNode(eu.NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
    R_ref = R0 @ P
    last = {"a": np.zeros(3)}
    frozen = {"on": start == "quasi-static"}  # the static solve holds the clamp at its start pose
    if start not in ("rest", "quasi-static"):
        raise ValueError(f"start must be 'rest' or 'quasi-static', got {start!r}")
    inertial = _inertial_loads(mbs, club, k0, nodes, body if head else None, n_elements) if frozen["on"] else []

    def offset(mbs_, t, item, pars):
        k = motion.kinematics(np.array([t0 + (0.0 if frozen["on"] else t)]))
        p = k.position[0] + k.R[0] @ np.array([sc, 0.0, 0.0])
        a = np.asarray(eu.RotationMatrix2RotXYZ(R_ref.T @ k.R[0] @ P))
        a = last["a"] + (a - last["a"] + np.pi) % (2 * np.pi) - np.pi  # continuous angles
        last["a"] = a
        return list(p) + list(a)

    mbs.AddObject(eu.GenericJoint(markerNumbers=[mbs.AddMarker(eu.MarkerNodeRigid(nodeNumber=ground,
                                                                                  localHT=exu.HT(rotation=R_ref))),
                                                 mbs.AddMarker(eu.MarkerNodeRigid(nodeNumber=nodes[0], localHT=exu.HT(
                                                     rotation=spine_frame(shaft).T @ P)))],
                                  offsetUserFunction=offset))
    mbs.Assemble()
    ss = exu.SimulationSettings()
    ti = ss.timeIntegration
    ti.numberOfSteps = int(round(T / dt))
    ti.endTime = T
    ti.generalizedAlpha.useIndex2Constraints = False
    ti.generalizedAlpha.useNewmark = False
    ti.generalizedAlpha.spectralRadius = spectral_radius
    ti.verboseMode = 0
    ti.newton.relativeTolerance = 1e-6  # 1e-8 stalls on round-off of a 4e6 N axial stiffness
    ss.solutionSettings.writeSolutionToFile = False
    ss.solutionSettings.sensorsWritePeriod = dt
    clock = time.perf_counter()
    if frozen["on"]:
        _quasi_static_start(exu, mbs, ss, nodes, body if head else None, k0, inertial, club.head)
        frozen["on"] = False
        last["a"] = np.zeros(3)
    mbs.SolveDynamic(ss)
    wall = time.perf_counter() - clock
    pos, vel, rot = (np.asarray(mbs.GetSensorStoredData(s)) for s in sensors)
    R_body = rot[:, 1:10].reshape(-1, 3, 3)
    if not head:  # the tip node's frame is its section's: turned back to C's axes
        R_body = R_body @ spine_frame(shaft).T
    return ReferenceSwing(t=pos[:, 0] + t0, face_center=pos[:, 1:4], face_velocity=vel[:, 1:4],
                          R_body=R_body, wall_s=wall, n_elements=n_elements, dt=dt)
