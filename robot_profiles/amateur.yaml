name: amateur
description: the average male recreational golfer's driver speed, 93 mph, descending blow and a wider spread
source: "reference numbers section 3.2: average male recreational golfer ~93 mph (USGA/R&A, 2024)"
robot:
  style: passive-wrist
  arm_length_m: 0.60
setup:
  handedness: right
  path_deg: -1.0
  attack_deg: -2.0
target:
  club_speed_mph: 93.0
repeatability:
  speed_sd_pct: 2.5
  timing_sd_ms: 3.0
  setup_sd_mm: [8.0, 8.0, 6.0]
  aim_sd_deg: 1.0
