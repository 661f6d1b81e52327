"""The marker-cleaning steps of the paper's pipeline (Sandhu et al. 2010, section 2.1), one function each.

1. ``fix_swaps``: mislabelled markers inside a rigid cluster, found from the inter-marker distances;
2. ``patch_gaps``: gaps up to ``max_gap`` (25 ms) patched with local cubics; longer gaps are an error;
3. ``velocity_filter``: zero-phase 4th-order Butterworth whose cut-off rises with marker speed from
   5 Hz (slow phases, noise-dominated) to 30 Hz (fast phases); optionally split at a ball strike so
   the filter never smears the impact into the pre-impact speed;
4. ``trim_waggle``: keep from the first speed inflection after the takeaway starts (speed above
   75 mm/s; the paper's rule) or from the end of the still address (``start="address"``) to the end
   of the follow-through.
"""

from __future__ import annotations

import itertools

import numpy as np
from scipy.signal import butter, sosfiltfilt

from golf_env.errors import ConfigError
from golf_env.mocap.markers import MarkerSet, nanmean, nanmedian


def _pair_distances(x):
    """(n, k, k) distances between the k markers of x (n, k, 3)."""
    return np.linalg.norm(x[:, :, None, :] - x[:, None, :, :], axis=-1)


def fix_swaps(ms: MarkerSet, cluster: list[str], tol: float = 0.002) -> tuple[MarkerSet, int]:
    """Relabel frames where markers of a rigid ``cluster`` were swapped.

    The reference distance matrix is the per-pair median over the capture (a swap lasts a minority of
    frames); at each frame the label permutation that best matches it is taken when it beats the
    identity by more than ``tol`` (m). Returns the repaired set and the number of frames relabelled.
    """
    idx = [ms.index(n) for n in cluster]
    x = ms.xyz[:, idx]
    ref = nanmedian(_pair_distances(x), axis=0)
    perms = [p for p in itertools.permutations(range(len(idx)))]
    err = np.full((x.shape[0], len(perms)), np.inf)
    for j, p in enumerate(perms):
        d = _pair_distances(x[:, list(p)])
        err[:, j] = np.sqrt(nanmean((d - ref) ** 2, axis=(1, 2)))
    best = np.argmin(np.where(np.isfinite(err), err, np.inf), axis=1)
    fix = (best != 0) & (err[np.arange(len(best)), best] + tol < err[:, 0])
    out = ms.copy()
    for f in np.nonzero(fix)[0]:
        out.xyz[f, idx] = x[f, list(perms[best[f]])]
    return out, int(fix.sum())


def patch_gaps(ms: MarkerSet, max_gap: float = 0.025, frame0: int = 0) -> tuple[MarkerSet, list]:
    """Fill gaps of at most ``max_gap`` seconds with a cubic fitted to the neighbouring samples.

    Returns the patched set and a list of (marker, first frame, last frame) patched. A longer gap
    raises ConfigError naming the marker, the frames and the limit. Frames are counted from
    ``frame0`` (the capture's number of ``ms``' first frame, when ``ms`` is a window of it).
    """
    out = ms.copy()
    dt = 1.0 / ms.rate
    patched = []
    for k, name in enumerate(ms.labels):
        bad = ~np.all(np.isfinite(ms.xyz[:, k]), axis=1)
        if not bad.any():
            continue
        edges = np.diff(np.r_[0, bad.astype(int), 0])
        starts, ends = np.nonzero(edges == 1)[0], np.nonzero(edges == -1)[0] - 1
        for a, b in zip(starts, ends):
            length = (b - a + 1) * dt
            if length > max_gap + 1e-9 or a == 0 or b == len(ms.t) - 1:
                where = "at the start" if a == 0 else "at the end" if b == len(ms.t) - 1 else ""
                raise ConfigError(f"marker '{name}' is missing in frames {a + frame0}-{b + frame0} "
                                  f"({length * 1e3:.0f} ms{', ' if where else ''}"
                                  f"{where}), longer than the {max_gap * 1e3:.0f} ms that can be patched "
                                  "(raise max_gap to allow it)", ms.source, name)
            # a cubic fitted by least squares to the samples around the gap (as many on each side as
            # the gap is long, at least 8): it bridges the gap smoothly without following the noise
            half = max(8, b - a + 1)
            lo, hi = max(0, a - half), min(len(ms.t), b + 1 + half)
            win = np.arange(lo, hi)
            good = win[~bad[win]]
            tc = ms.t[good] - ms.t[a]
            coef = np.polynomial.polynomial.polyfit(tc, ms.xyz[good, k], 3)
            out.xyz[a: b + 1, k] = np.polynomial.polynomial.polyval(ms.t[a: b + 1] - ms.t[a], coef).T
            patched.append((name, int(a + frame0), int(b + frame0)))
    return out, patched


