"""HFO's referee (mhauskn/rcssserver ``HFORef``; model §2.2-2.3): trial reset and end conditions.

Outcome codes are HFO's ``status_t`` values.
"""


from ..constants import (
    ATTACKER_CONNECT_BODY,
    HFO_CAPTURE_DISTANCE,
    HFO_GOAL_LINE_X,
    HFO_GOAL_MOUTH_Y,
    HFO_TURNOVER_CYCLES,
    KEEPER_CONNECT_BODY,
    KEEPER_START_X,
    KEEPER_START_Y,
    OFFENSE_OFFSETS,
    OFFENSE_PLACEMENT_SCALE,
    ON_BALL_OFFSET_X,
    PITCH_HALF_LENGTH,
    PITCH_HALF_WIDTH,
    PLACEMENT_X_MIN,
    PLACEMENT_Y_LIMIT,
)
from . import params as rp
from .attacker_view import reset_view
from .geometry import norm
from .jit import kernel
from .physics import place_player
from .state import (
    ATTACKER,
    BAX,
    BAY,
    BODY,
    BVX,
    BVY,
    BX,
    BY,
    CYCLE,
    HOLDER,
    HOLDER_ATTACKER,
    HOLDER_KEEPER,
    INTENTION,
    KEEPER,
    NO_INTENTION,
    NOBODY,
    OUTCOME,
    PREV_BX,
    PREV_BY,
    PX,
    PY,
    TURNOVER,
    UNTOUCHED,
)
from .world_model import reset_attacker_belief, reset_beliefs

IN_GAME, GOAL, CAPTURED_BY_DEFENSE, OUT_OF_BOUNDS, OUT_OF_TIME = 0, 1, 2, 3, 4
OUTCOME_NAMES = ("IN_GAME", "GOAL", "CAPTURED_BY_DEFENSE", "OUT_OF_BOUNDS", "OUT_OF_TIME")
N_OUTCOMES = len(OUTCOME_NAMES)

_OFFSETS_X = tuple(float(o[0]) for o in OFFENSE_OFFSETS)
_OFFSETS_Y = tuple(float(o[1]) for o in OFFENSE_OFFSETS)


@kernel
def shuffled_offset(rng):
    """The offset HFORef's shuffled list gives the first (here: the only) offense player."""
    # A Fisher-Yates shuffle of the ten offsets; only the first element is ever used.
    order = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
    for i in range(9, 0, -1):
        j = rng.integers(0, i + 1)
        order[i], order[j] = order[j], order[i]
    return _OFFSETS_X[order[0]], _OFFSETS_Y[order[0]]


@kernel
def reset_field(state, rules, rng):
    """``HFORef::resetField`` for one attacker and one goalie, drawing from ``rng`` (the
    placement generator). Body angles are kept when ``rules[CARRY_BODY_ANGLE]`` is set (HFO's
    ``place()``); otherwise players face their connection angles."""
    bx = rng.uniform(rules[rp.BALL_X_MIN] * PITCH_HALF_LENGTH, rules[rp.BALL_X_MAX] * PITCH_HALF_LENGTH)
    by = rng.uniform(rules[rp.BALL_Y_MIN] * PITCH_HALF_WIDTH, rules[rp.BALL_Y_MAX] * PITCH_HALF_WIDTH)
    state[BX] = bx
    state[BY] = by
    state[BVX] = 0.0
    state[BVY] = 0.0
    state[BAX] = 0.0
    state[BAY] = 0.0
    ox, oy = shuffled_offset(rng)
    # offense_on_ball: 0 nobody, 1 the attacker, larger a random offense player, which with a
    # single attacker is the attacker itself.
    if rules[rp.OFFENSE_ON_BALL] >= 1.0:
        ax = bx + ON_BALL_OFFSET_X
        ay = by
    else:
        ax = bx + OFFENSE_PLACEMENT_SCALE * (rng.random() + ox)
        ay = by + OFFENSE_PLACEMENT_SCALE * (rng.random() + oy)
        ax = min(max(ax, PLACEMENT_X_MIN), PITCH_HALF_LENGTH)
        ay = min(max(ay, -PLACEMENT_Y_LIMIT), PLACEMENT_Y_LIMIT)
    carry = rules[rp.CARRY_BODY_ANGLE] > 0.0 and state[CYCLE] > 0.0
    fresh = state[CYCLE] <= 0.0
    attacker_body = state[ATTACKER + BODY] if carry else ATTACKER_CONNECT_BODY
    keeper_body = state[KEEPER + BODY] if carry else KEEPER_CONNECT_BODY
    place_player(state, ATTACKER, ax, ay, attacker_body)
    place_player(state, KEEPER, KEEPER_START_X, KEEPER_START_Y, keeper_body)
    # the beliefs after the placement: a run's first trial has seen this layout
    reset_attacker_belief(state, fresh)
    reset_beliefs(state, fresh)
    if fresh:
        reset_view(state)  # the attacker's view of the keeper (perception "librcsc")
    state[CYCLE] = 0.0
    state[UNTOUCHED] = 0.0
    state[TURNOVER] = 0.0
    state[PREV_BX] = bx
    state[PREV_BY] = by
    state[HOLDER] = NOBODY
    state[OUTCOME] = IN_GAME
    state[INTENTION] = NO_INTENTION


