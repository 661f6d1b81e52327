"""Ball flight: drag, Magnus lift and spin decay in still air, from the launch to the ground.

The ball (``launch.Ball``: mass m, radius R, cross-section A) moves under gravity and the air force

    m dv/dt = -m g Z + 1/2 rho A |u|^2 (-C_D u_hat + C_L l_hat),    l_hat = unit(w_perp x u),

with u = v - wind(z) the velocity relative to the air at the ball's height and w_perp the spin across
it (rifle spin along u makes no lift). The spin axis keeps its direction in W; the spin rate decays as
dw/dt = -lambda |u| w / R. The coefficients depend on the
Reynolds number Re = rho |u| 2R / mu and the spin ratio S = R |w_perp| / |u| (``AeroModel``):

* ``LYU_2018`` (the default): the non-spinning drag and the lift of Lyu, Kensrud, Smith & Tosaya
  (2018), *Aerodynamics of Golf Balls in Still Air* (Proceedings 2(6):238), averaged over 13
  production balls: C_D0(Re) through (5e4, 7.5e4, 1e5, 1.5e5, 2.2e5) -> (0.48, 0.30, 0.215, 0.20,
  0.20) and C_L(S) through (0.045, 0.075, 0.105, 0.185, 0.32) -> (0.10, 0.13, 0.17, 0.25, 0.315);
  the spin's extra drag (C_D = C_D0 + 0.18 S) and the spin decay (lambda = 2e-5) are Smits & Smith's.
  It carries the TrackMan tour-average drive (167 mph, 10.9 deg, 2,686 rpm) 278 yd, apex 34 yd,
  landing at 39 deg (TrackMan: 275 yd, 32 yd, 38 deg).
* ``SMITS_SMITH``: Smits & Smith (1994), *A new aerodynamic model of a golf ball in flight* (Science
  and Golf II, pp. 340-347) as the MacDonald & Hanzely equations implement it: C_D = 0.24 + 0.18 S,
  C_L through S = (0, 0.04, 0.1, 0.2, 0.4) -> (0, 0.10, 0.16, 0.23, 0.33); a ball of the early 1990s
  (the same drive carries 249 yd).
* ``QUINTAVALLA_2002``: the USGA indoor test range's linear fits, Quintavalla (2002), *A generally
  applicable model for the aerodynamic behavior of golf balls* (Science and Golf IV): C_D = 0.171 +
  0.62 S, C_L = 0.083 + 0.885 S (taken linearly to 0 below S = 0.05, where the fit's intercept would
  lift a ball without spin), fitted over driver-like spin ratios; its drag grows too fast beyond them.

``golf_env.ball.launch_monitor`` flies TrackMan's tour averages, driver to wedge, with each model (the
README's validation table): ``LYU_2018`` is the closest over the whole range and the default.

Reference numbers section 5 lists the sources. Tables are held at their end values beyond their
range (a drive stays inside them but for the last metres of the descent at Re < 5e4).

**Air** (``Air``): density from the temperature, the altitude (the International Standard Atmosphere's
pressure) and the humidity; a steady wind with the log profile of the surface layer above the ground.

The equations are integrated with classical RK4 at a fixed step (``dt``, default 0.1 s: over 2,000
random drives the carry, offline and apex are within 5 mm of a 2 ms solution, see the tests), in compiled
code over a batch of balls, 64 abreast (``_fly``: SIMD over the balls, 7 us a drive against 33 us one ball
at a time); the landing and the apex are found on the cubic Hermite interpolant of the last step. The ball starts at the tee (its centre
``ball_height`` above the ground plane z = -ball_height) and lands when it touches the ground (its
centre one radius above it).

Outputs (``FLIGHT_FIELDS``): carry (m; the horizontal distance from the tee to the landing point),
carry along the target line and offline (m; right of the target line +), apex (m above the ground),
landing angle (deg below the horizontal), flight time (s), and the spin and speed at landing.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from golf_env.constants import GRAVITY
from golf_env.errors import ConfigError, SimulationError
from golf_env.ball.launch import Ball

YARD = 0.9144
#: the longest flight the integrator follows (s): a drive lands in ~7 s, a 90 m/s skyball in < 15 s
MAX_FLIGHT_TIME = 30.0
#: the teed ball's centre above the ground (m)
TEE_HEIGHT = 0.04


@dataclass(frozen=True)
class AeroModel:
    """Drag and lift coefficients and spin decay of a ball: C_D = C_D0(Re) + cd_spin S, with C_D0
    piecewise linear in the Reynolds number Re = rho |v| 2R / mu through (cd_re, cd0); C_L piecewise
    linear in S through (cl_spin, cl); both held at their end values beyond the tables;
    dw/dt = -spin_decay |v| w / R."""

    name: str
    cd_re: tuple
    cd0: tuple
    cd_spin: float
    cl_spin: tuple
    cl: tuple
    spin_decay: float
    source: str = ""

    def __post_init__(self):
        for xs, ys, field in ((self.cd_re, self.cd0, "cd_re"), (self.cl_spin, self.cl, "cl_spin")):
            x = np.asarray(xs, dtype=float)
            if x.ndim != 1 or x.size < 1 or np.any(np.diff(x) <= 0) or len(ys) != x.size:
                raise ConfigError("expected increasing abscissae with one coefficient each", self.name, field)
        for name in ("cd_spin", "spin_decay"):
            if not (np.isfinite(getattr(self, name)) and getattr(self, name) >= 0):
                raise ConfigError(f"expected a non-negative number, got {getattr(self, name)!r}", self.name, name)

    def arrays(self):
        return tuple(np.asarray(a, dtype=float) for a in (self.cd_re, self.cd0, self.cl_spin, self.cl))


SMITS_SMITH = AeroModel("Smits & Smith (1994)", cd_re=(1e5,), cd0=(0.24,), cd_spin=0.18,
                        cl_spin=(0.0, 0.04, 0.1, 0.2, 0.4), cl=(0.0, 0.10, 0.16, 0.23, 0.33), spin_decay=2.0e-5,
                        source="Smits & Smith, Science and Golf II (1994) 340-347")
LYU_2018 = AeroModel("Lyu et al. (2018)", cd_re=(5e4, 7.5e4, 1e5, 1.5e5, 2.2e5), cd0=(0.48, 0.30, 0.215, 0.20, 0.20),
                     cd_spin=0.18, cl_spin=(0.0, 0.045, 0.075, 0.105, 0.185, 0.32),
                     cl=(0.0, 0.10, 0.13, 0.17, 0.25, 0.315), spin_decay=2.0e-5,
                     source="Lyu, Kensrud, Smith & Tosaya, Proceedings 2(6):238 (2018), 13-ball averages")
QUINTAVALLA_2002 = AeroModel("Quintavalla (2002)", cd_re=(1e5,), cd0=(0.171,), cd_spin=0.62,
                             cl_spin=(0.0, 0.05, 0.6), cl=(0.0, 0.083 + 0.885 * 0.05, 0.083 + 0.885 * 0.6),
                             spin_decay=2.0e-5,
                             source="Quintavalla, Science and Golf IV (2002): USGA indoor test range fits")
#: no air at all (the vacuum limit, for tests)
VACUUM = AeroModel("vacuum", cd_re=(1e5,), cd0=(0.0,), cd_spin=0.0, cl_spin=(0.0,), cl=(0.0,), spin_decay=0.0)
#: the flight models of the literature, by name (``golf_env.ball.launch_monitor`` compares them)
AERO_MODELS = {"lyu-2018": LYU_2018, "smits-smith-1994": SMITS_SMITH, "quintavalla-2002": QUINTAVALLA_2002}


#: the wind's reference height (m): weather reports and launch-monitor software give the wind at 10 m
WIND_REF_HEIGHT = 10.0
#: the aerodynamic roughness length of a mown fairway (m), the log profile's z0 (WMO short grass 0.01-0.04)
FAIRWAY_ROUGHNESS = 0.03


@dataclass(frozen=True)
class Air:
    """The air at ``temperature_c`` (deg C), ``altitude_m`` above sea level and ``humidity_pct`` relative
    humidity (%), with a wind of ``wind_mps`` (m/s, at :data:`WIND_REF_HEIGHT` above the ground) blowing
    from ``wind_from_deg`` (deg, measured from the target line clockwise seen from above: 0 blows from the
    target, a head wind; 90 from the right of the target line; 180 from behind, a tail wind).

    * Pressure: the ISA at that altitude, p = 101325 (1 - 0.0065 h / 288.15)^5.2559 Pa.
    * Density of moist air: rho = (p - p_v) / (R_d T) + p_v / (R_v T) with R_d = 287.05 and R_v = 461.5
      J/(kg K) and the vapour pressure p_v = RH p_sat(T), p_sat from Buck (1981), *New equations for
      computing vapor pressure* (J Appl Meteorol 20:1527): 611.21 exp((18.678 - T/234.5) T / (257.14 + T))
      Pa, T in deg C. Humid air is lighter than dry air: a ball flies slightly farther.
    * Wind: the neutral atmospheric surface layer's log profile above the ground,
      u(z) = u_ref ln(z / z0) / ln(z_ref / z0) for z > z0 (zero below), with z0 the fairway's roughness
      (:data:`FAIRWAY_ROUGHNESS`); horizontal, steady, without gusts.

    The default is the ISA sea level (15 C, dry, 1.225 kg/m^3) in still air."""

    temperature_c: float = 15.0
    altitude_m: float = 0.0
    humidity_pct: float = 0.0
    wind_mps: float = 0.0
    wind_from_deg: float = 0.0

    def __post_init__(self):
        for name, lo, hi, unit in (("temperature_c", -40.0, 55.0, "deg C"), ("altitude_m", -500.0, 5000.0, "m"),
                                   ("humidity_pct", 0.0, 100.0, "%"), ("wind_mps", 0.0, 30.0, "m/s"),
                                   ("wind_from_deg", -360.0, 360.0, "deg")):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float, np.floating, np.integer)) \
                    or not (np.isfinite(v) and lo <= v <= hi):
                raise ConfigError(f"expected {lo:g} to {hi:g} {unit}, got {v!r}", "Air", name)

    @property
    def pressure(self) -> float:
        return 101325.0 * (1.0 - 0.0065 * self.altitude_m / 288.15) ** 5.2559

    @property
    def vapour_pressure(self) -> float:
        """Partial pressure of water vapour (Pa), Buck (1981)."""
        t = self.temperature_c
        return self.humidity_pct / 100.0 * 611.21 * np.exp((18.678 - t / 234.5) * t / (257.14 + t))

    @property
    def density(self) -> float:
        T = self.temperature_c + 273.15
        pv = self.vapour_pressure
        return (self.pressure - pv) / (287.05 * T) + pv / (461.5 * T)

    @property
    def viscosity(self) -> float:
        """Dynamic viscosity (Pa s), Sutherland's law (dry air; vapour changes it by < 1 %)."""
        T = self.temperature_c + 273.15
        return 1.458e-6 * T ** 1.5 / (T + 110.4)

    @property
    def wind(self) -> np.ndarray:
        """The wind's velocity (3,) m/s in W at the reference height (X toward the target, Y left)."""
        a = np.radians(self.wind_from_deg)
        return -self.wind_mps * np.array([np.cos(a), -np.sin(a), 0.0])

    def wind_at(self, height):
        """The wind's velocity (..., 3) m/s at ``height`` (m above the ground, any shape): the log profile
        (zero at and below the roughness length)."""
        z = np.asarray(height, dtype=float)
        f = np.where(z > FAIRWAY_ROUGHNESS, np.log(np.maximum(z, FAIRWAY_ROUGHNESS) / FAIRWAY_ROUGHNESS), 0.0)
        return (f / np.log(WIND_REF_HEIGHT / FAIRWAY_ROUGHNESS))[..., None] * self.wind

    def describe(self) -> str:
        """One line for reports: the air's state and the wind."""
        wind = ("still" if self.wind_mps == 0 else
                f"wind {self.wind_mps:g} m/s at {WIND_REF_HEIGHT:g} m from {self.wind_from_deg:g} deg "
                "(0 = head wind, 90 = from the right)")
        return (f"{self.temperature_c:g} C at {self.altitude_m:g} m, {self.humidity_pct:g} % humidity "
                f"({self.density:.4f} kg/m^3), {wind}")

    def spec(self) -> dict:
        """The fields, for a campaign's specification (``Air(**spec)`` rebuilds it)."""
        return {"temperature_c": self.temperature_c, "altitude_m": self.altitude_m,
                "humidity_pct": self.humidity_pct, "wind_mps": self.wind_mps, "wind_from_deg": self.wind_from_deg}


