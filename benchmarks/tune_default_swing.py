"""How the DefaultSwing torque parameters were chosen (not run by CI; takes several minutes).

    python benchmarks/tune_default_swing.py [--maxfev 1200]

A bounded Powell search over the pendulum's hub torque, wrist release and brake, arm inertia, cock
angle and top position, for a swing that looks like recorded drives (reference numbers section 3):
face-centre speed 47 m/s, grip angular speed 42 rad/s at impact, 0.27 s from the top, the hands
below 60 % of their peak speed at impact, shaft lean 0-10 deg, and flexible-shaft deflections in the
published ranges (bend loft ~2.5 deg, |lead| < 4 cm, toe-down > 1.5 cm, lag < 10 cm on the way down).
Prints the best parameters; DefaultSwing's defaults are the rounded result.
"""

import argparse

import numpy as np
from scipy.optimize import minimize

from golf_env.club.catalog import get_club
from golf_env.dynamics import ClubModel
from golf_env.impact import find_impact
from golf_env.motion import DefaultSwing
from golf_env.simulate import simulate

NAMES = ["hub_torque", "release_time", "release_torque", "brake_time", "brake_ratio", "arm_inertia", "beta0",
         "arm_top"]
BOUNDS = [(60, 260), (0.02, 0.2), (0, 30), (0.1, 0.26), (0, 1.5), (0.5, 1.6), (-2.0, -1.2), (-2.8, -2.0)]


def penalty(x, club, model, verbose=False):
    kw = dict(zip(NAMES, x))
    try:
        m = DefaultSwing(club=club, **kw)
        r = simulate(model=model, motion=m)
        rep = find_impact(r)
    except Exception:  # noqa: BLE001 - an infeasible swing (never reaches the ball, diverges)
        return 1e6
    if not rep.impact:
        return 1e6
    hands = np.linalg.norm(r.kin.velocity, axis=1)
    lag = -r.tip_deflection[r.t < rep["time_s"], 1].min()
    pen = (((rep["club_speed_mps"] - 47.0) / 0.5) ** 2 + ((rep["grip_angular_speed_radps"] - 42) / 1.5) ** 2
           + ((m.downswing_time - 0.27) / 0.01) ** 2 + max(0, m.shaft_lean_deg - 10) ** 2
           + max(0, -m.shaft_lean_deg) ** 2 + 100 * max(0, rep["grip_speed_mps"] / hands.max() - 0.6) ** 2
           + ((rep["loft_change_deg"] - 2.5) / 0.7) ** 2 + 1e4 * max(0, abs(rep["lead_deflection_m"]) - 0.04) ** 2
           + 1e4 * max(0, lag - 0.10) ** 2 + 1e5 * max(0, 0.015 - rep["toe_down_deflection_m"]) ** 2)
    if verbose:
        print({k: round(float(v), 4) for k, v in kw.items()})
        print(f"speed {rep['club_speed_mps']:.2f} m/s, grip {rep['grip_angular_speed_radps']:.1f} rad/s, "
              f"T {m.downswing_time:.3f} s, loft change {rep['loft_change_deg']:.2f} deg, "
              f"lead {rep['lead_deflection_m']:.3f} m, lag {lag:.3f} m, penalty {pen:.2f}")
    return pen


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--maxfev", type=int, default=1200)
    args = ap.parse_args()
    club = get_club()
    model = ClubModel.build(club)
    x0 = [getattr_default(n) for n in NAMES]
    best = minimize(penalty, x0, args=(club, model), method="Powell", bounds=BOUNDS,
                    options=dict(maxfev=args.maxfev, xtol=1e-3, ftol=1e-4))
    penalty(best.x, club, model, verbose=True)


def getattr_default(name):
    from golf_env.motion.robot import PendulumDrive

    return getattr(PendulumDrive(), name)


if __name__ == "__main__":
    main()
