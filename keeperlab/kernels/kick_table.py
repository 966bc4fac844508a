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
more than 94 % / 90 % of the maximum power, -0.5 x the last kick's power (a sequence's
``power_`` is its last kick's, kick_table.cpp:1376, 1525, 1813), -30 when the first kick's
noise could carry the ball out of the kickable area at its sub-target
(``KICK_MISS_POSSIBILITY``: the kicker's movement noise, the ball's and the kick's, against
the kickable area less the sub-target's distance less 0.05 m, kick_table.cpp:1467-1488,
1696-1715), and the goalie's interference at a sub-target: where it could control the ball
the sub-target is not used, where it could tackle (success > 0.7) -500, where it could control
the ball after one dash -600. The last kick sends the ball at the target point from where it
lies (``(target_point - state.pos_).setLength(first_speed)``, kick_table.cpp:1341, 1459,
1679). Simplified *[I]*: three kicks are searched over every pair of sub-targets, where
librcsc walks a precomputed table of pairs by target direction and stops after ten
successes. Global frame, metres, metres per cycle.
"""

import math

import numpy as np

from ..constants import (
    BALL_ACCEL_MAX,
    BALL_DECAY,
    BALL_RAND,
    BALL_SIZE,
    BALL_SPEED_MAX,
    KICK_RAND,
    KICKABLE_AREA,
    KICKABLE_MARGIN,
    MAX_DASH_ACCEL,
    MAX_POWER,
    PLAYER_DECAY,
    PLAYER_RAND,
    PLAYER_SIZE,
)
from .geometry import direction_deg, norm, normalize_deg, unit_deg
from .jit import kernel
from .keeper_actions import goalie_control_radius
from .physics import kick_power_rate, kick_rate_at
from .state import BODY, BVX, BVY, BX, BY, KEEPER, PVX, PVY, PX, PY

RING_POINTS = (8, 12, 15)  # STATE_DIVS_NEAR, _MID, _FAR
RING_MARGINS = (0.3, 0.5, 0.7)  # of kickable_margin
N_STATES = 8 + 12 + 15
TACKLE_RATE_LIMIT = 0.7  # TACKLABLE above this tackle success
INTERFERE_BUFFER = 0.15  # m beyond the control radius: KICKABLE
KICK_MISS_BUFFER = 0.05  # m inside the kickable area the first kick's noise must stay
KICK_MISS_PENALTY = 30.0
REACH_MARGIN = 1e-9  # m/cycle above the rounding of a kick's largest speed (about 1e-15)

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
def _sub_target_rates():
    """Each sub-target's kick rate, as a kick's largest acceleration there (it depends on
    the sub-target alone)."""
    out = np.empty(N_STATES)
    for i in range(N_STATES):
        out[i] = min(MAX_POWER * kick_rate_at(_DISTANCES[i], normalize_deg(_ANGLES[i])),
                     BALL_ACCEL_MAX)
    return out


SUB_TARGET_RATES = _sub_target_rates()


@kernel
def _kicker_at(state, p, step):
    """Where the kicker (player block ``p``), which only kicks, is ``step`` (1 or 2) cycles
    ahead."""
    f = 1.0 if step == 1 else 1.0 + PLAYER_DECAY
    return state[p + PX] + state[p + PVX] * f, state[p + PY] + state[p + PVY] * f


@kernel
def _goalie_at(state, step):
    """Where the goalie, coasting, is ``step`` cycles ahead."""
    k = KEEPER
    f = (1.0 - PLAYER_DECAY**step) / (1.0 - PLAYER_DECAY)
    return state[k + PX] + state[k + PVX] * f, state[k + PY] + state[k + PVY] * f


@kernel
def _interference(gx, gy, ux, uy, x, y):
    """The goalie's interference with the ball left at (x, y), the goalie then at (gx, gy)
    with its body along the unit vector (ux, uy): -1 it could control it there (the
    sub-target is not used), else the score's penalty."""
    control = goalie_control_radius(x, y)
    d = norm(x - gx, y - gy)
    if d < control + INTERFERE_BUFFER:
        return -1.0
    along = (x - gx) * ux + (y - gy) * uy
    across = -(x - gx) * uy + (y - gy) * ux
    if along > 0.0 and 1.0 - ((along / 2.0) ** 6 + (abs(across) / 1.25) ** 6) > TACKLE_RATE_LIMIT:
        return 500.0
    if norm(x - gx - MAX_DASH_ACCEL * ux, y - gy - MAX_DASH_ACCEL * uy) < control:
        return 600.0
    return 0.0


