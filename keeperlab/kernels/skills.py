"""librcsc body skills shared by the attacker and the keepers: they turn a goal (a point to go
to, a ball to intercept, an angle to face) into one body command (model §3.1, §4.4 GoToPoint).
Global frame, metres, degrees.
"""

import math

from ..constants import (
    DASH_POWER_RATE,
    INERTIA_MOMENT,
    MAX_MOMENT,
    MAX_POWER,
    PLAYER_DECAY,
    RECOVER_DEC_THR,
    STAMINA_INC_MAX,
    STAMINA_MAX,
)
from . import commands as cmd
from .geometry import direction_deg, normalize_deg
from .jit import kernel
from .state import BODY, BX, EFFORT, PVX, PVY, PX, PY, RECOVER_MODE, RECOVERY, STAMINA

GO_TO_DIR_THRESHOLD = 15.0  # deg, librcsc Body_GoToPoint default angle threshold
STAMINA_RESERVE = RECOVER_DEC_THR * STAMINA_MAX + 1.0  # stamina kept by safety dash power
NORMAL_DASH_RATE = 1.7  # Strategy::get_normal_dash_power: min(1.7 x stamina_inc, max power)
RECOVER_MODE_ENTER = 0.5  # recover mode below 0.5 stamina_max (HFO src/strategy.cpp:1167) ...
RECOVER_MODE_LEAVE = 0.7  # ... until above 0.7 stamina_max (strategy.cpp:1171)
RECOVER_MODE_DASH = 25.0  # stamina_inc - 25 in recover mode (strategy.cpp:1195)


@kernel
def set_command(command, kind, first, second):
    command[0] = kind
    command[1] = first
    command[2] = second


@kernel
def safety_dash_power(state, p, power):
    """Limit |power| so that stamina stays above the recovery-decay threshold (librcsc
    ``StaminaModel::getSafetyDashPower``; a backward dash costs twice its power)."""
    available = max(0.0, state[p + STAMINA] - STAMINA_RESERVE)
    if power < 0.0:
        return -min(-power, 0.5 * available)
    return min(power, available)


@kernel
def update_recover_mode(state, p):
    """``Strategy::get_normal_dash_power``'s recover mode, a flag with hysteresis: on once
    stamina is under half of stamina_max, off again above 70 % (HFO src/strategy.cpp:1163-1176).
    The real player updates it whenever it computes a dash power; here it is updated every
    cycle from the stamina, which differs only if stamina crosses a threshold between two
    such calls."""
    if state[p + STAMINA] < RECOVER_MODE_ENTER * STAMINA_MAX:
        state[p + RECOVER_MODE] = 1.0
    elif state[p + STAMINA] > RECOVER_MODE_LEAVE * STAMINA_MAX:
        state[p + RECOVER_MODE] = 0.0


@kernel
def normal_dash_power(state, p, defender):
    """``Strategy::get_normal_dash_power`` for a lone player (HFO src/strategy.cpp:1145-1240).

    Full power while our defence line is ahead of the player and the ball within 20 m of it
    (strategy.cpp:1184). For a lone ``defender`` (the keeper) librcsc's defence line is the
    ball's x in its own frame (``WorldModel::updateOurDefenseLine``, world_model.cpp:3721-3811:
    the line of a team with one player is 0, pulled back to the ball behind it), so the
    keeper dashes at full power whenever the ball is in front of it (the ball is then always
    within 20 m of the line); the lone attacker's line is 0, never ahead of it. Otherwise
    45 x recovery - 25 in recover mode, else 1.7 x 45 x recovery ("normal mode"; the
    kickable-teammate, offside-area and opponent-ball branches need teammates or an offside
    line and are left out)."""
    if defender and state[BX] < state[p + PX]:
        return MAX_POWER
    inc = STAMINA_INC_MAX * state[p + RECOVERY]
    if state[p + RECOVER_MODE] > 0.0:
        return max(0.0, inc - RECOVER_MODE_DASH)
    return min(NORMAL_DASH_RATE * inc, MAX_POWER)


@kernel
def turn_moment_for(state, p, angle_error):
    """The turn moment that rotates the body by ``angle_error`` degrees at the current speed."""
    speed = math.hypot(state[p + PVX], state[p + PVY])
    return min(max(angle_error * (1.0 + INERTIA_MOMENT * speed), -MAX_MOMENT), MAX_MOMENT)


@kernel
def turn_to_angle(state, p, angle, command):
    set_command(command, cmd.TURN, turn_moment_for(state, p, normalize_deg(angle - state[p + BODY])), 0.0)


@kernel
def turn_to_point(state, p, tx, ty, command):
    turn_to_angle(state, p, direction_deg(tx - state[p + PX], ty - state[p + PY]), command)


@kernel
def inertia_final_point(state, p):
    f = 1.0 / (1.0 - PLAYER_DECAY)
    return state[p + PX] + state[p + PVX] * f, state[p + PY] + state[p + PVY] * f


@kernel
def go_to_point(state, p, tx, ty, tolerance, max_power, dir_threshold, back_ok, command):
    """librcsc ``Body_GoToPoint``: turn when the target direction is off by more than
    max(dir_threshold, asin(tolerance / distance)), otherwise dash with the power needed to
    bring the inertia end point onto the target (at most ``max_power``, stamina-limited).
    With ``back_ok`` a target behind the body is approached by dashing backwards.
    Returns False, issuing nothing, when the inertia end point is within ``tolerance``.
    """
    ix, iy = inertia_final_point(state, p)
    d = math.hypot(tx - ix, ty - iy)
    if d < tolerance:
        return False
    target_dir = direction_deg(tx - state[p + PX], ty - state[p + PY])
    error = normalize_deg(target_dir - state[p + BODY])
    threshold = max(dir_threshold, math.degrees(math.asin(min(1.0, tolerance / d))))
    sign = 1.0
    if back_ok and abs(error) > 180.0 - threshold:
        sign = -1.0
    elif abs(error) > threshold:
        turn_to_angle(state, p, target_dir, command)
        return True
    needed = d * (1.0 - PLAYER_DECAY) / (state[p + EFFORT] * DASH_POWER_RATE)
    power = safety_dash_power(state, p, sign * min(max_power, needed))
    set_command(command, cmd.DASH, power, 0.0)
    return True
