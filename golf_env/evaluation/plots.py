"""The robot-test report's plots (matplotlib, drawn off-screen to PNG):

* ``metrics.png``: headline metrics per source, a bar per club with +-1 sd error bars;
* ``dispersion.png``: landing points (offline vs carry) of every swing, per source, a colour per club;
* ``deflection.png``: lead and toe-down tip deflection against time to impact, the nominal swing of
  each robot profile (its calibrated, un-jittered motion) on each club, overlaid;
* ``trajectories.png``: the nominal swings' ball flights, side and top views.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from golf_env.ball.flight import YARD
from golf_env.evaluation.campaign import Campaign
from golf_env.evaluation.report import HEADLINE

BAR_METRICS = ("club_speed_mps", "ball_speed_mps", "launch_angle_deg", "back_spin_rpm", "carry_yd", "face_angle_deg")


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def metric_bars(summ: dict, campaign: Campaign, path) -> None:
    plt = _pyplot()
    clubs = [c.name for c in campaign.club_specs]
    sources = [s.name for s in campaign.sources]
    fig, axes = plt.subplots(2, 3, figsize=(13, 7), constrained_layout=True)
    width = 0.8 / len(clubs)
    x = np.arange(len(sources))
    for ax, key in zip(axes.ravel(), BAR_METRICS):
        label, unit = HEADLINE[key]
        for i, c in enumerate(clubs):
            m = [summ[c][s][key]["mean"] for s in sources]
            sd = [summ[c][s][key]["sd"] for s in sources]
            ax.bar(x + (i - (len(clubs) - 1) / 2) * width, m, width, yerr=np.nan_to_num(sd), capsize=3, label=c)
        ax.set_xticks(x, sources, rotation=15)
        ax.set_title(f"{label} ({unit})" if unit else label)
        vals = [summ[c][s][key]["mean"] for c in clubs for s in sources]
        vals = [v for v in vals if np.isfinite(v)]
        if vals and key not in ("face_angle_deg",) and min(vals) > 0:
            lo, hi = min(vals), max(vals)
            ax.set_ylim(max(0.0, lo - 0.15 * (hi - lo + 0.05 * hi)), hi + 0.15 * (hi - lo + 0.05 * hi))
        ax.grid(axis="y", alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    fig.suptitle("Impact and launch per club (mean, error bars +-1 sd)")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def dispersion(rows, campaign: Campaign, path) -> None:
    plt = _pyplot()
    sources = [s.name for s in campaign.sources]
    fig, axes = plt.subplots(1, len(sources), figsize=(4.5 * len(sources), 4.8), squeeze=False,
                             constrained_layout=True)
    for ax, s in zip(axes[0], sources):
        for c in campaign.club_specs:
            pts = np.array([(r["offline_m"], r["carry_along_m"] / YARD) for r in rows
                            if r["club"] == c.name and r["source"] == s and r["impact"]])
            if pts.size:
                ax.scatter(pts[:, 0], pts[:, 1], s=14, alpha=0.7, label=c.name)
        ax.axvline(0.0, color="k", lw=0.6)
        ax.set_xlabel("offline (m, right +)")
        ax.set_ylabel("carry along the target line (yd)")
        ax.set_title(s)
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    fig.suptitle("Landing points")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def nominal_swings(campaign: Campaign) -> dict:
    """{(club, profile source): (SwingResult, ImpactTable)} of every robot profile's nominal swing."""
    from golf_env.impact import impact_table
    from golf_env.robots import load_profile
    from golf_env.simulate import simulate

    out = {}
    for s in campaign.sources:
        if s.kind != "profile":
            continue
        prof = load_profile(s.ref)
        for c in campaign.club_specs:
            club = prof.mounted(c)
            res = simulate(club, prof.motion(club, dt=campaign.dt, integrator=campaign.integrator), dt=campaign.dt,
                           integrator=campaign.integrator)
            out[(c.name, s.name)] = (res, impact_table(res))
    return out


def deflection(nominal: dict, campaign: Campaign, path) -> None:
    plt = _pyplot()
    sources = [s.name for s in campaign.sources if s.kind == "profile"]
    fig, axes = plt.subplots(2, len(sources), figsize=(4.5 * len(sources), 6), squeeze=False, sharex=True,
                             constrained_layout=True)
    for j, s in enumerate(sources):
        for c in campaign.club_specs:
            res, table = nominal[(c.name, s)]
            if not table.impact[0]:
                continue
            t = 1e3 * (res.t - table.metrics["time_s"][0])
            d = 1e3 * res.tip_deflection
            keep = t <= 5.0
            axes[0, j].plot(t[keep], d[keep, 1], label=c.name)
            axes[1, j].plot(t[keep], d[keep, 0], label=c.name)
        axes[0, j].set_title(s)
        axes[0, j].set_ylabel("lead deflection (mm)")
        axes[1, j].set_ylabel("toe-down deflection (mm)")
        axes[1, j].set_xlabel("time to impact (ms)")
        for ax in axes[:, j]:
            ax.axvline(0.0, color="k", lw=0.6)
            ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    fig.suptitle("Tip deflection of the nominal swings (in the club frame)")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def trajectories(nominal: dict, campaign: Campaign, path) -> None:
    from golf_env.ball.flight import TEE_HEIGHT, trajectory
    from golf_env.ball.launch import strike_launch

    plt = _pyplot()
    sources = [s.name for s in campaign.sources if s.kind == "profile"]
    fig, axes = plt.subplots(2, len(sources), figsize=(4.5 * len(sources), 6), squeeze=False, constrained_layout=True)
    for j, s in enumerate(sources):
        for c in campaign.club_specs:
            res, table = nominal[(c.name, s)]
            if not table.impact[0]:
                continue
            L = strike_launch(table, res.club.head)
            _, pos, _ = trajectory(L.velocity[0], L.spin[0], air=campaign.air, dt=0.02)
            axes[0, j].plot(pos[:, 0] / YARD, pos[:, 2] + TEE_HEIGHT, label=c.name)
            axes[1, j].plot(pos[:, 0] / YARD, -pos[:, 1], label=c.name)
        axes[0, j].set_title(s)
        axes[0, j].set_ylabel("height (m)")
        axes[1, j].set_ylabel("offline (m, right +)")
        axes[1, j].set_xlabel("downrange (yd)")
        for ax in axes[:, j]:
            ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    fig.suptitle("Ball flight of the nominal swings")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def draw_all(rows, summ: dict, campaign: Campaign, folder) -> list:
    """Draw every plot into ``folder``; returns [(file name, caption)]."""
    folder = Path(folder)
    out = []
    metric_bars(summ, campaign, folder / "metrics.png")
    out.append(("metrics.png", "Impact and launch per club: mean with +-1 sd error bars"))
    dispersion(rows, campaign, folder / "dispersion.png")
    out.append(("dispersion.png", "Landing points of every swing"))
    if any(s.kind == "profile" for s in campaign.sources):
        nominal = nominal_swings(campaign)
        deflection(nominal, campaign, folder / "deflection.png")
        out.append(("deflection.png", "Tip deflection against time to impact, nominal swing of each profile"))
        trajectories(nominal, campaign, folder / "trajectories.png")
        out.append(("trajectories.png", "Ball flights of the nominal swings"))
    return out
