"""Swing robots from robot_profiles/: calibrate each for a club, then 100 noisy repeats of one.

    python examples/robot_test_swings.py [CLUB]
"""

import sys

import numpy as np

from golf_env.club import load_club
from golf_env.impact import find_impact, find_impacts
from golf_env.robots import list_profiles, load_profile
from golf_env.simulate import simulate, simulate_batch

club = load_club(sys.argv[1] if len(sys.argv) > 1 and not sys.argv[1].startswith("/") else "driver-S")
for name in list_profiles():
    prof = load_profile(name)
    rep = find_impact(simulate(prof.mounted(club), prof.motion(club)))  # calibrated to the target speed
    print(f"{name:<15} target {prof.target_speed_mph:5.1f} mph -> {rep['club_speed_mps'] / 0.44704:6.2f} mph, "
          f"attack {rep['attack_angle_deg']:+5.2f} deg, path {rep['club_path_deg']:+5.2f} deg, "
          f"face to path {rep['face_to_path_deg']:+5.2f} deg")
prof = load_profile("iron-byron")
reports = find_impacts(simulate_batch(club, prof.sample(100, seed=0, club=club)))
speed = np.array([r["club_speed_mps"] for r in reports])
print(f"iron-byron, 100 repeats: {speed.mean():.3f} +- {speed.std(ddof=1):.3f} m/s")
