"""The marker-cleaning steps of the paper's pipeline (Sandhu et al. 2010, section 2.1), one function each.

1. ``fix_swaps``: mislabelled markers inside a rigid cluster, found from the inter-marker distances;
2. ``patch_gaps``: gaps up to ``max_gap`` (25 ms) patched with local cubics; longer gaps are an error;
3. ``velocity_filter``: zero-phase 4th-order Butterworth whose cut-off rises with marker speed from
   5 Hz (slow phases, noise-dominated) to 30 Hz (fast phases); optionally split at a ball strike so
   the filter never smears the impact into the pre-impact speed;
4. ``trim_waggle``: keep from the last speed minimum (inflection) before the sustained takeaway
   (speed above 75 mm/s) to the end of the follow-through.
"""

from __future__ import annotations

import itertools

import numpy as np
from scipy.signal import butter, sosfiltfilt

from golf_env.errors import ConfigError
from golf_env.motion.mocap.markers import MarkerSet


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
    ref = np.nanmedian(_pair_distances(x), axis=0)
    perms = [p for p in itertools.permutations(range(len(idx)))]
    err = np.full((x.shape[0], len(perms)), np.inf)
    for j, p in enumerate(perms):
        d = _pair_distances(x[:, list(p)])
        err[:, j] = np.sqrt(np.nanmean((d - ref) ** 2, axis=(1, 2)))
    best = np.argmin(np.where(np.isfinite(err), err, np.inf), axis=1)
    fix = (best != 0) & (err[np.arange(len(best)), best] + tol < err[:, 0])
    out = ms.copy()
    for f in np.nonzero(fix)[0]:
        out.xyz[f, idx] = x[f, list(perms[best[f]])]
    return out, int(fix.sum())