def butterworth(x: np.ndarray, fc: float, rate: float, order: int = 4) -> np.ndarray:
    """Zero-phase Butterworth low-pass of x (n, ...) along axis 0, -3 dB at ``fc`` (Hz).

    A 4th-order design (``order``) run forward and back (``sosfiltfilt``: |H|^2 of the design, i.e.
    -48 dB per octave above fc); its design cut-off is raised by the two-pass correction
    1 / (2^(1/2) - 1)^(1/(2 order)) (Winter's, 1.116 for order 4) so that the two passes together are
    -3 dB at fc. (A 2nd-order section passed twice, the other reading of "4th-order zero-lag", falls
    only 24 dB per octave: measured on the synthetic capture, its leak of 50-250 Hz marker noise
    rings the shaft's 52-137 Hz modes and moves the simulated face at impact by 0.5-0.9 deg.)
    """
    corr = (2.0 ** 0.5 - 1.0) ** (1.0 / (2 * order))
    sos = butter(order, min(fc / corr, 0.49 * rate), btype="low", fs=rate, output="sos")
    return sosfiltfilt(sos, x, axis=0, padtype="odd", padlen=min(int(round(0.6 * rate)), x.shape[0] - 1))


def cutoff_for_speed(speed: np.ndarray, f_lo: float = 5.0, f_hi: float = 30.0, v_lo: float = 0.1,
                     v_hi: float = 3.0) -> np.ndarray:
    """Cut-off frequency (Hz) per frame: f_lo below v_lo (m/s), f_hi above v_hi, log-linear between."""
    u = np.clip((np.log(np.maximum(speed, 1e-9)) - np.log(v_lo)) / (np.log(v_hi) - np.log(v_lo)), 0.0, 1.0)
    return f_lo * (f_hi / f_lo) ** u


def _bspline3(x):
    """Cubic B-spline kernel (C2, support |x| < 2, a partition of unity over the integers)."""
    x = np.abs(x)
    return np.where(x < 1, 2.0 / 3.0 - x**2 + 0.5 * x**3, np.where(x < 2, (2 - x) ** 3 / 6.0, 0.0))


def velocity_filter(ms: MarkerSet, markers: list[str] | None = None, f_lo: float = 5.0, f_hi: float = 30.0,
                    v_lo: float = 0.1, v_hi: float = 3.0, split_frame: int | None = None,
                    n_bank: int = 8, window: float = 0.1, smooth: float = 0.02, cluster: bool = False) -> MarkerSet:
    """Velocity-dependent zero-phase low-pass (the paper's 5-30 Hz filter).

    Each marker is filtered at a bank of ``n_bank`` cut-offs between f_lo and f_hi (log spaced);
    each frame takes the bank output at its own cut-off, chosen from the marker's speed after a
    f_lo pre-filter, taken as the largest speed within +-``window`` s (a brief stop between fast
    phases, the top of the backswing, keeps the bandwidth of the motion around it). The cut-off
    schedule is smoothed in time (Gaussian, ``smooth`` s) and the bank members are blended with
    cubic B-spline weights in log frequency: the blend is then C2 in time, so changing the cut-off
    adds no steps to the filtered velocity nor spikes to the acceleration (piecewise-linear
    blending of the members put 10-35 m/s^2 spikes into the still address, where the members
    differ by the noise). ``cluster``: one schedule for all ``markers`` (a rigid cluster), from
    the speed of their centroid, so the cluster is filtered consistently. With ``split_frame`` (a
    ball strike) the frames before and after it are filtered separately, so the impact's sudden
    deceleration is not smeared into the pre-impact motion.
    """
    from scipy.ndimage import gaussian_filter1d, maximum_filter1d

    names = ms.labels if markers is None else markers
    out = ms.copy()
    if split_frame is not None:
        kw = dict(f_lo=f_lo, f_hi=f_hi, v_lo=v_lo, v_hi=v_hi, n_bank=n_bank, window=window, smooth=smooth,
                  cluster=cluster)
        a = velocity_filter(ms.copy(xyz=ms.xyz[: split_frame + 1], t=ms.t[: split_frame + 1]), names, **kw)
        b = velocity_filter(ms.copy(xyz=ms.xyz[split_frame + 1:], t=ms.t[split_frame + 1:]), names, **kw)
        out.xyz = np.concatenate([a.xyz, b.xyz])
        return out
    rate = ms.rate
    if not (0.0 < f_lo <= f_hi < 0.5 * rate):
        raise ConfigError(f"cut-offs must satisfy 0 < f_lo <= f_hi < rate / 2 = {0.5 * rate:g} Hz, got f_lo = {f_lo:g}, "
                          f"f_hi = {f_hi:g} Hz", ms.source, "f_hi")
    if not np.all(np.isfinite(ms.get(names))):
        raise ConfigError("patch gaps before filtering", ms.source, "markers")
    bank_f = f_lo * (f_hi / f_lo) ** np.linspace(0, 1, n_bank)

    def schedule(slow):
        """Bank position (n,) in [0, n_bank - 1] from a trajectory (n, 3) low-passed at f_lo."""
        speed = np.linalg.norm(np.gradient(slow, ms.t, axis=0), axis=1)
        if window > 0:
            speed = maximum_filter1d(speed, size=2 * int(round(window * rate)) + 1, mode="nearest")
        logf = np.log(cutoff_for_speed(speed, f_lo, f_hi, v_lo, v_hi))
        if smooth > 0:
            logf = gaussian_filter1d(logf, smooth * rate, mode="nearest")
        return (n_bank - 1) * (logf - np.log(f_lo)) / max(np.log(f_hi / f_lo), 1e-12)

    # (k, n_bank, n, 3); member 0 (f_lo) is also the pre-filter the schedule needs (the filter is
    # linear, so the centroid's pre-filtered path is the mean of the markers')
    banks = np.stack([np.stack([butterworth(ms.xyz[:, ms.index(name)], f, rate) for f in bank_f]) for name in names])
    common = schedule(banks[:, 0].mean(axis=0)) if cluster else None
    rows = np.arange(ms.t.size)
    for bank, name in zip(banks, names):
        pos = common if cluster else schedule(bank[0])
        base = np.floor(pos).astype(int)
        acc = np.zeros((ms.t.size, 3))
        for d in (-1, 0, 1, 2):  # the four members under the cubic B-spline at pos
            j = base + d
            acc += _bspline3(pos - j)[:, None] * bank[np.clip(j, 0, n_bank - 1), rows]
        out.xyz[:, ms.index(name)] = acc
    return out


