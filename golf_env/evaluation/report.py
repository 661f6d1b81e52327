"""The robot-test report: ``results.csv`` and ``results.json`` (one row per swing, with its seed),
``summary`` statistics per club x source (``stats.summary``), the differences of every club from the
first (``stats.welch``), ``report.md`` and the plots (``plots``).

``results.csv`` writes every float with ``repr`` (the shortest string that reads back to the same
double), so the same campaign gives the same bytes on any number of workers.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from golf_env.constants import MPH
from golf_env.evaluation.campaign import COLUMNS, VALUES, Campaign
from golf_env.evaluation.stats import summary, welch

#: metrics the report leaves out of its tables (they are in the CSV / JSON)
_NOT_TABLED = ("time_s", "carry_m")
#: the headline metrics of the plots and the difference table: key -> (label, unit)
HEADLINE = {"club_speed_mps": ("club speed", "m/s"), "ball_speed_mps": ("ball speed", "m/s"),
            "smash_factor": ("smash factor", ""), "launch_angle_deg": ("launch angle", "deg"),
            "back_spin_rpm": ("back spin", "rpm"), "side_spin_rpm": ("side spin", "rpm"),
            "carry_yd": ("carry", "yd"), "offline_m": ("offline", "m"), "dynamic_loft_deg": ("dynamic loft", "deg"),
            "face_angle_deg": ("face angle", "deg"), "club_path_deg": ("club path", "deg"),
            "loft_change_deg": ("loft change", "deg"), "droop_deg": ("droop", "deg"), "closure_deg": ("closure", "deg")}


def _digits(key: str) -> int:
    if key.endswith("_rpm"):
        return 0
    if key.endswith("_yd"):
        return 1
    if key.endswith("_m"):
        return 4 if "deflection" in key or "offset" in key else 2
    if key.endswith("_s") or key == "smash_factor":
        return 3
    return 2


def _fmt(v: float, key: str) -> str:
    return "n/a" if not math.isfinite(v) else f"{v:.{_digits(key)}f}"


def _group(rows, club, source, key):
    return [r[key] for r in rows if r["club"] == club and r["source"] == source]


def summaries(rows, campaign: Campaign) -> dict:
    """{club: {source: {metric: summary}}} over the swings that struck the ball."""
    out = {}
    for c in campaign.club_specs:
        out[c.name] = {}
        for s in campaign.sources:
            hit = [r for r in rows if r["club"] == c.name and r["source"] == s.name]
            d = {k: summary([r[k] for r in hit]) for k in VALUES}
            d["swings"] = len(hit)
            d["impacts"] = sum(r["impact"] for r in hit)
            out[c.name][s.name] = d
    return out


def comparisons(rows, campaign: Campaign) -> dict:
    """{source: {club: {metric: welch(first club, club)}}} for every club after the first."""
    names = [c.name for c in campaign.club_specs]
    out = {}
    for s in campaign.sources:
        out[s.name] = {c: {k: welch(_group(rows, names[0], s.name, k), _group(rows, c, s.name, k)) for k in VALUES}
                       for c in names[1:]}
    return out


#: a text cell starting with one of these is a formula to a spreadsheet (OWASP's CSV injection list)
_FORMULA_START = ("=", "+", "-", "@", "\t", "\r")


def _csv_value(v) -> str:
    """A CSV cell: floats by ``repr``; text quoted where it must be, and a text cell that a spreadsheet
    would run as a formula (``= + - @``, tab, carriage return first) neutralised with a leading ``'``."""
    if isinstance(v, float):
        return repr(v)
    s = str(v)
    if s.startswith(_FORMULA_START):
        s = "'" + s
    return '"' + s.replace('"', '""') + '"' if any(ch in s for ch in ',"\n\r') else s


_MD_ESCAPES = {"&": "&amp;", "<": "&lt;", ">": "&gt;", "|": "\\|", "\\": "\\\\", "`": "\\`", "*": "\\*",
               "_": "\\_", "[": "\\[", "]": "\\]", "\n": " ", "\r": " "}


def md(text) -> str:
    """A name (a club's, a swing source's) as literal Markdown text: HTML escaped, a table's ``|`` and
    Markdown's emphasis, link and code characters backslash-escaped, line breaks as spaces."""
    return "".join(_MD_ESCAPES.get(ch, ch) for ch in str(text))


def write_csv(rows, path) -> None:
    lines = [",".join(COLUMNS)] + [",".join(_csv_value(r[k]) for k in COLUMNS) for r in rows]
    Path(path).write_text("\n".join(lines) + "\n")


