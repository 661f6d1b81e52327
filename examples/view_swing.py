"""Look at a swing: simulate the default driver, then write a standalone animated page, two headless
frames (down the line and face-on, at impact), a short video and the deflection plots.

    python examples/view_swing.py [OUT_DIR]
"""

import sys
from pathlib import Path

import imageio.v3 as iio
import numpy as np

from golf_env.impact import find_impact
from golf_env.simulate import simulate
from golf_env.viz.html import swing_html
from golf_env.viz.plots import swing_plots
from golf_env.viz.render import Renderer, write_video
from golf_env.viz.scene import club_geometry, swing_pose

out = Path(sys.argv[1] if len(sys.argv) > 1 else "out/example-view")
out.mkdir(parents=True, exist_ok=True)
result = simulate("driver-S", "default", full_history=True)
report = find_impact(result)
t_imp = report["time_s"]
geometry = club_geometry(result.model)

# the page: 10x slower than life, the deformation shown 3x; open swing.html#t=impact to start at the strike
(out / "swing.html").write_text(swing_html(result, fps=30, slowdown=10, exaggerate=3.0, impact_time=t_imp,
                                           caption="driver-S, default downswing (deformation x3)"))

# headless frames of the node just before the strike, from both fixed cameras
i = int(np.searchsorted(result.t, t_imp)) - 1
pose = swing_pose(result, geometry)
for camera in ("down-the-line", "face-on"):
    with Renderer(geometry, 640, 480, camera=camera) as renderer:
        for j in range(0, i + 1, 10):  # the face centre's trail up to impact
            frame = renderer.render(pose, j)
        frame = renderer.render(pose, i)
    iio.imwrite(out / f"impact-{camera}.png", frame)
    print(f"{camera}: frame {frame.shape} at t = {result.t[i]:.3f} s, head at "
          f"{np.array2string(pose.head_origin[i], precision=3)} m (W)")

n = write_video(swing_pose(result, geometry, fps=30, slowdown=5), geometry, out / "swing.mp4", fps=30,
                width=480, height=360)
paths = swing_plots(result, report, out)
print(f"impact at {t_imp:.4f} s: club speed {report['club_speed_mps']:.2f} m/s, droop {report['droop_deg']:+.2f} deg, "
      f"loft change {report['loft_change_deg']:+.2f} deg")
print(f"wrote {out}/swing.html, impact-*.png, swing.mp4 ({n} frames) and {len(paths)} plot files")
