"""Hostile input never crashes, hangs, or passes as a result (DESIGN section 7, the Reliability issue).

Every case below feeds one bad input (a file of ``tests/data/hostile/``, written by its
``generate.py``, or a bad command line) to the ``golf-env`` command. All cases run in one worker
process under a 2 GiB address-space limit (``tests/hostile_worker.py``); each must exit with status
2 and print exactly one line ``golf-env: error: ...`` that names the file (or option) and the field,
with no traceback and no "internal error", leave no output folder (nor a temporary one) behind,
and finish within 10 s.
"""

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

TESTS = Path(__file__).resolve().parent
HOSTILE = TESTS / "data" / "hostile"
EXAMPLES = TESTS.parent / "examples" / "data"

SIM = ["simulate", "--out", "{OUT}"]
MOCAP = ["mocap", "--grip-markers", "GRIP1,GRIP2,GRIP3", "--head-markers", "HEAD1,HEAD2,HEAD3", "--out", "{OUT}",
         "--calibration", "{EX}/synthetic_calibration.c3d"]

#: (id, command line, substrings the one error line must hold: the file or option, then the field or cause)
CASES = [
    # club YAML: unreadable, hostile YAML, every kind of bad field
    ("club-binary", SIM + ["--club", "{H}/club-binary.yaml"], ["club-binary.yaml", "UTF-8"]),
    ("club-utf16", SIM + ["--club", "{H}/club-utf16.yaml"], ["club-utf16.yaml", "not a text file"]),
    ("club-empty", SIM + ["--club", "{H}/club-empty.yaml"], ["club-empty.yaml", "empty"]),
    ("club-list", SIM + ["--club", "{H}/club-list.yaml"], ["club-list.yaml", "mapping"]),
    ("club-syntax", SIM + ["--club", "{H}/club-syntax.yaml"], ["club-syntax.yaml", "not valid YAML", "line"]),
    ("club-alias-bomb", SIM + ["--club", "{H}/club-alias-bomb.yaml"], ["club-alias-bomb.yaml", "aliases"]),
    ("club-deep", SIM + ["--club", "{H}/club-deep.yaml"], ["club-deep.yaml", "nested deeper"]),
    ("club-duplicate-key", SIM + ["--club", "{H}/club-duplicate-key.yaml"],
     ["club-duplicate-key.yaml", "'length' is given twice", "line"]),
    ("club-length-negative", SIM + ["--club", "{H}/club-length-negative.yaml"], ["club-length-negative", "shaft.length"]),
    ("club-length-huge", SIM + ["--club", "{H}/club-length-huge.yaml"], ["club-length-huge", "shaft.length"]),
    ("club-length-text", SIM + ["--club", "{H}/club-length-text.yaml"], ["club-length-text", "shaft.length", "number"]),
    ("club-length-nan", SIM + ["--club", "{H}/club-length-nan.yaml"], ["club-length-nan", "shaft.length", "finite"]),
    ("club-clamp-beyond-tip", SIM + ["--club", "{H}/club-clamp-beyond-tip.yaml"], ["clamp-beyond-tip", "shaft.clamp"]),
    ("club-EI-negative", SIM + ["--club", "{H}/club-EI-negative.yaml"], ["club-EI-negative", "shaft.EI", "positive"]),
    ("club-EI-limp", SIM + ["--club", "{H}/club-EI-limp.yaml"], ["club-EI-limp", "shaft.EI", "range"]),
    ("club-EI-inf", SIM + ["--club", "{H}/club-EI-inf.yaml"], ["club-EI-inf", "shaft.EI", "finite"]),
    ("club-EI-poly-too-long", SIM + ["--club", "{H}/club-EI-poly-too-long.yaml"], ["poly-too-long", "shaft.EI", "poly"]),
    ("club-EI-table-unsorted", SIM + ["--club", "{H}/club-EI-table-unsorted.yaml"], ["table-unsorted", "shaft.EI"]),
    ("club-GJ-zero", SIM + ["--club", "{H}/club-GJ-zero.yaml"], ["club-GJ-zero", "shaft.GJ"]),
    ("club-EA-tiny", SIM + ["--club", "{H}/club-EA-tiny.yaml"], ["club-EA-tiny", "shaft.EA", "range"]),
    ("club-mass-per-length-dict", SIM + ["--club", "{H}/club-mass-per-length-dict.yaml"],
     ["mass-per-length-dict", "shaft.mass_per_length"]),
    ("club-damping-above-one", SIM + ["--club", "{H}/club-damping-above-one.yaml"], ["damping", "shaft.damping_ratio"]),
    ("club-head-mass-huge", SIM + ["--club", "{H}/club-head-mass-huge.yaml"], ["head-mass-huge", "head.mass"]),
    ("club-head-mass-zero", SIM + ["--club", "{H}/club-head-mass-zero.yaml"], ["head-mass-zero", "head.mass"]),
    ("club-head-mass-negative", SIM + ["--club", "{H}/club-head-mass-negative.yaml"], ["mass-negative", "head.mass"]),
    ("club-cg-far", SIM + ["--club", "{H}/club-cg-far.yaml"], ["club-cg-far", "head.cg"]),
    ("club-face-center-far", SIM + ["--club", "{H}/club-face-center-far.yaml"], ["face-center-far", "head.face_center"]),
    ("club-inertia-not-positive", SIM + ["--club", "{H}/club-inertia-not-positive.yaml"],
     ["inertia-not-positive", "head.inertia", "positive definite"]),
    ("club-inertia-shape", SIM + ["--club", "{H}/club-inertia-shape.yaml"], ["inertia-shape", "head.inertia", "shape"]),
    ("club-inertia-huge", SIM + ["--club", "{H}/club-inertia-huge.yaml"], ["inertia-huge", "head.inertia"]),
    ("club-loft-200", SIM + ["--club", "{H}/club-loft-200.yaml"], ["club-loft-200", "head.loft_deg"]),
    ("club-lie-zero", SIM + ["--club", "{H}/club-lie-zero.yaml"], ["club-lie-zero", "head.lie_deg"]),
    ("club-handedness-up", SIM + ["--club", "{H}/club-handedness-up.yaml"], ["handedness-up", "head.handedness"]),
    ("club-name-list", SIM + ["--club", "{H}/club-name-list.yaml"], ["club-name-list", "field 'name'", "text"]),
    ("club-unknown-field", SIM + ["--club", "{H}/club-unknown-field.yaml"], ["unknown-field", "stiffness"]),
    ("club-mixed-keys", SIM + ["--club", "{H}/club-mixed-keys.yaml"], ["club-mixed-keys", "unknown field"]),
    ("club-missing-head", SIM + ["--club", "{H}/club-missing-head.yaml"], ["club-missing-head", "field 'head'"]),
    ("club-unknown-name", SIM + ["--club", "driver-Q"], ["driver-Q", "catalogue"]),
    ("club-file-missing", SIM + ["--club", "{H}/no-such-club.yaml"], ["no-such-club.yaml", "not found"]),
    # grip CSV: unreadable, malformed, and plausible-looking files in the wrong units
    ("grip-binary", SIM + ["--motion", "{H}/grip-binary.csv"], ["grip-binary.csv", "UTF-8"]),
    ("grip-utf16", SIM + ["--motion", "{H}/grip-utf16.csv"], ["grip-utf16.csv", "not a text file"]),
    ("grip-empty", SIM + ["--motion", "{H}/grip-empty.csv"], ["grip-empty.csv", "empty"]),
    ("grip-header-only", SIM + ["--motion", "{H}/grip-header-only.csv"], ["grip-header-only.csv", "field 't'"]),
    ("grip-one-row", SIM + ["--motion", "{H}/grip-one-row.csv"], ["grip-one-row.csv", "field 't'"]),
    ("grip-duplicate-column", SIM + ["--motion", "{H}/grip-duplicate-column.csv"],
     ["grip-duplicate-column.csv", "header", "more than once"]),
    ("grip-missing-column", SIM + ["--motion", "{H}/grip-missing-column.csv"], ["grip-missing-column.csv", "phi"]),
    ("grip-unknown-column", SIM + ["--motion", "{H}/grip-unknown-column.csv"], ["grip-unknown-column.csv", "speed"]),
    ("grip-nan", SIM + ["--motion", "{H}/grip-nan.csv"], ["grip-nan.csv", "field 'x'", "non-finite"]),
    ("grip-text-cell", SIM + ["--motion", "{H}/grip-text-cell.csv"], ["grip-text-cell.csv", "field 'x'", "fast"]),
    ("grip-ragged-row", SIM + ["--motion", "{H}/grip-ragged-row.csv"], ["grip-ragged-row.csv", "row 12"]),
    ("grip-time-backwards", SIM + ["--motion", "{H}/grip-time-backwards.csv"], ["grip-time-backwards.csv", "field 't'"]),
    ("grip-times-in-ms", SIM + ["--motion", "{H}/grip-times-in-ms.csv"], ["grip-times-in-ms.csv", "field 't'",
                                                                           "milliseconds"]),
    ("grip-times-divided-by-1000", SIM + ["--motion", "{H}/grip-times-divided-by-1000.csv"],
     ["grip-times-divided-by-1000.csv", "field 't'", "seconds"]),
    ("grip-times-1e4-too-long", SIM + ["--motion", "{H}/grip-times-1e4-too-long.csv"],
     ["grip-times-1e4-too-long.csv", "field 't'", "seconds"]),
    ("grip-positions-in-mm", SIM + ["--motion", "{H}/grip-positions-in-mm.csv"],
     ["grip-positions-in-mm.csv", "field 'x,y,z'", "metres"]),
    ("grip-angles-in-degrees", SIM + ["--motion", "{H}/grip-angles-in-degrees.csv"],
     ["grip-angles-in-degrees.csv", "field 'psi,theta,phi'", "degrees"]),
    ("grip-file-missing", SIM + ["--motion", "{H}/no-such-grip.csv"], ["no-such-grip.csv", "not found"]),
    ("grip-rows-over-limit", SIM + ["--motion", "{TMP}/huge-grip.csv"], ["huge-grip.csv", "rows"]),
    # robot profiles
    ("profile-20mph", SIM + ["--motion", "{H}/profile-20mph.yaml"], ["profile-20mph.yaml", "target.club_speed_mph",
                                                                     "does not reach the ball"]),
    ("profile-zero-speed", SIM + ["--motion", "{H}/profile-zero-speed.yaml"], ["zero-speed", "target.club_speed_mph"]),
    ("profile-1000mph", SIM + ["--motion", "{H}/profile-1000mph.yaml"], ["profile-1000mph", "target.club_speed_mph"]),
    ("profile-path-90deg", SIM + ["--motion", "{H}/profile-path-90deg.yaml"], ["path-90deg", "setup.path_deg"]),
    ("profile-speed-twice", SIM + ["--motion", "{H}/profile-speed-twice.yaml"],
     ["profile-speed-twice.yaml", "target.club_speed_mps", "not both"]),
    ("profile-brake-ratio-negative", SIM + ["--motion", "{H}/profile-brake-ratio-negative.yaml"],
     ["brake-ratio-negative", "brake_ratio"]),
    ("profile-strike-tolerance-negative", SIM + ["--motion", "{H}/profile-strike-tolerance-negative.yaml"],
     ["strike-tolerance-negative", "target.strike_tolerance_m"]),
    ("profile-style-unknown", SIM + ["--motion", "{H}/profile-style-unknown.yaml"], ["style-unknown", "robot.style"]),
    ("profile-name-mapping", SIM + ["--motion", "{H}/profile-name-mapping.yaml"], ["name-mapping", "field 'name'"]),
    ("profile-keyframes-short", SIM + ["--motion", "{H}/profile-keyframes-short.yaml"],
     ["keyframes-short", "robot.programmed.t_s"]),
    ("profile-alias-bomb", SIM + ["--motion", "{H}/profile-alias-bomb.yaml"], ["profile-alias-bomb", "aliases"]),
    ("profile-binary", SIM + ["--motion", "{H}/profile-binary.yaml"], ["profile-binary.yaml", "UTF-8"]),
    ("profile-unknown-name", SIM + ["--motion", "iron-bryon"], ["iron-bryon", "profile"]),
    # numbers on the command line
    ("dt-zero", SIM + ["--dt", "0"], ["--dt", "(0, 0.003]"]),
    ("dt-negative", SIM + ["--dt", "-1"], ["--dt", "(0, 0.003]"]),
    ("dt-nan", SIM + ["--dt", "nan"], ["--dt", "'nan'"]),
    ("dt-inf", SIM + ["--dt", "inf"], ["--dt", "'inf'"]),
    ("dt-huge", SIM + ["--dt", "1"], ["--dt", "'1'"]),
    ("dt-text", SIM + ["--dt", "small"], ["--dt", "'small'"]),
    ("dt-tiny-too-many-steps", SIM + ["--dt", "1e-9"], ["field 'dt'", "steps"]),
    ("modes-zero", SIM + ["--modes", "0"], ["--modes", "integer"]),
    ("modes-negative", SIM + ["--modes", "-3"], ["--modes", "integer"]),
    ("modes-huge", SIM + ["--modes", "1000"], ["--modes", "integer"]),
    ("modes-fraction", SIM + ["--modes", "2.5"], ["--modes", "integer"]),
    ("modes-more-than-the-model", SIM + ["--modes", "30"], ["n_modes", "30"]),
    ("modes-too-many-for-the-step", SIM + ["--modes", "12", "--integrator", "rk4", "--dt", "1e-3"],
     ["driver-S: field 'dt'", "classic RK4 is unstable", "expected dt <"]),
    ("integrator-unknown", SIM + ["--integrator", "euler"], ["--integrator", "'euler'"]),
    ("clamp-100in", ["frequency", "--clamp-in", "100"], ["--clamp-in", "100"]),
    ("clamp-negative", ["frequency", "--clamp-in", "-1"], ["--clamp-in", "-1"]),
    ("clamp-nan", ["frequency", "--clamp-in", "nan"], ["--clamp-in", "nan"]),
    ("clamp-beyond-shaft", ["frequency", "--clamp-in", "40"], ["--clamp-in", "free"]),
    ("tip-mass-negative", ["frequency", "--tip-mass-g", "-5"], ["--tip-mass-g", "-5"]),
    ("tip-mass-nan", ["frequency", "--tip-mass-g", "nan"], ["--tip-mass-g", "nan"]),
    ("tip-mass-huge", ["frequency", "--tip-mass-g", "1e9"], ["--tip-mass-g", "1e9"]),
    ("validate-elements-zero", ["validate", "--elements", "0", "--out", "{OUT}"], ["--elements", "integer"]),
    ("validate-unknown-club", ["validate", "--clubs", "driver-S,driver-Q", "--out", "{OUT}"], ["driver-Q", "catalogue"]),
    ("validate-moving-start", ["validate", "--motions", "{H}/grip-positions-in-mm.csv", "--out", "{OUT}"],
     ["grip-positions-in-mm.csv", "metres"]),
    ("inertia-unknown", SIM + ["--inertia", "third-order"], ["--inertia", "third-order", "exact"]),
    ("unknown-option", SIM + ["--speed", "fast"], ["unrecognized arguments", "--speed"]),
    ("unknown-command", ["swing"], ["invalid choice", "swing"]),
    # output folders: checked before any work
    ("out-empty-name", ["simulate", "--out", ""], ["--out", "empty name"]),
    ("out-current-folder", ["simulate", "--out", "."], ["--out", "current or parent"]),
    ("out-is-a-file", ["simulate", "--out", "{H}/generate.py"], ["generate.py", "--out", "not a folder"]),
    ("out-holds-a-result", ["simulate", "--out", "{USED}"], ["used-result", "--out", "--overwrite"]),
    ("out-under-a-file", ["simulate", "--out", "{H}/generate.py/sub"], ["generate.py", "--out"]),
    # marker captures
    ("markers-binary-c3d", MOCAP + ["{H}/markers-binary.c3d"], ["markers-binary.c3d", "C3D"]),
    ("markers-empty-c3d", MOCAP + ["{H}/markers-empty.c3d"], ["markers-empty.c3d", "empty"]),
    ("markers-truncated-c3d", MOCAP + ["{H}/markers-truncated.c3d"], ["markers-truncated.c3d", "frames"]),
    ("markers-binary-csv", MOCAP + ["{H}/markers-binary.csv"], ["markers-binary.csv", "UTF-8"]),
    ("markers-header-only", MOCAP + ["{H}/markers-header-only.csv"], ["markers-header-only.csv", "frames"]),
    ("markers-two-rows", MOCAP + ["{H}/markers-two-rows.csv"], ["markers-two-rows.csv", "frames"]),
    ("markers-units-unknown", MOCAP + ["{H}/markers-units-unknown.csv"], ["markers-units-unknown.csv", "units"]),
    ("markers-vertical-wrong-in-file", MOCAP + ["{H}/markers-vertical-wrong.csv"],
     ["markers-vertical-wrong.csv", "field 'vertical'", "'# vertical:' line"]),
    ("markers-vertical-wrong-on-command-line", MOCAP + ["{EX}/synthetic_swing.c3d", "--vertical", "x"],
     ["synthetic_swing.c3d", "field 'vertical'", "--vertical"]),
    ("markers-vertical-contradicts-file", MOCAP + ["{EX}/synthetic_swing.csv", "--vertical", "z"],
     ["synthetic_swing.csv", "field 'vertical'", "contradicts"]),
    ("markers-mm-labelled-cm", MOCAP + ["{H}/markers-mm-labelled-cm.csv"],
     ["markers-mm-labelled-cm.csv", "field 'units'", "10 times too large"]),
    ("markers-mm-labelled-m", MOCAP + ["{H}/markers-mm-labelled-m.csv"],
     ["markers-mm-labelled-m.csv", "field 'units'", "1000 times too large"]),
    ("markers-times-in-ms", MOCAP + ["{H}/markers-times-in-ms.csv"],
     ["markers-times-in-ms.csv", "field 't'", "milliseconds"]),
    ("markers-vertical-horizontal-axis", MOCAP + ["{EX}/synthetic_swing.c3d", "--vertical", "y"],
     ["synthetic_swing.c3d", "field 'vertical'", "vertical = y"]),
    ("markers-cut-before-impact", MOCAP + ["{H}/markers-cut-before-impact.csv"],
     ["markers-cut-before-impact.csv", "head markers", "cut before impact"]),
    ("markers-name-missing", ["mocap", "--grip-markers", "GRIP1,GRIP2,WRIST", "--head-markers", "HEAD1,HEAD2,HEAD3",
                              "--out", "{OUT}", "{EX}/synthetic_swing.c3d"], ["synthetic_swing.c3d", "WRIST"]),
    ("markers-four-in-a-cluster", ["mocap", "--grip-markers", "GRIP1,GRIP2,GRIP3,HEAD1", "--head-markers",
                                   "HEAD1,HEAD2,HEAD3", "--out", "{OUT}", "{EX}/synthetic_swing.c3d"],
     ["--grip-markers", "three"]),
    ("markers-in-both-clusters", ["mocap", "--grip-markers", "GRIP1,GRIP2,HEAD1", "--head-markers",
                                  "HEAD1,HEAD2,HEAD3", "--out", "{OUT}", "{EX}/synthetic_swing.c3d"],
     ["--head-markers", "HEAD1", "both"]),
    ("markers-file-missing", MOCAP + ["{H}/no-such-capture.c3d"], ["no-such-capture.c3d", "not found"]),
    ("markers-unknown-type", MOCAP + ["{H}/generate.py"], ["generate.py", ".py"]),
]