@kernel
def is_goal(prev_x, prev_y, x, y):
    """The ball's path prev -> current crossed x = +-52.585 between the posts (y within 7.07)."""
    if not (abs(x) > HFO_GOAL_LINE_X and abs(prev_x) <= HFO_GOAL_LINE_X):
        return False
    line_x = HFO_GOAL_LINE_X if x > 0.0 else -HFO_GOAL_LINE_X
    if x == prev_x:
        cross_y = y
    else:
        cross_y = prev_y + (y - prev_y) * (line_x - prev_x) / (x - prev_x)
    return abs(cross_y) <= HFO_GOAL_MOUTH_Y


@kernel
def in_hfo_area(x, y):
    """The offense half, 0 <= x <= 52.5 and |y| <= 34."""
    return 0.0 <= x <= PITCH_HALF_LENGTH and abs(y) <= PITCH_HALF_WIDTH


@kernel
def analyse(state, rules):
    """``HFORef::analyse`` after the cycle's movement: the outcome, in HFO's order.

    GOAL; OUT_OF_BOUNDS from the ball position of the *previous* analysis (so one cycle late);
    CAPTURED_BY_DEFENSE when the turnover counter reached 2; OUT_OF_TIME when the ball went
    untouched too long or the trial ran out of cycles. Otherwise the bookkeeping: the untouched
    counter rises, players strictly within 1.085 m of the ball become the holder (attacker
    first, which also clears the turnover counter; the keeper adds one to it), and a keeper
    holder ends the trial as CAPTURED_BY_DEFENSE at once.
    """
    state[CYCLE] += 1.0
    x = state[BX]
    y = state[BY]
    prev_x = state[PREV_BX]
    prev_y = state[PREV_BY]
    outcome = IN_GAME
    if is_goal(prev_x, prev_y, x, y):
        outcome = GOAL
    elif not in_hfo_area(prev_x, prev_y):
        outcome = OUT_OF_BOUNDS
    elif state[TURNOVER] >= HFO_TURNOVER_CYCLES:
        outcome = CAPTURED_BY_DEFENSE
    elif state[UNTOUCHED] > rules[rp.UNTOUCHED_TIME] or state[CYCLE] > rules[rp.TRIAL_TIME]:
        outcome = OUT_OF_TIME
    else:
        state[UNTOUCHED] += 1.0
        if norm(state[ATTACKER + PX] - x, state[ATTACKER + PY] - y) < HFO_CAPTURE_DISTANCE:
            state[HOLDER] = HOLDER_ATTACKER
            state[UNTOUCHED] = 0.0
            state[TURNOVER] = 0.0
        if norm(state[KEEPER + PX] - x, state[KEEPER + PY] - y) < HFO_CAPTURE_DISTANCE:
            state[HOLDER] = HOLDER_KEEPER
            state[UNTOUCHED] = 0.0
            state[TURNOVER] += 1.0
        if state[HOLDER] == HOLDER_KEEPER:
            outcome = CAPTURED_BY_DEFENSE
    state[PREV_BX] = x
    state[PREV_BY] = y
    state[OUTCOME] = outcome
    return outcome
