name: golflabs-draw
description: "Golf Laboratories servo robot programmed for a draw, 100 mph, in-to-out path (+3 deg) with the face closed to the path: a draw"
source: "reference numbers section 4: Golf Labs robots program straight, draw and fade deliveries (5-130 mph)"
robot:
  style: programmed
  arm_length_m: 0.62
  programmed:
    t_s:      [0.0000, 0.0275, 0.0550, 0.0825, 0.1100, 0.1375, 0.1649, 0.1787, 0.1917, 0.2047, 0.2177, 0.2308, 0.2438, 0.2568, 0.2698, 0.2828, 0.2959, 0.3089, 0.3219, 0.3349]
    arm_deg:  [-152.579, -152.533, -150.675, -143.204, -128.575, -106.830, -78.507, -62.393, -46.567, -31.037, -16.878, -5.148, 3.354, 8.161, 9.192, 7.036, 3.270, -0.300, -2.780, -4.491]
    club_deg: [-223.087, -223.018, -222.656, -220.935, -216.398, -206.341, -187.295, -173.407, -157.297, -138.369, -116.937, -93.436, -68.188, -41.178, -12.042, 19.414, 52.465, 86.195, 120.617, 155.978]
    roll_deg: [29.142, 25.992, 22.842, 19.692, 16.541, 13.391, 10.241, 8.666, 7.174, 5.682, 4.190, 2.699, 1.207, -0.285, -1.777, -3.268, -4.760, -6.252, -7.744, -9.235]
setup:
  handedness: right
  path_deg: 3.0
  attack_deg: 1.0
target:
  club_speed_mph: 100.0
repeatability:
  speed_sd_pct: 0.3
  timing_sd_ms: 0.3
  setup_sd_mm: [0.5, 0.5, 0.5]
  aim_sd_deg: 0.05
