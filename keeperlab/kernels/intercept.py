"""The intercept-cycle model: ball prediction and how many cycles a player needs to reach it
(model §4.5, librcsc ``player_intercept.cpp`` / ``self_intercept_v13.cpp``, simplified).

A player reaches the ball at cycle n when the ball's predicted position b_n lies within its
control radius of the player's inertia position after n cycles, or when the turns needed to
face b_n plus the full-power dashes needed to cover the remaining distance fit into n cycles.
Agent2D computes ``self_min`` and ``opp_min`` this way for both players, and the attacker's
shoot and dribble generators use the same test against the goalie.
"""

import math

import numpy as np

from ..constants import (
    BALL_DECAY,
    INERTIA_MOMENT,
    MAX_DASH_ACCEL,
    MAX_MOMENT,
    PLAYER_DECAY,
    PLAYER_REAL_SPEED_MAX,
    REACH_MAX_CYCLES,
)
from .geometry import direction_deg, normalize_deg
from .jit import kernel
from .state import BODY, BVX, BVY, BX, BY, PVX, PVY, PX, PY

UNREACHABLE = REACH_MAX_CYCLES + 1  # returned when no cycle up to REACH_MAX_CYCLES works
BACK_DASH_DISTANCE = 5.0  # m, targets this close and behind may be reached dashing backwards
MIN_TURN_TOLERANCE = 12.0  # deg, librcsc player_intercept angle buffer
MAX_TURNS = 3


def _dash_distance_table(cycles):
    """Distance covered by ``k`` full-power forward dashes from rest, k = 0..cycles."""
    table = np.zeros(cycles + 1)
    speed = 0.0
    travelled = 0.0
    for k in range(1, cycles + 1):
        speed = min(speed + MAX_DASH_ACCEL, PLAYER_REAL_SPEED_MAX)
        travelled += speed
        speed *= PLAYER_DECAY
        table[k] = travelled
    return table


def _travel_table(decay, cycles):
    """(1 - decay^n) / (1 - decay) for n = 0..cycles: travel per unit initial speed."""
    return (1.0 - decay ** np.arange(cycles + 1)) / (1.0 - decay)


DASH_TABLE = _dash_distance_table(REACH_MAX_CYCLES + 1)  # m: 0, 0.6, 1.44, 2.376, 3.35, ...
TRAVEL_TABLE_CYCLES = 128
BALL_TRAVEL = _travel_table(BALL_DECAY, TRAVEL_TABLE_CYCLES)
PLAYER_TRAVEL = _travel_table(PLAYER_DECAY, TRAVEL_TABLE_CYCLES)


@kernel
def ball_travel_factor(n):
    """(1 - decay^n) / (1 - decay): ball travel after n cycles per unit initial speed."""
    if n <= TRAVEL_TABLE_CYCLES:
        return BALL_TRAVEL[n]
    return (1.0 - BALL_DECAY**n) / (1.0 - BALL_DECAY)


@kernel
def player_travel_factor(n):
    """(1 - decay^n) / (1 - decay): player coasting after n cycles per unit initial speed."""
    if n <= TRAVEL_TABLE_CYCLES:
        return PLAYER_TRAVEL[n]
    return (1.0 - PLAYER_DECAY**n) / (1.0 - PLAYER_DECAY)


@kernel
def ball_position_after(state, n):
    """Ball position after ``n`` cycles without kicks, noise or collisions."""
    f = ball_travel_factor(n)
    return state[BX] + state[BVX] * f, state[BY] + state[BVY] * f


@kernel
def ball_rest_position(state):
    f = 1.0 / (1.0 - BALL_DECAY)
    return state[BX] + state[BVX] * f, state[BY] + state[BVY] * f


@kernel
def dash_cycles(distance):
    """Full-power dashes from rest needed to cover ``distance`` metres (0 if distance <= 0).

    k dashes cover k - (2/3)(1 - 0.4^k) m, so the answer is ceil(distance) or one more.
    """
    if distance <= 0.0:
        return 0
    k = max(1, int(math.ceil(distance)))
    n = DASH_TABLE.shape[0]
    while k < n and DASH_TABLE[k] < distance:
        k += 1
    if k >= n:
        k = n - 1 + int(math.ceil((distance - DASH_TABLE[n - 1]) / PLAYER_REAL_SPEED_MAX))
    return k


