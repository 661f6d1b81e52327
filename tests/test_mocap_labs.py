"""Recorded swings as labs share them (issue 9): no calibration trial and no calibration markers, 34
body markers with their own long gaps, a gap in the follow-through, Y-up in mm. A marker-set file
recovers the known grip motion to the pipeline's targets; the address calibration's reported
sensitivity bounds the error a 2 deg lie error at address makes; --list finds the clusters."""

import json

import numpy as np
import pytest

from golf_env.club.catalog import get_club
from golf_env.errors import ConfigError
from golf_env.impact import find_impact
from golf_env.mocap.pipeline import process_capture
from golf_env.mocap.synthetic import GRIP, HEAD, LAB_STYLE, capture_file, lab_frame, marker_set_text
from golf_env.simulate import simulate

pytest.importorskip("ezc3d")
LAB = lab_frame(25.0, (1.0, -2.0, 0.3))
KEYS = ("club_speed_mps", "face_angle_deg", "club_path_deg", "attack_angle_deg", "dynamic_loft_deg")


def _capture(tmp_path, name="lab.c3d", **kw):
    path = tmp_path / name
    return capture_file(path, get_club(), lab=LAB, **{**LAB_STYLE, **kw}), path


@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("lab")
    cap, path = _capture(tmp)
    ms = tmp / "markers.yaml"
    ms.write_text(marker_set_text(LAB_STYLE["triad_s"]))
    return cap, path, ms


def test_a_marker_set_file_recovers_the_known_grip_motion(lab):
    cap, path, ms = lab
    club = get_club()
    assert len(cap.captured.labels) == 42 and not any(m in cap.captured.labels for m in ("BUTT", "TIP", "FACE_C"))
    rec, cmp = process_capture(path, club, None, None, marker_set_path=ms)  # the file names the clusters
    assert cmp["calibration"]["method"] == "marker-set" and cmp["calibration"]["residuals"]["grip_rms_m"] < 1e-3
    butt_rms, ang_rms = cap.pose_errors(rec.grip)
    assert butt_rms < 2e-3 and ang_rms < 1.0
    ref = find_impact(simulate(club, cap.known_over(rec.grip)))
    known = cap.motion.kinematics(np.array([ref["time_s"]]))
    got_w = rec.grip.kinematics(np.array([ref["time_s"] - cap.motion.t_start]))
    assert np.linalg.norm(got_w.omega) == pytest.approx(np.linalg.norm(known.omega), rel=0.01)
    sim = cmp["simulated"]
    assert sim["club_speed_mps"] == pytest.approx(ref["club_speed_mps"], abs=0.3)
    for k in KEYS[1:]:
        assert sim[k] == pytest.approx(ref[k], abs=0.3), k
    # the follow-through gap is trimmed with the rest of the follow-through, and reported
    trimmed = cmp["pipeline"]["trimmed_after"]
    assert trimmed["markers_with_gaps_after"] == ["HEAD2"]
    gap_start = next(a for m, a, _ in cap.gaps if m == "HEAD2" and a > trimmed["frame"])
    assert gap_start > trimmed["frame"]


def test_the_same_gap_before_impact_fails_naming_the_marker_frames_and_limit(tmp_path, lab):
    _, _, ms = lab
    cap, path = _capture(tmp_path, "early.c3d", late_gap=("HEAD2", -0.1, 0.035))
    first, last = next((a, b) for m, a, b in cap.gaps if m == "HEAD2" and b - a > 15)
    with pytest.raises(ConfigError, match=rf"HEAD2.*missing in frames {first}-{last} \(36 ms\), longer than the 25 ms"):
        process_capture(path, get_club(), None, None, marker_set_path=ms)