def _expand(arg, subs):
    for k, v in subs.items():
        arg = arg.replace("{" + k + "}", str(v))
    return arg


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("hostile")
    used = tmp / "used-result"
    used.mkdir()
    (used / "impact.json").write_text('{"impact": true}\n')
    with open(tmp / "huge-grip.csv", "w") as fh:  # more rows than MAX_SAMPLES: made here, not committed
        from golf_env.files import MAX_SAMPLES

        fh.write("t,x,y,z,psi,theta,phi\n")
        fh.writelines(f"{i * 1e-5:.5f},0,0,1,0,1,0\n" for i in range(MAX_SAMPLES + 1))
    cases = []
    for cid, argv, _ in CASES:
        out = tmp / "out" / cid
        subs = {"H": HOSTILE, "EX": EXAMPLES, "TMP": tmp, "OUT": out, "USED": used}
        argv = [_expand(a, subs) for a in argv]
        target = next((argv[i + 1] for i, a in enumerate(argv[:-1]) if a == "--out"), None)
        cases.append({"id": cid, "argv": argv, "out": target})
    (tmp / "cases.json").write_text(json.dumps(cases))
    sys.path.insert(0, str(TESTS))
    from hostile_worker import folder_state

    before = {c["id"]: folder_state(c["out"]) for c in cases}
    r = subprocess.run([sys.executable, str(TESTS / "hostile_worker.py"), str(tmp / "cases.json"),
                        str(tmp / "results.json")], capture_output=True, text=True, timeout=1800)
    assert r.returncode == 0, r.stderr[-3000:]
    res = json.loads((tmp / "results.json").read_text())
    for cid, (state, siblings) in before.items():
        res[cid]["before"] = [state, siblings]
    yield res
    shutil.rmtree(tmp, ignore_errors=True)


