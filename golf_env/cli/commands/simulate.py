"""``golf-env simulate``: one swing of a club on a grip motion, its impact report and history."""

from __future__ import annotations

from golf_env.cli.common import inertia_option, number, output_options, wrote
from golf_env.files import ResultFolder


def add_parser(sub) -> None:
    """Add the command's parser to the subparsers ``sub``."""
    from golf_env.dynamics.integrator import DEFAULT_STEP, SCHEMES

    s = sub.add_parser("simulate", help="simulate one swing and report impact",
                       description="Simulate one swing of a club on a grip motion; write impact.json, swing.npz "
                                   "and swing.csv to --out and print the impact report.")
    s.add_argument("--club", default="driver-S", help="catalogue name or club YAML (default: driver-S)")
    s.add_argument("--motion", default="default",
                   help="'default' (pendulum downswing), 'default-full' (with address and backswing), a robot "
                        "profile name or YAML (calibrated for the club), or a grip CSV")
    output_options(s, "out/simulate")
    steps = ", ".join(f"{DEFAULT_STEP[k]:g} for {k}" for k in SCHEMES)
    s.add_argument("--dt", type=number(0.0, 3e-3, "s", lo_open=True), default=None,
                   help=f"integrator step in s, at most 3e-3 (default the integrator's: {steps}; classic RK4 is "
                        "unstable beyond ~1.5e-3)")
    s.add_argument("--integrator", choices=SCHEMES, default=SCHEMES[0],
                   help="exponential RK4, each mode's oscillator exact (etdrk4, default), or classic RK4 (rk4)")
    s.add_argument("--modes", type=number(1, 40, "modes", integer=True), default=9,
                   help="retained modes of the club (default 9)")
    inertia_option(s)
    s.set_defaults(func=run)


def run(args) -> int:
    from golf_env.club.catalog import load_club
    from golf_env.dynamics.integrator import DEFAULT_STEP
    from golf_env.dynamics.model import HEAD_MODELS, ModelOptions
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
        opts = ModelOptions(n_modes=args.modes, **HEAD_MODELS[args.inertia])
        dt = DEFAULT_STEP[args.integrator] if args.dt is None else args.dt
        result = simulate(club, motion, dt=dt, options=opts, full_history=True, integrator=args.integrator)
        report = find_impact(result).check_physical(f"club {args.club}, motion {args.motion}")
        report.to_json(out / "impact.json")
        result.save(out)
    print(f"club: {club.name}   motion: {motion.name}   dt = {dt * 1e3:g} ms ({args.integrator})   "
          f"modes = {result.model.n_modes}")
    print(report.table())
    wrote(args.out, "impact.json", "swing.npz", "swing.csv", "club.yaml")
    return 0
