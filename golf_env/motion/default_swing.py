"""The built-in default drive: the passive-wrist swing robot with its default pendulum drive.

A planar double pendulum (arm + wrist-hinged rigid club) in the plane through the target line and
the shaft at square address (see ``golf_env.motion.robot``): a hub torque that ramps up from the
top and brakes before impact, a torque-limited wrist hold released at 0.19 s with a modest
uncocking torque. So the release, the hands slowing before impact (13 m/s peak, 1.7 m/s at impact)
and the late rise of the club's angular velocity (42 rad/s at impact) are what a double pendulum
does; nothing is switched off at impact. The parameters (``PendulumDrive`` defaults) come from
``benchmarks/tune_default_swing.py``: 47 m/s face-centre speed, 0.275 s from the top, and shaft
deflections in the published ranges.
"""

from __future__ import annotations

from golf_env.club.catalog import get_club
from golf_env.motion.robot import PendulumDrive, SwingRobot

__all__ = ["DefaultSwing"]


class DefaultSwing(SwingRobot):
    """The default downswing (t = 0 at the top, impact at ``downswing_time`` ~0.275 s).

    Parameters
    ----------
    club : ClubSpec, optional
        The club (lie, rigid inertia, face centre); the default catalogue driver if omitted.
    full_swing : bool
        Start at address (0.3 s at rest), take the club back to the top (0.8 s), then swing down.
    follow_through : float
        Time simulated after impact (s).
    **drive : PendulumDrive fields
        Override pendulum parameters (hub_torque, release_time, ...).
    """

    def __init__(self, club=None, full_swing: bool = False, follow_through: float = 0.03, **drive):
        club = get_club() if club is None else club
        super().__init__(club, PendulumDrive(**drive), full_swing=full_swing, follow_through=follow_through,
                         name="default-swing" + ("-full" if full_swing else ""))
