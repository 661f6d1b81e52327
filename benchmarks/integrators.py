"""The club's integrators on the validation study's 32 cases: the largest change of every impact metric
against a fine classic-RK4 solution (0.125 ms) and against the old default (classic RK4 at 1 ms).

    python benchmarks/integrators.py [--steps etdrk4:2e-3,etdrk4:3e-3,rk4:1e-3]

The cases are `golf-env validate`'s reduced-model side: the four catalogue drivers, undamped, on the
eight motions, started undeformed at rest relative to the club frame. Each motion is calibrated once
(with the default integrator), so only the integration differs between the columns.
"""

import argparse
import time

from golf_env.club.catalog import load_club
from golf_env.dynamics.model import ClubModel, ModelOptions
from golf_env.impact import find_impact
from golf_env.robots import get_motion
from golf_env.simulate import simulate
from golf_env.validation.compare import DEFORMATION, METRICS, undamped

CLUBS = ("driver-L", "driver-R", "driver-S", "driver-X")
MOTIONS = ("default", "iron-byron", "tour-average", "amateur", "slow-swing", "usga-ods", "golflabs-draw",
           "golflabs-fade")
KEYS = tuple(k for k in METRICS + DEFORMATION if k != "time_s")


def run(cases, integrator: str, dt: float) -> dict:
    out = {}
    for name, model, motion in cases:
        r = find_impact(simulate(model=model, motion=motion, initial_state="rest", dt=dt, integrator=integrator))
        out[name] = {k: float(r[k]) for k in KEYS}
    return out


def worst(a: dict, b: dict) -> dict:
    """Per metric: (largest |b - a| over the cases, the case)."""
    w = {}
    for case in a:
        for k in KEYS:
            d = abs(b[case][k] - a[case][k])
            if d >= w.get(k, (-1.0, ""))[0]:
                w[k] = (d, case)
    return w


def fmt(k: str, d: float) -> str:
    return f"{d * 1e3:.4f} mm" if k.endswith("_m") else f"{d:.5f} {k.rsplit('_', 1)[1]}"


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--steps", default="etdrk4:2e-3,etdrk4:3e-3,rk4:1e-3",
                    help="comma-separated integrator:dt pairs to compare")
    args = ap.parse_args()
    cases = []
    for c in CLUBS:
        club = undamped(load_club(c))
        model = ClubModel.build(club, ModelOptions())
        cases += [(f"{c}/{mn}", model, get_motion(mn, club)) for mn in MOTIONS]
    fine = run(cases, "rk4", 1.25e-4)
    old = run(cases, "rk4", 1e-3)
    for spec in args.steps.split(","):
        integrator, dt = spec.split(":")
        t = time.perf_counter()
        res = run(cases, integrator, float(dt))
        wall = time.perf_counter() - t
        print(f"\n{integrator} at {float(dt) * 1e3:g} ms ({len(cases)} cases, {wall:.2f} s): largest change against")
        print(f"  {'metric':<24s} {'rk4 at 0.125 ms':>16s} {'rk4 at 1 ms':>16s}")
        wf, wo = worst(fine, res), worst(old, res)
        for k in KEYS:
            print(f"  {k:<24s} {fmt(k, wf[k][0]):>16s} {fmt(k, wo[k][0]):>16s}   ({wf[k][1]})")


if __name__ == "__main__":
    main()
