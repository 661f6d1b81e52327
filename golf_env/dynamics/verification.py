"""Uniform beams with optional tip bodies, and the modal read-outs of the verification cases of
DESIGN section 4 (asserted in tests/, printed by benchmarks/verification_report.py)."""

import numpy as np

from golf_env.club import ClubSpec, HeadSpec, Property, ShaftSpec
from golf_env.dynamics.model import ClubModel, ModelOptions


def beam(length=1.0, clamp=0.0, EI=1.0, GJ=1.0, mu=1.0, rhoI=0.0, rhoJ=1e-6, EA=1e8, zeta=0.0):
    """A uniform shaft (SI: m, N m^2, kg/m, kg m): unit stiffness and mass per length by default."""
    return ShaftSpec(length=length, clamp=clamp, EI_y=Property.constant(EI), EI_z=Property.constant(EI),
                     GJ=Property.constant(GJ), EA=Property.constant(EA), mass_per_length=Property.constant(mu),
                     rotary_inertia=Property.constant(rhoI), polar_inertia=Property.constant(rhoJ), damping_ratio=zeta)


def tip_body(mass=0.0, inertia=None, cg=(0.0, 0.0, 0.0), lie_deg=60.0, loft_deg=10.0, face=(0.0, 0.0, 0.0)):
    """A rigid tip body (kg, kg m^2 (3, 3) about its CG, m in the head frame); massless by default."""
    J = np.zeros((3, 3)) if inertia is None else np.asarray(inertia, dtype=float)
    return HeadSpec(mass=mass, cg=np.asarray(cg, dtype=float), inertia=J, face_center=np.asarray(face, dtype=float),
                    loft_deg=loft_deg, lie_deg=lie_deg)


def build(shaft, head=None, **opt):
    """The model of ``shaft`` + ``head`` with the verification defaults (8 bending functions per plane,
    2 torsion, all modes kept, no gravity); ``opt`` overrides ModelOptions fields."""
    head = head or tip_body()
    defaults = dict(n_bend=8, n_torsion=2, n_modes=None, gravity=0.0)
    defaults.update(opt)
    return ClubModel.build(ClubSpec("test-beam", shaft, head), ModelOptions(**defaults))


def mode_families(model):
    """Natural frequencies (rad/s) split into bending (either plane) and torsion modes."""
    nb = model.options.n_bend
    Phi = model.Phi
    bend_part = np.sum(Phi[: 2 * nb] ** 2, axis=0)
    tors_part = np.sum(Phi[2 * nb:] ** 2, axis=0)
    w = np.sqrt(model.omega2)
    return w[bend_part > tors_part], w[tors_part >= bend_part]


def rotating_frequencies(model, drive):
    """Frequencies (rad/s) of the linearised gyroscopic system about a steady state."""
    K, G, _ = model.system_matrices(drive)
    n = model.n_modes
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-K, -G]])
    ev = np.linalg.eigvals(A)
    return np.sort(np.abs(ev.imag[ev.imag > 1e-9]))
