"""A recorded swing through the pipeline: the shipped synthetic C3D -> grip motion -> simulation, and
the measured vs simulated head at impact.

    python examples/mocap_pipeline.py [OUT_DIR]
"""

import sys
from pathlib import Path

from golf_env.cli import main

data = Path(__file__).parent / "data"
out = sys.argv[1] if len(sys.argv) > 1 else "out/example-mocap"
sys.exit(main(["mocap", str(data / "synthetic_swing.c3d"), "--grip-markers", "GRIP1,GRIP2,GRIP3",
               "--head-markers", "HEAD1,HEAD2,HEAD3", "--calibration", str(data / "synthetic_calibration.c3d"),
               "--out", out]))
