"""The reduced model against the beam-element reference on one club and one grip motion: the
paper's Table 1 comparison (``golf-env validate``).

Both models run undamped (the reference's beam elements take no structural damping) and start the
same way at the motion's first instant: undeformed and moving rigidly with the club frame (at
rest relative to it: the reduced model's ``initial_state="rest"``, every beam node and the head
given the frame's rigid-body velocity field). For a motion that starts at rest at the top this is
the club's real state; for one that starts moving (a grip CSV cut near the top, a recording) the
real shaft is already bent and bending, and the undeformed start rings the first mode (several per
cent of club speed against a quasi-static start: ``simulate``'s default). ``start="quasi-static"``
starts both bent in equilibrium under gravity and the frame's acceleration at the first instant
(the reference by a static solve under the rigid-body acceleration field), moving rigidly with the
frame: the right start for a moving motion, and the one that lets the models agree there. The same virtual
frequency test (5 in clamp, 205 g tip weight) runs on both first: their first two bending
frequencies must agree within :data:`FREQUENCY_TOLERANCE`, or the models are not the same club.
"""

from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from golf_env.club import ClubSpec
from golf_env.constants import INCH
from golf_env.dynamics.model import ClubModel, ModelOptions
from golf_env.dynamics.physics import DEFAULT_DT, DEFAULT_INTEGRATOR
from golf_env.errors import ConfigError
from golf_env.frequency import bending_frequencies_hz
from golf_env.impact import find_impact
from golf_env.simulate import simulate

#: the metrics compared at impact (both models use golf_env.impact's definitions): the face's ...
METRICS = ("club_speed_mps", "face_angle_deg", "dynamic_loft_deg", "club_path_deg", "attack_angle_deg", "time_s")
#: ... and the head's deformation (the paper's Table 1 rows), the reference's from its head's pose
DEFORMATION = ("loft_change_deg", "droop_deg", "closure_deg", "lead_deflection_m", "toe_down_deflection_m")
#: largest relative difference of the first two test frequencies of the two models
FREQUENCY_TOLERANCE = 5e-3
#: the issue's agreement goals: angles (deg), speed (m/s)
GOAL = {"deg": 0.1, "mps": 0.1, "s": 1e-3, "m": 1e-3}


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


def reduced_wall(model: ClubModel, motion, state: str = "rest", windows: int = 5, runs: int = 11,
                 pause: float = 0.2) -> float:
    """The reduced model's wall time (s) for one swing with its impact report (``simulate`` +
    ``find_impact`` on a built model): the median of ``runs`` swings in each of ``windows`` windows
    ``pause`` s apart, the quietest window's. On a shared 2-core machine a window can catch other work
    (a BLAS pool still spinning after the previous case's reference, the VM's neighbours) that doubles
    a 2 ms swing; the 3 s reference run averages such transients out, a 20 ms window does not."""
    medians = []
    for _ in range(windows):
        time.sleep(pause)
        walls = []
        for _ in range(runs):
            t = time.perf_counter()
            find_impact(simulate(model=model, motion=motion, initial_state=state))
            walls.append(time.perf_counter() - t)
        medians.append(float(np.median(walls)))
    return min(medians)


def compare_swing(club, motion, n_elements: int = 16, dt: float = 1e-4, start: str = "rest",
                  options: ModelOptions | None = None) -> dict:
    """Impact metrics of both models on ``motion`` (started as the module docstring says), their wall
    times and ratio, and the frequency guard; a ConfigError when the guard fails. ``options``: the
    reduced model's (default ``ModelOptions()``)."""
    from golf_env.validation.reference import simulate_reference

    club = undamped(club)
    guard = frequency_test(club)
    if max(abs(x) for x in guard["relative_difference"]) > FREQUENCY_TOLERANCE:
        raise ConfigError(f"the two models' frequency tests differ by more than {FREQUENCY_TOLERANCE:.1%} ({guard})",
                          club.name, "club")
    model = ClubModel.build(club, options)
    state = "rest" if start == "rest" else "quasi-static"
    red = find_impact(simulate(model=model, motion=motion, initial_state=state))
    if not red.impact:
        raise ConfigError(f"the reduced model misses the ball ({red.reason})", motion.name, "motion")
    t_red = reduced_wall(model, motion, state)
    ref_swing = simulate_reference(club, motion, n_elements, dt, t_end=min(motion.t_end, red["time_s"] + 0.01),
                                   start=start)
    ref = ref_swing.impact(club)
    tracks = deformation_tracks(club, motion, model, ref_swing, state)
    tr = tracks["reference"]
    ref = {**ref, **{k: float(np.interp(ref["time_s"], tr["t"], tr[k])) for k in DEFORMATION}}
    rows = {}
    for k in METRICS + DEFORMATION:
        unit = k.rsplit("_", 1)[1]
        diff = red[k] - ref[k]
        rows[k] = {"reduced": red[k], "reference": ref[k], "difference": diff, "goal": GOAL[unit],
                   "within_goal": bool(abs(diff) <= GOAL[unit])}
    return {"club": club.name, "motion": motion.name, "metrics": rows, "frequency_test": guard,
            "reference": {"n_elements": n_elements, "dt_s": dt, "wall_s": ref_swing.wall_s}, "start": start,
            "reduced": {"modes": model.n_modes, "dt_s": DEFAULT_DT, "integrator": DEFAULT_INTEGRATOR, "wall_s": t_red,
                        "exact_head": model.options.exact_head},
            "speed_ratio": ref_swing.wall_s / t_red, "tracks": tracks, "impact_time_s": {"reduced": red["time_s"],
                                                                                         "reference": ref["time_s"]}}


