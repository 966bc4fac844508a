"""librcsc's multi-kick planner, ``KickTable`` behind ``Body_SmartKick`` (librcsc
rcsc/action/kick_table.cpp, body_smart_kick.cpp; model §5.1): the kick sequence of at most
three kicks that sends the ball along a direction at a wanted speed, the intermediate kicks
leaving the ball at sub-targets around the kicker's coming positions.

Sub-targets: three rings of 8, 12 and 15 points (kick_table.h:60-75) at player_size +
kickable_margin x {0.3, 0.5, 0.7} + ball_size from the kicker's position one and two cycles
ahead (its inertia; it only kicks), at angles relative to its body (kick_table.cpp:111-160,
711-860). A sequence is scored as ``KickTable::evaluate`` (kick_table.cpp:1845-1940): 1000,
minus a large penalty for falling short of the wanted speed (unless one kick comes within
the allowed threshold), -50 for two kicks, -200 for three, -75 / -25 when the last kick needs
more than 94 % / 90 % of the maximum power, -0.5 x the first kick's power, and the goalie's
interference at a sub-target: where it could control the ball the sub-target is not used,
where it could tackle (success > 0.7) -500, where it could control the ball after one dash
-600. Global frame, metres, metres per cycle.
"""

import math

import numpy as np

from ..constants import (
    BALL_ACCEL_MAX,
    BALL_DECAY,
    BALL_SIZE,
    BALL_SPEED_MAX,
    KICKABLE_MARGIN,
    MAX_DASH_ACCEL,
    MAX_POWER,
    PLAYER_DECAY,
    PLAYER_SIZE,
)
from .geometry import normalize_deg, unit_deg
from .jit import kernel
from .keeper_actions import goalie_control_radius
from .physics import kick_power_rate, kick_rate_at
from .state import BODY, BVX, BVY, BX, BY, KEEPER, PVX, PVY, PX, PY

RING_POINTS = (8, 12, 15)  # STATE_DIVS_NEAR, _MID, _FAR
RING_MARGINS = (0.3, 0.5, 0.7)  # of kickable_margin
N_STATES = 8 + 12 + 15
TACKLE_RATE_LIMIT = 0.7  # TACKLABLE above this tackle success
INTERFERE_BUFFER = 0.15  # m beyond the control radius: KICKABLE

# (distance from the kicker, angle off its body) of each sub-target
_DISTANCES = np.concatenate([np.full(n, PLAYER_SIZE + m * KICKABLE_MARGIN + BALL_SIZE)
                             for n, m in zip(RING_POINTS, RING_MARGINS, strict=True)])
_ANGLES = np.concatenate([360.0 * np.arange(n) / n for n in RING_POINTS])


@kernel
def max_speed_along(vx, vy, accel, ux, uy):
    """Largest speed s with |s u - v| <= accel (one kick from ball velocity v), capped at 3.0;
    0 when no kick can send the ball along u (``KickTable::calc_max_velocity``)."""
    along = vx * ux + vy * uy
    perp2 = vx * vx + vy * vy - along * along
    if accel * accel < perp2:
        return 0.0
    return min(along + math.sqrt(accel * accel - perp2), BALL_SPEED_MAX)


@kernel
def _sub_target(state, p, i, step):
    """Position of sub-target ``i`` ``step`` (1 or 2) cycles ahead, and its kick rate."""
    f = 1.0 if step == 1 else 1.0 + PLAYER_DECAY
    cx = state[p + PX] + state[p + PVX] * f
    cy = state[p + PY] + state[p + PVY] * f
    ux, uy = unit_deg(state[p + BODY] + _ANGLES[i])
    rate = kick_rate_at(_DISTANCES[i], normalize_deg(_ANGLES[i]))
    return cx + _DISTANCES[i] * ux, cy + _DISTANCES[i] * uy, min(MAX_POWER * rate, BALL_ACCEL_MAX)


@kernel
def _interference(state, x, y, step):
    """The goalie's interference with the ball left at (x, y) ``step`` cycles ahead: -1 it
    could control it there (the sub-target is not used), else the score's penalty."""
    k = KEEPER
    f = (1.0 - PLAYER_DECAY**step) / (1.0 - PLAYER_DECAY)
    gx = state[k + PX] + state[k + PVX] * f
    gy = state[k + PY] + state[k + PVY] * f
    control = goalie_control_radius(x, y)
    d = math.hypot(x - gx, y - gy)
    if d < control + INTERFERE_BUFFER:
        return -1.0
    ux, uy = unit_deg(state[k + BODY])
    along = (x - gx) * ux + (y - gy) * uy
    across = -(x - gx) * uy + (y - gy) * ux
    if along > 0.0 and 1.0 - ((along / 2.0) ** 6 + (abs(across) / 1.25) ** 6) > TACKLE_RATE_LIMIT:
        return 500.0
    if math.hypot(x - gx - MAX_DASH_ACCEL * ux, y - gy - MAX_DASH_ACCEL * uy) < control:
        return 600.0
    return 0.0


