"""Snapshot of every shipped result, to check that a refactor leaves them as they are.

    python benchmarks/snapshot.py --write before.json      # on the old code
    python benchmarks/snapshot.py --check before.json      # on the new code: prints the largest differences

Covers: the default swing on every catalogue club (report and the face-centre track), the full
swing, a miss, a left-handed robot, every robot profile calibrated on every catalogue club (the
calibration and its report), seeded repeat batches of two profiles, a jittered MotionBatch, a
poses-only grip CSV, and the shipped mocap capture's comparison. Numbers are compared with an
absolute tolerance (default 1e-9); the script prints the worst keys and exits 1 if any exceeds it.

Results that pass through a root solve or a finite difference are sensitive to round-off: the
calibrated profiles (a Brent solve on the drive scale) and the seeded repeats (whose jitter is
scaled by finite-difference speed sensitivities of a chaotic double pendulum). The old code itself
moves them by ~5e-9 when its calibrated scale is nudged by 10 ulp, so they are compared with
``--tol-sensitive`` (default 1e-7).
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
FULL: dict = {}


def _imports():
    """The public entry points, wherever the package keeps them (old and new layouts)."""
    from golf_env.club.catalog import get_club, list_clubs
    from golf_env.impact import find_impact, find_impacts
    from golf_env.simulate import simulate, simulate_batch

    try:
        from golf_env.robots import list_profiles, load_profile
    except ImportError:
        from golf_env.motion.profile import list_profiles, load_profile
    try:
        from golf_env.mocap import read_markers
        from golf_env.mocap.pipeline import compare, recover_swing
    except ImportError:
        from golf_env.mocap import read_markers
        from golf_env.mocap.pipeline import compare, recover_swing
    return dict(get_club=get_club, list_clubs=list_clubs, find_impact=find_impact, find_impacts=find_impacts,
                simulate=simulate,
                simulate_batch=simulate_batch, list_profiles=list_profiles, load_profile=load_profile,
                read_markers=read_markers, compare=compare, recover_swing=recover_swing)


def _flat(prefix, obj, out):
    if isinstance(obj, dict):
        for k, v in obj.items():
            _flat(f"{prefix}.{k}", v, out)
    elif isinstance(obj, (list, tuple, np.ndarray)):
        arr = np.asarray(obj, dtype=float).ravel()
        for i, v in enumerate(arr):
            out[f"{prefix}[{i}]"] = float(v)
    elif isinstance(obj, (bool, np.bool_)) or obj is None:
        out[prefix] = None if obj is None else bool(obj)
    elif isinstance(obj, (int, float, np.floating, np.integer)):
        out[prefix] = float(obj)
    else:
        out[prefix] = str(obj)


def _full_history() -> dict:
    """simulate's keyword for the whole motion (the old simulate always integrated all of it)."""
    import inspect

    from golf_env.simulate import simulate

    return {"full_history": True} if "full_history" in inspect.signature(simulate).parameters else {}


