"""Step-wise control, as a Gymnasium environment will do it: 4 robots' joints driven by hub and wrist
torques 10 ms at a time (``PendulumJoints``), their rig's forward kinematics at the RK4 stage times
(``RobotRig``), and a batch of 4 flexible clubs (``ClubPhysics``) stepped on them, reading the face
centre, club speed, shaft tension and the streaming impact detector after every step.

    python examples/club_physics_stepping.py
"""

import numpy as np

from golf_env.club.catalog import get_club
from golf_env.dynamics import ClubModel, ClubPhysics
from golf_env.motion.robot import PendulumDrive, PendulumJoints, SwingRobot, law_torques

n, dt, control = 4, 1e-3, 10  # clubs, RK4 step (s), RK4 steps per control step
club = get_club()
drive = PendulumDrive()
rig = SwingRobot(club, drive).rig  # the passive-wrist robot's geometry, placed for the default swing
joints = PendulumJoints(club, rig.plane, rig.arm_length, n=n)
joints.reset([drive.arm_top, drive.arm_top + drive.beta0, 0.0, 0.0])
physics = ClubPhysics(ClubModel.build(club), n, dt)
gain = np.array([0.96, 0.98, 1.0, 1.02])  # each robot's hub torque, relative to the law's
params = drive.params(club, rig.plane, rig.arm_length)


def frames(t, ang, rate, acc):
    """Club-frame kinematics (n, samples) of the joint samples (n, samples, 2) through the rig."""
    z = np.zeros(ang.shape[0] * ang.shape[1])
    k = rig.kinematics(np.repeat(t[None], n, 0).ravel(), *[(ang[..., j].ravel(), rate[..., j].ravel(),
                                                            acc[..., j].ravel()) for j in (0, 1)], (z, z, z))
    return k.map(lambda a: a.reshape((n, t.size) + a.shape[1:]))


t = 0.0
for step in range(40):
    tau = np.array([law_torques(params, t, joints.state[b]) for b in range(n)])  # the "policy": the law
    ang, rate, acc = joints.step(gain * tau[:, 0], tau[:, 1], control * dt, 2 * control)
    kin = frames(t + 0.5 * dt * np.arange(2 * control + 1), ang, rate, acc)
    if step == 0:
        physics.reset(kin)
    physics.step(kin)
    t += control * dt
    if step % 5 == 4 or np.all(physics.impact_node >= 0):
        speed = ", ".join(f"{v:5.1f}" for v in physics.club_speed())
        print(f"t = {t:.3f} s  club speed [{speed}] m/s  tension {physics.shaft_tension().max():6.0f} N  "
              f"struck: {(physics.impact_node >= 0).astype(int)}")
    if np.all(physics.impact_node >= 0):
        break
strike = physics.t0 + dt * (physics.impact_node + 1)
print(f"each club struck the ball's plane just before t = {', '.join(f'{x:.3f}' for x in strike)} s "
      "(a stronger hub strikes earlier); status", physics.status)
