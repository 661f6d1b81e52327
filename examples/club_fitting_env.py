"""golf_env/ClubFitting-v2, the one-step fitting environment, searched by brute force: iron-byron's swing
(set up on driver-S) with lofts from 8 to 14 deg and three shaft stiffnesses: the carry, the offline
distance and the reward of each fit (carry over the base club's, less 0.02 per metre offline).

    python examples/club_fitting_env.py
"""

import gymnasium as gym

import golf_env  # noqa: F401

env = gym.make("golf_env/ClubFitting-v2").unwrapped
env.reset(seed=0)
print(f"base club {env.base.name} on {env.profile.name}: carry {env.base_result['carry_yd']:.1f} yd, "
      f"launch {env.base_result['launch_angle_deg']:.1f} deg, spin {env.base_result['back_spin_rpm']:.0f} rpm")
best = None
for ei in (0.8, 1.0, 1.25):
    row = []
    for loft in (8.0, 9.5, 11.0, 12.5, 14.0):
        env.reset(seed=0)  # one swing an episode
        _, reward, _, _, info = env.step(env.action_for(ei, 0.0, loft))
        row.append(f"{info['carry_yd']:5.1f}/{info['offline_m']:+5.1f}/{reward:.3f}")
        if best is None or reward > best[0]:
            best = (reward, ei, loft, info)
    print(f"EI x{ei:<5} carry yd / offline m / reward at loft 8, 9.5, 11, 12.5, 14 deg: " + "  ".join(row))
r, ei, loft, info = best
print(f"best fit: EI x{ei}, loft {loft} deg -> carry {info['carry_yd']:.1f} yd, offline {info['offline_m']:+.1f} m, "
      f"launch {info['launch_angle_deg']:.1f} deg, spin {info['back_spin_rpm']:.0f} rpm, reward {r:.3f}")
