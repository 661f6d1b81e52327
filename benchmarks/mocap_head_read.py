"""How true the recorded-swing pipeline reads the head and the grip of captures as they really come (a
study, not a test; issue 22).

    python benchmarks/mocap_head_read.py [--seeds 8] [--rates 360,500] [--noise-mm 0.25,0.5]

For each capture rate and marker noise, synthetic captures with a strike (the head markers lose 30 %
of their speed at the known club's strike instant) and the issue's small grip triad (40-56 mm sides,
20 mm off the shaft axis, 0.31-0.36 m down it) go through ``recover_swing`` with their marker-set file,
and the pipeline's reads are set against the truth:

- the strike's contact instant (``find_strike``), ms;
- the measured head at impact (``RecoveredSwing.measured_impact``: the turning-frame read of the
  head cluster's pre-impact poses) against the known club's: speed %, face, path, attack, loft deg;
  beside it, for comparison, a cubic fitted straight to the face centre's last 14 ms (the pipeline's
  read before issue 22, here on unfiltered markers at the same instant);
- the grip over the downswing (butt RMS mm, orientation RMS deg) and at impact (angular speed and
  butt speed, %).

Prints the RMS and the largest error over the seeds.
"""

import argparse

import numpy as np

from golf_env.club.catalog import get_club
from golf_env.impact import face_metrics, find_impact
from golf_env.mocap.club_frame import MarkerSetSpec
from golf_env.mocap.pipeline import pre_impact_fit, recover_swing
from golf_env.mocap.synthetic import GRIP, HEAD, HEAD_MARKERS_H, lab_frame, offset_triad, synthetic_capture

KEYS = ("face_angle_deg", "club_path_deg", "attack_angle_deg", "dynamic_loft_deg")
COLUMNS = ["contact ms", "speed %", "face", "path", "attack", "loft", "direct speed %", "direct face",
           "direct path", "butt mm", "orient deg", "grip w %", "butt v %"]


def errors(club, rate, noise, seed):
    tri = offset_triad()
    spec = MarkerSetSpec(dict(zip(GRIP, tri)), dict(zip(HEAD, HEAD_MARKERS_H)), "<marker set>")
    cap = synthetic_capture(club, rate=rate, strike=0.3, triad=tri, seed=seed, noise_mm=noise,
                            noise_bound_mm=2 * noise, lab=lab_frame(25.0, (1.0, -2.0, 0.3)))
    rec = recover_swing(cap.captured, club, GRIP, HEAD, marker_set=spec)
    truth = find_impact(cap.result)
    meas = rec.measured_impact()
    centroid, R, f, n_H = rec.head_pose
    fc = centroid + np.einsum("nij,j->ni", R, f)
    _, v = pre_impact_fit(rec.t, fc, rec.contact_time)
    n, _ = pre_impact_fit(rec.t, np.einsum("nij,j->ni", R, n_H), rec.contact_time, degree=2)
    direct = face_metrics(n / np.linalg.norm(n), v)
    butt, ang = cap.pose_errors(rec.grip, (cap.t_top, cap.t_impact))
    w, vb = cap.grip_speed_errors(rec.grip, cap.t_impact)
    pct = lambda a: 100 * (a["club_speed_mps"] / truth["club_speed_mps"] - 1)  # noqa: E731
    return np.array([1e3 * (rec.contact_time - cap.t_impact), pct(meas)] + [meas[k] - truth[k] for k in KEYS]
                    + [pct(direct), direct["face_angle_deg"] - truth["face_angle_deg"],
                       direct["club_path_deg"] - truth["club_path_deg"], 1e3 * butt, ang, 100 * w, 100 * vb])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", type=int, default=8)
    ap.add_argument("--rates", default="360,500", help="capture rates (Hz), comma-separated")
    ap.add_argument("--noise-mm", default="0.25,0.5", help="marker noise RMS (mm), comma-separated")
    args = ap.parse_args()
    club = get_club()
    print(f"{args.seeds} seeds each; errors against the truth (RMS / largest):")
    print(f"{'rate':>5} {'noise':>6}  " + "".join(f"{c:>16}" for c in COLUMNS))
    for rate in (float(r) for r in args.rates.split(",")):
        for noise in (float(x) for x in args.noise_mm.split(",")):
            E = np.array([errors(club, rate, noise, s) for s in range(args.seeds)])
            rms, top = np.sqrt(np.mean(E**2, axis=0)), np.abs(E).max(axis=0)
            print(f"{rate:5.0f} {noise:6.2f}  " + "".join(f"{a:7.3f} / {b:6.3f}" for a, b in zip(rms, top)), flush=True)


if __name__ == "__main__":
    main()
