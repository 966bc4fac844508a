"""The keeper's two HFO high-level actions, as HFO gives them to a learning goalie
(LARG/HFO ``src/agent.cpp``, ``bhv_basic_move.cpp``; librcsc ``Body_Intercept2009``; model §3.1).

``MOVE`` is HFO's ``Bhv_BasicMove`` (not the goalie's own basic move): tackle when it would
succeed with probability >= 0.8 while the attacker can kick, intercept when the keeper's reach
is less than the attacker's + 3 cycles, otherwise go to the formation home (50, 0) and face
the ball. ``INTERCEPT`` is ``Body_Intercept2009`` with save_recovery. Global frame.
"""


from ..constants import (
    CATCHABLE_REACH,
    FORMATION_GOALIE_HOME_X,
    FORMATION_GOALIE_HOME_Y,
    KICKABLE_AREA,
    MAX_POWER,
    PENALTY_AREA_HALF_WIDTH,
    PENALTY_AREA_X,
    PITCH_HALF_LENGTH,
)
from . import commands as cmd
from .geometry import norm
from .intercept import player_reach_cycle
from .intercept_table import candidates, opponent_reach, self_reach
from .jit import kernel
from .physics import tackle_probability_at_least
from .self_intercept import intercept_with
from .skills import (
    GO_TO_CYCLES,
    GO_TO_DIR_THRESHOLD,
    go_to_point,
    normal_dash_power,
    set_command,
    turn_to_point,
)
from .state import ATTACKER, BX, BY, FROZEN, KEEPER, PVX, PVY, PX, PY, WM_ATT_COUNT, WM_BALL_COUNT
from .world_model import believes_opponent_kickable

MOVE, INTERCEPT = 0, 1

TACKLE_MIN_PROBABILITY = 0.8  # Bhv_BasicTackle(0.8, ...) in Bhv_BasicMove
INTERCEPT_MARGIN_CYCLES = 3  # Bhv_BasicMove: intercept if self_min < opp_min + 3
BLOCK_BALL_DISTANCE = 2.0  # m, Body_Intercept2009 kickable-opponent check
BLOCK_TOLERANCE = 0.1  # m
BLOCK_CYCLES = 1  # the block is planned to reach the attacker's next position in one cycle


@kernel
def in_penalty_area(x, y):
    """The defended penalty area in the global frame: x >= 36, |y| <= 20.16."""
    return x >= PENALTY_AREA_X and x <= PITCH_HALF_LENGTH and abs(y) <= PENALTY_AREA_HALF_WIDTH


@kernel
def goalie_control_radius(x, y):
    """librcsc's control radius for the goalie with the ball at (x, y): the catchable reach
    (1.30 m) in the penalty area (the last kick is always the attacker's), else the kickable
    area."""
    return CATCHABLE_REACH if in_penalty_area(x, y) else KICKABLE_AREA


@kernel
def keeper_control_radius(state):
    """:func:`goalie_control_radius` at the ball's position."""
    return goalie_control_radius(state[BX], state[BY])


@kernel
def attacker_can_kick(state):
    """``WorldModel::existKickableOpponent`` on the keeper's belief ``state``: the attacker within
    its kickable area plus librcsc's distance margins, unless it tackles or was seen more than
    a cycle before the ball (:func:`.world_model.believes_opponent_kickable`). Every use in
    the keeper's behaviours (Bhv_BasicTackle, Body_Intercept2009's block, the goalie's
    flowchart) is this test in the real code."""
    k, a = KEEPER, ATTACKER
    return believes_opponent_kickable(state[k + PX], state[k + PY], state[a + PX], state[a + PY],
                                      state[WM_ATT_COUNT], state[BX], state[BY],
                                      state[WM_BALL_COUNT], state[a + FROZEN] > 0.0)


@kernel
def keeper_reach_for_opponent(state):
    """The keeper's reach cycle as the attacker predicts it (``PlayerIntercept``)."""
    return player_reach_cycle(state, KEEPER, True, ATTACKER)


@kernel
def try_tackle(state, p, command):
    """``Bhv_BasicTackle(0.8)``: tackle forward when the attacker can kick the ball and the
    tackle would succeed with probability >= 0.8."""
    if attacker_can_kick(state) and tackle_probability_at_least(state, p, TACKLE_MIN_PROBABILITY):
        set_command(command, cmd.TACKLE, 0.0, 0.0)
        return True
    return False


@kernel
def keeper_intercept(state, table, command):
    """``Body_Intercept2009`` for the keeper, reading its interception table ``table``
    (:mod:`.intercept_table`). With the ball within 2 m of it and kickable by the attacker,
    and the attacker's next position farther from the goal than the keeper's, the keeper
    runs at the attacker's next position; otherwise it intercepts the ball."""
    k = KEEPER
    ball_d = norm(state[BX] - state[k + PX], state[BY] - state[k + PY])
    if ball_d < BLOCK_BALL_DISTANCE and attacker_can_kick(state):
        ax = state[ATTACKER + PX] + state[ATTACKER + PVX]
        ay = state[ATTACKER + PY] + state[ATTACKER + PVY]
        mx = state[k + PX] + state[k + PVX]
        my = state[k + PY] + state[k + PVY]
        if norm(ax - PITCH_HALF_LENGTH, ay) > norm(mx - PITCH_HALF_LENGTH, my):
            # Body_GoToPoint(attack_pos, 0.1, max power, -1, 1 cycle, ...) (:186-217)
            go_to_point(state, k, ax, ay, BLOCK_TOLERANCE, MAX_POWER, GO_TO_DIR_THRESHOLD,
                        BLOCK_CYCLES, command)
            return
    n = candidates(state, table)
    intercept_with(state, k, True, PITCH_HALF_LENGTH, opponent_reach(state, table), table[1],
                   n, command)


@kernel
def keeper_move(state, table, command):
    """HFO's ``MOVE`` for the keeper (``Bhv_BasicMove``, model §3.1), reading its
    interception table ``table``. Its candidates are searched at once: when it does not
    intercept, the search stops at the first (its reach is the attacker's + 3 or later,
    past what Body_Intercept2009 could use), so it costs no more than the reach alone."""
    k = KEEPER
    if try_tackle(state, k, command):
        return
    candidates(state, table)
    self_min, opp_min = self_reach(state, table), opponent_reach(state, table)
    if self_min <= INTERCEPT_MARGIN_CYCLES or self_min < opp_min + INTERCEPT_MARGIN_CYCLES:
        keeper_intercept(state, table, command)
        return
    ball_d = norm(state[BX] - state[k + PX], state[BY] - state[k + PY])
    tolerance = max(1.0, 0.1 * ball_d)
    if not go_to_point(state, k, FORMATION_GOALIE_HOME_X, FORMATION_GOALIE_HOME_Y, tolerance,
                       normal_dash_power(state, k, True), GO_TO_DIR_THRESHOLD, GO_TO_CYCLES, command):
        turn_to_point(state, k, state[BX], state[BY], command)


@kernel
def keeper_action_command(state, action, command, table):
    """The body command of the keeper's high-level ``action`` (MOVE or INTERCEPT), reading
    the interception table ``table`` of this decision (:func:`.intercept_table.new_table`)."""
    set_command(command, cmd.NONE, 0.0, 0.0)
    if action == MOVE:
        keeper_move(state, table, command)
    else:
        keeper_intercept(state, table, command)
