"""What an agent perceives when it does not see the full state: rcssserver's visual
quantisation of the objects it sees (``TrialRules.vision``; off by default, as keeperlab's
agents see the full state).

rcssserver reports a seen object's distance quantised in log space,
d' = q(exp(q(ln d, 0.1)), 0.1), and its direction rounded to whole degrees (server.conf
``quantize_step`` 0.1; ``player.cpp`` visual sensor). The relative distance error is about
+-5 %. Velocities are left exact here, and neither the limited view cone nor the neck is
modelled. Positions are global-frame metres.
"""

import math

from .geometry import norm
from .jit import kernel
from .state import ATTACKER, BX, BY, KEEPER, PX, PY

QUANTIZE_STEP = 0.1  # server.conf quantize_step (players and ball)
DISTANCE_STEP = 0.1  # m, the final rounding of the reported distance
DIRECTION_STEP = 1.0  # deg


@kernel
def quantise(value, step):
    return math.floor(value / step + 0.5) * step


@kernel
def seen_position(viewer_x, viewer_y, x, y):
    """Where a viewer at (viewer_x, viewer_y) believes an object at (x, y) is."""
    dx = x - viewer_x
    dy = y - viewer_y
    d = norm(dx, dy)
    if d <= 0.0:
        return x, y
    seen_d = quantise(math.exp(quantise(math.log(d), QUANTIZE_STEP)), DISTANCE_STEP)
    seen_dir = math.radians(quantise(math.degrees(math.atan2(dy, dx)), DIRECTION_STEP))
    return viewer_x + seen_d * math.cos(seen_dir), viewer_y + seen_d * math.sin(seen_dir)


@kernel
def perceive(state, viewer, out):
    """Copy ``state`` into ``out`` with the ball and the other player moved to where the
    player block ``viewer`` sees them."""
    out[:] = state
    vx = state[viewer + PX]
    vy = state[viewer + PY]
    out[BX], out[BY] = seen_position(vx, vy, state[BX], state[BY])
    other = KEEPER if viewer == ATTACKER else ATTACKER
    out[other + PX], out[other + PY] = seen_position(vx, vy, state[other + PX],
                                                     state[other + PY])
