"""``golf-env robot-test``: the virtual robot test (clubs x swing sources x repeats, launch and flight, report)."""

from __future__ import annotations

import argparse
import math
import shutil

from golf_env.cli.common import markers, names, number, output_options, wrote
from golf_env.errors import ConfigError
from golf_env.files import ResultFolder


#: the default campaign of ``golf-env robot-test`` (4 catalogue drivers x these profiles x 10 repeats)
DEFAULT_PROFILES = ("iron-byron", "tour-average", "amateur")


def _sweep(text: str):
    name, _, values = text.partition("=")
    try:
        vals = [float(v) for v in values.split(",") if v.strip()]
    except ValueError:
        vals = []
    if not name.strip() or not vals or not all(math.isfinite(v) for v in vals):
        raise argparse.ArgumentTypeError(f"expected NAME=V1,V2,... (ei_scale, cg_depth_mm or loft_deg), got {text!r}")
    return name.strip(), vals


#: the Dask address schemes --scheduler takes
SCHEDULER_SCHEMES = ("tcp", "tls", "ws", "wss", "ucx")


def _scheduler(text: str) -> str:
    """A Dask scheduler address SCHEME://HOST:PORT (argparse type: a bad one is one line naming it)."""
    from urllib.parse import urlsplit

    try:
        u = urlsplit(text)
        ok = u.scheme in SCHEDULER_SCHEMES and bool(u.hostname) and u.port is not None
    except ValueError:  # a port that is not a number
        ok = False
    if not ok:
        raise argparse.ArgumentTypeError(f"expected a Dask scheduler address {'|'.join(SCHEDULER_SCHEMES)}://HOST:PORT, "
                                         f"got {text!r}")
    return text


def _remove_store(store_path) -> None:
    """The campaign store and its WAL files."""
    for p in store_path.parent.glob(store_path.name + "*"):
        p.unlink(missing_ok=True)
    shutil.rmtree(store_path, ignore_errors=True)


def _recorded_sources(args, club_name: str, out) -> list:
    """The swing sources of ``--recorded``: 'golf-env mocap' result folders (or folders of them) as they
    are, and C3D / marker-CSV captures run through the pipeline (with ``--grip-markers``,
    ``--head-markers``, the first club) into OUT/recorded/NAME."""
    from pathlib import Path

    from golf_env.club.catalog import load_club
    from golf_env.evaluation.campaign import measurement, swing_source
    from golf_env.mocap.pipeline import process_capture, write_recording

    sources = []
    for item in args.recorded or []:
        p = Path(item)
        if p.is_dir():
            folders = [p] if (p / "grip.csv").is_file() else sorted(q.parent for q in p.glob("*/grip.csv"))
            if not folders:
                raise ConfigError("holds no recorded swing (a 'golf-env mocap' result folder has grip.csv and "
                                  "comparison.json)", item, "--recorded")
            for f in folders:
                src = swing_source(str(f), "--recorded")
                if measurement(src) is None:
                    raise ConfigError("has no comparison.json with the measured head; run 'golf-env mocap' on the "
                                      "capture, or pass the folder with --motions", str(f), "--recorded")
                sources.append(src)
        elif p.suffix.lower() in (".c3d", ".csv"):
            if not (args.grip_markers and args.head_markers) and not args.marker_set:
                raise ConfigError("a capture needs --grip-markers and --head-markers (its rigid clusters) or a "
                                  "--marker-set file that names them", item, "--recorded")
            if not p.is_file():
                raise ConfigError("no such file", item, "--recorded")
            folder = out / "recorded" / p.stem
            folder.mkdir(parents=True, exist_ok=False)
            rec, cmp = process_capture(p, load_club(club_name), args.grip_markers, args.head_markers, args.calibration,
                                       vertical=args.vertical, marker_set_path=args.marker_set)
            write_recording(folder, rec, cmp)
            sources.append(swing_source(str(folder), "--recorded"))
        else:
            raise ConfigError("expected a 'golf-env mocap' result folder, a folder of them, or a C3D / marker CSV",
                              item, "--recorded")
    return sources