@kernel
def _power(accel, rate_limit):
    return MAX_POWER * accel / rate_limit if rate_limit > 0.0 else MAX_POWER


@kernel
def _toward(x, y, tx, ty):
    """The unit vector from (x, y) toward the target (tx, ty), by its direction (the
    source's ``Ray2D`` from ``target_vel.th()``)."""
    return unit_deg(direction_deg(tx - x, ty - y))


@kernel
def _last_kick(vx, vy, rate, ux, uy, first_speed):
    """The last kick of a sequence, the ball with velocity (vx, vy) and kick rate ``rate``,
    the target along the unit vector (ux, uy) from it (:func:`_toward`): the fastest speed
    toward the target it reaches, at most ``first_speed``, and the power it takes."""
    speed = min(max_speed_along(vx, vy, rate, ux, uy), first_speed)
    return speed, _power(norm(ux * speed - vx, uy * speed - vy), rate)


@kernel
def _score(speed, first_speed, allowed, kicks, last_power, penalty, kick_miss):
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
    if kick_miss:
        score -= KICK_MISS_PENALTY
    return score - 0.5 * last_power


@kernel
def _three_kick_bound(penalty):
    """The highest score a three-kick sequence with this first interference penalty can
    get: :func:`_score` without its other (non-negative) deductions, computed in the same
    order, so that no such sequence's score exceeds it (rounding is monotone)."""
    return (1000.0 - penalty) - 200.0


@kernel
def _short_bound(reach, first_speed, penalty):
    """The highest score a three-kick sequence with this interference penalty can get when
    its last kick gives the ball at most ``reach`` m/cycle, less than ``first_speed``:
    :func:`_score`'s shortfall term at that speed and none of its other (non-negative)
    deductions, in the same order (rounding is monotone)."""
    return ((1000.0 - penalty) + (-10000.0 - (first_speed - reach) * 1.0e5)) - 200.0


@kernel
def _noise_rates(state, p):
    """The first kick's noise terms that do not depend on it (kick_table.cpp:1402-1413): the
    kicker's movement noise and rcssserver's kick-noise position and speed rates for the ball
    where it is now."""
    dx, dy = state[BX] - state[p + PX], state[BY] - state[p + PY]
    dir_rate = abs(normalize_deg(direction_deg(dx, dy) - state[p + BODY])) / 180.0
    dist_rate = (norm(dx, dy) - PLAYER_SIZE - BALL_SIZE) / KICKABLE_MARGIN
    speed_rate = 0.5 + 0.5 * norm(state[BVX], state[BVY]) / (BALL_SPEED_MAX * BALL_DECAY)
    my_noise = norm(state[p + PVX], state[p + PVY]) * PLAYER_RAND
    return my_noise, 0.5 + 0.25 * (dir_rate + dist_rate) + speed_rate


@kernel
def _kick_miss(my_noise, rates, accel, rate, v1x, v1y, i):
    """``KICK_MISS_POSSIBILITY`` of a first kick of acceleration ``accel`` (kick rate
    ``rate`` now) leaving the ball at velocity (v1x, v1y) toward sub-target ``i``."""
    power = accel / rate if rate > 0.0 else MAX_POWER
    noise = my_noise + norm(v1x, v1y) * BALL_RAND + KICK_RAND * (power / MAX_POWER) * rates
    return noise > KICKABLE_AREA - _DISTANCES[i] - KICK_MISS_BUFFER


