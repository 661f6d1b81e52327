"""Recorded swings from captures as they really come (issue 22), on synthetic captures whose truth is
known: 360 Hz, mm, Y up, a small grip triad 0.31-0.36 m down the shaft and 20 mm off its axis, a
capture trimmed to the swing (28 ms before the takeaway), the head markers lost 117 ms after impact
for 92 ms and the grip's 190 ms after for 31 ms, no ball marker, no trial, no marker set, a strike.

Each test asserts a measured quantity against the known truth with the tolerance the issue sets."""

import json
import subprocess
import sys

import numpy as np
import pytest

from golf_env.club.catalog import get_club
from golf_env.errors import ConfigError
from golf_env.impact import find_impact
from golf_env.mocap.club_frame import MarkerSetSpec
from golf_env.mocap.pipeline import (WINDOW_AFTER_STRIKE, compare, find_strike, process_capture, recover_swing)
from golf_env.mocap.synthetic import (AS_IT_COMES, GRIP, HEAD, HEAD_MARKERS_H, capture_file, lab_frame,
                                      marker_set_text, offset_triad, synthetic_capture)
from golf_env.simulate import simulate

pytest.importorskip("ezc3d")
LAB = lab_frame(25.0, (1.0, -2.0, 0.3))
KEYS = ("club_speed_mps", "face_angle_deg", "club_path_deg", "attack_angle_deg", "dynamic_loft_deg")
RATE = 360.0
AS_IT_COMES = {**AS_IT_COMES, "lab": LAB}


def _capture(tmp_path, name="capture.c3d", **kw):
    path = tmp_path / name
    return capture_file(path, get_club(), **{**AS_IT_COMES, **kw}), path


