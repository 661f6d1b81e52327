"""The ``golf-env`` command.

    golf-env simulate [--club NAME_OR_YAML] [--motion NAME_OR_CSV] [--out DIR] [--dt S]
    golf-env frequency [--club NAME_OR_YAML] [--clamp-in 5] [--tip-mass-g 205]
    golf-env clubs
    golf-env profiles [--club NAME_OR_YAML]

Bad input prints one clear line (file, field, what was expected) and exits with status 2.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from golf_env.errors import GolfEnvError


def _cmd_simulate(args) -> int:
    from golf_env.club.spec import load_club
    from golf_env.dynamics.model import ModelOptions
    from golf_env.impact import find_impact
    from golf_env.motion import get_motion
    from golf_env.simulate import simulate

    club = load_club(args.club)
    motion = get_motion(args.motion, club)
    hand = getattr(motion, "handedness", club.head.handedness)
    if hand != club.head.handedness:
        club = club.mirrored()
        print(f"note: the {hand}-handed robot swings the mirror-image club {club.name}")
    opts = ModelOptions(n_modes=args.modes)
    result = simulate(club, motion, dt=args.dt, options=opts)
    report = find_impact(result)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    report.to_json(out / "impact.json")
    result.save_npz(out / "swing.npz")
    result.save_csv(out / "swing.csv")
    print(f"club: {club.name}   motion: {motion.name}   dt = {args.dt * 1e3:g} ms   modes = {result.model.n_modes}")
    print(report.table())
    print(f"wrote {out / 'impact.json'}, {out / 'swing.npz'}, {out / 'swing.csv'}")
    return 0


def _cmd_frequency(args) -> int:
    from golf_env.club.spec import load_club
    from golf_env.frequency import INCH, shaft_frequency

    club = load_club(args.club)
    res = shaft_frequency(club.shaft, clamp_length=args.clamp_in * INCH, tip_mass=args.tip_mass_g / 1000.0)
    spine = "" if abs(res.cpm_stiff_plane - res.cpm) < 0.05 else f"   (stiff plane {res.cpm_stiff_plane:.1f} cpm)"
    print(f"{club.name}: {res.cpm:.1f} cpm ({res.hz:.3f} Hz) with a {args.clamp_in:g} in butt clamp and a "
          f"{args.tip_mass_g:g} g tip weight{spine}")
    return 0


def _cmd_clubs(args) -> int:
    from golf_env.club.catalog import DEFAULT_CLUB, list_clubs
    from golf_env.frequency import shaft_frequency

    print(f"{'name':<10} {'flex':<4} {'cpm':>6} {'shaft g':>8} {'head g':>7} {'loft':>5} {'lie':>5}  description")
    for c in list_clubs():
        cpm = shaft_frequency(c.shaft).cpm
        mark = " (default)" if c.name == DEFAULT_CLUB else ""
        print(f"{c.name:<10} {c.flex:<4} {cpm:6.1f} {c.shaft.mass() * 1e3:8.1f} {c.head.mass * 1e3:7.1f} "
              f"{c.head.loft_deg:5.1f} {c.head.lie_deg:5.1f}  {c.description}{mark}")
    return 0


def _cmd_profiles(args) -> int:
    from golf_env.club.spec import load_club
    from golf_env.impact import find_impact
    from golf_env.motion.profile import list_profiles, load_profile
    from golf_env.simulate import simulate

    club = load_club(args.club)
    print(f"calibrated for {club.name} (face-centre speed at impact of the flexible club)")
    print(f"{'profile':<15} {'style':<14} {'target':>9}     {'calibrated':<24} {'downswing':>9} {'attack':>10} "
          f"{'path':>10} {'face':>10}")
    for name in list_profiles():
        p = load_profile(name)
        motion = p.motion(club)
        rep = find_impact(simulate(p.mounted(club), motion))
        v = rep["club_speed_mps"]
        print(f"{name:<15} {p.style:<14} {p.target_speed_mph:5.1f} mph     {v:7.3f} m/s ({v / 0.44704:6.2f} mph) "
              f"{rep['downswing_time_s']:8.3f} s {rep['attack_angle_deg']:6.2f} deg {rep['club_path_deg']:6.2f} deg "
              f"{rep['face_angle_deg']:6.2f} deg")
    return 0


def build_parser() -> argparse.ArgumentParser:
    from golf_env.simulate import DEFAULT_DT

    p = argparse.ArgumentParser(prog="golf-env", description="Flexible golf-club simulator.")
    sub = p.add_subparsers(dest="command", required=True)
    s = sub.add_parser("simulate", help="simulate one swing and report impact",
                       description="Simulate one swing of a club on a grip motion; write impact.json, swing.npz "
                                   "and swing.csv to --out and print the impact report.")
    s.add_argument("--club", default="driver-S", help="catalogue name or club YAML (default: driver-S)")
    s.add_argument("--motion", default="default",
                   help="'default' (pendulum downswing), 'default-full' (with address and backswing), a robot "
                        "profile name or YAML (calibrated for the club), or a grip CSV")
    s.add_argument("--out", default="out/simulate", help="output folder (default: out/simulate)")
    s.add_argument("--dt", type=float, default=DEFAULT_DT, help=f"RK4 step in s (default {DEFAULT_DT})")
    s.add_argument("--modes", type=int, default=9, help="retained modes of the club (default 9)")
    s.set_defaults(func=_cmd_simulate)
    f = sub.add_parser("frequency", help="virtual shaft-frequency test (cpm)",
                       description="Clamp the butt, hang a tip weight, report the first bending frequency in cpm.")
    f.add_argument("--club", default="driver-S", help="catalogue name or club YAML (default: driver-S)")
    f.add_argument("--clamp-in", type=float, default=5.0, help="butt clamp length in inches (default 5)")
    f.add_argument("--tip-mass-g", type=float, default=205.0, help="tip weight in grams (default 205)")
    f.set_defaults(func=_cmd_frequency)
    c = sub.add_parser("clubs", help="list the built-in clubs", description="List the built-in club catalogue.")
    c.set_defaults(func=_cmd_clubs)
    pr = sub.add_parser("profiles", help="list the robot profiles with target and calibrated speeds",
                        description="List the shipped robot profiles; calibrate each for the club and report the "
                                    "target and achieved face-centre speed, downswing time, attack, path and face.")
    pr.add_argument("--club", default="driver-S", help="catalogue name or club YAML (default: driver-S)")
    pr.set_defaults(func=_cmd_profiles)
    return p


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except GolfEnvError as exc:
        print(f"golf-env: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
