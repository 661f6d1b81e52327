"""Ball flight (golf_env.ball.flight): the published carry of a tour drive, the analytic limits
(vacuum parabola, drag only, lift only), energy, the atmosphere and the step convergence."""

import dataclasses

import numpy as np
import pytest

from golf_env.constants import MPH
from golf_env.ball.flight import (LYU_2018, VACUUM, YARD, AeroModel, Air, fly, trajectory)
from golf_env.ball.launch import Ball
from golf_env.errors import ConfigError

RPM = 2 * np.pi / 60
BALL = Ball()


def tour_drive(side_rpm=0.0):
    """TrackMan's tour-average drive: 167 mph ball speed, 10.9 deg launch, 2,686 rpm back spin."""
    v, la = 167 * MPH, np.radians(10.9)
    return np.array([[v * np.cos(la), 0.0, v * np.sin(la)]]), np.array([[0.0, -2686 * RPM, -side_rpm * RPM]])


def test_tour_drive_carries_275_yards():
    f = fly(*tour_drive()).row(0)
    assert f["carry_yd"] == pytest.approx(275, rel=0.05)
    assert f["carry_m"] == pytest.approx(f["carry_yd"] * YARD)
    # the rest of the TrackMan tour average: max height 32 yd, land at ~38 deg, ~7 s in the air
    assert f["apex_m"] / YARD == pytest.approx(32, rel=0.15)
    assert 34 < f["landing_angle_deg"] < 44
    assert 6.0 < f["flight_time_s"] < 7.5
    assert f["offline_m"] == pytest.approx(0.0, abs=1e-9)


def test_carry_is_converged_in_the_step():
    # the default step (0.1 s) against 2 ms, over drives from 50 to 80 m/s, 5-20 deg, 1,500-5,000 rpm
    rng = np.random.default_rng(0)
    n = 200
    v, la = rng.uniform(50, 80, n), np.radians(rng.uniform(5, 20, n))
    vel = np.stack([v * np.cos(la), np.zeros(n), v * np.sin(la)], 1)
    spin = np.stack([np.zeros(n), -rng.uniform(1500, 5000, n) * RPM, rng.uniform(-1500, 1500, n) * RPM], 1)
    a, b = fly(vel, spin).values, fly(vel, spin, dt=0.002).values
    for k in ("carry_m", "offline_m", "apex_m"):
        assert np.abs(a[k] - b[k]).max() < 0.01


def test_balls_flown_together_are_each_flown_alone():
    """The kernel flies blocks of 64 balls abreast (SIMD lanes; a ball that has landed rides along until its
    block's last lands): every ball of a mixed batch (150: two full blocks and a partial one; drives to
    wedges, a 12 m/s chip whose Reynolds number leaves the drag table, a knuckleball without spin, in a
    cross wind) gets bit for bit the flight it gets alone."""
    rng = np.random.default_rng(7)
    n = 150
    v, la = rng.uniform(12, 80, n), np.radians(rng.uniform(3, 45, n))
    vel = np.stack([v * np.cos(la), rng.uniform(-3, 3, n), v * np.sin(la)], 1)
    spin = np.stack([np.zeros(n), -rng.uniform(1500, 10000, n) * RPM, rng.uniform(-1500, 1500, n) * RPM], 1)
    spin[5] = 0.0
    air = Air(wind_mps=5.0, wind_from_deg=70.0)
    together = fly(vel, spin, air=air).values
    assert np.all(np.isfinite(together["carry_m"])) and together["carry_m"].min() < 15.0
    for b in range(n):
        alone = fly(vel[b:b + 1], spin[b:b + 1], air=air).values
        for k, val in alone.items():
            assert together[k][b] == val[0] or (np.isnan(val[0]) and np.isnan(together[k][b])), (b, k)


def test_vacuum_flight_is_the_parabola():
    v, la, h = 60.0, np.radians(25.0), 0.04
    vel = np.array([[v * np.cos(la), 0.0, v * np.sin(la)]])
    f = fly(vel, np.array([[0.0, -300.0, 0.0]]), aero=VACUUM, ball_height=h).row(0)
    g = 9.81
    vz = v * np.sin(la)
    drop = h - BALL.radius  # the ball's centre comes down to one radius above the ground
    t = (vz + np.sqrt(vz**2 + 2 * g * drop)) / g
    assert f["flight_time_s"] == pytest.approx(t, rel=1e-9)
    assert f["carry_m"] == pytest.approx(v * np.cos(la) * t, rel=1e-9)
    assert f["apex_m"] == pytest.approx(h + vz**2 / (2 * g), rel=1e-9)
    assert f["landing_spin_rpm"] == pytest.approx(300.0 / RPM, rel=1e-12)