def _jsonable(x):
    if isinstance(x, float):
        return x if math.isfinite(x) else None
    if isinstance(x, dict):
        return {k: _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    return x


def write_json(rows, campaign: Campaign, summ: dict, comp: dict, timing: dict, path, recorded: dict | None = None) -> None:
    doc = {"campaign": campaign.spec(), "key": campaign.key(), "timing": timing, "summary": summ,
           "differences_from_first_club": comp, "recorded_vs_measured": recorded or {}}
    parts = [f"{json.dumps(k)}: {json.dumps(_jsonable(v))}" for k, v in doc.items()]
    swings = ",\n  ".join(json.dumps(_jsonable(r)) for r in rows)  # one swing per line
    Path(path).write_text("{\n " + ",\n ".join(parts) + ',\n "swings": [\n  ' + swings + "\n ]\n}\n")


#: how the report names each kind of swing source
SOURCE_KINDS = {"profile": "robot profile", "motion": "recorded grip motion",
                "policy": "trained policy, closed loop, one seeded episode per repeat"}


def flight_check(aero) -> str:
    """One sentence: the flight model against TrackMan's tour averages (golf_env.ball.launch_monitor)."""
    from golf_env.ball.launch_monitor import compare, summary

    s = summary(compare(aero=aero))
    return (f"flown from the measured launch of TrackMan's PGA and LPGA Tour averages, driver to wedge "
            f"({s['rows']} rows), it carries within {s['carry_err_pct']['worst']:.1f} % of the measured carry "
            f"(mean {s['carry_err_pct']['mean']:.1f} %), {s['height_err_yd']['worst']:.1f} yd of the height and "
            f"{s['landing_err_deg']['worst']:.1f} deg of the landing angle (the README's validation table).")


def markdown(campaign: Campaign, summ: dict, comp: dict, timing: dict, plots: list, recorded: dict | None = None) -> str:
    """The report.md text."""
    from golf_env.ball.flight import LYU_2018

    names = [c.name for c in campaign.club_specs]
    clubs = [md(c) for c in names]
    air = campaign.air
    L = ["# Virtual robot test", ""]
    L.append(f"Clubs: {', '.join(clubs)}. Swing sources: "
             + ", ".join(f"{md(s.name)} ({SOURCE_KINDS[s.kind]}{' in ' + md(s.env) if s.env else ''})"
                         for s in campaign.sources)
             + f". Repeats per robot profile or policy: {campaign.repeats} (a recording swings once). Seed {campaign.seed}; "
               f"campaign key `{campaign.key()}`.")
    L.append("")
    L.append(f"Air: {air.describe()}. Launch: "
             "impulse-momentum impact of the rigid head on the ball (COR from the club file, friction 0.4, ball "
             f"rolling at separation when friction allows). Flight: {LYU_2018.name}; {flight_check(LYU_2018)} "
             f"Club model step {campaign.dt * 1e3:g} ms ({campaign.integrator}).")
    L.append("")
    L.append(f"{timing['swings']} swings ({timing['ran']} simulated in this run, {timing['done_before']} resumed from "
             f"the store) with launch and flight in {timing['seconds']:.2f} s, calibrations and worker start-up included; "
             f"{timing['total_seconds']:.1f} s with this report.")
    L.append("")
    L.append("Values are mean +- sd over the swings that struck the ball, with the 95 % confidence interval of the "
             "mean (Student's t) below; differences are from the first club, with Welch's t-test "
             "(* p < 0.05). Angles follow the TrackMan signs for a right-handed golfer (open face, in-to-out path, "
             "fade spin and right of the target line positive).")
    for s in campaign.sources:
        L += ["", f"## {md(s.name)}", ""]
        hits = ", ".join(f"{md(c)} {summ[c][s.name]['impacts']}/{summ[c][s.name]['swings']}" for c in names)
        L.append(f"Impacts: {hits}.")
        L.append("")
        L.append("| metric | " + " | ".join(clubs) + " |")
        L.append("|---|" + "---|" * len(clubs))
        for k in VALUES:
            if k in _NOT_TABLED:
                continue
            cells = []
            for c in names:
                st = summ[c][s.name][k]
                cell = _fmt(st["mean"], k)
                if math.isfinite(st["sd"]):
                    cell += f" +- {_fmt(st['sd'], k)}<br>[{_fmt(st['ci_low'], k)}, {_fmt(st['ci_high'], k)}]"
                cells.append(cell)
            L.append(f"| {k} | " + " | ".join(cells) + " |")
        if len(clubs) > 1:
            L += ["", f"Differences from {clubs[0]} ({md(s.name)}):", ""]
            L.append("| metric | " + " | ".join(f"{c} - {clubs[0]}" for c in clubs[1:]) + " |")
            L.append("|---|" + "---|" * (len(clubs) - 1))
            for k in HEADLINE:
                cells = []
                for c in names[1:]:
                    w = comp[s.name][c][k]
                    star = "*" if w["significant"] else ""
                    p = "n/a" if not math.isfinite(w["p"]) else f"{w['p']:.3g}"
                    cells.append(f"{_fmt(w['diff'], k)}{star} (p {p})")
                L.append(f"| {k} | " + " | ".join(cells) + " |")
    L += recorded_markdown(recorded or {}, campaign)
    if plots:
        L += ["", "## Plots", ""]
        for name, caption in plots:
            L += [f"![{caption}]({name})", "", f"*{caption}*", ""]
    L += ["", "## Files", "",
          "- `results.csv`, `results.json`: one row per swing with its seed (re-run one with "
          "`RobotProfile.sample(1, seeds=[seed])`), every impact metric, the launch and the flight;",
          "- `campaign.sqlite`: the store the results were exported from.", ""]
    return "\n".join(L)


#: the measured impact metrics of a recorded swing (the pipeline's measured head), in the table's order
RECORDED = ("club_speed_mps", "dynamic_loft_deg", "face_angle_deg", "club_path_deg", "attack_angle_deg",
            "face_to_path_deg", "spin_loft_deg")


def recorded_comparison(rows, campaign: Campaign) -> dict:
    """{source: {"measured": {metric: value}, club: {metric: simulated}}} of every recorded swing
    with a measured head (``campaign.measurement``)."""
    from golf_env.evaluation.campaign import measurement

    out = {}
    for s in campaign.sources:
        meas = measurement(s)
        if meas is None:
            continue
        d = {"measured": {k: meas[k] for k in RECORDED if k in meas}}
        for c in campaign.club_specs:
            r = [x for x in rows if x["club"] == c.name and x["source"] == s.name]
            d[c.name] = {k: (r[0][k] if r else math.nan) for k in RECORDED}
        out[s.name] = d
    return out


def recorded_markdown(comp: dict, campaign: Campaign) -> list:
    """The report's recorded-swings section: simulated and measured at impact, per swing, in the layout
    of the paper's Table 2 (Sandhu et al. 2010)."""
    if not comp:
        return []
    clubs = [c.name for c in campaign.club_specs]
    L = ["", "## Recorded swings: simulated vs measured at impact", "",
         "The layout of Sandhu et al. (2010), Table 2: each recorded grip motion drives each club; the measured "
         "column is the head that the motion-capture pipeline recovered from the face markers.", ""]
    for name, d in comp.items():
        L += [f"**{md(name)}**", "", "| at impact | " + " | ".join(f"{md(c)} simulated" for c in clubs)
              + " | measured | " + " | ".join(f"{md(c)} - measured" for c in clubs) + " |",
              "|---|" + "---|" * (2 * len(clubs) + 1)]
        for k in RECORDED:
            m = d["measured"].get(k, math.nan)
            sim = [d[c][k] for c in clubs]
            L.append(f"| {k} | " + " | ".join(_fmt(v, k) for v in sim) + f" | {_fmt(m, k)} | "
                     + " | ".join(_fmt(v - m, k) for v in sim) + " |")
        L.append("")
    return L


def headline_table(summ: dict, campaign: Campaign) -> str:
    """A terminal table of the headline means per club x source."""
    keys = ("club_speed_mps", "ball_speed_mps", "smash_factor", "launch_angle_deg", "back_spin_rpm", "carry_yd",
            "offline_m", "face_angle_deg")
    head = ["club", "source", "n", "club mph", "ball mph", "smash", "launch", "spin", "carry yd", "offline m", "face"]
    rows = []
    for c in campaign.club_specs:
        for s in campaign.sources:
            d = summ[c.name][s.name]
            m = [d[k]["mean"] for k in keys]
            cells = [f"{m[0] / MPH:.1f}", f"{m[1] / MPH:.1f}", f"{m[2]:.3f}", f"{m[3]:.1f}", f"{m[4]:.0f}",
                     f"{m[5]:.1f}", f"{m[6]:+.1f}", f"{m[7]:+.2f}"]
            # no strike (n = 0): "n/a" as in report.md, never "nan"
            rows.append([c.name, s.name, str(d["impacts"])] +
                        [x if math.isfinite(v) else "n/a" for x, v in zip(cells, m)])
    w = [max(len(x) for x in col) for col in zip(head, *rows)]

    def line(r):
        return "  ".join(x.ljust(w[i]) if i < 2 else x.rjust(w[i]) for i, x in enumerate(r))

    return "\n".join([line(head)] + [line(r) for r in rows])
