"""Drive the club with grip motion from a CSV file (DESIGN section 6), here exported from the
default swing and read back: the same swing gives the same impact.

    python examples/grip_csv_motion.py [OUT_DIR]
"""

import sys
from pathlib import Path

from golf_env.impact import find_impact
from golf_env.motion import DefaultSwing, SampledGripMotion, write_grip_csv
from golf_env.simulate import simulate

out = Path(sys.argv[1] if len(sys.argv) > 1 else "out/example-csv")
out.mkdir(parents=True, exist_ok=True)
swing = DefaultSwing()
write_grip_csv(out / "grip.csv", swing.sample(0.002), derivatives=False)  # poses only, 500 Hz
motion = SampledGripMotion.from_csv(out / "grip.csv")  # rates from quintic + rotation splines
a, b = find_impact(simulate(motion=swing)), find_impact(simulate(motion=motion))
for key in ("club_speed_mps", "dynamic_loft_deg", "face_angle_deg", "loft_change_deg", "droop_deg"):
    print(f"{key:<18} analytic {a[key]:9.4f}   from CSV {b[key]:9.4f}")