def add_parser(sub) -> None:
    """Add the command's parser to the subparsers ``sub``."""
    rt = sub.add_parser("robot-test", help="virtual robot test: clubs x swing sources x repeats -> report",
                        description="Swing each club with each robot profile (repeats jittered by the profile's "
                                    "repeatability, seeded) and each recorded grip motion, launch and fly the ball, "
                                    "and write report.md, results.csv, results.json and plots to --out. Swings are "
                                    "committed to a store as they finish: an interrupted run resumes.")
    rt.add_argument("--clubs", type=names, default=None,
                    help="comma-separated catalogue names or club YAMLs (default: every catalogue club)")
    rt.add_argument("--profiles", type=names, default=None,
                    help=f"comma-separated robot profiles or profile YAMLs (default: {','.join(DEFAULT_PROFILES)}, "
                         "or none when --motions is given)")
    rt.add_argument("--motions", nargs="+", default=None, metavar="CSV_OR_DIR",
                    help="grip CSVs or 'golf-env mocap' result folders (each swung once per club)")
    rt.add_argument("--recorded", nargs="+", default=None, metavar="DIR_OR_C3D",
                    help="validation mode: recorded swings ('golf-env mocap' result folders, folders of them, or "
                         "captures with --grip-markers/--head-markers) simulated and set beside the measured head "
                         "(the paper's Table 2 layout)")
    rt.add_argument("--grip-markers", type=markers, default=None, help="grip-cluster markers of --recorded captures")
    rt.add_argument("--head-markers", type=markers, default=None, help="head markers of --recorded captures")
    rt.add_argument("--calibration", default=None, help="static calibration trial of --recorded captures")
    rt.add_argument("--marker-set", default=None, metavar="YAML",
                    help="marker-set file of --recorded captures (see golf-env mocap --help)")
    rt.add_argument("--vertical", default=None, choices=["x", "y", "z"], help="lab vertical of --recorded captures")
    rt.add_argument("--sweep", type=_sweep, action="append", default=None, metavar="NAME=V1,V2",
                    help="sweep a club parameter over values (repeatable): ei_scale (shaft bending stiffness "
                         "factor), cg_depth_mm (CG moved back from the face), loft_deg")
    rt.add_argument("--repeats", type=number(1, 100000, "repeats", integer=True), default=10,
                    help="swings per club and robot profile (default 10)")
    rt.add_argument("--seed", type=number(0, 2**32 - 1, "", integer=True), default=0,
                    help="campaign seed (default 0); every swing's own seed is in results.csv")
    rt.add_argument("--temperature-c", type=number(-40.0, 55.0, "deg C"), default=15.0,
                    help="air temperature in deg C (default 15)")
    rt.add_argument("--altitude-m", type=number(-500.0, 5000.0, "m"), default=0.0,
                    help="altitude above sea level in m (default 0)")
    rt.add_argument("--humidity-pct", type=number(0.0, 100.0, "%"), default=0.0,
                    help="relative humidity in %% (default 0, dry air)")
    rt.add_argument("--wind-mps", type=number(0.0, 30.0, "m/s"), default=0.0,
                    help="wind speed in m/s at 10 m above the ground (default 0, still air; a log profile "
                         "over the fairway below and above)")
    rt.add_argument("--wind-from-deg", type=number(-360.0, 360.0, "deg"), default=0.0,
                    help="where the wind blows from, clockwise from the target line seen from above: 0 a head "
                         "wind, 90 from the right, 180 a tail wind (default 0)")
    rt.add_argument("--processes", type=number(1, 256, "processes", integer=True), default=None,
                    help="local worker processes (default: one per core)")
    rt.add_argument("--workers", type=number(1, 256, "workers", integer=True), default=None,
                    help="run on a local Dask cluster of this many worker processes")
    rt.add_argument("--scheduler", type=_scheduler, default=None,
                    help="run on the Dask cluster at this address (tcp://HOST:PORT)")
    rt.add_argument("--scheduler-timeout", type=number(0.5, 600.0, "s"), default=8.0,
                    help="seconds to wait for the --scheduler to answer (default 8)")
    rt.add_argument("--policy", default=None, metavar="MODEL",
                    help="a trained stable-baselines3 model (agents/train.py's model.zip) as a swing source: one "
                         "seeded episode per repeat on each club, closed loop (needs --env; beside it by default: "
                         "the environment's own robot profile)")
    rt.add_argument("--env", default=None, metavar="ID",
                    help="the Gymnasium environment --policy swings in (golf_env/RobotSwing-v4 or SwingTuning-v2)")
    rt.add_argument("--no-plots", action="store_true", help="skip the plots")
    output_options(rt, "out/robot-test")
    rt.set_defaults(func=run)


