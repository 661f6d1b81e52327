"""The ``golf-env`` command.

    golf-env simulate [--club NAME_OR_YAML] [--motion NAME_OR_CSV] [--out DIR] [--dt S]
    golf-env frequency [--club NAME_OR_YAML] [--clamp-in 5] [--tip-mass-g 205]
    golf-env clubs
    golf-env profiles [--club NAME_OR_YAML]
    golf-env mocap SWING.c3d --grip-markers A,B,C --head-markers D,E,F [--calibration TRIAL.c3d] --out DIR
    golf-env validate [--clubs driver-S,driver-X] [--motions default,iron-byron] [--elements 16] --out DIR

One error path (DESIGN section 7): every failure prints one line ``golf-env: error: FILE: field 'F':
what was expected`` on stderr and exits with status 2, with no traceback unless ``--debug``. Output
folders are checked before any work, written to a temporary sibling and moved into place only when
complete; an existing result is replaced only with ``--overwrite``.
"""

from __future__ import annotations

import argparse
import math
import os
import sys

from golf_env.errors import ConfigError, GolfEnvError
from golf_env.files import ResultFolder


class UsageError(GolfEnvError):
    """A command line argparse refuses (unknown option, a value of the wrong type or range)."""


class _Parser(argparse.ArgumentParser):
    """argparse with its errors raised as :class:`UsageError` (one line, status 2, like every failure)."""

    def error(self, message):
        raise UsageError(f"{self.prog}: {message}")


def number(lo: float, hi: float, unit: str, integer: bool = False, lo_open: bool = False):
    """An argparse type: a finite number (an integer with ``integer``) in [lo, hi] (lo excluded with
    ``lo_open``), in ``unit``."""
    def parse(text: str):
        try:
            v = int(text) if integer else float(text)
        except ValueError:
            v = None
        if v is None or not math.isfinite(v) or v < lo or v > hi or (lo_open and v == lo):
            kind = "an integer" if integer else "a number"
            left = "(" if lo_open else "["
            raise argparse.ArgumentTypeError(f"expected {kind} in {left}{lo:g}, {hi:g}] {unit}, got {text!r}")
        return v

    return parse


def _wrote(folder: str, *names: str) -> None:
    """The closing line of a command that wrote a result folder."""
    print("wrote " + ", ".join(os.path.join(folder, n) for n in names))


def _markers(text: str):
    names = [n.strip() for n in text.split(",")]
    if len(names) != 3 or len(set(names)) != 3 or not all(names):
        raise argparse.ArgumentTypeError(f"expected three distinct marker names separated by commas (a rigid "
                                         f"cluster), got {text!r}")
    return names


def _cmd_simulate(args) -> int:
    from golf_env.club.catalog import load_club
    from golf_env.dynamics.model import ModelOptions
    from golf_env.impact import find_impact
    from golf_env.robots import get_motion
    from golf_env.simulate import simulate

    with ResultFolder(args.out, args.overwrite) as out:
        club = load_club(args.club)
        motion = get_motion(args.motion, club)
        hand = motion.handedness or club.head.handedness
        if hand != club.head.handedness:
            club = club.for_hand(hand)
            print(f"note: the {hand}-handed robot swings the mirror-image club {club.name}")
        opts = ModelOptions(n_modes=args.modes)
        result = simulate(club, motion, dt=args.dt, options=opts, full_history=True)
        report = find_impact(result).check_physical(f"club {args.club}, motion {args.motion}")
        report.to_json(out / "impact.json")
        result.save_npz(out / "swing.npz")
        result.save_csv(out / "swing.csv")
    print(f"club: {club.name}   motion: {motion.name}   dt = {args.dt * 1e3:g} ms   modes = {result.model.n_modes}")
    print(report.table())
    _wrote(args.out, "impact.json", "swing.npz", "swing.csv")
    return 0