@kernel
def cycles_to_reach_distance(distance):
    """librcsc ``PlayerType::cyclesToReachDistance``: full-power dashes from rest to cover
    ``distance`` m, with its 1 mm tolerance (common/player_type.cpp:640-665)."""
    if distance <= 0.001:
        return 0
    return dash_cycles(distance - 0.001)


@kernel
def predict_player_turn_cycle(body, speed, distance, target_angle, dist_thr, back_dash):
    """librcsc ``FieldAnalyzer::predict_player_turn_cycle`` (HFO src/chain_action/
    field_analyzer.cpp:110-154): the turns a player with ``body`` (deg) moving at ``speed``
    needs before dashing toward a target ``distance`` m away at ``target_angle``. A target
    within ``dist_thr`` needs no turn; otherwise the body must come within max(15 deg,
    asin(dist_thr / distance)); with ``back_dash`` a target within 5 m and more than 90 deg
    away is faced with the back. Each turn rotates at most 180 / (1 + 5 v), v decaying."""
    angle = abs(normalize_deg(target_angle - body))
    if back_dash and distance < BACK_DASH_DISTANCE and angle > 90.0:
        angle = abs(angle - 180.0)
    margin = 180.0
    if dist_thr < distance:
        margin = max(15.0, math.degrees(math.asin(dist_thr / distance)))
    turns = 0
    while angle > margin:
        angle -= MAX_MOMENT / (1.0 + INERTIA_MOMENT * speed)
        speed *= PLAYER_DECAY
        turns += 1
    return turns


@kernel
def turn_cycles(angle_error, speed):
    """Turns needed to remove ``angle_error`` degrees when the player moves at ``speed``.

    Each turn rotates at most 180 / (1 + 5 v) degrees, and the speed decays by 0.4 per cycle.
    """
    remaining = abs(angle_error)
    turns = 0
    while remaining > 0.0 and turns < MAX_TURNS:
        remaining -= MAX_MOMENT / (1.0 + INERTIA_MOMENT * speed)
        speed *= PLAYER_DECAY
        turns += 1
    return turns


@kernel
def can_reach_point(ix, iy, body, speed, tx, ty, radius, budget):
    """Whether a player whose inertia position is (ix, iy), body ``body`` degrees and speed
    ``speed`` m/cycle can get within ``radius`` of (tx, ty) by turning (as needed) and then
    dashing at full power, in at most ``budget`` cycles. Targets within 5 m behind the body
    are approached by a backward dash without turning."""
    dx = tx - ix
    dy = ty - iy
    d = math.hypot(dx, dy)
    if d <= radius:
        return True
    if budget <= 0:
        return False
    if budget < DASH_TABLE.shape[0] and d - radius > DASH_TABLE[budget]:
        return False
    dashes = dash_cycles(d - radius)
    if dashes > budget:
        return False
    error = abs(normalize_deg(direction_deg(dx, dy) - body))
    tolerance = max(MIN_TURN_TOLERANCE, math.degrees(math.asin(min(1.0, radius / d))))
    if error <= tolerance or (error > 180.0 - tolerance and d < BACK_DASH_DISTANCE):
        return True
    return turn_cycles(error - tolerance, speed) + dashes <= budget


@kernel
def reach_cycles(state, p, radius, max_cycles):
    """Smallest n <= ``max_cycles`` at which player block ``p`` can reach the moving ball with
    control radius ``radius``: the ball's position after n cycles is reachable, from the
    player's inertia position after n cycles, within n cycles. ``UNREACHABLE`` when none is."""
    px = state[p + PX]
    py = state[p + PY]
    vx = state[p + PVX]
    vy = state[p + PVY]
    body = state[p + BODY]
    speed = math.hypot(vx, vy)
    if math.hypot(state[BX] - px, state[BY] - py) <= radius:
        return 0
    for n in range(1, max_cycles + 1):
        ball_f = ball_travel_factor(n)
        player_f = player_travel_factor(n)
        if can_reach_point(px + vx * player_f, py + vy * player_f, body, speed,
                           state[BX] + state[BVX] * ball_f, state[BY] + state[BVY] * ball_f,
                           radius, n):
            return n
    return UNREACHABLE
