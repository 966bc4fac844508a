"""The intercept-cycle model: ball prediction, the dash table, and how many cycles another
player needs to reach the ball as a librcsc world model predicts it (model §4.5,
rcsc/player/player_intercept.cpp, intercept_table.cpp).

A player's reach (:func:`player_reach_cycle`) is the first cycle of the predicted ball path
whose ball lies within its control radius of its inertia point, or within at most one turn
plus the full-power dashes from rest needed to cover the rest; past the path's end, an
estimate for its last point. The attacker predicts the keeper's reach this way (``opp_min``
in Bhv_BasicMove, Body_Intercept2009) and the keepers the attacker's; a player's own reach is
:mod:`.self_intercept`'s.
"""

import math

import numpy as np

from ..constants import (
    BALL_DECAY,
    CATCHABLE_REACH,
    INERTIA_MOMENT,
    KICKABLE_AREA,
    MAX_DASH_ACCEL,
    MAX_MOMENT,
    PENALTY_AREA_HALF_WIDTH,
    PENALTY_AREA_X,
    PITCH_HALF_LENGTH,
    PITCH_HALF_WIDTH,
    PLAYER_DECAY,
    PLAYER_REAL_SPEED_MAX,
    REACH_MAX_CYCLES,
)
from .geometry import direction_deg, norm, normalize_deg, unit_deg
from .jit import kernel
from .state import ATTACKER, AV_BALL_COUNT, BODY, BVX, BVY, BX, BY, PVX, PVY, PX, PY

BACK_DASH_DISTANCE = 5.0  # m, targets this close and behind may be reached dashing backwards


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
def _int_powers(decay, size):
    """decay ** k for k = 0..size-1 as the kernels compute a float to an integer power
    (numba multiplies; pow gives other last bits), so a lookup is the expression's value."""
    out = np.empty(size)
    for k in range(size):
        out[k] = decay**k
    return out


@kernel
def _float_powers(decay, size):
    """decay ** k for k = 0.0, 1.0, ... as the kernels compute a float to a float power."""
    out = np.empty(size)
    for k in range(size):
        out[k] = decay ** float(k)
    return out


PLAYER_DECAY_INT_POWERS = _int_powers(PLAYER_DECAY, TRAVEL_TABLE_CYCLES + 1)
PLAYER_DECAY_FLOAT_POWERS = _float_powers(PLAYER_DECAY, TRAVEL_TABLE_CYCLES + 1)
BALL_DECAY_FLOAT_POWERS = _float_powers(BALL_DECAY, TRAVEL_TABLE_CYCLES + 1)


@kernel
def player_decay_power(n):
    """PLAYER_DECAY ** n for an integer n >= 0, bit for bit."""
    if n <= TRAVEL_TABLE_CYCLES:
        return PLAYER_DECAY_INT_POWERS[n]
    return PLAYER_DECAY**n


@kernel
def player_decay_power_of(c):
    """PLAYER_DECAY ** c for a float c (a whole number of cycles), bit for bit."""
    if 0.0 <= c <= TRAVEL_TABLE_CYCLES and c == math.floor(c):
        return PLAYER_DECAY_FLOAT_POWERS[int(c)]
    return PLAYER_DECAY**c


@kernel
def ball_decay_power_of(c):
    """BALL_DECAY ** c for a float c (a whole number of cycles), bit for bit."""
    if 0.0 <= c <= TRAVEL_TABLE_CYCLES and c == math.floor(c):
        return BALL_DECAY_FLOAT_POWERS[int(c)]
    return BALL_DECAY**c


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


TURN_MARGIN_MIN = 15.0  # deg, predict_player_turn_cycle's least margin (field_analyzer.cpp:133)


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
    if angle <= TURN_MARGIN_MIN:
        return 0  # within the least margin (no asin needed)
    margin = 180.0
    if dist_thr < distance:
        margin = max(TURN_MARGIN_MIN, math.degrees(math.asin(dist_thr / distance)))
    return turns_within(angle, margin, speed)


# a cosine this far from a margin's decides whether an angle is within it: far above the
# rounding of a cosine from a dot product and of the source's angles (about 1e-13 deg)
NO_TURN_COS_MARGIN = 1e-9
TURN_MARGIN_MIN_COS = math.cos(math.radians(TURN_MARGIN_MIN))


