name: tour-average
description: a PGA Tour average driver delivery, 113 mph, slightly descending blow, golfer-like repeatability
source: "reference numbers section 3.2: TrackMan tour driver ~113 mph, attack -1.3 deg (2004-08 table)"
robot:
  style: passive-wrist
  arm_length_m: 0.62
setup:
  handedness: right
  path_deg: 0.0
  attack_deg: -1.3
target:
  club_speed_mph: 113.0
repeatability:
  speed_sd_pct: 1.0
  timing_sd_ms: 1.5
  setup_sd_mm: [4.0, 4.0, 3.0]
  aim_sd_deg: 0.5