def _cmd_frequency(args) -> int:
    from golf_env.club.catalog import load_club
    from golf_env.frequency import INCH, shaft_frequency

    club = load_club(args.club)
    if args.clamp_in * INCH >= club.shaft.length - 0.2:
        raise ConfigError(f"the clamp must leave at least 0.2 m of the {club.shaft.length / INCH:.1f} in shaft free, "
                          f"got {args.clamp_in:g} in", "command line", "--clamp-in")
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
    from golf_env.club.catalog import load_club
    from golf_env.constants import MPH
    from golf_env.impact import find_impact
    from golf_env.robots import list_profiles, load_profile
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
        print(f"{name:<15} {p.style:<14} {p.target_speed_mph:5.1f} mph     {v:7.3f} m/s ({v / MPH:6.2f} mph) "
              f"{rep['downswing_time_s']:8.3f} s {rep['attack_angle_deg']:6.2f} deg {rep['club_path_deg']:6.2f} deg "
              f"{rep['face_angle_deg']:6.2f} deg")
    return 0


def _cmd_mocap(args) -> int:
    import json

    import numpy as np

    from golf_env.club.catalog import load_club
    from golf_env.mocap import read_markers
    from golf_env.mocap.pipeline import compare, recover_swing
    from golf_env.motion.sampled import write_grip_csv

    grip, head = args.grip_markers, args.head_markers
    if set(grip) & set(head):
        raise ConfigError(f"marker(s) {sorted(set(grip) & set(head))} are named in both clusters", "command line",
                          "--head-markers")
    with ResultFolder(args.out, args.overwrite) as out:
        club = load_club(args.club)
        capture = read_markers(args.capture, vertical=args.vertical, upper=grip, lower=head)
        trial = (read_markers(args.calibration, vertical=args.vertical, upper=grip, lower=head)
                 if args.calibration else None)
        rec = recover_swing(capture, club, grip, head, calibration=trial, max_gap=args.max_gap_ms / 1000.0,
                            f_hi=args.f_hi, start=args.start)
        cmp = compare(rec, club)
        cmp["pipeline"] = {k: (v if not isinstance(v, tuple) else list(v)) for k, v in rec.log.items()}
        write_grip_csv(out / "grip.csv", rec.grip.kinematics(rec.grip.times))
        np.savetxt(out / "measured_head.csv", np.column_stack([rec.t, rec.face_center, rec.face_normal]),
                   delimiter=",", header="t,face_x,face_y,face_z,normal_x,normal_y,normal_z", comments="", fmt="%.8g")
        (out / "comparison.json").write_text(json.dumps(cmp, indent=2, default=float) + "\n")
    print(f"{args.capture}: {rec.log['swapped_frames_' + grip[0]] + rec.log['swapped_frames_' + head[0]]} swapped "
          f"frames fixed, {len(rec.log['gaps_patched'])} gaps patched, swing frames {rec.log['trim_frames']}, "
          f"calibration residuals {1e3 * rec.log['calibration']['grip_rms_m']:.2f} / "
          f"{1e3 * rec.log['calibration']['head_rms_m']:.2f} mm")
    meas, sim = cmp["measured"], cmp["simulated"]
    print(f"{'at impact':<22} {'measured':>10} {'simulated':>10}")
    for k in ("club_speed_mps", "face_angle_deg", "club_path_deg", "attack_angle_deg", "dynamic_loft_deg"):
        print(f"{k:<22} {meas[k]:10.3f} {sim[k]:10.3f}")
    print(f"RMS head-trajectory difference over the last 50 ms: {1e3 * cmp['rms_head_trajectory_last_50ms_m']:.1f} mm")
    _wrote(args.out, "grip.csv", "measured_head.csv", "comparison.json")
    return 0