def run(args) -> int:
    import time

    from golf_env.club.catalog import CATALOG
    from golf_env.evaluation.campaign import Campaign, Store, profile_source, run, swing_source
    from golf_env.ball.flight import Air
    from golf_env.evaluation.report import (comparisons, headline_table, markdown, recorded_comparison, summaries,
                                            write_csv, write_json)

    if (args.policy is None) != (args.env is None):
        raise ConfigError("--policy MODEL and --env ID go together (a trained policy and the environment it swings "
                          "in)", "command line", "--env" if args.policy else "--policy")
    if args.scheduler and args.workers:
        raise ConfigError("give either --scheduler (an existing Dask cluster) or --workers (a local one)",
                          "command line", "--workers")
    t_start = time.perf_counter()
    folder = ResultFolder(args.out, args.overwrite)
    with folder as out:
        given = args.motions or args.recorded
        default = list(DEFAULT_PROFILES)
        if args.policy:  # beside the policy: the scripted profile its environment drives
            from golf_env.envs.rollout import env_profile

            default = [env_profile(args.env)]
        profiles = args.profiles if args.profiles is not None else ([] if given else default)
        clubs = args.clubs or list(CATALOG)
        sources = [profile_source(p) for p in profiles] + [swing_source(m) for m in args.motions or []]
        if args.policy:
            from golf_env.evaluation.campaign import policy_source

            sources.append(policy_source(args.policy, args.env))
        sources += _recorded_sources(args, clubs[0], out)
        campaign = Campaign(clubs=clubs, sources=sources,
                            repeats=args.repeats, seed=args.seed, sweep=dict(args.sweep or []),
                            air=Air(temperature_c=args.temperature_c, altitude_m=args.altitude_m,
                                    humidity_pct=args.humidity_pct, wind_mps=args.wind_mps,
                                    wind_from_deg=args.wind_from_deg))
        store_path = folder.path.absolute().parent / f".{folder.path.name}.campaign-{campaign.key()}.sqlite"
        existed = store_path.exists()
        try:
            store = Store(store_path, campaign)
        except BaseException:
            if not existed:  # no store to resume from is left behind
                _remove_store(store_path)
            raise
        try:
            pending = store.pending()
            done = campaign.n_swings - sum(len(t) for t in pending)
            if done:
                print(f"resuming: {done} of {campaign.n_swings} swings are in {store_path.name}")
            timing = run(campaign, store, workers=args.processes, scheduler=args.scheduler, dask_workers=args.workers,
                         scheduler_timeout=args.scheduler_timeout)
            timing["swings_per_s"] = timing["ran"] / timing["seconds"] if timing["ran"] else float("nan")
            rows = store.rows()
            summ, comp = summaries(rows, campaign), comparisons(rows, campaign)
            recorded = recorded_comparison(rows, campaign)
            write_csv(rows, out / "results.csv")
            plots = []
            if not args.no_plots:
                from golf_env.evaluation.plots import draw_all

                plots = draw_all(rows, summ, campaign, out)
            timing["total_seconds"] = time.perf_counter() - t_start
            write_json(rows, campaign, summ, comp, timing, out / "results.json", recorded)
            (out / "report.md").write_text(markdown(campaign, summ, comp, timing, plots, recorded))
            store.copy_to(out / "campaign.sqlite")
        except BaseException:
            kept = campaign.n_swings - sum(len(t) for t in store.pending())
            store.close()
            if not kept:  # failed before any swing: no store to resume from is left behind
                _remove_store(store_path)
            raise
        store.close()
    _remove_store(store_path)  # the result holds it now
    print(headline_table(summ, campaign))
    print(f"{timing['swings']} swings, {timing['ran']} simulated with launch and flight in {timing['seconds']:.2f} s "
          f"(calibrations and worker start-up included); {time.perf_counter() - t_start:.1f} s in all")
    names = ["report.md", "results.csv", "results.json", "campaign.sqlite"] + [p for p, _ in plots]
    if args.recorded and (folder.path / "recorded").is_dir():
        names.append("recorded/")
    wrote(args.out, *names)
    return 0
