"""golf_env/SwingTuning-v2 on a recorded swing: the shipped capture through the mocap pipeline, then
the one-step tuning environment: the recorded swing as it is, with more tempo, and with the face
rolled open, each measured at impact.

    python examples/swing_tuning_recorded.py [OUT_DIR]

Needs pip install 'golf_env[mocap]' (ezc3d reads the C3D capture).
"""

import sys
from pathlib import Path

import gymnasium as gym
import numpy as np

import golf_env  # noqa: F401
from golf_env.club.catalog import get_club
from golf_env.mocap.pipeline import process_capture, write_recording

data = Path(__file__).resolve().parent / "data"
out = Path(sys.argv[1] if len(sys.argv) > 1 else "out/example-tuning")
folder = out / "recorded"
folder.mkdir(parents=True, exist_ok=True)
rec, cmp = process_capture(data / "synthetic_swing.c3d", get_club(), ["GRIP1", "GRIP2", "GRIP3"],
                           ["HEAD1", "HEAD2", "HEAD3"], data / "synthetic_calibration.c3d")
write_recording(folder, rec, cmp)
env = gym.make("golf_env/SwingTuning-v2", base=str(folder), target_speed_mph=110.0)
env.reset(seed=0)
for label, action in (("as recorded", [0, 0, 0, 0]), ("tempo +10 %", [1, 0, 0, 0]), ("tempo +5 %", [0.5, 0, 0, 0]),
                      ("face rolled 2.5 deg open", [0, 0.5, 0, 0]), ("released 2.5 deg earlier", [0, 0, -0.5, 0])):
    env.reset(seed=0)  # one swing an episode
    _, reward, _, _, info = env.step(np.array(action, dtype=np.float32))
    m = info["impact"]
    print(f"{label:<26} club speed {m['club_speed_mps']:6.2f} m/s  face {m['face_angle_deg']:+6.2f}  path "
          f"{m['club_path_deg']:+6.2f}  loft {m['dynamic_loft_deg']:6.2f} deg  reward {reward:.3f}")
print("the recorded swing tuned toward 110 mph")