def _cmd_validate(args) -> int:
    import json

    from golf_env.club.catalog import load_club
    from golf_env.robots import get_motion

    from golf_env.validation.compare import compare_swing, table
    from golf_env.validation.reference import available

    if not available():
        raise ConfigError("the beam-element reference needs the 'validation' extra: pip install golf_env[validation]",
                          "command line", "validate")
    with ResultFolder(args.out, args.overwrite) as out:
        results = []
        for club_name in args.clubs.split(","):
            club = load_club(club_name.strip())
            for motion_name in args.motions.split(","):
                motion = get_motion(motion_name.strip(), club)
                r = compare_swing(club, motion, n_elements=args.elements, dt=args.dt)
                results.append(r)
                m = r["metrics"]
                print(f"{club.name:<9} {motion.name:<14} speed {m['club_speed_mps']['difference']:+.3f} m/s  face "
                      f"{m['face_angle_deg']['difference']:+.3f}  loft {m['dynamic_loft_deg']['difference']:+.3f}  path "
                      f"{m['club_path_deg']['difference']:+.3f}  attack {m['attack_angle_deg']['difference']:+.3f} deg"
                      f"   {r['reference']['wall_s']:.1f} s vs {1e3 * r['reduced']['wall_s']:.2f} ms "
                      f"({r['speed_ratio']:.0f}x)")
        (out / "comparison.json").write_text(json.dumps(results, indent=2) + "\n")
        (out / "table.md").write_text(table(results))
    _wrote(args.out, "comparison.json", "table.md")
    return 0


