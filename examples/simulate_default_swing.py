"""Simulate the default driver on the default downswing and print the impact report.

    python examples/simulate_default_swing.py [OUT_DIR]
"""

import sys
from pathlib import Path

from golf_env.impact import find_impact
from golf_env.simulate import simulate

out = Path(sys.argv[1] if len(sys.argv) > 1 else "out/example-default")
out.mkdir(parents=True, exist_ok=True)
result = simulate("driver-S", "default", full_history=True)  # the whole motion (saved below)
report = find_impact(result)
print(report.table())
F, M = result.grip_wrench
i = abs(result.t - report["time_s"]).argmin()
print(f"grip force at impact {abs(F[i]).max():.0f} N (max component), shaft tension {result.shaft_tension[i]:.0f} N")
report.to_json(out / "impact.json")
result.save_csv(out / "swing.csv")
print(f"wrote {out}/impact.json and {out}/swing.csv")