def test_drag_only_flight_is_the_analytic_decay():
    # no gravity, constant C_D, no spin, shot straight down from a 20 m tee: v = V / (1 + k V t),
    # distance = ln(1 + k V t) / k with k = rho A C_D / 2m
    aero = AeroModel("constant drag", cd_re=(1e5,), cd0=(0.25,), cd_spin=0.0, cl_spin=(0.0,), cl=(0.0,),
                     spin_decay=0.0)
    V, h = 40.0, 20.0
    f = fly(np.array([[0.0, 0.0, -V]]), np.zeros((1, 3)), aero=aero, gravity=0.0, ball_height=h).row(0)
    k = Air().density * BALL.area * 0.25 / (2 * BALL.mass)
    d = h - BALL.radius
    assert f["landing_speed_mps"] == pytest.approx(V * np.exp(-k * d), rel=1e-7)
    assert f["flight_time_s"] == pytest.approx((np.exp(k * d) - 1) / (k * V), rel=1e-7)


def test_lift_only_flight_is_a_circle():
    # no gravity, no drag, constant C_L, no decay: the Magnus force turns the ball on a circle of radius
    # 2m / (rho A C_L) at constant speed; top spin turns it down toward a ground 60 m below
    aero = AeroModel("constant lift", cd_re=(1e5,), cd0=(0.0,), cd_spin=0.0, cl_spin=(0.0,), cl=(0.2,),
                     spin_decay=0.0)
    V, h = 50.0, 60.0
    f = fly(np.array([[V, 0.0, 0.0]]), np.array([[0.0, 200.0, 0.0]]), aero=aero, gravity=0.0,
            ball_height=h).row(0)
    r = 2 * BALL.mass / (Air().density * BALL.area * 0.2)
    d = h - BALL.radius
    assert f["landing_speed_mps"] == pytest.approx(V, rel=1e-9)
    assert f["carry_m"] == pytest.approx(np.sqrt(r**2 - (r - d) ** 2), rel=1e-6)
    assert f["flight_time_s"] == pytest.approx(r * np.arccos((r - d) / r) / V, rel=1e-6)


def test_energy_never_increases():
    t, pos, vel = trajectory(*(a[0] for a in tour_drive(1500)), dt=0.01)
    e = 0.5 * np.sum(vel**2, axis=1) + 9.81 * pos[:, 2]
    assert np.all(np.diff(e) < 1e-9 * e[0])
    assert e[-1] < 0.6 * e[0]  # drag takes a good part of it
    assert pos[-1, 2] == pytest.approx(BALL.radius - 0.04, abs=1e-9)


def test_side_spin_curves_the_ball_to_its_side():
    fade = fly(*tour_drive(800)).row(0)
    draw = fly(*tour_drive(-800)).row(0)
    assert fade["offline_m"] > 10 and draw["offline_m"] < -10
    assert fade["offline_m"] == pytest.approx(-draw["offline_m"], rel=1e-9)


def test_standard_atmosphere_density():
    # ISA: 1.2250 kg/m^3 at sea level and 15 C; 1.1117 at 1,000 m (8.5 C); 1.0066 at 2,000 m (2 C)
    assert Air().density == pytest.approx(1.2250, rel=1e-3)
    assert Air(temperature_c=8.5, altitude_m=1000).density == pytest.approx(1.1117, rel=1e-3)
    assert Air(temperature_c=2.0, altitude_m=2000).density == pytest.approx(1.0066, rel=1e-3)
    # thin, warm air carries a drive farther (Denver's extra ~5-8 %)
    sea = fly(*tour_drive()).row(0)["carry_m"]
    denver = fly(*tour_drive(), air=Air(temperature_c=15.0, altitude_m=1609)).row(0)["carry_m"]
    assert 1.03 < denver / sea < 1.12


def test_bad_air_and_aero_are_refused():
    with pytest.raises(Exception, match="altitude_m"):
        Air(altitude_m=20000)
    with pytest.raises(Exception, match="cl_spin"):
        dataclasses.replace(LYU_2018, cl_spin=(0.0, 0.1), cl=(0.0,))


# --- air: humidity and wind ----------------------------------------------------------------------