@pytest.mark.parametrize("lie", [2.0, -2.0])
def test_the_address_calibrations_sensitivity_bounds_a_lie_error(tmp_path, lie):
    """The club stands 2 deg off its spec lie at address: the address calibration (which assumes the
    spec lie) errs, and its reported sensitivity per degree of lie predicts that error."""
    club = get_club()
    errs = {}
    for name, tilt in (("base", 0.0), ("tilted", lie)):
        cap, path = _capture(tmp_path, f"{name}.c3d", lie_error_deg=tilt)
        rec, cmp = process_capture(path, club, GRIP, HEAD)
        assert cmp["calibration"]["method"] == "address"
        ref = find_impact(simulate(club, cap.known_over(rec.grip)))
        errs[name] = {k: cmp["simulated"][k] - ref[k] for k in KEYS}
        sens = cmp["calibration"]["sensitivity_per_deg"]["lie"]
    assert "the face is square to the target line" in cmp["calibration"]["assumptions"]
    for k in KEYS:
        made = errs["tilted"][k] - errs["base"][k]  # what the lie error adds to the other assumptions' error
        predicted = -lie * sens["simulated." + k]  # the calibration assumed the club 2 deg flatter than it was
        assert abs(made) <= 1.5 * abs(predicted) + 0.06, (k, made, predicted)
        assert abs(errs["tilted"][k]) <= 2.0 * abs(sens["simulated." + k]) + abs(errs["base"][k]) + 0.06, k
    assert abs(sens["simulated.club_path_deg"]) > 0.1  # the lie error matters to the path: not a vacuous bound


def test_list_prints_labels_rate_units_coverage_and_the_rigid_clusters(capsys):
    from pathlib import Path

    from golf_env.cli import main

    data = Path(__file__).resolve().parents[1] / "examples" / "data"
    assert main(["mocap", str(data / "lab_swing.c3d"), "--list", "--vertical", "y"]) == 0
    out = capsys.readouterr().out
    assert "42 markers, 500 Hz" in out and "units mm" in out
    assert "GRIP1,GRIP2,GRIP3" in out and "-> --grip-markers" in out
    assert "HEAD1,HEAD2,HEAD3" in out and "-> --head-markers" in out
    assert "LWRA" in out and "LWRA," not in out  # a skin marker: listed, in no rigid cluster
    assert main(["mocap", str(data / "synthetic_swing.c3d"), "--list"]) == 0
    out = capsys.readouterr().out
    assert "HEAD1,HEAD2,HEAD3" in out and "-> --head-markers" in out


def test_mocap_command_with_a_marker_set_and_by_its_address(tmp_path, capsys):
    from pathlib import Path

    from golf_env.cli import main

    data = Path(__file__).resolve().parents[1] / "examples" / "data"
    assert main(["mocap", str(data / "lab_swing.c3d"), "--marker-set", str(data / "lab_markers.yaml"), "--out",
                 str(tmp_path / "ms")]) == 0
    cmp = json.loads((tmp_path / "ms" / "comparison.json").read_text())
    assert cmp["calibration"]["method"] == "marker-set" and "trimmed after it: gaps in HEAD2" in capsys.readouterr().out
    assert main(["mocap", str(data / "lab_swing.c3d"), "--grip-markers", "GRIP1,GRIP2,GRIP3", "--head-markers",
                 "HEAD1,HEAD2,HEAD3", "--out", str(tmp_path / "ad")]) == 0
    cmp = json.loads((tmp_path / "ad" / "comparison.json").read_text())
    assert cmp["calibration"]["method"] == "address" and set(cmp["calibration"]["sensitivity_per_deg"]) == {"lie", "face"}
    assert "per deg of lie / face error at address" in capsys.readouterr().out
    # refused clearly: no clusters named, two routes at once, a marker set naming other markers
    assert main(["mocap", str(data / "lab_swing.c3d"), "--out", str(tmp_path / "x")]) == 2
    assert "--list" in capsys.readouterr().err
    assert main(["mocap", str(data / "lab_swing.c3d"), "--marker-set", str(data / "lab_markers.yaml"), "--address",
                 "spec", "--out", str(tmp_path / "x")]) == 2
    assert "one calibration route" in capsys.readouterr().err
    bad = tmp_path / "bad.yaml"
    bad.write_text("units: mm\ngrip:\n  A: [1, 2, 3]\n  B: [1, 2, 4]\n  C: [1, 5, 3]\nhead:\n  HEAD1: [0, 0, 0]\n"
                   "  HEAD2: [1, 0, 0]\n  HEAD3: [0, 1, 0]\n")
    assert main(["mocap", str(data / "lab_swing.c3d"), "--marker-set", str(bad), "--out", str(tmp_path / "x")]) == 2
    assert "marker 'A' not found" in capsys.readouterr().err
