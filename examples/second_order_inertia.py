"""The head's inertial forces to second order in the deflections (``ModelOptions.second_order_inertia``,
off by default) on the catalogue drivers' default swing: what they change at impact. Against the
beam-element reference they bring club speed and path in (``golf-env validate --inertia second-order``;
README, validation).

    python examples/second_order_inertia.py
"""

from golf_env.club.catalog import get_club
from golf_env.dynamics.model import ModelOptions
from golf_env.impact import find_impact
from golf_env.simulate import simulate

KEYS = ("club_speed_mps", "face_angle_deg", "club_path_deg", "loft_change_deg", "droop_deg", "lead_deflection_m")
print(f"{'club':<10}" + "".join(f"{k.rsplit('_', 1)[0]:>17}" for k in KEYS))
for name in ("driver-L", "driver-R", "driver-S", "driver-X"):
    first, second = (find_impact(simulate(get_club(name), "default", options=ModelOptions(second_order_inertia=so)))
                     for so in (False, True))
    cells = [f"{second[k] - first[k]:+17.4f}" if not k.endswith("_m") else f"{1e3 * (second[k] - first[k]):+14.2f} mm"
             for k in KEYS]
    print(f"{name:<10}" + "".join(cells))
print("second order minus first order at impact (m/s, deg, mm)")