def test_moist_air_is_lighter():
    # moist air at 20 C and 50 % humidity: 1.1989 kg/m^3 (dry 1.2041); saturated 30 C air 1.1455
    assert Air(temperature_c=20.0).density == pytest.approx(1.2041, abs=2e-4)
    assert Air(temperature_c=20.0, humidity_pct=50.0).density == pytest.approx(1.1989, abs=5e-4)
    assert Air(temperature_c=30.0, humidity_pct=100.0).density == pytest.approx(1.1455, abs=1e-3)
    dry, humid = (fly(*tour_drive(), air=Air(temperature_c=30.0, humidity_pct=h)).row(0)["carry_m"] for h in (0, 100))
    assert humid > dry


def test_wind_profile_is_logarithmic():
    air = Air(wind_mps=5.0, wind_from_deg=0.0)
    u = air.wind_at(np.array([10.0, 1.0, 0.01, 100.0]))
    assert u[0] == pytest.approx([-5.0, 0.0, 0.0])           # the reference height: the given wind, against X
    assert u[1, 0] == pytest.approx(-5.0 * np.log(1 / 0.03) / np.log(10 / 0.03))
    assert np.all(u[2] == 0.0)                                # below the roughness length
    assert u[3, 0] / u[0, 0] == pytest.approx(np.log(100 / 0.03) / np.log(10 / 0.03))
    assert Air(wind_mps=5.0, wind_from_deg=90.0).wind == pytest.approx([0.0, 5.0, 0.0], abs=1e-12)  # from the right


def test_head_wind_shortens_a_drive_by_the_measured_amount():
    # Golf Australia's TrackMan test (Feb 2020): a 10 mph head wind took 16.5 m off a tour pro's stock drive;
    # the tour-average drive here loses that within 20 %, and a tail wind gives back less than a head wind
    # takes (TrackMan: 20 mph costs a 6-iron 39 yd and adds 23 yd)
    still = fly(*tour_drive()).row(0)["carry_m"]
    head = fly(*tour_drive(), air=Air(wind_mps=10 * MPH, wind_from_deg=0.0)).row(0)["carry_m"]
    tail = fly(*tour_drive(), air=Air(wind_mps=10 * MPH, wind_from_deg=180.0)).row(0)["carry_m"]
    assert still - head == pytest.approx(16.5, rel=0.2)
    assert 0 < tail - still < still - head


def test_cross_wind_drifts_the_ball_downwind_symmetrically():
    right = fly(*tour_drive(), air=Air(wind_mps=5.0, wind_from_deg=90.0)).row(0)
    left = fly(*tour_drive(), air=Air(wind_mps=5.0, wind_from_deg=-90.0)).row(0)
    assert right["offline_m"] < -5.0                          # blown left of the target line
    assert left["offline_m"] == pytest.approx(-right["offline_m"], rel=1e-9)
    assert left["carry_m"] == pytest.approx(right["carry_m"], rel=1e-9)


@pytest.mark.parametrize("field, value", [("humidity_pct", 101.0), ("wind_mps", -1.0), ("wind_mps", np.nan),
                                          ("wind_from_deg", 400.0)])
def test_bad_air_is_refused(field, value):
    with pytest.raises(ConfigError, match=field):
        Air(**{field: value})


def test_compiled_flight_feels_the_profile_at_the_balls_height():
    # a ball let down through a head wind without gravity or spin (constant drag): the compiled RK4
    # against an independent integration with Air.wind_at at the centre's height above the ground
    from scipy.integrate import solve_ivp

    air, h = Air(wind_mps=6.0, wind_from_deg=0.0), 5.0
    aero = AeroModel("const", cd_re=(1e5,), cd0=(0.3,), cd_spin=0.0, cl_spin=(0.0,), cl=(0.0,), spin_decay=0.0)
    q = air.density * BALL.area * 0.3 / (2 * BALL.mass)

    def rhs(t, y):
        u = y[3:] - air.wind_at(y[2])
        return np.concatenate([y[3:], -q * np.linalg.norm(u) * u])

    ground = lambda t, y: y[2] - BALL.radius
    ground.terminal, ground.direction = True, -1
    sol = solve_ivp(rhs, (0, 10), [0, 0, h, 0, 0, -4.0], events=ground, rtol=1e-11, atol=1e-12)
    f = fly(np.array([[0.0, 0.0, -4.0]]), np.zeros((1, 3)), aero=aero, air=air, gravity=0.0, ball_height=h,
            dt=0.002).row(0)
    assert sol.y_events[0][0][0] < -0.1  # blown back toward the golfer
    assert f["carry_along_m"] == pytest.approx(sol.y_events[0][0][0], rel=1e-6)
