"""The reduced model against the beam-element reference on one club and one grip motion: the
paper's Table 1 comparison (``golf-env validate``).

Both models run undamped (the reference's beam elements take no structural damping) and start
undeformed, at rest relative to the club frame, at the motion's first instant; so the motion must
start at rest (the default downswing and the robot profiles from the top do). The same virtual
frequency test (5 in clamp, 205 g tip weight) runs on both first: their first two bending
frequencies must agree within :data:`FREQUENCY_TOLERANCE`, or the models are not the same club.
"""

from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from golf_env.club import ClubSpec
from golf_env.constants import INCH
from golf_env.dynamics.model import ClubModel
from golf_env.errors import ConfigError
from golf_env.frequency import bending_frequencies_hz
from golf_env.impact import find_impact
from golf_env.simulate import simulate

#: the metrics compared (the face metrics at impact; both models use golf_env.impact's definitions)
METRICS = ("club_speed_mps", "face_angle_deg", "dynamic_loft_deg", "club_path_deg", "attack_angle_deg", "time_s")
#: largest relative difference of the first two test frequencies of the two models
FREQUENCY_TOLERANCE = 5e-3
#: the issue's agreement goals: angles (deg), speed (m/s)
GOAL = {"deg": 0.1, "mps": 0.1, "s": 1e-3}


def undamped(club) -> ClubSpec:
    """The club without structural damping (the beam elements take none, so both models run undamped)."""
    return ClubSpec(club.name, replace(club.shaft, damping_ratio=0.0), club.head, club.description, club.flex)


def frequency_test(club, n_elements: int = 32) -> dict:
    """First two bending frequencies (Hz) of the 5 in / 205 g frequency test on both models."""
    from golf_env.validation.reference import build_clamped

    clamp, tip = 5 * INCH, 0.205
    reduced = np.unique(np.round(bending_frequencies_hz(club.shaft, clamp, tip), 4))[:2]
    ref = np.unique(np.round(build_clamped(club, n_elements, tip_mass=tip, clamp=clamp).frequencies_hz(8), 4))[:2]
    return {"reduced_hz": reduced.tolist(), "reference_hz": ref.tolist(),
            "relative_difference": (ref / reduced - 1).tolist()}


def compare_swing(club, motion, n_elements: int = 16, dt: float = 1e-4) -> dict:
    """Impact metrics of both models on ``motion`` (a GripMotion that starts at rest), their wall times
    and ratio, and the frequency guard; a ConfigError when the guard fails or the motion is moving."""
    from golf_env.validation.reference import simulate_reference

    club = undamped(club)
    k0 = motion.kinematics(np.array([motion.t_start]))
    if np.linalg.norm(k0.velocity[0]) > 1e-6 or np.linalg.norm(k0.omega[0]) > 1e-6:
        raise ConfigError(f"starts moving (grip {np.linalg.norm(k0.velocity[0]):.3g} m/s, "
                          f"{np.linalg.norm(k0.omega[0]):.3g} rad/s); the comparison starts both models at rest",
                          motion.name, "motion")
    guard = frequency_test(club)
    if max(abs(x) for x in guard["relative_difference"]) > FREQUENCY_TOLERANCE:
        raise ConfigError(f"the two models' frequency tests differ by more than {FREQUENCY_TOLERANCE:.1%} ({guard})",
                          club.name, "club")
    model = ClubModel.build(club)
    red = find_impact(simulate(model=model, motion=motion, initial_state="rest"))
    if not red.impact:
        raise ConfigError(f"the reduced model misses the ball ({red.reason})", motion.name, "motion")
    walls = []
    for _ in range(21):
        t = time.perf_counter()
        find_impact(simulate(model=model, motion=motion, initial_state="rest"))
        walls.append(time.perf_counter() - t)
    t_red = float(np.median(walls))
    ref_swing = simulate_reference(club, motion, n_elements, dt, t_end=min(motion.t_end, red["time_s"] + 0.01))
    ref = ref_swing.impact(club)
    rows = {}
    for k in METRICS:
        unit = k.rsplit("_", 1)[1]
        diff = red[k] - ref[k]
        rows[k] = {"reduced": red[k], "reference": ref[k], "difference": diff, "goal": GOAL[unit],
                   "within_goal": bool(abs(diff) <= GOAL[unit])}
    return {"club": club.name, "motion": motion.name, "metrics": rows, "frequency_test": guard,
            "reference": {"n_elements": n_elements, "dt_s": dt, "wall_s": ref_swing.wall_s},
            "reduced": {"modes": model.n_modes, "dt_s": 1e-3, "wall_s": t_red},
            "speed_ratio": ref_swing.wall_s / t_red}


def table(results: list) -> str:
    """The comparison in the paper's Table 1 layout (markdown): one column pair per case."""
    head = "| metric | " + " | ".join(f"{r['club']} / {r['motion']}: reduced | reference | diff" for r in results) + " |"
    lines = [head, "|---|" + "---|---|---|" * len(results)]
    for k in METRICS:
        cells = []
        for r in results:
            m = r["metrics"][k]
            mark = "" if m["within_goal"] else " (!)"
            cells.append(f"{m['reduced']:.3f} | {m['reference']:.3f} | {m['difference']:+.3f}{mark}")
        lines.append(f"| {k} | " + " | ".join(cells) + " |")
    lines.append("| wall time | " + " | ".join(f"{1e3 * r['reduced']['wall_s']:.2f} ms | {r['reference']['wall_s']:.1f} s | "
                                               f"{r['speed_ratio']:.0f}x" for r in results) + " |")
    return "\n".join(lines) + "\n\n(!) beyond the goal: 0.1 deg, 0.1 m/s, 1 ms\n"