def build_parser() -> argparse.ArgumentParser:
    from golf_env.simulate import DEFAULT_DT

    p = _Parser(prog="golf-env", description="Flexible golf-club simulator. Every failure prints one line "
                                             "'golf-env: error: ...' and exits with status 2.")
    p.add_argument("--debug", action="store_true", help="show the traceback of a failure")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    overwrite = "replace an existing result in --out (default: refuse)"
    s = sub.add_parser("simulate", help="simulate one swing and report impact",
                       description="Simulate one swing of a club on a grip motion; write impact.json, swing.npz "
                                   "and swing.csv to --out and print the impact report.")
    s.add_argument("--club", default="driver-S", help="catalogue name or club YAML (default: driver-S)")
    s.add_argument("--motion", default="default",
                   help="'default' (pendulum downswing), 'default-full' (with address and backswing), a robot "
                        "profile name or YAML (calibrated for the club), or a grip CSV")
    s.add_argument("--out", default="out/simulate", help="output folder (default: out/simulate)")
    s.add_argument("--overwrite", action="store_true", help=overwrite)
    s.add_argument("--dt", type=number(0.0, 1e-3, "s", lo_open=True), default=DEFAULT_DT,
                   help=f"RK4 step in s, at most 1e-3 (default {DEFAULT_DT})")
    s.add_argument("--modes", type=number(1, 40, "modes", integer=True), default=9,
                   help="retained modes of the club (default 9)")
    s.set_defaults(func=_cmd_simulate)
    f = sub.add_parser("frequency", help="virtual shaft-frequency test (cpm)",
                       description="Clamp the butt, hang a tip weight, report the first bending frequency in cpm.")
    f.add_argument("--club", default="driver-S", help="catalogue name or club YAML (default: driver-S)")
    f.add_argument("--clamp-in", type=number(0.0, 40.0, "in"), default=5.0,
                   help="butt clamp length in inches (default 5)")
    f.add_argument("--tip-mass-g", type=number(0.0, 2000.0, "g"), default=205.0,
                   help="tip weight in grams, 0-2000 (default 205)")
    f.set_defaults(func=_cmd_frequency)
    c = sub.add_parser("clubs", help="list the built-in clubs", description="List the built-in club catalogue.")
    c.set_defaults(func=_cmd_clubs)
    pr = sub.add_parser("profiles", help="list the robot profiles with target and calibrated speeds",
                        description="List the shipped robot profiles; calibrate each for the club and report the "
                                    "target and achieved face-centre speed, downswing time, attack, path and face.")
    pr.add_argument("--club", default="driver-S", help="catalogue name or club YAML (default: driver-S)")
    pr.set_defaults(func=_cmd_profiles)
    mc = sub.add_parser("mocap", help="recorded swing: markers -> grip motion, measured vs simulated head",
                        description="Run the paper's pipeline on a C3D or marker CSV (swaps, gaps, velocity-dependent "
                                    "filter, waggle trim, club calibration, lab -> world), write grip.csv and "
                                    "measured_head.csv, simulate the club on the recovered grip motion and compare.")
    mc.add_argument("capture", help="C3D or marker CSV of the swing")
    mc.add_argument("--grip-markers", required=True, type=_markers,
                    help="three grip-cluster marker names, comma-separated")
    mc.add_argument("--head-markers", required=True, type=_markers, help="three head marker names, comma-separated")
    mc.add_argument("--calibration", help="static calibration trial with BUTT, TIP, FACE_C, FACE_HEEL, FACE_TOP "
                                          "(default: the capture's own address frames)")
    mc.add_argument("--club", default="driver-S", help="catalogue name or club YAML (default: driver-S)")
    mc.add_argument("--vertical", default=None, choices=["x", "y", "z"],
                    help="lab vertical axis x|y|z (default: from the file or inferred); checked against the still club")
    mc.add_argument("--max-gap-ms", type=number(0.0, 100.0, "ms", lo_open=True), default=25.0,
                    help="longest gap patched (default 25 ms)")
    mc.add_argument("--f-hi", type=number(1.0, 100.0, "Hz"), default=20.0,
                    help="grip markers' top filter cut-off in Hz, reached in fast phases (default 20)")
    mc.add_argument("--start", choices=["address", "inflection"], default="address",
                    help="grip motion starts at the still address (default) or at the paper's takeaway inflection")
    mc.add_argument("--out", default="out/mocap", help="output folder (default: out/mocap)")
    mc.add_argument("--overwrite", action="store_true", help=overwrite)
    mc.set_defaults(func=_cmd_mocap)
    va = sub.add_parser("validate", help="the reduced model against geometrically exact beam elements (Exudyn)",
                        description="Run each club on each motion with the reduced model and with the beam-element "
                                    "reference (both undamped, from rest), after the same virtual frequency test; "
                                    "write comparison.json and table.md (the paper's Table 1 layout) to --out.")
    va.add_argument("--clubs", default="driver-S", help="comma-separated catalogue names or club YAMLs (default driver-S)")
    va.add_argument("--motions", default="default",
                    help="comma-separated motions that start at rest: 'default' or robot profiles (default: default)")
    va.add_argument("--elements", type=number(4, 64, "elements", integer=True), default=16,
                    help="beam elements of the reference (default 16)")
    va.add_argument("--dt", type=number(0.0, 1e-3, "s", lo_open=True), default=1e-4,
                    help="time step of the reference in s (default 1e-4)")
    va.add_argument("--out", default="out/validate", help="output folder (default: out/validate)")
    va.add_argument("--overwrite", action="store_true", help=overwrite)
    va.set_defaults(func=_cmd_validate)
    return p


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


def main(argv=None) -> int:
    """Run a command; every failure becomes one line on stderr and exit status 2 (see the module docstring)."""
    argv = sys.argv[1:] if argv is None else list(argv)
    debug = "--debug" in argv
    try:
        args = build_parser().parse_args(argv)
        return args.func(args)
    except BrokenPipeError:  # the reader of stdout went away (golf-env clubs | head): not a failure of ours
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
    except KeyboardInterrupt:
        print("golf-env: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # noqa: BLE001 - the one error path
        if debug:
            raise
        if isinstance(exc, GolfEnvError):
            msg = str(exc)
        elif isinstance(exc, OSError):
            msg = f"{exc.filename + ': ' if exc.filename else ''}{exc.strerror or exc}"
        elif isinstance(exc, MemoryError):
            msg = "out of memory (an input far larger than a golf swing?)"
        else:
            msg = f"internal error {type(exc).__name__}: {exc} (rerun with --debug for the traceback)"
        print(f"golf-env: error: {_one_line(msg)}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