@kernel
def _power(accel, rate_limit):
    return MAX_POWER * accel / rate_limit if rate_limit > 0.0 else MAX_POWER


@kernel
def _last_kick(vx, vy, rate, ux, uy, first_speed):
    """The last kick of a sequence, the ball at velocity (vx, vy) and kick rate ``rate``: the
    fastest speed along (ux, uy) it reaches, at most ``first_speed``, and the power it takes."""
    speed = min(max_speed_along(vx, vy, rate, ux, uy), first_speed)
    return speed, _power(math.hypot(ux * speed - vx, uy * speed - vy), rate)


@kernel
def _score(speed, first_speed, allowed, kicks, first_power, last_power, penalty):
    score = 1000.0 - penalty
    if speed < first_speed - 1e-9:
        if kicks > 1 or speed < allowed:
            score += -10000.0 - (first_speed - speed) * 1.0e5
        else:
            score -= 50.0
    if kicks == 3:
        score -= 200.0
    elif kicks == 2:
        score -= 50.0
    if kicks > 1:
        if last_power > 0.94 * MAX_POWER:
            score -= 75.0
        elif last_power > 0.9 * MAX_POWER:
            score -= 25.0
    return score - 0.5 * first_power


@kernel
def _three_kick_bound(first_power, penalty):
    """The highest score a three-kick sequence with this first kick and first interference
    penalty can get: :func:`_score` without its other (non-negative) deductions, computed in
    the same order, so that no such sequence's score exceeds it (rounding is monotone)."""
    return (1000.0 - penalty) - 200.0 - 0.5 * first_power


@kernel
def plan_kicks(state, p, angle, first_speed, allowed, max_kicks):
    """The best sequence of at most ``max_kicks`` kicks sending the ball along ``angle``
    (deg) at ``first_speed`` (m/cycle): (score, speed reached, kicks, velocity the ball must
    have after this cycle's kick). A sequence that reaches ``allowed`` with one kick counts as
    reaching the speed (``Body_SmartKick``'s threshold)."""
    ux, uy = unit_deg(angle)
    bvx, bvy = state[BVX], state[BVY]
    accel_now = min(MAX_POWER * kick_power_rate(state, p), BALL_ACCEL_MAX)
    # one kick
    speed, power = _last_kick(bvx, bvy, accel_now, ux, uy, first_speed)
    best = _score(speed, first_speed, allowed, 1, power, power, 0.0)
    best_speed, best_kicks = speed, 1
    best_vx, best_vy = ux * speed, uy * speed
    if max_kicks < 2 or speed >= first_speed - 1e-9:
        return best, best_speed, best_kicks, best_vx, best_vy
    # the sub-targets two cycles ahead and the goalie's interference there do not depend on
    # the first kick: computed once, not once per first sub-target
    x2s = np.empty(N_STATES)
    y2s = np.empty(N_STATES)
    rate2s = np.empty(N_STATES)
    pen2s = np.empty(N_STATES)
    if max_kicks >= 3:
        for j in range(N_STATES):
            x2s[j], y2s[j], rate2s[j] = _sub_target(state, p, j, 2)
            pen2s[j] = _interference(state, x2s[j], y2s[j], 2)
    for i in range(N_STATES):
        x1, y1, rate1 = _sub_target(state, p, i, 1)
        v1x, v1y = x1 - state[BX], y1 - state[BY]
        a1 = math.hypot(v1x - bvx, v1y - bvy)
        if a1 > accel_now or math.hypot(v1x, v1y) > BALL_SPEED_MAX:
            continue
        pen1 = _interference(state, x1, y1, 1)
        if pen1 < 0.0:
            continue
        p1 = _power(a1, accel_now)
        # two kicks: the second from sub-target i
        in_x, in_y = v1x * BALL_DECAY, v1y * BALL_DECAY
        speed, p2 = _last_kick(in_x, in_y, rate1, ux, uy, first_speed)
        score = _score(speed, first_speed, allowed, 2, p1, p2, pen1)
        if score > best:
            best, best_speed, best_kicks, best_vx, best_vy = score, speed, 2, v1x, v1y
        if max_kicks < 3 or _three_kick_bound(p1, pen1) <= best:
            continue  # no sequence through sub-target i can beat the best
        # three kicks: sub-target i, then j
        for j in range(N_STATES):
            pen2 = pen2s[j]
            if pen2 < 0.0:
                continue
            x2, y2, rate2 = x2s[j], y2s[j], rate2s[j]
            v2x, v2y = x2 - x1, y2 - y1
            a2 = math.hypot(v2x - in_x, v2y - in_y)
            if a2 > rate1 or math.hypot(v2x, v2y) > BALL_SPEED_MAX:
                continue
            in2x, in2y = v2x * BALL_DECAY, v2y * BALL_DECAY
            speed, p3 = _last_kick(in2x, in2y, rate2, ux, uy, first_speed)
            score = _score(speed, first_speed, allowed, 3, p1, p3, pen1 + pen2)
            if score > best:
                best, best_speed, best_kicks, best_vx, best_vy = score, speed, 3, v1x, v1y
    return best, best_speed, best_kicks, best_vx, best_vy