def deformation_tracks(club, motion, model, ref_swing, state: str = "rest") -> dict:
    """The head's deformation over the swing in both models, as the impact metrics define it
    (``golf_env.impact.deformation_series``): ``{"reduced": {...}, "reference": {...}}`` with ``t`` (s),
    ``lead_deflection_m``, ``toe_down_deflection_m``, ``loft_change_deg``, ``droop_deg``, ``closure_deg``.
    The reference's come from its head: the tip point (face centre less the face offset turned by the
    head) and the head's rotation, each relative to the rigid club frame of the motion."""
    from scipy.spatial.transform import Rotation

    from golf_env.impact import deformation_series

    res = simulate(model=model, motion=motion, initial_state=state, full_history=True)
    red = {"t": res.t, **deformation_series(res.tip_rotation, res.tip_deflection, club.head.handedness)}
    kin = motion.kinematics(ref_swing.t)
    face_body = club.head.R_CH @ np.asarray(club.head.face_center)  # face offset from the tip in body (C) axes
    tip_W = ref_swing.face_center - np.einsum("nij,j->ni", ref_swing.R_body, face_body)
    d_C = np.einsum("nji,nj->ni", kin.R, tip_W - kin.position)
    phi = Rotation.from_matrix(np.einsum("nji,njk->nik", kin.R, ref_swing.R_body)).as_rotvec()
    ref = {"t": ref_swing.t, **deformation_series(phi, d_C[:, 1:], club.head.handedness)}
    return {"reduced": red, "reference": ref}


def plot_deformation(result: dict, path) -> None:
    """Both models' tip deflections and head rotations against time on one figure (PNG), the strike
    marked: the paper's Figures 4 and 5 with the reference overlaid."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    tr = result["tracks"]
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2), constrained_layout=True)
    panels = ((axes[0], (("lead_deflection_m", "lead"), ("toe_down_deflection_m", "toe-down")), 100.0, "tip deflection (cm)"),
              (axes[1], (("loft_change_deg", "loft change"), ("droop_deg", "droop"), ("closure_deg", "closure")), 1.0,
               "head rotation (deg)"))
    for ax, keys, scale, label in panels:
        for j, (k, name) in enumerate(keys):
            colour = f"C{j}"
            ax.plot(tr["reduced"]["t"], scale * tr["reduced"][k], color=colour, label=f"{name}, reduced")
            ax.plot(tr["reference"]["t"], scale * tr["reference"][k], color=colour, ls="--", lw=1.2,
                    label=f"{name}, beam elements")
        ax.axvline(result["impact_time_s"]["reduced"], color="0.4", ls=":", lw=1)
        ax.set_xlabel("time (s)")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"{result['club']} on {result['motion']}: reduced model (solid) and beam elements (dashed)")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def table(results: list) -> str:
    """The comparison in the paper's Table 1 layout (markdown): one column pair per case."""
    head = "| metric | " + " | ".join(f"{r['club']} / {r['motion']}: reduced | reference | diff" for r in results) + " |"
    lines = [head, "|---|" + "---|---|---|" * len(results)]
    for k in METRICS + DEFORMATION:
        cells = []
        for r in results:
            m = r["metrics"][k]
            mark = "" if m["within_goal"] else " (!)"
            cells.append(f"{m['reduced']:.3f} | {m['reference']:.3f} | {m['difference']:+.3f}{mark}")
        lines.append(f"| {k} | " + " | ".join(cells) + " |")
    lines.append("| wall time | " + " | ".join(f"{1e3 * r['reduced']['wall_s']:.2f} ms | {r['reference']['wall_s']:.1f} s | "
                                               f"{r['speed_ratio']:.0f}x" for r in results) + " |")
    return "\n".join(lines) + "\n\n(!) beyond the goal: 0.1 deg, 0.1 m/s, 1 mm, 1 ms\n"