#: the flight values, in order (``Flight.values`` keys)
FLIGHT_FIELDS = ("carry_m", "carry_yd", "carry_along_m", "offline_m", "apex_m", "landing_angle_deg",
                 "flight_time_s", "landing_speed_mps", "landing_spin_rpm")


@dataclass
class Flight:
    """n flights: ``values`` the named (n,) arrays of :data:`FLIGHT_FIELDS` (NaN where the launch was
    NaN); ``landing`` (n, 3) the landing points in W."""

    values: dict
    landing: np.ndarray

    def row(self, i: int) -> dict:
        return {k: float(v[i]) for k, v in self.values.items()}


#: balls per block of the flight kernel (``_fly``): every per-ball quantity is a row of this many lanes in
#: one flat buffer, at offsets that are compile-time constants, so the compiler vectorises the rate loops
#: over the balls (SIMD) without run-time alias checks (as the club's lanes head, ``exact_head.HB``)
FL = 64
# rows of a block (each FL long): the state y (7) and the RK4 rates k1..k4 (7 each), the stage state, the
# previous step's state and rates (7 each), the spin axis (3), the wind's profile factor, the air-relative
# speed, the spin ratio, the Reynolds number, C_D, C_L, the spin across the air velocity (3), that velocity (3)
R_Y, R_K1, R_K2, R_K3, R_K4, R_T, R_P, R_D = 0, 7, 14, 21, 28, 35, 42, 49
R_AX, R_FW, R_V, R_S, R_RE, R_CD, R_CL, R_W, R_U = 56, 59, 60, 61, 62, 63, 64, 65, 68
N_ROWS = 71


