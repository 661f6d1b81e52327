"""A high-fidelity reference of the club: geometrically exact 3-D beam finite elements (Exudyn's
``ObjectBeamGeometricallyExact``, Simo-Reissner) with the shaft's varying properties, the rigid head
with its full inertia tensor, and the clamp. It shares only the club spec with ``golf_env.dynamics``.

Needs the ``validation`` extra (``pip install golf_env[validation]``, Exudyn >= 1.9).

Geometry (C frame, DESIGN section 3): the flexible shaft runs from the clamp ``s_c`` to the tip ``L``
along ``x_C`` in ``n_elements`` equal elements, each with the section properties at its midpoint;
shear stiffness is made high (``SHEAR_FACTOR`` x EA) so the element behaves as the Rayleigh beam of
the reduced model. The stiffness matrix of the section is, in Exudyn's order
``[EA, GA_y, GA_z, GJ, (bending about y, z)]`` with the bending block ``[[D_ww, -D_vw], [-D_vw, D_vv]]``
of the club spec's ``EI_y``, ``EI_z`` and spine angle. The head is a rigid body at its CG (axes of C
at rest, inertia ``R_CH I R_CH^T``) fixed to the tip node by a rigid joint. The clamp node is fixed
(this module: modes and statics; the driven swing is built on the same model).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: shear stiffness GA as a multiple of EA (a stiff-shear Timoshenko element is a Rayleigh beam)
SHEAR_FACTOR = 1.0
#: least radius of gyration of a section (m): an Euler-Bernoulli test beam (no rotary inertia) gets
#: this much, which moves its frequencies by ~(r / L)^2 = 1e-6
MIN_GYRATION = 1e-3


def _exudyn():
    try:
        import exudyn as exu
        from exudyn import utilities as eu
    except ImportError as exc:  # pragma: no cover
        raise ImportError("the reference model needs the 'validation' extra: pip install golf_env[validation]") from exc
    return exu, eu


def section_stiffness(shaft, s: float) -> np.ndarray:
    """Exudyn's 6x6 section stiffness at s: EA, GA (stiff), GJ and the bending block in the section
    frame (curvatures about y and z), with the spine's principal axes."""
    GJ, EA = float(shaft.GJ(s)), float(shaft.EA(s))
    Dvv, Dww, Dvw = (float(x) for x in shaft.bending_stiffness(s))
    K = np.zeros((6, 6))
    K[0, 0] = EA
    K[1, 1] = K[2, 2] = SHEAR_FACTOR * EA
    K[3, 3] = GJ
    K[4:, 4:] = [[Dww, -Dvw], [-Dvw, Dvv]]
    return K


@dataclass
class ReferenceClub:
    """The Exudyn system of one club, clamped at ``s_c`` (build with :func:`build_clamped`)."""

    SC: object
    mbs: object
    nodes: list
    head_node: int
    n_elements: int
    club: object

    def node_position(self, i: int) -> np.ndarray:
        exu, _ = _exudyn()
        return np.asarray(self.mbs.GetNodeOutput(self.nodes[i], exu.OutputVariableType.Position))

    def node_rotation(self, i: int) -> np.ndarray:
        exu, _ = _exudyn()
        return np.asarray(self.mbs.GetNodeOutput(self.nodes[i], exu.OutputVariableType.RotationMatrix)).reshape(3, 3)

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
    shaft, head = club.shaft, club.head
    sc = shaft.clamp if clamp is None else float(clamp)
    L = shaft.length
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    s_nodes = np.linspace(sc, L, n_elements + 1)
    nodes = [mbs.AddNode(eu.NodeRigidBodyRotVecLG(referenceCoordinates=[float(s), 0.0, 0.0, 0.0, 0.0, 0.0]))
             for s in s_nodes]
    for i in range(n_elements):
        sm = 0.5 * (s_nodes[i] + s_nodes[i + 1])
        sec = exu.BeamSection()
        sec.stiffnessMatrix = section_stiffness(shaft, sm)
        rhoJ, rhoI, mu = (float(f(sm)) for f in (shaft.polar_inertia, shaft.rotary_inertia, shaft.mass_per_length))
        floor = mu * MIN_GYRATION**2  # a section without rotary inertia leaves the node rotations massless
        sec.inertia = np.diag([max(rhoJ, 2 * floor), max(rhoI, floor), max(rhoI, floor)])
        sec.massPerLength = mu
        beam = mbs.AddObject(eu.ObjectBeamGeometricallyExact(nodeNumbers=[nodes[i], nodes[i + 1]],
                                                             length=float(s_nodes[i + 1] - s_nodes[i]),
                                                             sectionData=sec))
        if load_per_mass is not None:
            mbs.AddLoad(eu.LoadMassProportional(markerNumber=mbs.AddMarker(eu.MarkerBodyMass(bodyNumber=beam)),
                                                loadVector=list(map(float, load_per_mass))))
    ground = mbs.AddNode(eu.NodePointGround(referenceCoordinates=[float(sc), 0.0, 0.0]))  # at the clamp node
    mbs.AddObject(eu.GenericJoint(markerNumbers=[mbs.AddMarker(eu.MarkerNodeRigid(nodeNumber=ground)),
                                                 mbs.AddMarker(eu.MarkerNodeRigid(nodeNumber=nodes[0]))]))
    tip = nodes[-1]
    head_body = None
    if tip_mass == 0.0:  # a bare shaft
        head_node = tip
    elif tip_mass is not None:
        head_body = mbs.AddObject(eu.MassPoint(mass=float(tip_mass),
                                               nodeNumber=mbs.AddNode(eu.NodePoint(referenceCoordinates=[L, 0, 0]))))
        mbs.AddObject(eu.SphericalJoint(markerNumbers=[mbs.AddMarker(eu.MarkerNodePosition(nodeNumber=tip)),
                                                       mbs.AddMarker(eu.MarkerBodyPosition(bodyNumber=head_body))]))
        head_node = tip
    else:
        c = head.R_CH @ head.cg
        IC = head.R_CH @ head.inertia @ head.R_CH.T
        inertia = eu.RigidBodyInertia(mass=float(head.mass), inertiaTensor=IC)
        d = mbs.CreateRigidBody(inertia=inertia, nodeType=exu.NodeType.RotationEulerParameters,
                                referencePosition=[L + c[0], c[1], c[2]], returnDict=True)
        head_body, head_node = d["bodyNumber"], d["nodeNumber"]
        mbs.AddObject(eu.GenericJoint(markerNumbers=[mbs.AddMarker(eu.MarkerNodeRigid(nodeNumber=tip)),
                                                     mbs.AddMarker(eu.MarkerBodyRigid(bodyNumber=head_body,
                                                                                      localPosition=list(-c)))]))
        tip_mass = head.mass
    if load_per_mass is not None and tip_mass:
        mbs.AddLoad(eu.LoadMassProportional(markerNumber=mbs.AddMarker(eu.MarkerBodyMass(bodyNumber=head_body)),
                                            loadVector=list(map(float, load_per_mass))))
    mbs.Assemble()
    return ReferenceClub(SC=SC, mbs=mbs, nodes=nodes, head_node=head_node, n_elements=n_elements, club=club)
