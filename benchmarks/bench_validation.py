"""The reduced model against the geometrically exact beam-element reference on the default swing of
every catalogue club (no damping in either; both start undeformed at rest): impact metrics, wall
time of each model (the reduced: simulate + impact report on a built model, the median of 11 swings
in the quietest of 5 windows 0.2 s apart, ``compare.reduced_wall``) and their
ratio, with the reference at two meshes.

    python benchmarks/bench_validation.py [--elements 16 32] [--dt 1e-4] [--inertia first-order]
"""

import argparse

from golf_env.club.catalog import list_clubs
from golf_env.dynamics.model import DEFAULT_HEAD, HEAD_MODELS, ClubModel, ModelOptions
from golf_env.impact import find_impact
from golf_env.motion import DefaultSwing
from golf_env.simulate import DEFAULT_DT, DEFAULT_INTEGRATOR, simulate
from golf_env.validation.compare import reduced_wall, undamped
from golf_env.validation.reference import simulate_reference

KEYS = ("club_speed_mps", "face_angle_deg", "dynamic_loft_deg", "club_path_deg", "attack_angle_deg")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--elements", type=int, nargs="+", default=[16, 32])
    ap.add_argument("--dt", type=float, default=1e-4)
    ap.add_argument("--inertia", choices=list(HEAD_MODELS), default=DEFAULT_HEAD,
                    help="the reduced model's head (golf-env validate --inertia)")
    args = ap.parse_args()
    swing = DefaultSwing()
    simulate(options=ModelOptions(**HEAD_MODELS[args.inertia]))  # warm-up (numba)
    print(f"default swing, reference dt = {args.dt:g} s; reduced model 9 modes, "
          f"{DEFAULT_DT * 1e3:g} ms ({DEFAULT_INTEGRATOR}); differences reduced - reference")
    print(f"{'club':<9} {'elements':>8} " + " ".join(f"{k:>17}" for k in KEYS) + "   ref s  reduced ms   ratio")
    for c in list_clubs():
        club = undamped(c)
        model = ClubModel.build(club, ModelOptions(**HEAD_MODELS[args.inertia]))  # built once (a few ms)
        red = find_impact(simulate(model=model, motion=swing, initial_state="rest"))
        t_red = reduced_wall(model, swing, "rest")
        for ne in args.elements:
            ref_swing = simulate_reference(club, swing, ne, args.dt, t_end=red["time_s"] + 0.01)
            ref = ref_swing.impact(club)
            diffs = " ".join(f"{red[k] - ref[k]:+17.4f}" for k in KEYS)
            print(f"{c.name:<9} {ne:>8} {diffs}   {ref_swing.wall_s:5.1f}  {1e3 * t_red:10.2f}  "
                  f"{ref_swing.wall_s / t_red:6.0f}x")
        print(f"{'':<9} {'ref':>8} " + " ".join(f"{ref[k]:17.4f}" for k in KEYS))


if __name__ == "__main__":
    main()
