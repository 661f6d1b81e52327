"""Many swings at once: 500 repeats of the default swing with robot-like jitter, integrated as one
batch, and the spread of the impact metrics (mean +- standard deviation).

    python examples/batch_repeats.py
"""

import time

import numpy as np

from golf_env.motion import DefaultSwing, MotionBatch
from golf_env.impact import find_impacts
from golf_env.simulate import simulate_batch

rng = np.random.default_rng(1)
n = 500
motions = MotionBatch(DefaultSwing(), speed_scale=1 + 0.005 * rng.standard_normal(n),
                      time_shift=0.001 * rng.standard_normal(n), offset=0.002 * rng.standard_normal((n, 3)))
t0 = time.perf_counter()
batch = simulate_batch("driver-S", motions)
reports = find_impacts(batch)
print(f"{n} swings simulated and analysed in {time.perf_counter() - t0:.2f} s")
for key in ("club_speed_mps", "dynamic_loft_deg", "face_angle_deg", "loft_change_deg", "impact_toe_offset_m"):
    v = np.array([r[key] for r in reports if r.impact])
    print(f"{key:<22} {v.mean():9.4f} +- {v.std():.4f}")
