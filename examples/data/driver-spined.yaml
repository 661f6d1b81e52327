# A 45 in driver with a tapered, slightly spined shaft (SI units; s measured from the butt).
name: driver-spined
description: example club with a spine (EI_z 4 % softer than EI_y), polynomial GJ
flex: S
shaft:
  length: 1.143
  clamp: 0.18
  EI_y: {table: [[0.0, 78.0], [0.3, 67.0], [0.7, 35.0], [1.0, 19.5], [1.143, 16.4]]}
  EI_z: {table: [[0.0, 75.0], [0.3, 64.3], [0.7, 33.6], [1.0, 18.7], [1.143, 15.7]]}
  spine_angle_deg: 20.0
  GJ: {poly: [45.0, -30.0]}
  EA: 2.5e6
  mass_per_length: {table: [[0.0, 0.062], [1.143, 0.048]]}
  rotary_inertia: 1.2e-6
  damping_ratio: 0.01
head:
  mass: 0.200
  cg: [-0.025, -0.030, -0.008]
  inertia: [[2.843e-4, 0.5302e-4, -0.733e-4], [0.5302e-4, 4.085e-4, 0.0005e-4], [-0.733e-4, 0.0005e-4, 5.679e-4]]
  face_center: [0.015, -0.035, -0.005]
  loft_deg: 10.5
  lie_deg: 58.0
  face_angle_deg: 0.0
