name: usga-ods
description: USGA Overall Distance Standard test swing, servo-electric Golf Laboratories
  robot at 120 mph
source: 'reference numbers section 4: ODS since 2004 at 120 mph (Golf Laboratories
  robot, USGA)'
robot:
  style: programmed
  arm_length_m: 0.62
  programmed:
    t_s:
    - 0.0
    - 0.1
    arm_deg:
    - -152.579
    - -152.533
    - -150.675
    - -143.204
    - -128.575
    - -106.83
    - -78.507
    - -62.393
    - -46.567
    - -31.037
    - -16.878
    - -5.148
    - 3.354
    - 8.161
    - 9.192
    - 7.036
    - 3.27
    - -0.3
    - -2.78
    - -4.491
    club_deg:
    - -223.087
    - -223.018
    - -222.656
    - -220.935
    - -216.398
    - -206.341
    - -187.295
    - -173.407
    - -157.297
    - -138.369
    - -116.937
    - -93.436
    - -68.188
    - -41.178
    - -12.042
    - 19.414
    - 52.465
    - 86.195
    - 120.617
    - 155.978
setup:
  handedness: right
  path_deg: 0.0
  attack_deg: 0.0
target:
  club_speed_mph: 120.0
repeatability:
  speed_sd_pct: 0.3
  timing_sd_ms: 0.3
  setup_sd_mm:
  - 0.5
  - 0.5
  - 0.5
  aim_sd_deg: 0.05
