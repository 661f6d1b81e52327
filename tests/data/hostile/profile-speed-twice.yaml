name: iron-byron
description: True Temper / Battelle Iron Byron as the USGA ran it, a constant 109
  mph, one arm on a driven hub and a free-hinged wrist
source: 'reference numbers section 4: USGA Iron Byron 109 mph (1974-2004); free hinge
  wrist; Manning: repeatable within half a percent'
robot:
  style: passive-wrist
  arm_length_m: 0.62
  passive_wrist: {}
setup:
  handedness: right
  path_deg: 0.0
  attack_deg: -1.0
target:
  club_speed_mph: 109.0
  club_speed_mps: 10.0
repeatability:
  speed_sd_pct: 0.5
  timing_sd_ms: 0.5
  setup_sd_mm:
  - 1.0
  - 1.0
  - 1.0
  aim_sd_deg: 0.1