def _segments(xs, ys):
    """A piecewise-linear table through (xs, ys), held at its end values, as (knots, widths, slopes) of its
    segments: value(x) = ys[0] + sum_j slopes[j] clip(x - knots[j], 0, widths[j]) (branch-free, so that it
    vectorises over the lanes; exact in exact arithmetic)."""
    k = xs.size - 1
    knots, widths, slopes = np.empty(k), np.empty(k), np.empty(k)
    for j in range(k):
        knots[j] = xs[j]
        widths[j] = xs[j + 1] - xs[j]
        slopes[j] = (ys[j + 1] - ys[j]) / widths[j]
    return knots, widths, slopes


def _add_table(Wb, src, dst, nl, knots, widths, slopes):
    """Wb[dst + l] += the table's segments at x = Wb[src + l] for the nl lanes (``_segments``)."""
    for j in range(knots.size):
        x0, w, sl = knots[j], widths[j], slopes[j]
        for l in range(nl):
            Wb[dst + l] += sl * min(max(Wb[src + l] - x0, 0.0), w)


def _rates(Wb, src, dst, nl, p, cd, cl, cd_first, cl_first):
    """d/dt of the lanes' states y = (x, y, z, vx, vy, vz, w) in rows src.. into rows dst.. of the block
    Wb (offsets in floats; the spin axes in rows R_AX..); p = (q = rho A / 2m, g, radius, Re per m/s,
    cd_spin, decay, wind x, wind y at the reference height, z0, 1 / ln(z_ref / z0), the tee height); cd,
    cl the AeroModel's tables as ``_segments`` with their first values. The air force acts on the
    velocity relative to the wind at the ball's height."""
    q, g, R, re_v, cd_spin, decay = p[0], p[1], p[2], p[3], p[4], p[5]
    F = FL
    if p[6] != 0.0 or p[7] != 0.0:  # the log profile at each ball's height (log: not vectorised, so only with
        for l in range(nl):  # wind; without it the row keeps the zeros ``_fly`` made it with)
            z = Wb[src + 2 * F + l] + p[10]  # the centre's height above the ground
            Wb[R_FW * F + l] = np.log(z / p[8]) * p[9] if z > p[8] else 0.0
    for l in range(nl):
        vx = Wb[src + 3 * F + l] - Wb[R_FW * F + l] * p[6]
        vy = Wb[src + 4 * F + l] - Wb[R_FW * F + l] * p[7]
        vz = Wb[src + 5 * F + l]
        w = Wb[src + 6 * F + l]
        a0, a1, a2 = Wb[R_AX * F + l], Wb[(R_AX + 1) * F + l], Wb[(R_AX + 2) * F + l]
        v = np.sqrt(vx * vx + vy * vy + vz * vz)
        # the spin across the velocity and the lift direction w_perp x v
        wa = w * (a0 * vx + a1 * vy + a2 * vz) / v
        px, py, pz = w * a0 - wa * vx / v, w * a1 - wa * vy / v, w * a2 - wa * vz / v
        S = R * np.sqrt(px * px + py * py + pz * pz) / v
        Wb[R_V * F + l] = v
        Wb[R_S * F + l] = S
        Wb[R_RE * F + l] = re_v * v
        Wb[R_CD * F + l] = cd_first + cd_spin * S
        Wb[R_CL * F + l] = cl_first
        Wb[R_W * F + l], Wb[(R_W + 1) * F + l], Wb[(R_W + 2) * F + l] = px, py, pz
        Wb[R_U * F + l], Wb[(R_U + 1) * F + l], Wb[(R_U + 2) * F + l] = vx, vy, vz
    _add_table(Wb, R_RE * F, R_CD * F, nl, cd[0], cd[1], cd[2])
    _add_table(Wb, R_S * F, R_CL * F, nl, cl[0], cl[1], cl[2])
    for l in range(nl):
        vx, vy, vz = Wb[R_U * F + l], Wb[(R_U + 1) * F + l], Wb[(R_U + 2) * F + l]
        px, py, pz = Wb[R_W * F + l], Wb[(R_W + 1) * F + l], Wb[(R_W + 2) * F + l]
        v, c_d, c_l = Wb[R_V * F + l], Wb[R_CD * F + l], Wb[R_CL * F + l]
        lx, ly, lz = py * vz - pz * vy, pz * vx - px * vz, px * vy - py * vx
        ln = np.sqrt(lx * lx + ly * ly + lz * lz)
        f = q * v * v
        fl = f * c_l / ln if ln > 0.0 else 0.0  # (no lift without spin across the velocity)
        Wb[dst + l] = Wb[src + 3 * F + l]
        Wb[dst + F + l] = Wb[src + 4 * F + l]
        Wb[dst + 2 * F + l] = Wb[src + 5 * F + l]
        Wb[dst + 3 * F + l] = -f * c_d * vx / v + fl * lx
        Wb[dst + 4 * F + l] = -f * c_d * vy / v + fl * ly
        Wb[dst + 5 * F + l] = -f * c_d * vz / v - g + fl * lz
        Wb[dst + 6 * F + l] = -decay * v * Wb[src + 6 * F + l] / R