@kernel
def no_turn_verdict(bux, buy, dx, dy, seen_dist, distance, dist_thr, least_cos):
    """Whether a turn prediction with a back dash (:func:`predict_player_turn_cycle`,
    PlayerIntercept's) gives no turn, from cosines instead of angles: 1 surely none, 0 surely
    some, -1 too near the margin to say. (bux, buy): the body's unit vector; (dx, dy): the
    target from the player, ``seen_dist`` = |(dx, dy)|; ``distance``: the prediction's
    distance argument (``seen_dist``, or less for a seeing noise); ``least_cos``: the cosine
    of the least margin (15 deg, 12 for PlayerIntercept).

    No turn when the target is within ``dist_thr``, else when its angle off the body (off the
    back for a target within 5 m and more than 90 deg off) is within max(least margin,
    asin(dist_thr / distance)): a cosine of at least min(least_cos, sqrt(1 - (dist_thr /
    distance)^2))."""
    if dist_thr >= distance:
        return 1
    if seen_dist < 1e-6:
        return -1  # the direction of a near-zero vector: the source's atan2 decides
    ratio = dist_thr / distance
    cos_margin = min(least_cos, math.sqrt(1.0 - ratio * ratio))
    cos_angle = (dx * bux + dy * buy) / seen_dist
    if distance < BACK_DASH_DISTANCE:
        cos_angle = abs(cos_angle)  # facing it, or turning the back to it
    if cos_angle > cos_margin + NO_TURN_COS_MARGIN:
        return 1
    if cos_angle < cos_margin - NO_TURN_COS_MARGIN:
        return 0
    return -1


@kernel
def turns_within(angle, margin, speed):
    """Turns until ``angle`` (deg) is within ``margin``, each rotating at most 180 / (1 + 5 v)
    for a player moving at v, v decaying between turns."""
    turns = 0
    while angle > margin:
        angle -= MAX_MOMENT / (1.0 + INERTIA_MOMENT * speed)
        speed *= PLAYER_DECAY
        turns += 1
    return turns


@kernel
def max_turn_cycles(speed):
    """The most turns :func:`predict_player_turn_cycle` gives a player moving at ``speed``:
    those for a target 180 deg off against the least margin. :func:`turns_within` subtracts
    the same steps from any start angle (at most 180 deg, the margin at least 15 deg), and a
    rounded subtraction keeps the order of its operands, so no target needs more."""
    return turns_within(180.0, TURN_MARGIN_MIN, speed)


# --- PlayerIntercept: another player's reach as a player's world model predicts it --------
BALL_CACHE_CYCLES = 30  # InterceptTable::MAX_CYCLE (intercept_table.cpp:53)
BALL_CACHE_STOP_SPEED = 0.01  # m/cycle, from the 5th cycle (intercept_table.cpp:358-364)
BALL_CACHE_MARGIN = 5.0  # m beyond the pitch (intercept_table.cpp:334-339)
OPPONENT_TURN_MARGIN = 12.0  # deg (player_intercept.cpp:214)
OPPONENT_TURN_MARGIN_COS = math.cos(math.radians(OPPONENT_TURN_MARGIN))
OPPONENT_FAR_MARGIN = 0.5  # m (player_intercept.cpp:117-120)
OPPONENT_FINAL_SHRINK = 0.03  # of the opponent's distance from the observer (:358-361)
KICKABLE_ERROR_RATE = 0.02  # check_player_kickable's distance error rates (world_model.cpp:3567-3572)
KICKABLE_ERROR_MAX = 0.25  # m
# SelfObject::updateBallInfo (self_object.cpp:992-1001): a player believes the ball kickable
# only this far inside its kickable area, by the ball's seen position count (0, or more; the
# source's count >= 2 buffer of 0.255 is overwritten by the count >= 1 line after it)
KICKABLE_BUFFER_SEEN = 0.055  # m
KICKABLE_BUFFER_UNSEEN = 0.155  # m


@kernel
def self_kickable(state, p):
    """Whether player block ``p`` believes it can kick the ball (``SelfObject::isKickable``
    before ``updateKickableState``): the ball within its kickable area less a buffer for the
    sighting's age, the attacker's ``AV_BALL_COUNT`` (cycles since it saw the ball; the
    keeper's sighting taken as fresh: the trial ends before it could kick)."""
    count = state[AV_BALL_COUNT] if p == ATTACKER else 0.0
    buffer = KICKABLE_BUFFER_SEEN if count <= 0.0 else KICKABLE_BUFFER_UNSEEN
    return norm(state[BX] - state[p + PX], state[BY] - state[p + PY]) <= KICKABLE_AREA - buffer


@kernel
def ball_cache_size(state, observer_kickable):
    """Entries of librcsc's ball cache (``InterceptTable::createBallCache``,
    intercept_table.cpp:325-375): the ball now, then each cycle up to 30, stopping after the
    cycle the ball leaves the pitch by 5 m or, from the 5th, moves slower than 0.01; only
    the present ball (twice) when the observer can kick it."""
    if observer_kickable:
        return 2
    bx, by, vx, vy = state[BX], state[BY], state[BVX], state[BVY]
    size = 1
    for i in range(1, BALL_CACHE_CYCLES + 1):
        bx += vx
        by += vy
        vx *= BALL_DECAY
        vy *= BALL_DECAY
        size += 1
        if i >= 5 and vx * vx + vy * vy < BALL_CACHE_STOP_SPEED * BALL_CACHE_STOP_SPEED:
            break
        if abs(bx) > PITCH_HALF_LENGTH + BALL_CACHE_MARGIN or \
                abs(by) > PITCH_HALF_WIDTH + BALL_CACHE_MARGIN:
            break
    return size


