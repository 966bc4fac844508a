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

import numpy as np

from .geometry import direction_deg, norm
from .jit import kernel
from .state import ATTACKER, BX, BY, KEEPER, PX, PY

QUANTIZE_STEP = 0.1  # server.conf quantize_step (players and ball)
DISTANCE_STEP = 0.1  # m, the final rounding of the reported distance
DIRECTION_STEP = 1.0  # deg


@kernel
def quantise(value, step):
    return math.floor(value / step + 0.5) * step


# The reported distance depends on the distance only through round(ln d / 0.1), and the
# reported direction is a whole degree: both are read from tables of the very expressions
# (built by these kernels, so every entry has the bits the expression gives).
LOG_STEPS_MIN, LOG_STEPS_MAX = -100, 100  # round(ln d / 0.1): d from 4.5e-5 m to 2.2e4 m


@kernel
def _seen_distance_of_steps(steps):
    return quantise(math.exp(steps * QUANTIZE_STEP), DISTANCE_STEP)


@kernel
def _seen_distance_table():
    out = np.empty(LOG_STEPS_MAX - LOG_STEPS_MIN + 1)
    for k in range(LOG_STEPS_MIN, LOG_STEPS_MAX + 1):
        out[k - LOG_STEPS_MIN] = _seen_distance_of_steps(k)
    return out


@kernel
def _direction_tables():
    """cos and sin of every whole degree from -180 to 180, as radians(degree) gives them."""
    out = np.empty((2, 361))
    for k in range(-180, 181):
        rad = math.radians(k * DIRECTION_STEP)
        out[0, k + 180] = math.cos(rad)
        out[1, k + 180] = math.sin(rad)
    return out


SEEN_DISTANCE = _seen_distance_table()
DIRECTION_COS_SIN = _direction_tables()


@kernel
def seen_distance(d):
    """rcssserver's reported distance of an object ``d`` m away (d > 0):
    q(exp(q(ln d, 0.1)), 0.1)."""
    steps = math.floor(math.log(d) / QUANTIZE_STEP + 0.5)  # q(ln d, 0.1) / 0.1
    if LOG_STEPS_MIN <= steps <= LOG_STEPS_MAX:
        return SEEN_DISTANCE[steps - LOG_STEPS_MIN]
    return _seen_distance_of_steps(steps)


@kernel
def seen_position(viewer_x, viewer_y, x, y):
    """Where a viewer at (viewer_x, viewer_y) believes an object at (x, y) is."""
    dx = x - viewer_x
    dy = y - viewer_y
    return seen_position_at(viewer_x, viewer_y, x, y, norm(dx, dy), direction_deg(dx, dy))


@kernel
def seen_position_at(viewer_x, viewer_y, x, y, d, direction):
    """:func:`seen_position` given the object's distance ``d`` = norm(x - viewer_x,
    y - viewer_y) and ``direction`` = direction_deg of the same difference (deg), which a
    caller that has already computed them passes on."""
    if d <= 0.0:
        return x, y
    seen_d = seen_distance(d)
    degree = math.floor(direction / DIRECTION_STEP + 0.5) + 180
    return (viewer_x + seen_d * DIRECTION_COS_SIN[0, degree],
            viewer_y + seen_d * DIRECTION_COS_SIN[1, degree])


@kernel
def copy_state(state, out):
    """``out[:] = state`` for two distinct arrays of one size, element by element: numba's
    slice assignment first checks whether the two overlap, and took 55 ns for a state where
    this loop takes 14."""
    for i in range(state.shape[0]):
        out[i] = state[i]


@kernel
def perceive(state, viewer, out):
    """Copy ``state`` into ``out`` with the ball and the other player moved to where the
    player block ``viewer`` sees them."""
    copy_state(state, out)
    vx = state[viewer + PX]
    vy = state[viewer + PY]
    out[BX], out[BY] = seen_position(vx, vy, state[BX], state[BY])
    other = KEEPER if viewer == ATTACKER else ATTACKER
    out[other + PX], out[other + PY] = seen_position(vx, vy, state[other + PX],
                                                     state[other + PY])
