"""librcsc body skills shared by the attacker and the keepers: they turn a goal (a point to go
to, a ball to intercept, an angle to face) into one body command (model §3.1, §4.4 GoToPoint).
Global frame, metres, degrees.
"""

import math

from ..constants import (
    DASH_ANGLE_STEP,
    DASH_POWER_RATE,
    INERTIA_MOMENT,
    MAX_MOMENT,
    MAX_POWER,
    PLAYER_DECAY,
    PLAYER_SPEED_MAX,
    RECOVER_DEC_THR,
    STAMINA_INC_MAX,
    STAMINA_MAX,
)
from . import commands as cmd
from .geometry import direction_deg, norm, normalize_deg, unit_deg
from .jit import kernel
from .physics import dash_direction_rate
from .state import BODY, BX, EFFORT, PVX, PVY, PX, PY, RECOVER_MODE, RECOVERY, STAMINA

GO_TO_DIR_THRESHOLD = 15.0  # deg, librcsc Body_GoToPoint default angle threshold
GO_TO_CYCLES = 100  # Body_GoToPoint2010's default reach cycle (body_go_to_point2010.h)
ADJUSTABLE_DISTANCE = 1.0  # m beyond the tolerance for an omni dash (body_go_to_point2010.cpp:56)
ADJUST_MAX_ANGLE = 100.0  # deg: omni dashes up to 100 deg off the body ("Magic Number")
BACK_MODE_DISTANCE = 2.0  # m: a target this near and behind is approached backwards (doTurn)
BACK_MODE_STAMINA = 500.0  # stamina above the recovery threshold the back mode needs
GO_TO_MIN_ACCEL = 0.05  # m/cycle^2: a smaller required acceleration is no dash (doDash)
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
    speed = norm(state[p + PVX], state[p + PVY])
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
def _adjust_dash(state, p, rel_x, rel_y, tolerance, max_power, dir_threshold, cycle, command):
    """``Body_GoToPoint2010::doAdjustDash`` (body_go_to_point2010.cpp:225-433): a target within
    ``tolerance`` + 1 m of the inertia point, sideways by ``tolerance`` or more and more than
    ``dir_threshold`` off the body, is approached by an omni-directional dash (+-45, +-90 deg,
    within 90 deg of it) of up to 3 dashes planned, the first sent, when that ends within
    ``tolerance``: the nearest end (within 0.1 m or tied: the fewest dashes or most stamina).
    (rel_x, rel_y): the target from the inertia point in the body frame. True when it dashed."""
    if rel_x * rel_x + rel_y * rel_y > (tolerance + ADJUSTABLE_DISTANCE) ** 2:
        return False
    if abs(rel_y) < tolerance:
        return False
    target_angle = direction_deg(rel_x, rel_y)
    if abs(target_angle) < dir_threshold:
        return False
    ux, uy = unit_deg(state[p + BODY])
    vel_x = state[p + PVX] * ux + state[p + PVY] * uy
    vel_y = -state[p + PVX] * uy + state[p + PVY] * ux
    best_dir = -360.0
    best_dist = 1e6
    best_cycle = 1000
    best_power = 0.0
    best_stamina = 0.0
    # the player's own inertia over the reach cycle, in the body frame
    f = (1.0 - PLAYER_DECAY**cycle) / (1.0 - PLAYER_DECAY)
    for k in range(8):
        direction = -180.0 + DASH_ANGLE_STEP * k
        if abs(direction) < 0.5 or abs(direction) > ADJUST_MAX_ANGLE:
            continue
        if abs(normalize_deg(direction - target_angle)) > 90.0:
            continue
        rate = state[p + EFFORT] * DASH_POWER_RATE * dash_direction_rate(direction)
        dx, dy = unit_deg(direction)
        x, y = vel_x * f, vel_y * f
        mvx, mvy = vel_x, vel_y
        stamina = state[p + STAMINA]
        first = 0.0
        planned = 0  # no first dash: nothing to send in this direction
        for i in range(min(3, cycle)):
            need_x, need_y = rel_x - x, rel_y - y
            along = need_x * dx + need_y * dy
            n = cycle - i
            accel = along * (1.0 - PLAYER_DECAY) / (1.0 - PLAYER_DECAY**n)
            if accel < 0.01:
                break
            available = max(0.0, stamina - STAMINA_RESERVE)
            power = min(min(available, max_power), accel / rate, MAX_POWER)
            if i == 0:
                first = power
            mvx += power * rate * dx
            mvy += power * rate * dy
            x += mvx
            y += mvy
            mvx *= PLAYER_DECAY
            mvy *= PLAYER_DECAY
            stamina -= power
            planned = i + 1
        if planned == 0:
            continue
        dist = norm(x - rel_x, y - rel_y)
        if dist < tolerance:
            update = False
            if dist < 0.1 or abs(dist - best_dist) < 0.001:
                update = planned < best_cycle or stamina > best_stamina
            elif dist < best_dist:
                update = True
            if update:
                best_dir, best_dist, best_cycle, best_power, best_stamina = \
                    direction, dist, planned, first, stamina
    if best_dir == -360.0:
        return False
    set_command(command, cmd.DASH, best_power, best_dir)
    return True


