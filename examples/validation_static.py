"""The face's twist under swing-sized loads, three ways: the reduced model (second-order tip rotation,
and the first-order rotation of earlier versions), an exact Kirchhoff rod solved by shooting, and
geometrically exact beam elements on Exudyn (if the 'validation' extra is installed).

    python examples/validation_static.py
"""

import numpy as np
from scipy.spatial.transform import Rotation

from golf_env.club.catalog import get_club
from golf_env.dynamics.model import ClubModel, ModelOptions
from golf_env.validation.static_rod import solve_static

club = get_club("driver-S")
g = np.array([2300.0, -150.0, 400.0])  # load per unit mass in C, m/s^2: centrifugal pull, droop and lag loads
rod = solve_static(club, g, rtol=1e-9, steps=2)
rows = [("exact rod (shooting)", rod.Q_tip)]
for second in (True, False):
    m = ClubModel.build(club, ModelOptions(n_bend=10, n_torsion=4, n_modes=None, gravity=0.0,
                                           second_order_rotation=second))
    d = np.zeros(12)
    d[:3] = -g
    phi = m.tip_rotation_vector(m.Phi @ m.quasi_static(d))
    rows.append((f"reduced, {'second' if second else 'first'}-order rotation", Rotation.from_rotvec(phi).as_matrix()))
try:
    from golf_env.validation.reference import build_clamped

    ref = build_clamped(club, 32, load_per_mass=g)
    ref.solve_static()
    rows.append(("beam elements (Exudyn, 32)", ref.node_rotation(-1)))
except ImportError:
    print("(Exudyn not installed: pip install golf_env[validation] adds the beam-element reference)")
print(f"tip section under {g.tolist()} m/s^2 per kg; angles in deg, rotation vector in C")
print(f"{'model':<36} {'twist':>8} {'phi_y':>8} {'phi_z':>8}   twist - rod's")
twist_rod = np.degrees(Rotation.from_matrix(rod.Q_tip).as_rotvec())[0]
for name, Q in rows:
    rv = np.degrees(Rotation.from_matrix(Q).as_rotvec())
    print(f"{name:<36} {rv[0]:8.3f} {rv[1]:8.3f} {rv[2]:8.3f}   {rv[0] - twist_rod:+.3f}")