def patch_gaps(ms: MarkerSet, max_gap: float = 0.025) -> tuple[MarkerSet, list]:
    """Fill gaps of at most ``max_gap`` seconds with a cubic fitted to the neighbouring samples.

    Returns the patched set and a list of (marker, first frame, last frame) patched. A longer gap
    raises ConfigError naming the marker, the frames and the limit.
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
                raise ConfigError(f"marker '{name}' is missing in frames {a}-{b} ({length * 1e3:.0f} ms{', ' if where else ''}"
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
            patched.append((name, int(a), int(b)))
    return out, patched


def butterworth(x: np.ndarray, fc: float, rate: float, order: int = 4) -> np.ndarray:
    """Zero-phase 4th-order Butterworth low-pass of x (n, ...) along axis 0, -3 dB at ``fc`` (Hz).

    A 2nd-order section run forward and back; its design cut-off is raised by Winter's correction
    1 / (2^(1/2) - 1)^(1/4) = 1.247 so that the two passes together are -3 dB at fc.
    """
    n = order // 2
    corr = (2.0 ** 0.5 - 1.0) ** (1.0 / (2 * n))
    sos = butter(n, min(fc / corr, 0.49 * rate), btype="low", fs=rate, output="sos")
    return sosfiltfilt(sos, x, axis=0, padtype="odd", padlen=min(3 * (2 * (order // 2) + 1) * 10, x.shape[0] - 1))


def cutoff_for_speed(speed: np.ndarray, f_lo: float = 5.0, f_hi: float = 30.0, v_lo: float = 0.1,
                     v_hi: float = 3.0) -> np.ndarray:
    """Cut-off frequency (Hz) per frame: f_lo below v_lo (m/s), f_hi above v_hi, log-linear between."""
    u = np.clip((np.log(np.maximum(speed, 1e-9)) - np.log(v_lo)) / (np.log(v_hi) - np.log(v_lo)), 0.0, 1.0)
    return f_lo * (f_hi / f_lo) ** u


def velocity_filter(ms: MarkerSet, markers: list[str] | None = None, f_lo: float = 5.0, f_hi: float = 30.0,
                    v_lo: float = 0.1, v_hi: float = 3.0, split_frame: int | None = None,
                    n_bank: int = 8, window: float = 0.1) -> MarkerSet:
    """Velocity-dependent zero-phase low-pass (the paper's 5-30 Hz filter).

    Each marker is filtered at a bank of cut-offs between f_lo and f_hi; each frame takes the bank
    output at its own cut-off (interpolated in log frequency), chosen from the marker's speed after a
    f_lo pre-filter, taken as the largest speed within +-``window`` s: a brief stop between fast
    phases (the top of the backswing) keeps the bandwidth of the motion around it. With ``split_frame`` (a ball strike) the frames before and after it are filtered
    separately, so the impact's sudden deceleration is not smeared into the pre-impact motion.
    """
    names = ms.labels if markers is None else markers
    out = ms.copy()
    if split_frame is not None:
        a = velocity_filter(ms.copy(xyz=ms.xyz[: split_frame + 1], t=ms.t[: split_frame + 1]), names, f_lo, f_hi,
                            v_lo, v_hi, None, n_bank, window)
        b = velocity_filter(ms.copy(xyz=ms.xyz[split_frame + 1:], t=ms.t[split_frame + 1:]), names, f_lo, f_hi,
                            v_lo, v_hi, None, n_bank, window)
        out.xyz = np.concatenate([a.xyz, b.xyz])
        return out
    rate = ms.rate
    if not np.all(np.isfinite(ms.get(names))):
        raise ConfigError("patch gaps before filtering", ms.source, "markers")
    bank_f = f_lo * (f_hi / f_lo) ** np.linspace(0, 1, n_bank)
    for name in names:
        k = ms.index(name)
        x = ms.xyz[:, k]
        slow = butterworth(x, f_lo, rate)
        speed = np.linalg.norm(np.gradient(slow, ms.t, axis=0), axis=1)
        if window > 0:
            from scipy.ndimage import maximum_filter1d

            speed = maximum_filter1d(speed, size=2 * int(round(window * rate)) + 1, mode="nearest")
        fc = cutoff_for_speed(speed, f_lo, f_hi, v_lo, v_hi)
        bank = np.stack([butterworth(x, f, rate) for f in bank_f])  # (n_bank, n, 3)
        pos = np.interp(np.log(fc), np.log(bank_f), np.arange(n_bank))
        i0 = np.clip(np.floor(pos).astype(int), 0, n_bank - 2)
        w = (pos - i0)[:, None]
        rows = np.arange(x.shape[0])
        out.xyz[:, k] = (1 - w) * bank[i0, rows] + w * bank[i0 + 1, rows]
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
                after: float = 0.15, end_frame: int | None = None) -> tuple[MarkerSet, int, int]:
    """Cut the waggle and the pause before the takeaway, and what follows the follow-through.

    The static phase is the last run of at least ``min_static`` seconds in which the mean speed of
    ``markers`` (after a 5 Hz pre-filter) stays below ``threshold`` (75 mm/s) before the swing's
    speed peak; the brief stop at the top of the backswing is shorter and does not count. The
    capture starts at the first inflection of the speed (sign change of its second derivative) after
    the speed exceeds the threshold, and ends ``after`` seconds past the peak (or at ``end_frame``).
    Returns (trimmed set, first frame, last frame) in the input's frames.
    """
    still, speed, peak = static_phase(ms, markers, threshold, min_static)
    cross = still.stop  # first frame above the threshold
    acc2 = np.gradient(np.gradient(speed, ms.t), ms.t)
    flips = np.nonzero(np.sign(acc2[cross:peak - 1]) != np.sign(acc2[cross + 1:peak]))[0]
    start = cross + int(flips[0]) + 1 if flips.size else cross
    last = end_frame if end_frame is not None else min(len(ms.t) - 1, peak + int(round(after * ms.rate)))
    out = ms.copy(xyz=ms.xyz[start: last + 1], t=ms.t[start: last + 1])
    return out, start, last