@kernel
def go_to_point(state, p, tx, ty, tolerance, max_power, dir_threshold, cycle, command):
    """librcsc ``Body_GoToPoint2010`` (body_go_to_point2010.cpp:65-620) to reach (tx, ty) in
    ``cycle`` cycles (100: the callers' default, the inertia's end): nothing to do within
    ``tolerance`` of the inertia point after ``cycle`` cycles; else an omni-directional dash
    to a target near and to the side (:func:`_adjust_dash`); else a turn when the target is
    off by more than max(dir_threshold, asin(tolerance / distance)), the back turned to it
    (a back dash follows) when it is within 2 m, beyond one turn and behind; else the dash
    whose first speed covers the distance in ``cycle`` cycles, less the present speed once
    more (the source subtracts the velocity from a distance already measured from the
    inertia point), at most ``max_power``, stamina-limited. Returns False, with a turn of 0
    as the source's dummy command, when it did nothing. The goal-post detour
    (``checkGoalPost``) is left out."""
    if abs(max_power) < 0.1:
        set_command(command, cmd.TURN, 0.0, 0.0)
        return False
    f = (1.0 - PLAYER_DECAY**cycle) / (1.0 - PLAYER_DECAY)
    ix = state[p + PX] + state[p + PVX] * f
    iy = state[p + PY] + state[p + PVY] * f
    d = norm(tx - ix, ty - iy)
    if d < tolerance:
        set_command(command, cmd.TURN, 0.0, 0.0)
        return False
    body = state[p + BODY]
    ux, uy = unit_deg(body)
    rel_x = (tx - ix) * ux + (ty - iy) * uy
    rel_y = -(tx - ix) * uy + (ty - iy) * ux
    if _adjust_dash(state, p, rel_x, rel_y, tolerance, max_power, dir_threshold, cycle, command):
        return True
    speed = norm(state[p + PVX], state[p + PVY])
    turn = normalize_deg(direction_deg(tx - ix, ty - iy) - body)
    back = False
    if abs(turn) > MAX_MOMENT / (1.0 + INERTIA_MOMENT * speed) and abs(turn) > 90.0 and \
            d < BACK_MODE_DISTANCE and state[p + STAMINA] > STAMINA_RESERVE - 1.0 + BACK_MODE_STAMINA:
        back = True
        turn = normalize_deg(turn + 180.0)
    threshold = 180.0
    if tolerance < d:
        threshold = math.degrees(math.asin(tolerance / d))
    threshold = max(dir_threshold, threshold)
    if abs(turn) >= threshold:
        set_command(command, cmd.TURN, turn_moment_for(state, p, turn), 0.0)
        return True
    sign = -1.0 if back else 1.0
    along = rel_x * sign
    first_speed = along * (1.0 - PLAYER_DECAY) / (1.0 - PLAYER_DECAY**cycle)
    first_speed = min(max(first_speed, -PLAYER_SPEED_MAX), PLAYER_SPEED_MAX)
    vel_along = (state[p + PVX] * ux + state[p + PVY] * uy) * sign
    accel = first_speed - vel_along
    if abs(accel) < GO_TO_MIN_ACCEL:
        set_command(command, cmd.TURN, 0.0, 0.0)
        return False
    power = min(accel / (state[p + EFFORT] * DASH_POWER_RATE), max_power) * sign
    power = safety_dash_power(state, p, min(max(power, -MAX_POWER), MAX_POWER))
    set_command(command, cmd.DASH, power, 0.0)
    return True