def snapshot(quick: bool = False) -> dict:
    from golf_env.motion import DefaultSwing, MotionBatch, SampledGripMotion, TranslatedGripMotion, write_grip_csv
    from golf_env.motion.robot import PendulumDrive, SwingRobot

    f = _imports()
    global FULL
    FULL = _full_history()
    out = {}
    clubs = f["list_clubs"]()
    for club in clubs:
        r = f["simulate"](club, DefaultSwing(club), **FULL)
        rep = f["find_impact"](r)
        _flat(f"default.{club.name}", rep.to_dict(), out)
        _flat(f"default.{club.name}.face_x", r.face_center[0][::25], out)
    r = f["simulate"]("driver-S", "default-full")
    _flat("default-full", f["find_impact"](r).to_dict(), out)
    miss = TranslatedGripMotion(DefaultSwing(), offset=(0.0, 0.0, 0.30))
    _flat("miss", f["find_impact"](f["simulate"](motion=miss)).to_dict(), out)
    club = f["get_club"]()
    left = SwingRobot(club.mirrored(), PendulumDrive(), path_deg=2.0, attack_deg=-1.0, face_roll_deg=1.5,
                      handedness="left")
    _flat("left", f["find_impact"](f["simulate"](club.mirrored(), left)).to_dict(), out)
    for c in (clubs[:1] + clubs[2:3]) if quick else clubs:
        for name in f["list_profiles"]():
            p = f["load_profile"](name)
            cal = p.calibrate(c)
            d = cal.to_dict()
            _flat(f"profile.{name}.{c.name}.cal", {k: v for k, v in d.items() if not isinstance(v, str)}, out)
            rep = f["find_impact"](f["simulate"](p.mounted(c), p.motion(c)))
            _flat(f"profile.{name}.{c.name}.report", rep.to_dict(), out)
    for name in ("tour-average", "golflabs-draw"):
        p = f["load_profile"](name)
        reps = f["find_impacts"](f["simulate_batch"](club, p.sample(40, seed=3, club=club)))
        for b, rep in enumerate(reps):
            _flat(f"repeats.{name}[{b}]", rep.to_dict(), out)
    rng = np.random.default_rng(1)
    n = 60
    mb = MotionBatch(DefaultSwing(), speed_scale=1 + 0.005 * rng.standard_normal(n),
                     time_shift=0.001 * rng.standard_normal(n), offset=0.002 * rng.standard_normal((n, 3)))
    for b, rep in enumerate(f["find_impacts"](f["simulate_batch"]("driver-S", mb))):
        _flat(f"batch[{b}]", rep.to_dict(), out)
    with tempfile.TemporaryDirectory() as tmp:
        write_grip_csv(Path(tmp) / "grip.csv", DefaultSwing().sample(0.002), derivatives=False)
        m = SampledGripMotion.from_csv(Path(tmp) / "grip.csv")
        _flat("csv", f["find_impact"](f["simulate"](motion=m)).to_dict(), out)
    data = ROOT / "examples" / "data"
    grip, head = ["GRIP1", "GRIP2", "GRIP3"], ["HEAD1", "HEAD2", "HEAD3"]
    cap = f["read_markers"](data / "synthetic_swing.c3d", upper=grip, lower=head)
    trial = f["read_markers"](data / "synthetic_calibration.c3d", upper=grip, lower=head)
    rec = f["recover_swing"](cap, club, grip, head, calibration=trial)
    _flat("mocap", f["compare"](rec, club), out)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--write", help="write the snapshot to this JSON file")
    g.add_argument("--check", help="compare with this JSON snapshot")
    ap.add_argument("--tol", type=float, default=1e-9, help="absolute tolerance (default 1e-9)")
    ap.add_argument("--tol-sensitive", type=float, default=1e-7,
                    help="tolerance of the round-off-sensitive groups (profile., repeats.; default 1e-7)")
    ap.add_argument("--quick", action="store_true", help="profiles on two clubs only")
    args = ap.parse_args()
    t0 = time.perf_counter()
    snap = snapshot(args.quick)
    print(f"{len(snap)} numbers in {time.perf_counter() - t0:.1f} s")
    if args.write:
        Path(args.write).write_text(json.dumps(snap, indent=0, sort_keys=True))
        print(f"wrote {args.write}")
        return 0
    ref = json.loads(Path(args.check).read_text())
    missing = sorted(set(ref) - set(snap))
    extra = sorted(set(snap) - set(ref))
    diffs = []
    for k in set(ref) & set(snap):
        a, b = ref[k], snap[k]
        if isinstance(a, float) and isinstance(b, float):
            d = abs(a - b) if np.isfinite(a) or np.isfinite(b) else 0.0
            diffs.append((d, k, a, b))
        elif a != b:
            diffs.append((float("inf"), k, a, b))
    diffs.sort(reverse=True)
    for d, k, a, b in diffs[:15]:
        print(f"  {d:10.3e}  {k}: {a} -> {b}")
    sensitive = ("profile.", "repeats.")
    bad = [x for x in diffs if x[0] > (args.tol_sensitive if x[1].startswith(sensitive) else args.tol)]
    direct = [x for x in diffs if not x[1].startswith(sensitive)]
    print(f"largest difference outside the sensitive groups: {direct[0][0]:.3e} ({direct[0][1]})" if direct else "")
    if args.quick:
        missing = [k for k in missing if not k.startswith("profile.")]
    print(f"{len(diffs)} compared, {len(bad)} beyond {args.tol:g} ({args.tol_sensitive:g} for {', '.join(sensitive)}); "
          f"missing {len(missing)}, new {len(extra)}")
    for k in missing[:10]:
        print(f"  missing: {k}")
    return 1 if bad or missing else 0


if __name__ == "__main__":
    sys.exit(main())
