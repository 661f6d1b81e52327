"""Convergence of the impact metrics of the default swing with the Ritz basis, retained modes and step.

    python benchmarks/convergence.py

Each row simulates the default club on the default downswing; the last row is the reference
(10 bending functions per plane, 5 torsion, 25 modes, 10 us step). Differences are to that row.
"""

import numpy as np

from golf_env.club.catalog import get_club
from golf_env.dynamics import ClubModel, ModelOptions
from golf_env.impact import find_impact
from golf_env.motion import DefaultSwing
from golf_env.simulate import simulate

CASES = [  # n_bend, n_torsion, n_modes, dt
    (3, 1, 6, 1e-3), (5, 2, 8, 1e-3), (5, 2, 9, 1e-3), (5, 2, 9, 5e-4), (5, 2, 10, 5e-4), (6, 3, 10, 5e-4),
    (8, 4, 14, 1e-4), (8, 4, 18, 5e-5), (10, 5, 25, 1e-5),
]
KEYS = [("club_speed_mps", "speed m/s"), ("dynamic_loft_deg", "dyn loft"), ("face_angle_deg", "face"),
        ("loft_change_deg", "loft chg"), ("droop_deg", "droop"), ("closure_deg", "closure")]


def main():
    club = get_club()
    motion = DefaultSwing(club)
    rows = []
    for nb, nt, nm, dt in CASES:
        model = ClubModel.build(club, ModelOptions(n_bend=nb, n_torsion=nt, n_modes=nm))
        rep = find_impact(simulate(model=model, motion=motion, dt=dt))
        rows.append(((nb, nt, nm, dt, model.natural_frequencies_hz[-1]), [rep[k] for k, _ in KEYS]))
    ref = np.array(rows[-1][1])
    head = "n_bend n_tors modes   dt(ms) f_max(Hz) | " + " ".join(f"{label:>10}" for _, label in KEYS)
    print(head)
    print("-" * len(head))
    for (nb, nt, nm, dt, fmax), vals in rows:
        print(f"{nb:6d} {nt:6d} {nm:5d} {dt * 1e3:8.3f} {fmax:9.0f} | " + " ".join(f"{v:10.4f}" for v in vals))
    print("\ndifference to the reference (last row); the default is 5/2/9 at 1 ms:")
    for (nb, nt, nm, dt, _), vals in rows[:-1]:
        d = np.array(vals) - ref
        worst_angle = np.max(np.abs(d[1:]))
        print(f"{nb:6d} {nt:6d} {nm:5d} {dt * 1e3:8.3f}           | " + " ".join(f"{v:10.4f}" for v in d)
              + f"   max |angle| {worst_angle:.4f} deg, |speed| {abs(d[0]):.4f} m/s")


if __name__ == "__main__":
    main()