def test_the_corpus_is_large_and_every_file_is_used():
    """At least 60 hostile inputs, and every file of tests/data/hostile appears in a case."""
    assert len(CASES) >= 60
    named = " ".join(" ".join(argv) for _, argv, _ in CASES)
    files = [p.name for p in HOSTILE.iterdir() if p.suffix in (".yaml", ".csv", ".c3d")]
    assert len(files) >= 60
    assert [f for f in files if f not in named] == []


@pytest.mark.parametrize("cid,argv,must", CASES, ids=[c[0] for c in CASES])
def test_hostile_input_fails_with_one_clear_line(results, cid, argv, must):
    r = results[cid]
    lines = r["stderr"].strip().splitlines()
    assert r["rc"] == 2, r
    assert len(lines) == 1 and lines[0].startswith("golf-env: error: "), r["stderr"]
    msg = lines[0]
    assert "Traceback" not in msg and "internal error" not in msg, msg
    for token in must:
        assert token in msg, f"{token!r} not in: {msg}"
    assert r["seconds"] < 10.0, r  # a hang guard: every refusal comes before any long work
    # the target is as it was (absent: no output folder left behind; a previous result or a file stays),
    # and no temporary folder is left beside it
    assert [r["out"], r["siblings"]] == r["before"], r
    assert r["siblings"] == [], r
