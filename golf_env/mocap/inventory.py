"""What a capture holds, to help pick its club markers (``golf-env mocap CAPTURE --list``): the labels,
rate, units and length, each marker's coverage and gaps, and the rigid clusters it finds.

A **rigid cluster** is a set of at least three markers whose mutual distances keep a robust spread
(1.4826 x the median absolute deviation, so a few swapped frames do not count) under ``tol`` (1.5 mm)
over the frames where both are seen (markers on one rigid body:
the grip clamp, the head; skin markers move by more), each pair 5 mm to 0.5 m apart. Clusters whose
centroid never moves faster than 0.1 m/s are static (the BALL and TARGET markers); of the moving
three-marker clusters the fastest is likely the head and the next the grip.
"""

from __future__ import annotations

import numpy as np

from golf_env.mocap.markers import MarkerSet, nanmean

#: a pair of markers is on one rigid body when their distance varies by less than this (m, sd)
RIGID_TOL = 0.0015
#: ... and they are this far apart (m)
RIGID_SPAN = (0.005, 0.5)
#: a cluster whose centroid stays slower than this (m/s) is static
STATIC_SPEED = 0.1


def coverage(ms: MarkerSet) -> list:
    """Per marker: (name, fraction of frames seen, number of gaps, longest gap in s)."""
    out = []
    dt = 1.0 / ms.rate
    for k, name in enumerate(ms.labels):
        seen = np.all(np.isfinite(ms.xyz[:, k]), axis=1)
        edges = np.diff(np.r_[0, (~seen).astype(int), 0])
        starts, ends = np.nonzero(edges == 1)[0], np.nonzero(edges == -1)[0]
        longest = float((ends - starts).max() * dt) if starts.size else 0.0
        out.append((name, float(seen.mean()), int(starts.size), longest))
    return out


def _cliques(adj: dict) -> list:
    """Maximal cliques of a small undirected graph (Bron-Kerbosch with pivoting)."""
    found = []

    def grow(r, p, x):
        if not p and not x:
            found.append(r)
            return
        pivot = max(p | x, key=lambda u: len(adj[u] & p))
        for v in list(p - adj[pivot]):
            grow(r | {v}, p & adj[v], x & adj[v])
            p = p - {v}
            x = x | {v}

    grow(set(), set(adj), set())
    return found


def rigid_clusters(ms: MarkerSet, tol: float = RIGID_TOL, min_shared: float = 0.3) -> list:
    """Rigid clusters (module docstring), largest first: dicts with ``markers``, ``spacing_m`` (min,
    max), ``distance_sd_m`` (the largest pair's), ``top_speed_mps`` of the centroid, ``static``."""
    n, k = ms.xyz.shape[:2]
    seen = np.all(np.isfinite(ms.xyz), axis=2)
    adj = {i: set() for i in range(k)}
    stats = {}
    for i in range(k):
        for j in range(i + 1, k):
            both = seen[:, i] & seen[:, j]
            if both.sum() < max(10, min_shared * n):
                continue
            d = np.linalg.norm(ms.xyz[both, i] - ms.xyz[both, j], axis=1)
            med = float(np.median(d))
            sd = 1.4826 * float(np.median(np.abs(d - med)))  # robust: a label swap's frames do not count
            if RIGID_SPAN[0] <= med <= RIGID_SPAN[1] and sd < tol:
                adj[i].add(j)
                adj[j].add(i)
                stats[(i, j)] = (med, sd)
    out = []
    for c in _cliques({i: a for i, a in adj.items() if a}):
        if len(c) < 3:
            continue
        c = sorted(c)
        pairs = [stats[(a, b)] for a in c for b in c if a < b]
        x = nanmean(ms.xyz[:, c], axis=1)
        ok = np.all(np.isfinite(x), axis=1)
        v = np.linalg.norm(np.diff(x[ok], axis=0), axis=1) * ms.rate if ok.sum() > 2 else np.zeros(1)
        top = float(np.percentile(v, 99.5)) if v.size else 0.0
        out.append({"markers": [ms.labels[i] for i in c], "spacing_m": (min(p[0] for p in pairs), max(p[0] for p in pairs)),
                    "distance_sd_m": max(p[1] for p in pairs), "top_speed_mps": top, "static": top < STATIC_SPEED})
    return sorted(out, key=lambda d: (-len(d["markers"]), d["markers"]))


def suggestion(ms: MarkerSet, grip: list, head: list, vertical: str | None = None) -> list:
    """The command line that runs the pipeline on this capture with the clusters found, and the
    calibration it would take (``pipeline.calibration_route``'s order), as printable lines."""
    from golf_env.mocap.club_frame import CAL_MARKERS

    cmd = f"golf-env mocap {ms.source} --grip-markers {','.join(grip)} --head-markers {','.join(head)}"
    if vertical:
        cmd += f" --vertical {vertical}"
    if all(m in ms.labels for m in CAL_MARKERS):
        how = "the capture's own BUTT, TIP and FACE markers"
    elif "BALL" in ms.labels:
        how = "the address (the BALL marker places the club)"
    else:
        how = ("the capture alone (no BALL marker, trial or marker set: the spec club at its lie at address, "
               "its assumptions and their sensitivities in comparison.json; add --marker-set or --calibration "
               "when you have one)")
    return ["", "suggested:", f"  {cmd} --out out/mocap", f"  (calibrates from {how})"]


def listing(ms: MarkerSet, vertical: str | None = None) -> str:
    """The printable inventory of a capture (``golf-env mocap --list``), ending with the suggested
    command line (``suggestion``; ``vertical`` as the user gave it)."""
    n = len(ms.t)
    lines = [f"{ms.source}: {len(ms.labels)} markers, {ms.rate:.4g} Hz, {n} frames ({ms.t[-1] - ms.t[0]:.2f} s), "
             f"units {ms.units}, {ms.vertical_from or 'vertical z'}", "",
             f"{'marker':<10} {'seen':>7} {'gaps':>5} {'longest gap':>12}"]
    for name, frac, gaps, longest in coverage(ms):
        lines.append(f"{name:<10} {100 * frac:6.1f}% {gaps:5d} {longest * 1e3:9.0f} ms")
    clusters = rigid_clusters(ms)
    lines += ["", f"rigid clusters (spacings steady within {RIGID_TOL * 1e3:g} mm):"]
    moving = [c for c in clusters if not c["static"] and len(c["markers"]) == 3]
    moving.sort(key=lambda c: -c["top_speed_mps"])
    hint = {}
    if moving:
        hint[tuple(moving[0]["markers"])] = "  -> --head-markers (the fastest)"
    if len(moving) > 1:
        hint[tuple(moving[1]["markers"])] = "  -> --grip-markers"
    for c in clusters:
        lo, hi = c["spacing_m"]
        what = "static" if c["static"] else f"top speed {c['top_speed_mps']:5.1f} m/s"
        lines.append(f"  {','.join(c['markers']):<28} spacing {lo * 1e3:5.0f}-{hi * 1e3:4.0f} mm, sd "
                     f"{c['distance_sd_m'] * 1e3:4.2f} mm, {what}{hint.get(tuple(c['markers']), '')}")
    if not clusters:
        lines.append("  none: no three markers keep their spacings (is this a capture of a club?)")
    if len(moving) > 1:
        lines += suggestion(ms, moving[1]["markers"], moving[0]["markers"], vertical)
    return "\n".join(lines)
