"""Calibration of a robot profile for one club, as a lab operator does when a club is mounted.

A root solve on the drive scale (a dynamically similar pendulum, torques x k^2 and times / k, or
the servo program's time scale) makes the *flexible* club's face-centre speed at impact equal the
target; then the robot is moved so the ball meets the face centre and the arc is shifted to the
profile's attack angle (rounds until the strike is within 0.5 mm and the attack within 0.05 deg; a
strike left beyond the profile's ``strike_tolerance_m`` after five rounds, or a drive that does not
reach the ball, is a ConfigError naming the profile).
Every simulation uses the caller's model options and step. Results are kept in a bounded cache per
(profile, club, swing length, model options, step).
"""

from __future__ import annotations

import hashlib
import json
from collections import OrderedDict
from dataclasses import asdict, dataclass, fields

import numpy as np
from scipy.optimize import brentq

from golf_env.dynamics.model import ClubModel, ModelOptions
from golf_env.dynamics.physics import DEFAULT_DT, DEFAULT_INTEGRATOR
from golf_env.errors import ConfigError
from golf_env.geometry import face_frame
from golf_env.impact import find_impact
from golf_env.motion.robot import TIMING_STEP, RobotBatch
from golf_env.simulate import simulate


class BoundedCache:
    """A least-recently-used mapping of at most ``maxsize`` entries."""

    def __init__(self, maxsize: int):
        self.maxsize = int(maxsize)
        self._d: OrderedDict = OrderedDict()

    def get(self, key):
        if key in self._d:
            self._d.move_to_end(key)
            return self._d[key]
        return None

    def put(self, key, value):
        self._d[key] = value
        self._d.move_to_end(key)
        while len(self._d) > self.maxsize:
            self._d.popitem(last=False)
        return value

    def clear(self) -> None:
        self._d.clear()

    def __len__(self) -> int:
        return len(self._d)


#: calibrations, their speed sensitivities and the club models they were built on
CALIBRATIONS = BoundedCache(256)
SENSITIVITIES = BoundedCache(256)
MODELS = BoundedCache(16)


def _digest(obj) -> str:
    return hashlib.sha1(json.dumps(obj, sort_keys=True, default=str).encode()).hexdigest()[:16]


def club_key(club) -> str:
    return _digest(club.to_dict())


def model_for(club, options: ModelOptions | None = None) -> ClubModel:
    """The club's model under ``options`` (cached: building one takes a few milliseconds)."""
    opt = options or ModelOptions()
    key = (club_key(club), _digest(asdict(opt)))
    return MODELS.get(key) or MODELS.put(key, ClubModel.build(club, opt))


@dataclass(frozen=True)
class Calibration:
    """A profile's drive set for one club: scale, robot placement and the attack input used."""

    profile: str
    club: str
    scale: float
    placement: tuple
    attack_input_deg: float
    club_speed_mps: float
    target_speed_mps: float
    attack_deg: float
    strike_offset_m: float
    downswing_time_s: float
    iterations: int

    def to_dict(self) -> dict:
        return {f.name: getattr(self, f.name) for f in fields(self)}


def _impact_frame(rep):
    """Toe and up directions of the face at impact, in W, from the reported dynamic loft and face angle."""
    lo, fa = np.radians(rep["dynamic_loft_deg"]), np.radians(rep["face_angle_deg"])
    return face_frame(np.array([np.cos(lo) * np.cos(fa), -np.cos(lo) * np.sin(fa), np.sin(lo)]))


#: the scale is solved until the impact speed is within this fraction of the target
SPEED_RTOL = 1e-10


def _solve_scale(f, k, slope, target):
    """The drive scale ``x`` with ``f(x) = 0`` (impact speed minus target, m/s), starting at ``k``.

    Secant steps from ``k``; the first step uses ``slope`` (d speed / d scale from the previous round)
    or, in the first round, speed proportional to scale (a dynamically similar swing). Converged when
    ``|f| <= SPEED_RTOL * target``. Steps are kept within a factor of 1.5; if the secant does not
    converge in 10 steps, a bracketing Brent solve to the same tolerance takes over. Returns
    ``(scale, slope at the root)``.
    """
    tol = SPEED_RTOL * target
    x0, f0 = k, f(k)
    if abs(f0) <= tol:
        return x0, slope if slope is not None else (f0 + target) / x0
    s = slope if slope is not None and np.isfinite(slope) and slope > 0 else (f0 + target) / x0
    for _ in range(10):
        if not (np.isfinite(s) and s > 0):
            break
        x1 = min(max(x0 - f0 / s, x0 / 1.5), x0 * 1.5)
        f1 = f(x1)
        if abs(f1) <= tol:
            return x1, s
        if f1 == f0:
            break
        s = (f1 - f0) / (x1 - x0)
        x0, f0 = x1, f1
    lo, hi = k * 0.85, k * 1.15
    flo, fhi = f(lo), f(hi)
    while flo > 0:
        hi, fhi, lo = lo, flo, lo * 0.85
        flo = f(lo)
    while fhi < 0:
        lo, flo, hi = hi, fhi, hi * 1.15
        fhi = f(hi)
    x = brentq(f, lo, hi, xtol=1e-12, rtol=4 * np.finfo(float).eps)
    return x, (fhi - flo) / (hi - lo)


