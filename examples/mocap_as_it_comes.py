"""A capture as a public data set shares a tour player's drive (the shipped synthetic
``trimmed_swing.c3d``: 360 Hz, a small grip cluster off the shaft, trimmed to the swing, the markers
lost after impact, no ball marker, no trial or marker set): its inventory and suggested command,
then the pipeline with the marker names only, and what the capture-alone calibration assumed.

    python examples/mocap_as_it_comes.py [OUT_DIR]
"""

import json
import sys
from pathlib import Path

from golf_env.cli import main

capture = Path(__file__).parent / "data" / "trimmed_swing.c3d"
out = Path(sys.argv[1] if len(sys.argv) > 1 else "out/example-mocap-as-it-comes")
assert main(["mocap", str(capture), "--list"]) == 0
assert main(["mocap", str(capture), "--grip-markers", "GRIP1,GRIP2,GRIP3", "--head-markers", "HEAD1,HEAD2,HEAD3",
             "--out", str(out)]) == 0
cmp = json.loads((out / "comparison.json").read_text())
print(f"\ncalibrated from the {cmp['calibration']['method']} alone, assuming:")
for a in cmp["calibration"]["assumptions"]:
    print(f"  - {a}")
sens = cmp["calibration"]["sensitivity_per_mm"]["tip_along_shaft"]
print(f"a 10 mm error in the tip's place along the shaft moves the simulated speed by "
      f"{10 * sens['simulated.club_speed_mps']:+.2f} m/s and the measured by {10 * sens['measured.club_speed_mps']:+.2f}")