def _stage(Wb, dst, base, rates, h, nl):
    """Rows dst.. = rows base.. + h rows rates.. (7 rows, nl lanes)."""
    for i in range(7):
        for l in range(nl):
            Wb[dst + i * FL + l] = Wb[base + i * FL + l] + h * Wb[rates + i * FL + l]


def _hermite(a, b, va, vb, h, s):
    """Cubic Hermite value at s in [0, 1] of the step from a to b (derivatives va, vb, length h)."""
    s2, s3 = s * s, s * s * s
    return ((2 * s3 - 3 * s2 + 1) * a + (s3 - 2 * s2 + s) * h * va + (-2 * s3 + 3 * s2) * b
            + (s3 - s2) * h * vb)


def _fly(y0, axes, p, tabs, ground, dt, t_max, out, track, n_track):
    """Integrate every ball b of y0 (B, 7) (spin axes (B, 3)) until its centre comes down to z = ``ground``:
    out (B, 10) = landing x, y, z, time, landing vx, vy, vz, w, apex z, 0 (1 when t_max was reached
    first); track (T, 7) the first ball's states at the steps (when n_track > 0). Blocks of ``FL`` balls
    step together (rows of lanes, ``_rates``); a ball that has landed rides along until its block's last
    has (its numbers are no longer read), so every ball's arithmetic is the one-ball run's."""
    B = y0.shape[0]
    F = FL
    cd, cl = _segments(tabs[0], tabs[1]), _segments(tabs[2], tabs[3])
    cd_first, cl_first = tabs[1][0], tabs[3][0]
    Wb = np.zeros(N_ROWS * F)
    flying = np.zeros(F, dtype=np.bool_)
    apex = np.zeros(F)
    for b0 in range(0, B, F):
        nl = min(F, B - b0)
        for l in range(nl):
            for i in range(7):
                Wb[R_Y * F + i * F + l] = y0[b0 + l, i]
            for a in range(3):
                Wb[(R_AX + a) * F + l] = axes[b0 + l, a]
            flying[l] = True
            apex[l] = y0[b0 + l, 2]
        left = nl
        t = 0.0
        step = 0
        if b0 == 0 and n_track > 0:
            for i in range(7):
                track[0, i] = Wb[R_Y * F + i * F]
        _rates(Wb, R_Y * F, R_K1 * F, nl, p, cd, cl, cd_first, cl_first)  # then each step's end rates are the next's k1
        while t < t_max and left > 0:
            for i in range(7):
                for l in range(nl):
                    Wb[R_P * F + i * F + l] = Wb[R_Y * F + i * F + l]
                    Wb[R_D * F + i * F + l] = Wb[R_K1 * F + i * F + l]
            _stage(Wb, R_T * F, R_Y * F, R_K1 * F, 0.5 * dt, nl)
            _rates(Wb, R_T * F, R_K2 * F, nl, p, cd, cl, cd_first, cl_first)
            _stage(Wb, R_T * F, R_Y * F, R_K2 * F, 0.5 * dt, nl)
            _rates(Wb, R_T * F, R_K3 * F, nl, p, cd, cl, cd_first, cl_first)
            _stage(Wb, R_T * F, R_Y * F, R_K3 * F, dt, nl)
            _rates(Wb, R_T * F, R_K4 * F, nl, p, cd, cl, cd_first, cl_first)
            for i in range(7):
                for l in range(nl):
                    o = i * F + l
                    Wb[R_Y * F + o] += dt * (Wb[R_K1 * F + o] + 2 * Wb[R_K2 * F + o] + 2 * Wb[R_K3 * F + o]
                                             + Wb[R_K4 * F + o]) / 6.0
            t += dt
            step += 1
            if b0 == 0 and step < n_track:
                for i in range(7):
                    track[step, i] = Wb[R_Y * F + i * F]
            _rates(Wb, R_Y * F, R_K1 * F, nl, p, cd, cl, cd_first, cl_first)
            for l in range(nl):
                if not flying[l]:
                    continue
                za, zb = Wb[(R_P + 2) * F + l], Wb[(R_Y + 2) * F + l]
                va, vb = Wb[(R_D + 2) * F + l], Wb[(R_K1 + 2) * F + l]
                if Wb[(R_P + 5) * F + l] > 0.0 and vb <= 0.0:  # the apex lies in this step: the Hermite's stationary point
                    lo, hi = 0.0, 1.0
                    for _ in range(50):  # bisection on the interpolant's slope (monotone enough in one step)
                        s = 0.5 * (lo + hi)
                        d = ((6 * s * s - 6 * s) * za + (3 * s * s - 4 * s + 1) * dt * va + (-6 * s * s + 6 * s) * zb
                             + (3 * s * s - 2 * s) * dt * vb)
                        if d > 0:
                            lo = s
                        else:
                            hi = s
                    apex[l] = max(apex[l], _hermite(za, zb, va, vb, dt, 0.5 * (lo + hi)))
                if zb <= ground and Wb[(R_Y + 5) * F + l] < 0.0:
                    lo, hi = 0.0, 1.0
                    for _ in range(60):
                        s = 0.5 * (lo + hi)
                        if _hermite(za, zb, va, vb, dt, s) > ground:
                            lo = s
                        else:
                            hi = s
                    s = 0.5 * (lo + hi)
                    b = b0 + l
                    for i in range(3):
                        out[b, i] = _hermite(Wb[(R_P + i) * F + l], Wb[(R_Y + i) * F + l], Wb[(R_D + i) * F + l],
                                             Wb[(R_K1 + i) * F + l], dt, s)
                        out[b, 4 + i] = _hermite(Wb[(R_P + 3 + i) * F + l], Wb[(R_Y + 3 + i) * F + l],
                                                 Wb[(R_D + 3 + i) * F + l], Wb[(R_K1 + 3 + i) * F + l], dt, s)
                    out[b, 3] = t - dt + s * dt
                    out[b, 7] = Wb[(R_P + 6) * F + l] + s * (Wb[(R_Y + 6) * F + l] - Wb[(R_P + 6) * F + l])
                    out[b, 9] = 0.0
                    flying[l] = False
                    left -= 1
        for l in range(nl):
            out[b0 + l, 8] = apex[l]
            if flying[l]:
                out[b0 + l, 9] = 1.0