@kernel
def _opponent_control(goalie, x, y):
    """PlayerIntercept's control area: the catchable reach for a goalie with the ball in a
    penalty area (|x| > 36, |y| < 20.16), else the kickable area (player_intercept.cpp:108-111)."""
    if goalie and abs(x) > PENALTY_AREA_X and abs(y) < PENALTY_AREA_HALF_WIDTH:
        return CATCHABLE_REACH
    return KICKABLE_AREA


@kernel(inline=True)
def _opponent_turns(px, py, vx, vy, body, body_x, body_y, cycle, control, tx, ty):
    """``PlayerIntercept::predictTurnCycle`` (player_intercept.cpp:185-239): at most one
    turn, needed when the target is off the body by more than max(12 deg, asin(control /
    distance)) from the inertia point after ``cycle`` cycles (a target within 5 m and behind
    is faced with the back). (body_x, body_y): the body's unit vector."""
    f = player_travel_factor(cycle)
    dx, dy = tx - (px + vx * f), ty - (py + vy * f)
    d = norm(dx, dy)
    verdict = no_turn_verdict(body_x, body_y, dx, dy, d, d, control, OPPONENT_TURN_MARGIN_COS)
    if verdict >= 0:
        return 1 - verdict  # decided by the cosines, without the angles
    angle = abs(normalize_deg(direction_deg(dx, dy) - body))
    if d < BACK_DASH_DISTANCE and angle > 90.0:
        angle = 180.0 - angle
    if angle <= OPPONENT_TURN_MARGIN:
        return 0  # within the least margin (no asin needed)
    margin = 180.0
    if control < d:
        margin = math.degrees(math.asin(control / d))
    margin = max(margin, OPPONENT_TURN_MARGIN)
    return 1 if angle > margin else 0


@kernel
def player_reach_cycle(state, p, goalie, observer):
    """The cycles player block ``p`` needs to reach the ball as the player at block
    ``observer`` predicts it: librcsc ``InterceptTable::predictOpponent`` with
    ``PlayerIntercept::predict`` (intercept_table.cpp:575-640, player_intercept.cpp:55-387),
    for a player seen this cycle (position count 0: no bonus cycles). 0 when it can kick the
    ball (with check_player_kickable's error margins); otherwise the first cycle of the ball
    cache, from the ball line's lateral distance on, whose ball the player reaches after at
    most one turn and full-power dashes from its inertia point; else the ball's last cached
    point (``predictFinal``). ``goalie``: the player is a goalie (its catchable reach in a
    penalty area)."""
    px, py = state[p + PX], state[p + PY]
    vx, vy = state[p + PVX], state[p + PVY]
    body = state[p + BODY]
    ox, oy = state[observer + PX], state[observer + PY]
    bx, by, bvx, bvy = state[BX], state[BY], state[BVX], state[BVY]
    from_observer = norm(px - ox, py - oy)
    ball_from_observer = norm(bx - ox, by - oy)
    error = min(KICKABLE_ERROR_MAX, ball_from_observer * KICKABLE_ERROR_RATE) + \
        min(KICKABLE_ERROR_MAX, from_observer * KICKABLE_ERROR_RATE)
    if norm(bx - px, by - py) < KICKABLE_AREA + error:
        return 0
    observer_kickable = self_kickable(state, observer)
    size = ball_cache_size(state, observer_kickable)
    if observer_kickable:  # the cache holds the present ball only
        bvx, bvy = 0.0, 0.0
    # the lateral distance from the ball's line (its direction 0 deg when it stands still)
    ux, uy = 1.0, 0.0
    speed = norm(state[BVX], state[BVY])
    if speed > 0.0:
        ux, uy = state[BVX] / speed, state[BVY] / speed
    lateral = abs(-(px - bx) * uy + (py - by) * ux)
    start = int(math.floor(lateral / PLAYER_REAL_SPEED_MAX))
    body_x, body_y = unit_deg(body)
    for cycle in range(start, size):
        f = ball_travel_factor(cycle)
        tx, ty = bx + bvx * f, by + bvy * f
        control = _opponent_control(goalie, tx, ty)
        if control + PLAYER_REAL_SPEED_MAX * cycle + OPPONENT_FAR_MARGIN < norm(tx - px, ty - py):
            continue
        turns = _opponent_turns(px, py, vx, vy, body, body_x, body_y, cycle, control, tx, ty)
        dashes = cycle - turns
        if dashes < 0:
            continue
        g = player_travel_factor(cycle)
        gap = norm(tx - (px + vx * g), ty - (py + vy * g)) - control
        if gap < 0.0 or cycles_to_reach_distance(gap) <= dashes:
            return cycle
    # predictFinal: the last cached ball
    f = ball_travel_factor(size - 1)
    tx, ty = bx + bvx * f, by + bvy * f
    control = _opponent_control(goalie, tx, ty)
    turns = _opponent_turns(px, py, vx, vy, body, body_x, body_y, 100, control, tx, ty)
    g = player_travel_factor(100)
    gap = norm(tx - (px + vx * g), ty - (py + vy * g)) - control - \
        OPPONENT_FINAL_SHRINK * from_observer
    if gap < 0.0:
        return size
    return max(size, turns + max(1, cycles_to_reach_distance(gap)))
