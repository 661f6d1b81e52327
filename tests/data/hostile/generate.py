"""Write the hostile-input corpus of ``tests/test_hostile.py`` into this folder (deterministic).

    python tests/data/hostile/generate.py

Each file is a valid input with one defect (the file name says which): club YAMLs, grip CSVs, robot
profiles and marker captures, made from the catalogue club, the default swing, a shipped profile and
the shipped synthetic capture of ``examples/data``.
"""

import copy
from pathlib import Path

import numpy as np
import yaml

from golf_env.club.catalog import get_club
from golf_env.motion import DefaultSwing, write_grip_csv

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[2]


def dump(name, data):
    (HERE / name).write_text(yaml.safe_dump(data, sort_keys=False))


def alias_bomb() -> str:
    """1 KB of YAML whose nested aliases expand to 9^10 (3.5e9) strings ("billion laughs")."""
    lines = ["a: &a [x, x, x, x, x, x, x, x, x]"]
    for prev, c in zip("abcdefghi", "bcdefghij"):
        lines.append(f"{c}: &{c} [" + ", ".join([f"*{prev}"] * 9) + "]")
    return "\n".join(lines) + "\nname: *j\n"


def clubs():
    base = get_club("driver-S").to_dict()

    def club(name, section=None, field=None, value=None, edit=None):
        d = copy.deepcopy(base)
        if edit is not None:
            edit(d)
        elif section is None:
            d[field] = value
        else:
            d[section][field] = value
        dump(f"club-{name}.yaml", d)

    (HERE / "club-binary.yaml").write_bytes(bytes(np.random.default_rng(1).integers(0, 256, 2000, dtype=np.uint8)))
    (HERE / "club-utf16.yaml").write_bytes(yaml.safe_dump(base).encode("utf-16"))
    (HERE / "club-empty.yaml").write_text("")
    (HERE / "club-list.yaml").write_text("- shaft\n- head\n")
    (HERE / "club-syntax.yaml").write_text("name: broken\nshaft: [1.143, 0.18\nhead: {mass: 0.2\n")
    (HERE / "club-alias-bomb.yaml").write_text(alias_bomb())
    (HERE / "club-deep.yaml").write_text("name: " + "[" * 200 + "]" * 200 + "\n")
    # a duplicated key: YAML keeps the last silently; a club file must give each field once
    text = yaml.safe_dump(base, sort_keys=False)
    (HERE / "club-duplicate-key.yaml").write_text(text.replace("  length:", "  length: 2.0\n  length:", 1))
    club("length-negative", "shaft", "length", -1.143)
    club("length-huge", "shaft", "length", 1e300)
    club("length-text", "shaft", "length", "long")
    club("length-nan", "shaft", "length", float("nan"))
    club("clamp-beyond-tip", "shaft", "clamp", 2.0)
    club("EI-negative", "shaft", "EI", {"table": [[0.0, 60.0], [0.6, 20.0], [1.143, -5.0]]})
    club("EI-limp", "shaft", "EI", 1e-3)
    club("EI-inf", "shaft", "EI", float("inf"))
    club("EI-poly-too-long", "shaft", "EI", {"poly": [1.0] * 10})
    club("EI-table-unsorted", "shaft", "EI", {"table": [[1.143, 20.0], [0.0, 60.0]]})
    club("GJ-zero", "shaft", "GJ", 0.0)
    club("EA-tiny", "shaft", "EA", 1e-3)
    club("mass-per-length-dict", "shaft", "mass_per_length", {"foo": 1})
    club("damping-above-one", "shaft", "damping_ratio", 1.5)
    club("head-mass-huge", "head", "mass", 1e6)
    club("head-mass-negative", "head", "mass", -0.2)
    club("head-mass-zero", "head", "mass", 0.0)
    club("cg-far", "head", "cg", [3.0, 0.0, 0.0])
    club("face-center-far", "head", "face_center", [0.0, -3.0, 0.0])
    club("inertia-not-positive", "head", "inertia", [[1e-4, 0, 0], [0, -2e-4, 0], [0, 0, 3e-4]])
    club("inertia-shape", "head", "inertia", [1e-4, 2e-4, 3e-4])
    club("inertia-huge", "head", "inertia", [[10.0, 0, 0], [0, 10.0, 0], [0, 0, 10.0]])
    club("loft-200", "head", "loft_deg", 200.0)
    club("lie-zero", "head", "lie_deg", 0.0)
    club("handedness-up", "head", "handedness", "up")
    club("name-list", None, "name", ["a", "b"])
    club("unknown-field", "shaft", "stiffness", 3)
    club("mixed-keys", None, 1, "one")

    def no_head(d):
        del d["head"]

    club("missing-head", edit=no_head)