try:
    from golf_env.jit import numba as _nb

    # numpy's error model: a division is a division, not a branch to ZeroDivisionError, which is what lets
    # the compiler vectorise the rate loops (the flight's inputs are finite and its speeds positive)
    _inline = _nb.njit(cache=True, inline="always", error_model="numpy")
    _segments = _inline(_segments)
    _add_table = _inline(_add_table)
    _rates = _inline(_rates)
    _stage = _inline(_stage)
    _hermite = _inline(_hermite)
    _fly = _nb.njit(cache=True, error_model="numpy")(_fly)
except ImportError:  # pragma: no cover
    pass


def _initial(velocity, spin):
    v = np.asarray(velocity, dtype=float)
    w = np.asarray(spin, dtype=float)
    rate = np.linalg.norm(w, axis=1)
    axes = np.where(rate[:, None] > 0, w / np.where(rate > 0, rate, 1.0)[:, None], np.array([0.0, -1.0, 0.0]))
    y0 = np.zeros((len(v), 7))
    y0[:, 3:6] = v
    y0[:, 6] = rate
    return np.ascontiguousarray(y0), np.ascontiguousarray(axes)


def _params(ball, air, aero, gravity, ball_height):
    wind = air.wind
    p = np.array([air.density * ball.area / (2.0 * ball.mass), gravity, ball.radius,
                  air.density * 2.0 * ball.radius / air.viscosity, aero.cd_spin, aero.spin_decay,
                  wind[0], wind[1], FAIRWAY_ROUGHNESS, 1.0 / np.log(WIND_REF_HEIGHT / FAIRWAY_ROUGHNESS), ball_height])
    return p, aero.arrays()


