"""Plots of one simulated swing (matplotlib, off-screen), PNG and SVG: ``golf-env plot RESULT_DIR``.

* ``deflection``: the tip's lead (+) / lag (-) and toe-down (+) / toe-up (-) deflection against time,
  as the paper's Figure 4;
* ``head_angles``: loft change, droop and closure of the head against time, as the paper's Figure 5;
* ``head_speed``: face-centre (club) speed and head-CG speed;
* ``grip_loads``: the force and the moment (about the butt) the hands apply, components in W and
  magnitude;
* ``summary``: the impact report as a table.

Every time plot marks the strike with a dashed line. Signs as the impact metrics (``golf_env.impact``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from golf_env.impact import ImpactReport, deformation_series

FIGURES = ("deflection", "head_angles", "head_speed", "grip_loads", "summary")
FORMATS = ("png", "svg")


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _mark_impact(ax, report: ImpactReport) -> None:
    if report.impact:
        ax.axvline(report["time_s"], color="0.3", ls="--", lw=1, label="impact")
    ax.grid(alpha=0.3)
    ax.set_xlabel("time (s)")


def _save(fig, folder: Path, name: str, formats) -> list:
    paths = []
    for ext in formats:
        path = folder / f"{name}.{ext}"
        fig.savefig(path, dpi=120)
        paths.append(path)
    return paths


def swing_plots(result, report: ImpactReport, folder, formats=FORMATS, title: str = "") -> list:
    """Draw every figure of ``FIGURES`` for ``result`` (a ``SwingResult``) and its impact ``report`` into
    ``folder`` (which exists), in each of ``formats``; returns the paths written."""
    plt = _pyplot()
    folder = Path(folder)
    t = result.t
    title = title or result.club.name
    d = deformation_series(result.tip_rotation, result.tip_deflection, result.club.head.handedness)
    paths = []

    fig, ax = plt.subplots(figsize=(7, 4.2), constrained_layout=True)
    ax.plot(t, 100 * d["lead_deflection_m"], label="lead (+) / lag (-)")
    ax.plot(t, 100 * d["toe_down_deflection_m"], label="toe-down (+) / toe-up (-)")
    ax.set_ylabel("tip deflection (cm)")
    _mark_impact(ax, report)
    ax.legend()
    ax.set_title(f"{title}: shaft deflection at the tip")
    paths += _save(fig, folder, "deflection", formats)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(7, 4.2), constrained_layout=True)
    for key, label in (("loft_change_deg", "loft change (+ adds loft)"), ("droop_deg", "droop (+ toe down)"),
                       ("closure_deg", "closure (+ closing)")):
        ax.plot(t, d[key], label=label)
    ax.set_ylabel("head rotation from the undeformed club (deg)")
    _mark_impact(ax, report)
    ax.legend()
    ax.set_title(f"{title}: loft change, droop and closure")
    paths += _save(fig, folder, "head_angles", formats)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(7, 4.2), constrained_layout=True)
    ax.plot(t, result.club_speed, label="face centre (club speed)")
    ax.plot(t, np.linalg.norm(result.cg[1], axis=1), label="head CG", ls=":")
    ax.set_ylabel("speed (m/s)")
    _mark_impact(ax, report)
    ax.legend()
    ax.set_title(f"{title}: head speed")
    paths += _save(fig, folder, "head_speed", formats)
    plt.close(fig)

    F, M = result.grip_wrench
    fig, axes = plt.subplots(2, 1, figsize=(7, 6.5), sharex=True, constrained_layout=True)
    for ax, v, name, unit in ((axes[0], F, "force", "N"), (axes[1], M, "moment about the butt", "N m")):
        for j, c in enumerate("XYZ"):
            ax.plot(t, v[:, j], lw=1, label=f"{c}_W")
        ax.plot(t, np.linalg.norm(v, axis=1), color="k", lw=1.5, label="magnitude")
        ax.set_ylabel(f"{name} ({unit})")
        _mark_impact(ax, report)
        ax.legend(fontsize=8, ncol=5)
    axes[0].set_xlabel("")
    axes[0].set_title(f"{title}: what the hands apply to the club")
    paths += _save(fig, folder, "grip_loads", formats)
    plt.close(fig)

    rows = [[k, f"{v:.4g}"] for k, v in report.to_dict().items() if k != "impact"] if report.impact else \
        [["impact", "none"], ["reason", report.reason]]
    fig, ax = plt.subplots(figsize=(6, 0.3 * len(rows) + 0.8), constrained_layout=True)
    ax.axis("off")
    table = ax.table(cellText=rows, colLabels=["metric", "value"], loc="center", cellLoc="left")
    table.auto_set_font_size(False)
    table.set_fontsize(9)
    ax.set_title(f"{title}: impact report")
    paths += _save(fig, folder, "summary", formats)
    plt.close(fig)
    return paths