def static_phase(ms: MarkerSet, markers, threshold: float = 0.075, min_static: float = 0.1):
    """The last still phase before the swing: the last run of >= ``min_static`` s in which the mean
    speed of ``markers`` (after a 5 Hz pre-filter) stays below ``threshold`` (m/s) before the speed
    peak. Returns (slice of its frames, speed (n,), peak frame); error when there is none."""
    x = butterworth(ms.get(markers).mean(axis=1), 5.0, ms.rate)
    speed = np.linalg.norm(np.gradient(x, ms.t, axis=0), axis=1)
    peak = int(np.argmax(speed))
    slow = speed[:peak] < threshold
    need = int(round(min_static * ms.rate))
    edges = np.diff(np.r_[0, slow.astype(int), 0])
    runs = [(a, b) for a, b in zip(np.nonzero(edges == 1)[0], np.nonzero(edges == -1)[0]) if b - a >= need]
    if not runs:
        raise ConfigError(f"no static phase: the markers never stay below {threshold * 1e3:.0f} mm/s for "
                          f"{min_static * 1e3:.0f} ms before the swing", ms.source, "markers")
    return slice(int(runs[-1][0]), int(runs[-1][1])), speed, peak


def trim_waggle(ms: MarkerSet, markers: list[str], threshold: float = 0.075, min_static: float = 0.1,
                after: float = 0.15, end_frame: int | None = None, start: str = "inflection",
                address_lead: float = 0.1) -> tuple[MarkerSet, int, int]:
    """Cut the waggle and the pause before the takeaway, and what follows the follow-through.

    The static phase is the last run of at least ``min_static`` seconds in which the mean speed of
    ``markers`` (after a 5 Hz pre-filter) stays below ``threshold`` (75 mm/s) before the swing's
    speed peak; the brief stop at the top of the backswing is shorter and does not count.

    ``start="inflection"`` (the paper's rule): the capture starts at the first inflection of the
    speed (sign change of its second derivative) after the speed exceeds the threshold.
    ``start="address"``: it starts ``address_lead`` seconds before the static phase ends (the club
    still at address, the waggle already cut), so that a simulation starting in quasi-static
    equilibrium starts in the state the club is really in; at the inflection the takeaway is at its
    peak acceleration and the shaft is not in quasi-static equilibrium.
    It ends ``after`` seconds past the speed peak (or at ``end_frame``).
    Returns (trimmed set, first frame, last frame) in the input's frames.
    """
    still, speed, peak = static_phase(ms, markers, threshold, min_static)
    if start == "inflection":
        cross = still.stop  # first frame above the threshold
        acc2 = np.gradient(np.gradient(speed, ms.t), ms.t)
        flips = np.nonzero(np.sign(acc2[cross:peak - 1]) != np.sign(acc2[cross + 1:peak]))[0]
        first = cross + int(flips[0]) + 1 if flips.size else cross
    elif start == "address":
        first = max(still.start, still.stop - 1 - int(round(address_lead * ms.rate)))
    else:
        raise ValueError(f"start must be 'inflection' or 'address', got {start!r}")
    last = end_frame if end_frame is not None else min(len(ms.t) - 1, peak + int(round(after * ms.rate)))
    out = ms.copy(xyz=ms.xyz[first: last + 1], t=ms.t[first: last + 1])
    return out, first, last