def fly(velocity, spin, *, ball: Ball = Ball(), air: Air = Air(), aero: AeroModel = LYU_2018,
        gravity: float = GRAVITY, ball_height: float = TEE_HEIGHT, dt: float = 0.1) -> Flight:
    """Fly n balls launched from the tee (W's origin) with velocity (n, 3) m/s and spin (n, 3) rad/s in
    W; NaN launches give NaN flights. Raises SimulationError for a ball still in the air after
    :data:`MAX_FLIGHT_TIME` (a launch no golf shot makes)."""
    if not 0 < dt <= 0.2:
        raise ValueError(f"dt must be in (0, 0.2] s, got {dt!r}")
    v = np.atleast_2d(np.asarray(velocity, dtype=float))
    w = np.atleast_2d(np.asarray(spin, dtype=float))
    ok = np.all(np.isfinite(v), axis=1) & np.all(np.isfinite(w), axis=1)
    out = np.full((len(v), 10), np.nan)
    if np.any(ok):
        y0, axes = _initial(v[ok], w[ok])
        p, tabs = _params(ball, air, aero, gravity, ball_height)
        res = np.zeros((int(ok.sum()), 10))
        _fly(y0, axes, p, tabs, ball.radius - ball_height, dt, MAX_FLIGHT_TIME, res, np.zeros((1, 7)), 0)
        if np.any(res[:, 9] > 0):
            raise SimulationError(f"a ball is still in the air after {MAX_FLIGHT_TIME:g} s "
                                  f"(launch speed {np.linalg.norm(v[ok][np.argmax(res[:, 9])]):.4g} m/s)")
        out[ok] = res
    return _flight_values(out, ball, ball_height)


