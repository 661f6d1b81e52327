"""Numbers every layer shares (SI): the ball, the impact window, gravity, unit conversions.

The impact rule itself (DESIGN section 5) is stated in ``golf_env.impact``; these are its numbers.
"""

#: ball radius (m); the ball's centre is the origin of the world frame W at address
BALL_RADIUS = 0.021335
#: a crossing of the plane x = -R_b counts as impact only within this distance (m) of the ball in y and z
IMPACT_WINDOW = 0.1
#: standard gravity (m/s^2), along -Z_W
GRAVITY = 9.81
#: metres per second in one mile per hour
MPH = 0.44704
#: metres in one inch
INCH = 0.0254
