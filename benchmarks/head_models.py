"""The reduced model's head treatments against the beam-element reference: first order in the
deflections and the exact head on its exact tip pose with the shaft's exact potential (``ModelOptions.exact_head``):
each one's impact metrics minus the reference's, and its time per swing (``simulate`` + ``find_impact``).

    python benchmarks/head_models.py [CLUB ...] [--motion default]   (needs .[validation])

Both models undamped and starting undeformed at rest (``golf-env validate``'s default).
"""

import argparse

from golf_env.club.catalog import get_club
from golf_env.dynamics.model import HEAD_MODELS, ModelOptions
from golf_env.robots import get_motion
from golf_env.validation.compare import compare_swing

KEYS = {"club_speed_mps": ("speed", 1.0), "face_angle_deg": ("face", 1.0), "dynamic_loft_deg": ("loft", 1.0),
        "loft_change_deg": ("loft chg", 1.0), "droop_deg": ("droop", 1.0), "closure_deg": ("closure", 1.0),
        "lead_deflection_m": ("lead mm", 1e3), "toe_down_deflection_m": ("toe mm", 1e3)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("clubs", nargs="*", default=["driver-S", "driver-L"])
    ap.add_argument("--motion", default="default")
    args = ap.parse_args()
    print(f"{'':<28}" + "".join(f"{label:>10}" for label, _ in KEYS.values()) + "   reduced ms")
    for name in args.clubs:
        club = get_club(name)
        motion = get_motion(args.motion, club)
        for i, (label, options) in enumerate(HEAD_MODELS.items()):
            r = compare_swing(club, motion, options=ModelOptions(**options))
            if i == 0:
                print(f"{name + ' ' + motion.name:<28}" + "".join(
                    f"{r['metrics'][k]['reference'] * f:10.3f}" for k, (_, f) in KEYS.items()) + "   (reference)")
            print(f"{'  ' + label + ', minus ref':<28}" + "".join(
                f"{r['metrics'][k]['difference'] * f:+10.3f}" for k, (_, f) in KEYS.items())
                  + f"   {r['reduced']['wall_s'] * 1e3:.2f}")


if __name__ == "__main__":
    main()