def grips():
    kin = DefaultSwing().sample(0.004)
    base = HERE / "_grip.csv"
    write_grip_csv(base, kin, derivatives=False)
    lines = base.read_text().splitlines()
    base.unlink()
    header, rows = lines[0].split(","), [r.split(",") for r in lines[1:]]

    def grip(name, header=header, rows=rows):
        (HERE / f"grip-{name}.csv").write_text("\n".join([",".join(header)] + [",".join(r) for r in rows]) + "\n")

    def scaled(cols, k):
        idx = [header.index(c) for c in cols]
        return [[f"{float(v) * k:.10g}" if j in idx else v for j, v in enumerate(r)] for r in rows]

    (HERE / "grip-binary.csv").write_bytes(bytes(np.random.default_rng(2).integers(0, 256, 3000, dtype=np.uint8)))
    (HERE / "grip-utf16.csv").write_bytes("\n".join(lines).encode("utf-16"))
    (HERE / "grip-empty.csv").write_text("")
    grip("header-only", rows=[])
    grip("one-row", rows=rows[:1])
    grip("duplicate-column", header=header + ["x"], rows=[r + [f"{float(r[1]) + 0.3:.10g}"] for r in rows])
    grip("missing-column", header=header[:-1], rows=[r[:-1] for r in rows])
    grip("unknown-column", header=header + ["speed"], rows=[r + ["1.0"] for r in rows])
    grip("nan", rows=rows[:40] + [[rows[40][0], "nan"] + rows[40][2:]] + rows[41:])
    grip("text-cell", rows=rows[:10] + [[rows[10][0], "fast"] + rows[10][2:]] + rows[11:])
    grip("ragged-row", rows=rows[:10] + [rows[10][:4]] + rows[11:])
    grip("time-backwards", rows=rows[:20] + [rows[21], rows[20]] + rows[22:])
    grip("times-in-ms", rows=scaled(["t"], 1e3))
    grip("times-divided-by-1000", rows=scaled(["t"], 1e-3))
    grip("times-1e4-too-long", rows=scaled(["t"], 1e4))
    grip("positions-in-mm", rows=scaled(["x", "y", "z"], 1e3))
    grip("angles-in-degrees", rows=scaled(["psi", "theta", "phi"], 180.0 / np.pi))


def profiles():
    base = yaml.safe_load((ROOT / "robot_profiles" / "iron-byron.yaml").read_text())
    prog = yaml.safe_load((ROOT / "robot_profiles" / "usga-ods.yaml").read_text())

    def prof(name, edit, src=base):
        d = copy.deepcopy(src)
        edit(d)
        dump(f"profile-{name}.yaml", d)

    def setter(*keys, value):
        def edit(d):
            x = d
            for k in keys[:-1]:
                x = x.setdefault(k, {})
            x[keys[-1]] = value
        return edit

    prof("20mph", setter("target", "club_speed_mph", value=20.0))
    prof("zero-speed", setter("target", "club_speed_mph", value=0.0))
    prof("1000mph", setter("target", "club_speed_mph", value=1000.0))
    prof("path-90deg", setter("setup", "path_deg", value=90.0))
    prof("speed-twice", setter("target", "club_speed_mps", value=10.0))
    prof("brake-ratio-negative", setter("robot", "passive_wrist", "brake_ratio", value=-0.5))
    prof("strike-tolerance-negative", setter("target", "strike_tolerance_m", value=-0.01))
    prof("style-unknown", setter("robot", "style", value="telekinetic"))
    prof("name-mapping", setter("name", value={"first": "iron"}))
    prof("keyframes-short", setter("robot", "programmed", "t_s", value=[0.0, 0.1]), src=prog)
    (HERE / "profile-alias-bomb.yaml").write_text(alias_bomb())
    (HERE / "profile-binary.yaml").write_bytes(bytes(np.random.default_rng(3).integers(0, 256, 1500, dtype=np.uint8)))


def captures():
    src = ROOT / "examples" / "data"
    lines = (src / "synthetic_swing.csv").read_text().splitlines()
    meta = [ln for ln in lines if ln.startswith("#")]
    body = [ln for ln in lines if not ln.startswith("#")]
    assert meta == ["# units: mm", "# vertical: y"], meta

    def cap(name, meta, body):
        (HERE / f"markers-{name}.csv").write_text("\n".join(meta + body) + "\n")

    c3d = (src / "synthetic_swing.c3d").read_bytes()
    (HERE / "markers-truncated.c3d").write_bytes(c3d[:2048])
    (HERE / "markers-binary.c3d").write_bytes(bytes(np.random.default_rng(4).integers(0, 256, 4096, dtype=np.uint8)))
    (HERE / "markers-empty.c3d").write_bytes(b"")
    cap("header-only", meta, body[:1])
    cap("two-rows", meta, body[:3])
    cap("units-unknown", ["# units: inch", "# vertical: y"], body[:200])
    cap("vertical-wrong", ["# units: mm", "# vertical: z"], body)
    cap("mm-labelled-cm", ["# units: cm", "# vertical: y"], body[:300])
    cap("mm-labelled-m", ["# units: m", "# vertical: y"], body[:300])

    def ms_times(row):
        cells = row.split(",")
        return ",".join([f"{float(cells[0]) * 1e3:.3f}"] + cells[1:])

    cap("times-in-ms", meta, body[:1] + [ms_times(r) for r in body[1:300]])
    cap("cut-before-impact", meta, body[: int(0.6 * len(body))])
    (HERE / "markers-binary.csv").write_bytes(bytes(np.random.default_rng(5).integers(0, 256, 4096, dtype=np.uint8)))


if __name__ == "__main__":
    for old in HERE.glob("*"):
        if old.suffix in (".yaml", ".csv", ".c3d"):
            old.unlink()
    clubs()
    grips()
    profiles()
    captures()
    print(f"wrote {sum(1 for p in HERE.iterdir() if p.suffix in ('.yaml', '.csv', '.c3d'))} files in {HERE}")
