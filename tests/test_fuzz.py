"""Seeded fuzzing of the two main inputs (the Reliability issue): every club YAML and grip CSV either
simulates to finite results (time series and impact report) or is refused with the package's own
error (ConfigError or SimulationError); nothing else escapes, nothing returns NaN."""

import copy
import math

import numpy as np
import pytest
import yaml

from golf_env.club import load_club_yaml
from golf_env.club.catalog import get_club
from golf_env.errors import ConfigError, SimulationError
from golf_env.impact import find_impact
from golf_env.motion import DefaultSwing, SampledGripMotion, write_grip_csv
from golf_env.simulate import simulate

N_CASES = 120

SCALAR_FIELDS = [("shaft", "length"), ("shaft", "clamp"), ("shaft", "EI"), ("shaft", "GJ"), ("shaft", "EA"),
                 ("shaft", "mass_per_length"), ("shaft", "rotary_inertia"), ("shaft", "damping_ratio"),
                 ("shaft", "spine_angle_deg"), ("head", "mass"), ("head", "loft_deg"), ("head", "lie_deg"),
                 ("head", "face_angle_deg")]
VECTOR_FIELDS = [("head", "cg"), ("head", "face_center"), ("head", "inertia")]
ODD_VALUES = [0.0, -1.0, float("nan"), float("inf"), -float("inf"), 1e308, -1e-308, "text", "1e6", [], {}, None,
              True, [1.0, 2.0], {"table": [[0.0, 1.0]]}, {"poly": []}, {"table": [[0.0, 50.0], [2.0, 20.0]]}]


def _finite(result, report):
    assert np.all(np.isfinite(result.q)) and np.all(np.isfinite(result.qd))
    fc, fv = result.face_center
    assert np.all(np.isfinite(fc)) and np.all(np.isfinite(fv))
    if report.impact:
        assert all(math.isfinite(v) for v in report.metrics.values() if isinstance(v, float)), report.metrics


def _mutate_club(rng, d):
    for _ in range(int(rng.integers(1, 4))):
        if rng.random() < 0.7:
            sec, name = SCALAR_FIELDS[int(rng.integers(len(SCALAR_FIELDS)))]
            old = d[sec].get(name, 1.0)
            r = rng.random()
            if r < 0.75 and isinstance(old, (int, float)):  # mostly plausible clubs (they reach the simulator)
                span = 4.0 if r < 0.25 else 0.6
                d[sec][name] = float(old) * 10.0 ** rng.uniform(-span, span) * (1 if rng.random() < 0.9 else -1)
            else:
                d[sec][name] = copy.deepcopy(ODD_VALUES[int(rng.integers(len(ODD_VALUES)))])
        else:
            sec, name = VECTOR_FIELDS[int(rng.integers(len(VECTOR_FIELDS)))]
            a = np.asarray(d[sec][name], dtype=float)
            flat = a.ravel()
            i = int(rng.integers(flat.size))
            flat[i] = flat[i] * 10.0 ** rng.uniform(-1, 1) + rng.normal(0, 0.02)
            if rng.random() < 0.2:
                flat[i] = float(["nan", "inf", "-inf"][int(rng.integers(3))])
            d[sec][name] = flat.reshape(a.shape).tolist() if rng.random() < 0.9 else flat[:-1].tolist()
    return d


@pytest.mark.parametrize("seed", range(N_CASES))
def test_fuzzed_club_yaml_simulates_finitely_or_is_refused(tmp_path, seed):
    rng = np.random.default_rng(1000 + seed)
    d = _mutate_club(rng, get_club("driver-S").to_dict())
    p = tmp_path / "club.yaml"
    p.write_text(yaml.safe_dump(d))
    try:
        club = load_club_yaml(p)
        res = simulate(club, "default")
        _finite(res, find_impact(res))
    except (ConfigError, SimulationError) as exc:
        assert str(exc)  # the package's own, explained refusal


@pytest.fixture(scope="module")
def grip_rows(tmp_path_factory):
    p = tmp_path_factory.mktemp("fuzz") / "grip.csv"
    write_grip_csv(p, DefaultSwing().sample(0.002), derivatives=False)
    lines = p.read_text().splitlines()
    return lines[0].split(","), [r.split(",") for r in lines[1:]]


def _mutate_grip(rng, header, rows):
    header, rows = list(header), [list(r) for r in rows]
    for _ in range(int(rng.integers(1, 4))):
        k = int(rng.integers(10))
        j = int(rng.integers(len(header)))
        i = int(rng.integers(len(rows))) if rows else 0
        if k == 0:  # scale a column
            f = 10.0 ** rng.uniform(-3, 3)
            rows = [r[:j] + [f"{float(r[j]) * f:.10g}"] + r[j + 1:] for r in rows]
        elif k == 1:  # noise on a column
            s = 10.0 ** rng.uniform(-5, 0)
            rows = [r[:j] + [f"{float(r[j]) + rng.normal(0, s):.10g}"] + r[j + 1:] for r in rows]
        elif k == 2 and rows:  # an odd cell
            rows[i][j] = ["nan", "inf", "", "x", "1e999", "--", "0x10"][int(rng.integers(7))]
        elif k == 3 and len(rows) > 2:  # swap two rows
            a, b = rng.choice(len(rows), 2, replace=False)
            rows[a], rows[b] = rows[b], rows[a]
        elif k == 4 and rows:  # duplicate a row
            rows.insert(i, list(rows[i]))
        elif k == 5:  # keep a random window of rows
            a = int(rng.integers(len(rows) + 1))
            rows = rows[a: a + int(rng.integers(len(rows) + 1))]
        elif k == 6:  # shift the time
            rows = [[f"{float(r[0]) + rng.uniform(-100, 100):.10g}"] + r[1:] for r in rows]
        elif k == 7:  # permute the columns (header too: still a valid file)
            perm = rng.permutation(len(header))
            header = [header[p] for p in perm]
            rows = [[r[p] for p in perm] for r in rows]
        elif k == 8:  # drop a column
            header = header[:j] + header[j + 1:]
            rows = [r[:j] + r[j + 1:] for r in rows]
        elif k == 9:  # decimate
            rows = rows[:: int(rng.integers(2, 40))]
    return header, rows


@pytest.mark.parametrize("seed", range(N_CASES))
def test_fuzzed_grip_csv_simulates_finitely_or_is_refused(tmp_path, grip_rows, seed):
    rng = np.random.default_rng(5000 + seed)
    header, rows = _mutate_grip(rng, *grip_rows)
    p = tmp_path / "grip.csv"
    p.write_text("\n".join([",".join(header)] + [",".join(r) for r in rows]) + "\n")
    try:
        motion = SampledGripMotion.from_csv(p)
        res = simulate("driver-S", motion)
        _finite(res, find_impact(res))
    except (ConfigError, SimulationError) as exc:
        assert str(exc)