def calibrate(profile, club, use_cache: bool = True, full_swing: bool = False, options: ModelOptions | None = None,
              dt: float = DEFAULT_DT, integrator: str = DEFAULT_INTEGRATOR) -> Calibration:
    """Set the drive so the flexible club meets the ball at the target speed, on the face centre,
    at the profile's attack angle (see the module docstring), simulated with step ``dt`` and
    ``integrator`` (``ClubPhysics``)."""
    club = profile.mounted(club)
    opt = options or ModelOptions()
    key = (profile.key(), club_key(club), bool(full_swing), _digest(asdict(opt)), float(dt), integrator)
    if use_cache and CALIBRATIONS.get(key) is not None:
        return CALIBRATIONS.get(key)
    model = model_for(club, opt)
    placement = np.zeros(3)
    attack_in = profile.attack_deg
    state = {}
    seen = {}

    def measure(k):
        if k not in seen:
            try:
                robot = profile.robot(club, k, placement, attack_in, full_swing=full_swing)
            except ConfigError as exc:
                raise ConfigError(f"with the drive scaled by {k:.3g} toward {profile.target_speed_mph:.1f} mph the robot "
                                  f"does not reach the ball with {club.name} ({exc}): this robot cannot swing this "
                                  "club at that speed", profile.path or profile.name, "target.club_speed_mph") from None
            rep = find_impact(simulate(model=model, motion=robot, dt=dt, integrator=integrator))
            if not rep.impact:
                raise ConfigError(f"with the drive scaled by {k:.3g} toward {profile.target_speed_mph:.1f} mph, the "
                                  f"face centre of {club.name} does not reach the ball ({rep.reason}): this robot "
                                  "cannot swing this club at that speed", profile.path or profile.name,
                                  "target.club_speed_mph")
            seen[k] = (rep, robot)
        state["rep"], state["robot"] = seen[k]
        return state["rep"]

    k = 1.0
    slope = None
    it = 0
    for it in range(1, 6):
        seen.clear()  # the placement and attack changed: every scale is measured anew

        def f(x):
            return measure(x)["club_speed_mps"] - profile.target_speed

        k, slope = _solve_scale(f, k, slope, profile.target_speed)
        rep = measure(k)
        toe, up = _impact_frame(rep)
        d_toe, d_high = rep["impact_toe_offset_m"], rep["impact_high_offset_m"]
        d_att = profile.attack_deg - rep["attack_angle_deg"]
        if abs(d_toe) < 5e-4 and abs(d_high) < 5e-4 and abs(d_att) < 0.05:
            break
        # move the robot so the face centre comes onto the contact point; shift the arc for the attack
        placement = placement + (d_toe * toe + d_high * up)
        attack_in += d_att
    rep = state["rep"]
    offset = float(np.hypot(rep["impact_toe_offset_m"], rep["impact_high_offset_m"]))
    if offset > profile.strike_tolerance:
        raise ConfigError(f"after {it} rounds the calibrated swing strikes {offset * 1e3:.1f} mm from the face centre of "
                          f"{club.name}, beyond the profile's {profile.strike_tolerance * 1e3:g} mm",
                          profile.path or profile.name, "target.strike_tolerance_m")
    cal = Calibration(profile=profile.name, club=club.name, scale=float(k), placement=tuple(placement.tolist()),
                      attack_input_deg=float(attack_in), club_speed_mps=rep["club_speed_mps"],
                      target_speed_mps=profile.target_speed, attack_deg=rep["attack_angle_deg"],
                      strike_offset_m=float(np.hypot(rep["impact_toe_offset_m"], rep["impact_high_offset_m"])),
                      downswing_time_s=state["robot"].downswing_time, iterations=it)
    return CALIBRATIONS.put(key, cal)


def speed_sensitivities(profile, club, cal: Calibration, base, perturbed, options: ModelOptions | None = None,
                        dt: float = DEFAULT_DT, integrator: str = DEFAULT_INTEGRATOR):
    """(elasticity dln v/dln s of the impact speed to the drive speed, relative speed change per
    second of release delay), measured by simulation and cached per (profile, club, options, dt,
    integrator)."""
    opt = options or ModelOptions()
    key = (profile.key(), club_key(club), _digest(asdict(opt)), float(dt), integrator)
    found = SENSITIVITIES.get(key)
    if found is None:
        model = model_for(club, opt)
        v0 = cal.club_speed_mps
        faster = RobotBatch(base, None, [1.01], [0.0], [[0.0, 0.0, 0.0]], [0.0]).member(0)
        run = dict(model=model, dt=dt, integrator=integrator)
        e = np.log(find_impact(simulate(motion=faster, **run))["club_speed_mps"] / v0) / np.log(1.01)
        dv = 0.0
        if perturbed is not None:
            dv = (find_impact(simulate(motion=perturbed, **run))["club_speed_mps"] - v0) / TIMING_STEP / v0
        found = SENSITIVITIES.put(key, (float(e), float(dv)))
    e, dv = found
    return e, (dv if perturbed is not None else 0.0)