@pytest.fixture(scope="module")
def as_it_comes(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("capture")
    cap, path = _capture(tmp)
    rec, cmp = process_capture(path, get_club(), GRIP, HEAD)
    return cap, path, rec, cmp


def test_the_window_ends_after_the_strike_and_what_follows_is_trimmed_and_reported(as_it_comes):
    cap, _, rec, cmp = as_it_comes
    log = cmp["pipeline"]
    strike = log["strike"]
    assert strike["how"] == "deceleration"
    assert strike["time_s"] == pytest.approx(cap.t_impact, abs=0.2e-3)  # a fraction of the 2.8 ms frame
    end = log["trimmed_after"]
    assert 0.09 <= end["time_s"] - strike["time_s"] <= WINDOW_AFTER_STRIKE + 1 / RATE  # before the head is lost
    assert sorted(end["markers_with_gaps_after"]) == sorted(GRIP + HEAD)
    assert rec.t[-1] == pytest.approx(end["time_s"])


def test_a_gap_inside_the_window_still_fails_naming_the_marker_its_frames_and_the_limit(tmp_path):
    cap, path = _capture(tmp_path, late_gap=[("GRIP3", -0.06, 0.03)])
    first, last = next((a, b) for m, a, b in cap.gaps if m == "GRIP3" and b - a > 9)
    with pytest.raises(ConfigError, match=rf"field 'GRIP3': marker 'GRIP3' is missing in frames {first}-{last} "
                                          r"\(31 ms\), longer than the 25 ms that can be patched"):
        process_capture(path, get_club(), GRIP, HEAD)


@pytest.mark.parametrize("noise, tol_ms", [(0.0, 0.03), (0.5, 0.2)])
def test_the_strike_instant_is_read_to_a_fraction_of_a_frame(noise, tol_ms):
    """The synthetic head loses 30 % of its speed at the known club's strike instant; read from the
    distance travelled before and after, within tol (the frame is 2.8 ms)."""
    for seed in range(3 if noise else 1):
        cap = synthetic_capture(get_club(), rate=RATE, strike=0.3, noise_mm=noise, seed=seed)
        s = find_strike(cap.captured, HEAD)
        assert s.how == "deceleration" and s.time_s == pytest.approx(cap.t_impact, abs=tol_ms * 1e-3), seed
        assert cap.captured.t[s.frame] <= s.time_s < cap.captured.t[s.frame + 1]


def test_without_a_still_address_the_swing_starts_at_the_first_frames_and_says_what_it_costs(as_it_comes):
    """The capture starts 28 ms before the takeaway: the grip motion starts at its first frame, the
    club in quasi-static equilibrium there. comparison.json says so, and what starting 20 ms later would
    change; the truth's own cost (the known motion from that frame against the whole known swing, which
    had its still address) is as small as the club is slow there."""
    cap, _, rec, cmp = as_it_comes
    st = cmp["start"]
    assert st["method"] == "first frames" and st["time_s"] == pytest.approx(0.0)
    assert "quasi-static" in st["state"] and st["butt_speed_mps"] < 0.3
    moved = st["change_if_started_20ms_later"]
    assert set(moved) == set(KEYS) and all(np.isfinite(v) for v in moved.values())
    assert abs(moved["club_speed_mps"]) < 0.3
    truth = find_impact(cap.result)
    from_first = find_impact(simulate(get_club(), cap.known_over(rec.grip)))
    assert from_first["club_speed_mps"] == pytest.approx(truth["club_speed_mps"], abs=0.15)
    assert from_first["face_angle_deg"] == pytest.approx(truth["face_angle_deg"], abs=0.3)


def test_the_capture_alone_calibrates_and_lists_each_assumption_with_its_sensitivity(as_it_comes):
    _, _, rec, cmp = as_it_comes
    cal = cmp["calibration"]
    assert cal["method"] == "capture"
    text = " ".join(cal["assumptions"])
    for phrase in ("spec lie", "square to the target line", "stance line", "grip cluster's centroid",
                   "level, along the shaft, with the head cluster's centroid", "centred strike"):
        assert phrase in text, phrase
    assert set(cal["sensitivity_per_deg"]) == {"lie", "face", "lean"}
    assert set(cal["sensitivity_per_mm"]) == {"grip_offset_y", "grip_offset_z", "tip_along_shaft"}
    for block in list(cal["sensitivity_per_deg"].values()) + list(cal["sensitivity_per_mm"].values()):
        assert set(block) == {f"{s}.{k}" for s in ("simulated", "measured") for k in KEYS}
        assert all(np.isfinite(v) for v in block.values())
    # a degree of face error at address (or of the target line) turns the path by most of a degree (the
    # frame turns; the club's placement against its markers turns with it)
    assert 0.6 < abs(cal["sensitivity_per_deg"]["face"]["measured.club_path_deg"]) < 1.2
    assert "the ball where the face centre met it" in cmp["pipeline"]["world"]["origin"]


def test_the_stance_line_gives_the_target_line_and_the_cluster_line_misses_it(tmp_path):
    """With the feet square to the target line their markers give X within 0.3 deg; without foot
    markers, X square to the head-to-grip cluster line misses by the crown cluster's offset (degrees),
    which the path then carries: the reason the assumption is listed."""
    club = get_club()
    cap = synthetic_capture(club, **{**AS_IT_COMES, "noise_mm": 0.0})
    rec = recover_swing(cap.captured, club, GRIP, HEAD)
    yaw = np.degrees(np.arctan2(rec.R_LW[0, 1], rec.R_LW[0, 0])) - 25.0
    assert abs(yaw) < 0.3
    bare = synthetic_capture(club, **{**AS_IT_COMES, "noise_mm": 0.0, "body_markers": False})
    rec = recover_swing(bare.captured, club, GRIP, HEAD)
    yaw = np.degrees(np.arctan2(rec.R_LW[0, 1], rec.R_LW[0, 0])) - 25.0
    assert 2.0 < abs(yaw) < 10.0
    assert "head-to-grip cluster line" in " ".join(rec.log["calibration_route"]["assumptions"])


@pytest.mark.parametrize("change", ["lie", "grip_offset"])
def test_the_reported_sensitivity_predicts_the_error_an_assumption_makes(tmp_path, change):
    """Make one assumption false by a known amount (the club 2 deg more upright at address than its
    spec lie; the grip cluster 10 mm further off the shaft axis): the capture-alone calibration errs by
    what its sensitivity per degree or mm predicts."""
    club = get_club()
    base_kw = dict(noise_mm=0.0)
    if change == "lie":
        made_kw, amount, name = dict(lie_error_deg=2.0), 2.0, "lie"
    else:
        made_kw, amount, name = dict(triad=offset_triad(offset=0.030)), 10.0, "grip_offset"
    out = {}
    for label, kw in (("base", base_kw), ("made", {**base_kw, **made_kw})):
        cap, path = _capture(tmp_path, f"{label}.c3d", **kw)
        rec, cmp = process_capture(path, club, GRIP, HEAD)
        ref = find_impact(simulate(club, cap.known_over(rec.grip)))
        out[label] = ({k: cmp["simulated"][k] - ref[k] for k in KEYS}, cmp["calibration"])
    cal = out["base"][1]
    for k in KEYS:
        made = out["made"][0][k] - out["base"][0][k]
        if name == "lie":
            predicted = -amount * cal["sensitivity_per_deg"]["lie"]["simulated." + k]
        else:  # offset_triad's azimuth 60 deg from y_C toward z_C
            s = cal["sensitivity_per_mm"]
            predicted = -amount * (np.cos(np.radians(60)) * s["grip_offset_y"]["simulated." + k]
                                   + np.sin(np.radians(60)) * s["grip_offset_z"]["simulated." + k])
        # the offset is a pure placement error: linear; the lie tilts the whole swing (second order too)
        rel, floor = (0.2, 0.03) if name == "grip_offset" else (0.6, 0.06)
        assert abs(made - predicted) <= rel * abs(predicted) + floor, (k, made, predicted)


@pytest.fixture(scope="module")
def head_reads():
    """The measured head at impact against the truth on synthetic captures with a strike (360 Hz, the
    small triad, a marker-set file so that only the read is tested), 0.25 mm noise, five seeds."""
    club = get_club()
    tri = offset_triad()
    spec = MarkerSetSpec(dict(zip(GRIP, tri)), dict(zip(HEAD, HEAD_MARKERS_H)), "<marker set>")
    errs = []
    for seed in range(5):
        cap = synthetic_capture(club, rate=RATE, strike=0.3, triad=tri, seed=seed, noise_mm=0.25,
                                noise_bound_mm=0.5)
        meas = recover_swing(cap.captured, club, GRIP, HEAD, marker_set=spec).measured_impact()
        truth = find_impact(cap.result)
        errs.append([meas["club_speed_mps"] / truth["club_speed_mps"] - 1.0]
                    + [meas[k] - truth[k] for k in ("face_angle_deg", "club_path_deg")])
    return np.array(errs)


def test_the_measured_head_at_impact_is_true_to_half_a_percent_and_three_tenths_of_a_degree(head_reads):
    assert np.abs(head_reads[:, 0]).max() < 0.005
    assert np.abs(head_reads[:, 1]).max() < 0.3
    assert np.abs(head_reads[:, 2]).max() < 0.3


def test_the_measured_head_is_read_from_pre_impact_samples_only():
    """Whatever the head markers do after the strike's contact (here: thrown 5 cm away in every frame),
    the measured head at impact does not move."""
    club = get_club()
    cap = synthetic_capture(club, rate=RATE, strike=0.3, noise_mm=0.3)
    rec = recover_swing(cap.captured, club, GRIP, HEAD)
    a = rec.measured_impact()
    centroid, R, f, n = rec.head_pose
    after = rec.t > rec.contact_time
    rec.head_pose = (centroid + 0.05 * after[:, None], R, f, n)
    b = rec.measured_impact()
    assert all(a[k] == b[k] for k in KEYS)


def test_a_small_off_axis_triad_meets_the_grip_pose_targets():
    """The issue's second capture (360 Hz, 0.5 mm noise, the triad 40-56 mm apart 20 mm off the axis,
    gaps, a swap, a waggle, a strike; its marker-set file): over the downswing the butt within 2 mm RMS
    and the orientation within 0.5 deg RMS; the grip's angular speed at impact within 1 %."""
    club = get_club()
    tri = offset_triad()
    sides = sorted(np.linalg.norm(tri[a] - tri[b]) for a, b in ((0, 1), (0, 2), (1, 2)))
    assert sides == pytest.approx([0.040, 0.048, 0.056])
    assert np.linalg.norm(tri.mean(axis=0)[1:]) == pytest.approx(0.020)
    spec = MarkerSetSpec(dict(zip(GRIP, tri)), dict(zip(HEAD, HEAD_MARKERS_H)), "<marker set>")
    for seed in (0, 1):
        cap = synthetic_capture(club, rate=RATE, strike=0.3, triad=tri, seed=seed, lab=LAB)
        rec = recover_swing(cap.captured, club, GRIP, HEAD, marker_set=spec)
        butt, ang = cap.pose_errors(rec.grip, (cap.t_top, cap.t_impact))
        assert butt < 2e-3 and ang < 0.5, (seed, butt, ang)
        w, _ = cap.grip_speed_errors(rec.grip, cap.t_impact)
        assert abs(w) < 0.01, (seed, w)


def test_the_marker_set_text_places_a_given_triad():
    from golf_env.mocap.club_frame import load_marker_set

    tri = offset_triad()
    import tempfile
    from pathlib import Path

    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "m.yaml"
        p.write_text(marker_set_text(triad=tri))
        spec = load_marker_set(p)
    assert np.allclose([spec.grip[m] for m in GRIP], tri, atol=1e-6)


def _run(*args, cwd):
    return subprocess.run([sys.executable, "-m", "golf_env.cli", "mocap", *args], cwd=cwd, capture_output=True, text=True,
                          timeout=600)


def test_the_command_line_takes_the_capture_as_it_comes_with_no_warning(as_it_comes, tmp_path):
    """'golf-env mocap' with the marker names only: one summary, no warning or traceback on stderr;
    --list names the clusters and suggests that command; a refusal is one line naming file, marker and
    frames."""
    _, path, _, _ = as_it_comes
    r = _run(str(path), "--list", cwd=tmp_path)
    assert r.returncode == 0 and r.stderr == "", r.stderr
    assert "suggested:" in r.stdout and "--grip-markers GRIP1,GRIP2,GRIP3 --head-markers HEAD1,HEAD2,HEAD3" in r.stdout
    assert "capture alone" in r.stdout
    r = _run(str(path), "--grip-markers", "GRIP1,GRIP2,GRIP3", "--head-markers", "HEAD1,HEAD2,HEAD3",
             "--out", str(tmp_path / "m"), cwd=tmp_path)
    assert r.returncode == 0 and r.stderr == "", r.stderr
    assert "calibration: capture" in r.stdout and "start: first frames" in r.stdout
    assert "from the head's deceleration" in r.stdout
    cmp = json.loads((tmp_path / "m" / "comparison.json").read_text())
    assert cmp["calibration"]["method"] == "capture"
    cap, bad = _capture(tmp_path, "gap.c3d", late_gap=[("HEAD2", -0.05, 0.04)])
    r = _run(str(bad), "--grip-markers", "GRIP1,GRIP2,GRIP3", "--head-markers", "HEAD1,HEAD2,HEAD3", "--out",
             str(tmp_path / "g"), cwd=tmp_path)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1
    assert "gap.c3d" in r.stderr and "HEAD2" in r.stderr and "frames" in r.stderr and "Traceback" not in r.stderr


def test_the_robot_test_takes_the_capture_with_the_marker_names_only(as_it_comes, tmp_path):
    from golf_env.cli import main

    _, path, _, _ = as_it_comes
    out = tmp_path / "rt"
    assert main(["robot-test", "--clubs", "driver-S", "--recorded", str(path), "--grip-markers", "GRIP1,GRIP2,GRIP3",
                 "--head-markers", "HEAD1,HEAD2,HEAD3", "--out", str(out)]) == 0
    doc = json.loads((out / "results.json").read_text())
    cmp = doc["recorded_vs_measured"][path.stem]
    meas = json.loads((out / "recorded" / path.stem / "comparison.json").read_text())
    assert meas["calibration"]["method"] == "capture"
    assert cmp is not None


def test_the_capture_alone_measured_head_is_true_to_the_strike(as_it_comes):
    """Through the capture-alone calibration (no ball, trial or marker set; 0.5 mm noise) the measured
    head at impact keeps its speed within 0.3 m/s of the truth: its read needs the face centre's place
    on the head only to a few cm. Its path carries the target line's and the placement's errors (the
    assumptions' sensitivities), within 1.5 deg here."""
    cap, _, rec, cmp = as_it_comes
    truth = find_impact(cap.result)
    assert cmp["measured"]["club_speed_mps"] == pytest.approx(truth["club_speed_mps"], abs=0.3)
    assert abs(cmp["measured"]["club_path_deg"] - truth["club_path_deg"]) < 1.5
    again = compare(rec, get_club())
    assert again["simulated"] == cmp["simulated"] and again["measured"] == cmp["measured"]
