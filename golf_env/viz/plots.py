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

    def curves(name: str, ylabel: str, heading: str, lines) -> None:
        """One figure of time series ``lines`` ((values, label, line style), ...) with the strike marked."""
        fig, ax = plt.subplots(figsize=(7, 4.2), constrained_layout=True)
        for y, label, style in lines:
            ax.plot(t, y, style, label=label)
        ax.set_ylabel(ylabel)
        _mark_impact(ax, report)
        ax.legend()
        ax.set_title(f"{title}: {heading}")
        paths.extend(_save(fig, folder, name, formats))
        plt.close(fig)

    curves("deflection", "tip deflection (cm)", "shaft deflection at the tip",
           [(100 * d["lead_deflection_m"], "lead (+) / lag (-)", "-"),
            (100 * d["toe_down_deflection_m"], "toe-down (+) / toe-up (-)", "-")])
    curves("head_angles", "head rotation from the undeformed club (deg)", "loft change, droop and closure",
           [(d["loft_change_deg"], "loft change (+ adds loft)", "-"), (d["droop_deg"], "droop (+ toe down)", "-"),
            (d["closure_deg"], "closure (+ closing)", "-")])
    curves("head_speed", "speed (m/s)", "head speed",
           [(result.club_speed, "face centre (club speed)", "-"),
            (np.linalg.norm(result.cg[1], axis=1), "head CG", ":")])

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