@kernel
def plan_kicks(state, p, tx, ty, first_speed, allowed, max_kicks):
    """The best sequence of at most ``max_kicks`` kicks sending the ball at the target point
    (tx, ty) at ``first_speed`` (m/cycle): (score, speed reached, kicks, velocity the ball must
    have after this cycle's kick). A sequence that reaches ``allowed`` with one kick counts as
    reaching the speed (``Body_SmartKick``'s threshold)."""
    bx, by = state[BX], state[BY]
    bvx, bvy = state[BVX], state[BVY]
    rate_now = kick_power_rate(state, p)
    accel_now = min(MAX_POWER * rate_now, BALL_ACCEL_MAX)
    # one kick
    ux, uy = _toward(bx, by, tx, ty)
    speed, power = _last_kick(bvx, bvy, accel_now, ux, uy, first_speed)
    best = _score(speed, first_speed, allowed, 1, power, 0.0, False)
    best_speed, best_kicks = speed, 1
    best_vx, best_vy = ux * speed, uy * speed
    if max_kicks < 2 or speed >= first_speed - 1e-9:
        return best, best_speed, best_kicks, best_vx, best_vy
    my_noise, rates = _noise_rates(state, p)
    # what does not depend on the first kick is computed once, not once per first
    # sub-target: the sub-targets' directions and kick rates, the goalie's body, the
    # kicker's and the goalie's positions, and for each sub-target two cycles ahead, the
    # goalie's interference there and (once it is needed) the direction from it to the target
    gux, guy = unit_deg(state[KEEPER + BODY])
    c1x, c1y = _kicker_at(state, p, 1)
    g1x, g1y = _goalie_at(state, 1)
    sub_ux = np.empty(N_STATES)
    sub_uy = np.empty(N_STATES)
    x2s = np.empty(N_STATES)
    y2s = np.empty(N_STATES)
    pen2s = np.empty(N_STATES)
    to_x = np.empty(N_STATES)
    to_y = np.empty(N_STATES)
    for j in range(N_STATES):
        sub_ux[j], sub_uy[j] = unit_deg(state[p + BODY] + _ANGLES[j])
    if max_kicks >= 3:
        c2x, c2y = _kicker_at(state, p, 2)
        g2x, g2y = _goalie_at(state, 2)
        for j in range(N_STATES):
            x2s[j] = c2x + _DISTANCES[j] * sub_ux[j]
            y2s[j] = c2y + _DISTANCES[j] * sub_uy[j]
            pen2s[j] = _interference(g2x, g2y, gux, guy, x2s[j], y2s[j])
            to_x[j] = np.nan  # not yet computed
    for i in range(N_STATES):
        x1 = c1x + _DISTANCES[i] * sub_ux[i]
        y1 = c1y + _DISTANCES[i] * sub_uy[i]
        rate1 = SUB_TARGET_RATES[i]
        v1x, v1y = x1 - bx, y1 - by
        a1 = norm(v1x - bvx, v1y - bvy)
        if a1 > accel_now or norm(v1x, v1y) > BALL_SPEED_MAX:
            continue
        pen1 = _interference(g1x, g1y, gux, guy, x1, y1)
        if pen1 < 0.0:
            continue
        miss = _kick_miss(my_noise, rates, a1, rate_now, v1x, v1y, i)
        # two kicks: the second from sub-target i
        in_x, in_y = v1x * BALL_DECAY, v1y * BALL_DECAY
        ux, uy = _toward(x1, y1, tx, ty)
        speed, p2 = _last_kick(in_x, in_y, rate1, ux, uy, first_speed)
        score = _score(speed, first_speed, allowed, 2, p2, pen1, miss)
        if score > best:
            best, best_speed, best_kicks, best_vx, best_vy = score, speed, 2, v1x, v1y
        if max_kicks < 3 or _three_kick_bound(pen1) <= best:
            continue  # no sequence through sub-target i can beat the best
        # three kicks: sub-target i, then j
        for j in range(N_STATES):
            pen2 = pen2s[j]
            if pen2 < 0.0:
                continue
            x2, y2, rate2 = x2s[j], y2s[j], SUB_TARGET_RATES[j]
            v2x, v2y = x2 - x1, y2 - y1
            a2 = norm(v2x - in_x, v2y - in_y)
            if a2 > rate1 or norm(v2x, v2y) > BALL_SPEED_MAX:
                continue
            in2x, in2y = v2x * BALL_DECAY, v2y * BALL_DECAY
            # the last kick adds at most rate2 to the ball's speed: a sequence sure to fall
            # short that cannot beat the best is not planned to the end
            reach = norm(in2x, in2y) + rate2 + REACH_MARGIN
            if reach < first_speed - 1e-9 and _short_bound(reach, first_speed, pen1 + pen2) <= best:
                continue
            if np.isnan(to_x[j]):
                to_x[j], to_y[j] = _toward(x2, y2, tx, ty)
            speed, p3 = _last_kick(in2x, in2y, rate2, to_x[j], to_y[j], first_speed)
            score = _score(speed, first_speed, allowed, 3, p3, pen1 + pen2, miss)
            if score > best:
                best, best_speed, best_kicks, best_vx, best_vy = score, speed, 3, v1x, v1y
    return best, best_speed, best_kicks, best_vx, best_vy