def _flight_values(out, ball, ball_height) -> Flight:
    x, y, t = out[:, 0], out[:, 1], out[:, 3]
    vl = out[:, 4:7]
    carry = np.hypot(x, y)
    vh = np.hypot(vl[:, 0], vl[:, 1])
    vals = {"carry_m": carry, "carry_yd": carry / YARD, "carry_along_m": x, "offline_m": -y,
            "apex_m": out[:, 8] + ball_height, "landing_angle_deg": np.degrees(np.arctan2(-vl[:, 2], vh)),
            "flight_time_s": t, "landing_speed_mps": np.linalg.norm(vl, axis=1),
            "landing_spin_rpm": out[:, 7] * 60.0 / (2.0 * np.pi)}
    return Flight(vals, out[:, :3].copy())


def trajectory(velocity, spin, *, ball: Ball = Ball(), air: Air = Air(), aero: AeroModel = LYU_2018,
               gravity: float = GRAVITY, ball_height: float = TEE_HEIGHT, dt: float = 0.05):
    """(t (T,), positions (T, 3), velocities (T, 3), in W) of one ball's flight at the integrator's
    steps, the last row its landing (for plots)."""
    y0, axes = _initial(np.reshape(velocity, (1, 3)), np.reshape(spin, (1, 3)))
    p, tabs = _params(ball, air, aero, gravity, ball_height)
    T = int(MAX_FLIGHT_TIME / dt) + 2
    track = np.full((T, 7), np.nan)
    res = np.zeros((1, 10))
    _fly(y0, axes, p, tabs, ball.radius - ball_height, dt, MAX_FLIGHT_TIME, res, track, T)
    if res[0, 9] > 0:
        raise SimulationError(f"the ball is still in the air after {MAX_FLIGHT_TIME:g} s")
    n = int(np.isfinite(track[:, 0]).sum())  # the steps to the first one past the landing
    t = dt * np.arange(n)
    t[-1] = res[0, 3]
    pos, vel = track[:n, :3].copy(), track[:n, 3:6].copy()
    pos[-1], vel[-1] = res[0, :3], res[0, 4:7]
    return t, pos, vel
