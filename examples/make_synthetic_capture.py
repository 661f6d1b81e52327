"""Write the small synthetic capture shipped in examples/data (labelled synthetic): a full robot swing of
the default driver with a waggle and a pause at address, 500 Hz, 0.5 mm RMS noise bounded at 1 mm,
a 0.1 m grip triad, three gaps, one label swap, in a lab frame turned 25 deg (C3D in mm, Z up; the
same capture as CSV in mm, Y up), plus the static calibration trial; and a capture as labs share one
(``LAB_STYLE``: no calibration markers, 34 body markers, a long follow-through with a late gap, the
grip triad 0.32 m down the shaft; C3D in mm, Y up) with its marker-set file; and a capture as a public
data set shares a tour player's drive (``AS_IT_COMES``: 360 Hz, a small grip cluster off the shaft,
trimmed to the swing, the markers lost after impact, no ball marker, a strike; C3D in mm, Y up).

    python examples/make_synthetic_capture.py [OUT_DIR]
"""

import sys
from pathlib import Path

from golf_env.mocap import write_c3d, write_marker_csv
from golf_env.mocap.synthetic import (AS_IT_COMES, LAB_STYLE, lab_frame, marker_set_text, synthetic_calibration_trial,
                                      synthetic_capture)

out = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).parent / "data")
out.mkdir(parents=True, exist_ok=True)
lab = lab_frame(25.0, (1.0, -2.0, 0.0))
cap = synthetic_capture(lab=lab, seed=0)
write_c3d(out / "synthetic_swing.c3d", cap.captured, units="mm")
write_marker_csv(out / "synthetic_swing.csv", cap.captured, units="mm", vertical="y")
write_c3d(out / "synthetic_calibration.c3d", synthetic_calibration_trial(lab=lab, seed=1), units="mm")
labs = synthetic_capture(lab=lab, seed=2, **LAB_STYLE)
write_c3d(out / "lab_swing.c3d", labs.captured, units="mm", vertical="y")
(out / "lab_markers.yaml").write_text(marker_set_text(LAB_STYLE["triad_s"]))
trimmed = synthetic_capture(lab=lab, seed=3, **AS_IT_COMES)
write_c3d(out / "trimmed_swing.c3d", trimmed.captured, units="mm", vertical="y")
print(f"wrote {out}/trimmed_swing.c3d ({len(trimmed.captured.labels)} markers, 360 Hz, Y up, mm, trimmed to the swing)")
print(f"wrote {out}/lab_swing.c3d ({len(labs.captured.labels)} markers, Y up, mm) and lab_markers.yaml")
print(f"wrote {out}/synthetic_swing.c3d, synthetic_swing.csv and synthetic_calibration.c3d "
      f"({cap.captured.xyz.shape[0]} frames, {len(cap.captured.labels)} markers, gaps {cap.gaps}, swap {cap.swap})")
