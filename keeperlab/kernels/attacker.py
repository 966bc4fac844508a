"""The lone Agent2D attacker (LARG/HFO ``sample_player`` as unum 11, ``RoleCenterForward``;
model §5). Global frame: it attacks +x toward the goal centre (52.5, 0).

Every cycle, as ``SamplePlayer::doPreprocess`` and the role do (HFO src/sample_player.cpp):

1. with the ball kickable, **shoot** when, within 30 m of the goal, a course to one of 25
   goal-line targets exists that the goalie cannot catch (``ShootGenerator``,
   ``Bhv_StrictCheckShoot``); the shot is re-planned every cycle and kicked with
   ``Body_SmartKick`` (:mod:`keeperlab.kernels.kick_table`);
2. else go on with a queued **dribble intention** (``IntentionNormalDribble``: the planned
   turns and dashes after a dribble kick), which is cancelled when the goalie comes close to
   the ball, when a turn is no longer needed, when a dash would lose the ball, or, with the
   ball kickable again, when the chain search prefers another action;
3. else, with the ball kickable, ``Bhv_ChainAction``: turn toward the attack when facing
   away from it with nobody near, otherwise the best short dribble or self-pass by the chain
   evaluator's value of the state it ends in, if it beats the current state (a dribble after
   which a shot is possible wins outright: the chain [dribble, shoot]), otherwise hold the
   ball (``Body_HoldBall2008``);
4. else ``Bhv_BasicMove``: intercept when self_min <= 3 or self_min < opp_min + 3, otherwise
   head for the ball's rest point.

The attacker decides on the state it is given (the true state, or what it sees); all
randomness is the server's.
"""

import math

import numpy as np

from ..constants import (
    BALL_ACCEL_MAX,
    BALL_DECAY,
    BALL_RAND,
    BALL_SIZE,
    BALL_SPEED_MAX,
    CATCHABLE_REACH,
    DASH_POWER_RATE,
    GOAL_HALF_WIDTH,
    INERTIA_MOMENT,
    KICK_RAND,
    KICKABLE_AREA,
    KICKABLE_MARGIN,
    MAX_DASH_ACCEL,
    MAX_MOMENT,
    MAX_POWER,
    PENALTY_AREA_HALF_WIDTH,
    PENALTY_AREA_X,
    PITCH_HALF_LENGTH,
    PITCH_HALF_WIDTH,
    PLAYER_DECAY,
    PLAYER_RAND,
    PLAYER_REAL_SPEED_MAX,
    PLAYER_SIZE,
    STAMINA_INC_MAX,
    TACKLE_DIST,
    TACKLE_WIDTH,
)
from . import commands as cmd
from .geometry import direction_deg, norm, normalize_deg, unit_deg
from .intercept import (
    TURN_MARGIN_MIN_COS,
    ball_rest_position,
    ball_travel_factor,
    cycles_to_reach_distance,
    max_turn_cycles,
    no_turn_verdict,
    player_travel_factor,
    predict_player_turn_cycle,
    self_kickable,
)
from .jit import kernel
from .keeper_actions import goalie_control_radius, keeper_reach_for_opponent
from .kick_table import max_speed_along, plan_kicks
from .physics import kick_power_rate, kick_rate_at
from .self_intercept import I_CYCLE, N_FIELDS, intercept_with, self_intercept
from .self_intercept import MAX_CANDIDATES as INTERCEPT_CANDIDATES
from .skills import (
    GO_TO_CYCLES,
    GO_TO_DIR_THRESHOLD,
    go_to_point,
    normal_dash_power,
    safety_dash_power,
    set_command,
    turn_moment_for,
    turn_to_point,
)
from .sorting import stable_argsort
from .state import (
    AK_BODY_COUNT,
    AK_GHOST,
    AK_KNOWN,
    AK_POS_COUNT,
    AK_SEEN_X,
    AK_SEEN_Y,
    AK_VEL_COUNT,
    ATTACKER,
    AV_BALL_COUNT,
    AV_OPP_MIN,
    AV_SELF_MIN,
    BODY,
    BVX,
    BVY,
    BX,
    BY,
    EFFORT,
    FROZEN,
    INT_DASHES,
    INT_TURNS,
    INT_TX,
    INT_TY,
    INTENTION,
    INTENTION_DRIBBLE,
    INTENTION_TURN,
    KEEPER,
    NO_INTENTION,
    PVX,
    PVY,
    PX,
    PY,
    RECOVERY,
    STAMINA,
)

# --- shoot generator (HFO src/chain_action/shoot_generator.cpp, bhv_strict_check_shoot.cpp;
# model §5.1) ------------------------------------------------------------------------------
SHOOT_RANGE = 30.0  # m from the goal centre (shoot_generator.cpp:135-143)
SHOOT_TARGETS = 25
SHOOT_MIN_SPEED = 1.5  # m/cycle
SHOOT_SPEED_STEP = 0.3  # m/cycle
SHOOT_GOALIE_BUFFER = 0.15  # m, CONTROL_AREA_BUF (shoot_generator.cpp:452)
SHOOT_GOALIE_SEEN_NOISE = 0.02  # of the goalie's distance, seen_dist_noise (:472)
SHOOT_GOALIE_DASH_CONTROL = 0.9  # dash distance less 0.9 control (:527-534)
SHOOT_GOALIE_MIN_X = 6.0  # m, their penalty-area line - 30 (:386-402)
SHOOT_CLOSE_X = 51.5  # m, targets move behind the line when the ball is this close
SHOOT_CLOSE_TARGET_DX = 1.5
ONE_KICK_FRACTION = 0.99  # Bhv_StrictCheckShoot: one kick when it gives 99 % of the speed
SMART_KICK_MAX_KICKS = 3  # Body_SmartKick's max steps for a shot

# --- dribble generators and the chain search (HFO src/chain_action/short_dribble_generator.cpp,
# self_pass_generator.cpp, action_chain_graph.cpp, sample_field_evaluator.cpp) ---------------
DRIBBLE_DIRECTIONS = 16  # 22.5 deg steps relative to the body
DRIBBLE_BACK_LIMIT = 100.0  # deg off the attacking axis excluded while the player's x < 16
DRIBBLE_BACK_LIMIT_X = 16.0  # m
DRIBBLE_DASHES_MAX = 4
DRIBBLE_DASHES_MIN = 2
DRIBBLE_TURN_TOLERANCE = 10.0  # deg left for the dash direction to absorb
DRIBBLE_MAX_TURNS = 2
DRIBBLE_TRAP_AHEAD = PLAYER_SIZE + 0.2 * KICKABLE_MARGIN + BALL_SIZE  # 0.525 m
DRIBBLE_STAMINA_RESERVE = 2400.0 + 300.0  # recover_dec_thr value + 300 (short dribble)
DRIBBLE_OPPONENT_RANGE = 20.0  # m: farther opponents are not checked
DRIBBLE_BEHIND = -4.0  # m: opponents this far behind the kick are ignored
FIELD_MARGIN = 1.0  # m, trap points stay inside |x| <= 51.5, |y| <= 33
KICK_COLLISION_DISTANCE = PLAYER_SIZE + BALL_SIZE + 0.1  # 0.485 m
SELF_PASS_DIRECTIONS = 60  # 6 deg steps relative to the body, at most one turn
SELF_PASS_ANGLE_LIMIT = 85.0  # deg off the axis while ball x < 41
SELF_PASS_ANGLE_LIMIT_X = 41.0  # m, their penalty-area line + 5
SELF_PASS_MIN_DASHES = 5
SELF_PASS_MAX_DASH = 20  # dashes when ball x >= 20 (13 below 10, 15 below 20)
SELF_PASS_MAX_TURNS = 1
SELF_PASS_MAX_COURSES = 10  # courses kept per direction
SELF_PASS_STAMINA_RESERVE = 2400.0 + 350.0  # recover_dec_thr value + 350
RUN_GOAL_LINE_MARGIN = 2.5  # m, self-pass runs stop past x = 50
RUN_TOUCHLINE_MARGIN = 3.0  # m
CHAIN_MAX_EVALUATIONS = 500  # ActionChainGraph DEFAULT_MAX_EVALUATE_LIMIT
MAX_CANDIDATES = DRIBBLE_DIRECTIONS * 3 + SELF_PASS_DIRECTIONS * SELF_PASS_MAX_COURSES + 1
SHOOT_CHANCE_DISTANCE = 17.0  # m, FieldAnalyzer::can_shoot_from radius
SHOOT_CHANCE_POST_MARGIN = 0.5  # m each side
SHOOT_GOALIE_AREA_BONUS_MAX = 5.0  # cycles: bound(0, posCount, 5) (shoot_generator.cpp:564-569)
SHOOT_CHANCE_CLEAR_ANGLE = 20.0  # deg beyond the goalie's hidden cone
GOALIE_HIDDEN_HALF_WIDTH = 1.2  # m, catchable_area_l: the cone half-angle is asin(1.2 / d)
SHOOT_CHANCE_BONUS = 1.0e6
SELF_HOLDER_BONUS = 5.0e5
SHOOT_CHAIN_VALUE = 1.0e7  # a chain that ends in a shot: the ball "in the goal"
GOAL_VALUE_RADIUS = 40.0  # m: value = x + max(0, 40 - distance to goal)

# --- IntentionNormalDribble (HFO src/chain_action/bhv_normal_dribble.cpp:116-548) ----------
GOALIE_NEAR_BALL = CATCHABLE_REACH + 1.05  # m, goalie vs ball with the next ball in the area
OPPONENT_NEAR_BALL = KICKABLE_AREA + 0.2  # m
OPPONENT_NEAR_NEXT_BALL = 1.05 + KICKABLE_AREA + 0.3  # m
OPPONENT_LINE_CLEAR = 1.2  # m: the opponent's body line passes this far from the ball
OPPONENT_TOO_CLOSE = 0.6 + 1.2  # m
OPPONENT_UNKNOWN_CLOSE = 1.2 + 1.2  # m, an opponent whose direction is unknown
OPPONENT_FRESH = 5.0  # posCount: getOpponentNearestToSelf(5) (world_model.h:810-815)
DRIBBLE_AHEAD = 0.5  # m along the kick: a goalie this far ahead gets up to 8 count cycles
SELF_PASS_AHEAD = 0.8  # m (self_pass_generator.cpp:707-725)
SELF_PASS_PENALTY_X = 35.0  # m
HOLD_STALE = 10.0  # posCount beyond which Body_HoldBall ignores an opponent (:556)
TARGET_REACHED = 1.0  # m: ball and player this close to the target end the dribble
TURN_DONE_MIN = 15.0  # deg: a planned turn smaller than max(15, atan2(0.5, d)) ends it

FORCE_KICKABLE_MARGIN = 0.001  # m inside the kickable area (self_object.cpp:1085)
FORCE_KICKABLE_SELF = 10  # cycles: "XXX magic number XXX" (self_object.cpp:1088)
FORCE_KICKABLE_LEAD = 7  # cycles the opponent must be sooner (self_object.cpp:1089-1090)

# --- Body_HoldBall2008 (librcsc rcsc/action/body_hold_ball2008.cpp) ------------------------
HOLD_FACE_X = PITCH_HALF_LENGTH - 5.0  # m: the hold turns to face (47.5, 0)
HOLD_FRONT = PLAYER_SIZE + BALL_SIZE + 0.05  # m ahead of the player (keepFront)
HOLD_DIRECTIONS = 20
HOLD_RADII = (0.4, 0.6, 0.8)  # of kickable_margin beyond the sizes
HOLD_SAFE = 100.0  # evaluateKeepPoint: a point is safe at 100
HOLD_OPPONENT_RANGE = TACKLE_DIST + 1.05 + 1.0  # m from the ball
HOLD_LONG_MOVE = 1.6  # kickable areas: a longer ball move has the keep distance threshold
HOLD_KEEP_BUFFER = 0.4  # m: the threshold's margin inside the kickable area, and its scale
HOLD_PITCH_MARGIN = 0.2  # m inside the touch and goal lines (max_pitch_x / _y)

# --- Bhv_ChainAction::doTurnToForward (HFO src/chain_action/bhv_chain_action.cpp:355-642) --
FORWARD_POINT_X = 42.0  # m: turn to (42, y / 2)
FORWARD_TURN_ANGLE = 110.0  # deg off the forward point
FORWARD_CLEAR_DISTANCE = 4.0  # m: no opponent this close
FORWARD_KEEP_DISTANCE = PLAYER_SIZE + 0.5 * KICKABLE_MARGIN + BALL_SIZE  # 0.735 m
FORWARD_KEEP_DIRECTIONS = 12

NOT_FOUND = -1.0e300

# what the attacker decided this cycle (attacker_command's return value)
DECISION_SHOOT, DECISION_SHORT_DRIBBLE, DECISION_SELF_PASS, DECISION_HOLD = 1, 2, 3, 4
DECISION_RUN, DECISION_INTERCEPT, DECISION_GO_TO, DECISION_TURN = 5, 6, 7, 8
DECISION_NAMES = ("", "shoot", "short dribble", "self-pass", "hold", "dribble run",
                  "intercept", "go to ball", "turn forward")


# --- kick helpers ---------------------------------------------------------------------------
@kernel
def kick_accel_max(state, p):
    return min(MAX_POWER * kick_power_rate(state, p), BALL_ACCEL_MAX)


@kernel
def kick_to_velocity(state, p, vx, vy, command):
    """The kick that changes the ball velocity to (vx, vy), clipped at full power."""
    rate = kick_power_rate(state, p)
    ax = vx - state[BVX]
    ay = vy - state[BVY]
    power = norm(ax, ay) / rate if rate > 0.0 else 0.0
    direction = normalize_deg(direction_deg(ax, ay) - state[p + BODY])
    set_command(command, cmd.KICK, min(power, MAX_POWER), direction)


# --- shooting -------------------------------------------------------------------------------
@kernel
def goalie_ignored_by_shot(state, p, angle):
    """``ShootGenerator::createShoot`` leaves the goalie out of a course when it is tackling,
    is short of their penalty-area line - 30 (x < 6), wide of the penalty area, or more than
    90 deg off the shot as seen from the kicker (HFO src/chain_action/shoot_generator.cpp:
    386-402)."""
    if goalie_left_out_of_shots(state):
        return True
    return abs(normalize_deg(angle - goalie_seen_direction(state, p))) > 90.0


@kernel
def goalie_left_out_of_shots(state):
    """:func:`goalie_ignored_by_shot`'s tests that do not depend on the course."""
    k = KEEPER
    return state[k + FROZEN] > 0.0 or state[k + PX] < SHOOT_GOALIE_MIN_X or \
        abs(state[k + PY]) > PENALTY_AREA_HALF_WIDTH


@kernel
def goalie_seen_direction(state, p):
    """Direction (deg) of the goalie from player block ``p``."""
    k = KEEPER
    return direction_deg(state[k + PX] - state[p + PX], state[k + PY] - state[p + PY])


@kernel
def maybe_goalie_catch(state, p, angle, speed, length):
    """librcsc ``ShootGenerator::maybeGoalieCatch`` (shoot_generator.cpp:445-611) for a shot
    along ``angle`` at first ``speed`` to a target ``length`` m away: 2 if the goalie
    catches it, 1 if it may ("goalie never reach" cleared), 0 if it never reaches it.

    It cannot catch a shot it is more than 1 m behind; from the cycle its lateral distance
    allows, it catches the ball when its inertia point is within control + 0.15 (control =
    1.30 in the penalty area, with 2 % of its distance from the kicker taken off as seeing
    noise, else 1.085), or when its turns (``predict_player_turn_cycle`` with control + 0.1,
    back dash allowed; +1 cycle when it turns; none when its body was not seen for more than
    a cycle) and dashes over (distance - 0.9 control) x 0.999 fit into the cycle plus a
    bonus for the cycles n since the attacker saw it: min(n, 5) in the area, min(max(0,
    n - 1), 1) - 1 outside (shoot_generator.cpp:538-569). In the area a reach within n + 1
    cycles more makes it "maybe". n is 0 but with ``perception="librcsc"``, where the
    attacker keeps a belief of the goalie (:mod:`.attacker_view`)."""
    if goalie_ignored_by_shot(state, p, angle):
        return 0
    ux, uy = unit_deg(angle)
    return goalie_catch_along(state, p, ux, uy, speed, length)


@kernel(inline=True)
def goalie_catch_along(state, p, ux, uy, speed, length):
    """:func:`maybe_goalie_catch` for a shot along the unit vector (ux, uy) the goalie is not
    left out of (the shoot generator tests that once per target, not once per speed)."""
    bux, buy = unit_deg(state[KEEPER + BODY])
    return goalie_catch_with(state, p, ux, uy, speed, length, bux, buy,
                             goalie_turns_max(state), True, 0)[0]


@kernel(inline=True)
def goalie_catch_with(state, p, ux, uy, speed, length, bux, buy, turns_max, bounded, probe):
    """:func:`goalie_catch_along` given the goalie's body as a unit vector (bux, buy) and
    :func:`goalie_turns_max`, which a search computes once for all its courses: (verdict,
    the cycle that caught the ball, 0 when none did).

    With ``bounded``, the goalie's turns are predicted (an atan2, an asin and a loop) only
    where the verdict of the cycle needs their number: the turns are none, or at least one,
    or at most ``turns_max``, and the steps they give rise with them, so where the fewest and
    the most possible give the same verdict, it is the verdict
    (:func:`.intercept.no_turn_verdict` tells none from some). Without ``bounded`` every
    turn count is predicted: the same result, which the tests compare.

    ``probe`` is a cycle to test first (the cycle that caught the search's last course; 0
    for none): the verdict is 2 as soon as any cycle of the course catches the ball, and a
    probe the course reaches lies within the cycles the walk from the first one visits (the
    walk stops at the first cycle whose ball has covered the course or crossed the goal
    line; the ball's travel grows with the cycle, its x too where ux >= 0, and otherwise
    stays at most its start's, which the probe asks to lie inside the line), so a catch
    there is the walk's verdict without the cycles before it."""
    k = KEEPER
    gx = state[k + PX] - state[BX]
    gy = state[k + PY] - state[BY]
    along = gx * ux + gy * uy
    if along < -1.0:
        return 0, 0  # FieldAnalyzer::estimate_min_reach_cycle: behind the start
    min_cycle = max(1, int(math.floor(abs(-gx * uy + gy * ux) / PLAYER_REAL_SPEED_MAX)))
    noise = SHOOT_GOALIE_SEEN_NOISE * norm(state[k + PX] - state[p + PX],
                                           state[k + PY] - state[p + PY])
    pos_count = max(0.0, state[AK_POS_COUNT])  # cycles since the attacker saw the goalie
    if probe >= min_cycle and (ux >= 0.0 or state[BX] <= PITCH_HALF_LENGTH) and \
            _goalie_catch_in(state, probe, ux, uy, speed, length, noise, pos_count, bux, buy,
                             turns_max, bounded, False) == 2:
        return 2, probe
    maybe = 0
    # up to the cycle the ball covers the course (calc_length_geom_series, rounded up)
    for cycle in range(min_cycle, NEVER_COVERED):
        verdict = _goalie_catch_in(state, cycle, ux, uy, speed, length, noise, pos_count, bux,
                                   buy, turns_max, bounded, maybe == 0)
        if verdict < 0:
            break
        if verdict == 2:
            return 2, cycle
        if verdict == 1:
            maybe = 1
    return maybe, 0


@kernel(inline=True)
def _goalie_catch_in(state, cycle, ux, uy, speed, length, noise, pos_count, bux, buy,
                     turns_max, bounded, ask_maybe):
    """One cycle of :func:`goalie_catch_with`'s walk: -1 when the ball has covered the
    course by then or crossed the goal line, 2 when the goalie catches it in that cycle, 1
    when it may (asked only with ``ask_maybe``), else 0. ``noise``: the goalie's seeing
    noise (m), ``pos_count``: the cycles since the attacker saw it."""
    travelled = speed * ball_travel_factor(cycle)
    if not before_length_covered(travelled, speed, length, cycle):
        return -1
    bx = state[BX] + ux * travelled
    by = state[BY] + uy * travelled
    if bx > PITCH_HALF_LENGTH:
        return -1
    k = KEEPER
    in_area = bx > PENALTY_AREA_X and abs(by) < PENALTY_AREA_HALF_WIDTH
    control = CATCHABLE_REACH if in_area else KICKABLE_AREA
    f = player_travel_factor(cycle)
    ix = state[k + PX] + state[k + PVX] * f
    iy = state[k + PY] + state[k + PVY] * f
    seen_dist = norm(bx - ix, by - iy)
    target_dist = seen_dist
    if in_area:
        target_dist -= noise
    if target_dist - control - SHOOT_GOALIE_BUFFER < 0.001:
        return 2
    dash_dist = target_dist
    if cycle > 1:
        dash_dist = (dash_dist - SHOOT_GOALIE_DASH_CONTROL * control) * 0.999
    n_dash = cycles_to_reach_distance(dash_dist)
    if n_dash > cycle + pos_count:
        return 0
    if in_area:
        bonus = min(pos_count, SHOOT_GOALIE_AREA_BONUS_MAX)
    else:
        bonus = min(max(0.0, pos_count - 1.0), 1.0) - 1.0
    caught_by = cycle + bonus
    maybe_by = cycle + pos_count + 1 if in_area and ask_maybe else -1.0  # -1: not asked
    most = 0
    if state[AK_BODY_COUNT] <= 1.0:  # else no turn is predicted
        verdict = -1
        if bounded:
            verdict = no_turn_verdict(bux, buy, bx - ix, by - iy, seen_dist, target_dist,
                                      control + 0.1, TURN_MARGIN_MIN_COS)
        if verdict != 1:
            fewest, most = (1 if verdict == 0 else 0), turns_max
            low, high = _turn_steps(n_dash, fewest), _turn_steps(n_dash, most)
            if verdict < 0 or (low <= caught_by) != (high <= caught_by) or \
                    (low <= maybe_by) != (high <= maybe_by):
                most = predict_player_turn_cycle(
                    state[k + BODY], norm(state[k + PVX], state[k + PVY]), target_dist,
                    direction_deg(bx - ix, by - iy), control + 0.1, True)
    n_step = _turn_steps(n_dash, most)
    if n_step <= caught_by:
        return 2
    if n_step <= maybe_by:
        return 1
    return 0


@kernel
def _turn_steps(n_dash, n_turn):
    """The goalie's steps to the ball: its dashes, and its turns plus one when it turns."""
    return n_dash if n_turn == 0 else n_turn + n_dash + 1


NEVER_COVERED = 1000000  # cycles: what calc_length_geom_series answers for a length never covered
# how far (relative) the travel must lie from the length for :func:`before_length_covered` to
# decide without the logarithm: far above the rounding of either (about 1e-14 relative)
COVERED_MARGIN = 1e-9


@kernel
def ball_cycles_to_travel(speed, length):
    """librcsc ``calc_length_geom_series``: cycles for a ball leaving at ``speed`` to cover
    ``length`` (a large number when it never does)."""
    if speed <= 0.0:
        return float(NEVER_COVERED)
    rest = 1.0 - length * (1.0 - BALL_DECAY) / speed
    if rest <= 0.0:
        return float(NEVER_COVERED)
    return math.log(rest) / math.log(BALL_DECAY)


@kernel(inline=True)
def before_length_covered(travelled, speed, length, cycle):
    """``cycle < ceil(ball_cycles_to_travel(speed, length))`` for a whole ``cycle`` from 1 to
    ``NEVER_COVERED`` - 1, given ``travelled`` = speed x ball_travel_factor(cycle), the ball's
    travel by then: the ball has not yet covered ``length``. ball_cycles_to_travel is
    log(rest) / log(decay) with rest = 1 - length (1 - decay) / speed, and cycle < it
    exactly when rest < decay^cycle, that is travelled < length; the logarithm is taken only
    where the two lie within ``COVERED_MARGIN`` of each other. The margin holds against the
    rounding because a cycle from 1 on puts the bound where rest <= decay, and there a
    relative 1e-9 of the length moves log(rest) by 1e-9 x (1 - rest) / rest, against
    rest's own rounding of about 1e-16 / rest."""
    if travelled < length * (1.0 - COVERED_MARGIN):
        return True
    if travelled > length * (1.0 + COVERED_MARGIN):
        return False
    return cycle < math.ceil(ball_cycles_to_travel(speed, length))


@kernel
def shoot_targets_y(state):
    """y of the 25 targets between the posts, each post narrowed by min(1.5, 0.6 + 0.042 x
    distance from the ball to that post)."""
    d_left = norm(PITCH_HALF_LENGTH - state[BX], -GOAL_HALF_WIDTH - state[BY])
    d_right = norm(PITCH_HALF_LENGTH - state[BX], GOAL_HALF_WIDTH - state[BY])
    lo = -GOAL_HALF_WIDTH + min(1.5, 0.6 + 0.042 * d_left)
    hi = GOAL_HALF_WIDTH - min(1.5, 0.6 + 0.042 * d_right)
    ys = np.empty(SHOOT_TARGETS)
    for i in range(SHOOT_TARGETS):
        ys[i] = lo + (hi - lo) * i / (SHOOT_TARGETS - 1)
    return ys


# exp(x) below 2^-54 for x < -38, so that 1 - exp(x) rounds to exactly 1
EXP_NEGLIGIBLE = -38.0


@kernel
def _goalie_rate(delta, sigma):
    exponent = -delta * delta / (2.0 * sigma * sigma)
    if exponent < EXP_NEGLIGIBLE:
        return 1.0  # what the expression gives, without the exponential
    return 1.0 - math.exp(exponent)


@kernel
def _y_rate(length, ty):
    if length <= 8.0:
        return 1.0
    excess = max(0.0, abs(ty) - 4.0)
    return math.exp(-excess * excess / (2.0 * 5.51 * 5.51))


@kernel
def best_shot(state, p):
    """The best shoot course of a kickable ball: :func:`best_shot_from` with the one-kick
    speed of each target."""
    return best_shot_from(state, p, -1.0)


@kernel
def best_shot_from(state, p, one_step_speed):
    """The best shoot course (``ShootGenerator`` + ``evaluateCourses``): (score, target x,
    target y, first speed, one-kick max speed); score is ``NOT_FOUND`` when the goalie
    catches every course. Per target the speed rises from max((distance + 5) x 0.06, the
    one-kick maximum, 1.5) in steps of 0.3 until a course the goalie never reaches; a course
    scores (1 + 50 for one kick + 100 for no field opponent + 100 when the goalie never
    reaches it) x (1 - exp(-a^2 / 2 s^2)), a its angle off the goalie and s 1 deg when the
    goalie never reaches it, else 10 deg, x the centre preference beyond 8 m; the first
    course of the highest score wins. Targets are visited by their best possible score, and
    a target that cannot beat the best so far is not searched: the result is the same.
    ``one_step_speed`` is the one-step maximum speed of every target, or negative for the kickable
    ball's own (``KickTable::calc_max_velocity``); ShootGenerator gives a ball not yet
    kickable 0.1 m/cycle from its next position (shoot_generator.cpp:145, 240-246)."""
    k = KEEPER
    tx = PITCH_HALF_LENGTH
    if state[BX] > SHOOT_CLOSE_X and abs(state[BY]) < GOAL_HALF_WIDTH:
        tx = state[p + PX] + SHOOT_CLOSE_TARGET_DX
    goalie_dir = direction_deg(state[k + PX] - state[BX], state[k + PY] - state[BY])
    left_out = goalie_left_out_of_shots(state)
    seen_dir = 0.0 if left_out else goalie_seen_direction(state, p)
    ys = shoot_targets_y(state)
    accel_max = kick_accel_max(state, p)  # the one-kick speed's, the same for every target
    bux, buy = unit_deg(state[k + BODY])  # the goalie test's, the same for every course
    turns_max = goalie_turns_max(state)
    lengths = np.empty(SHOOT_TARGETS)
    angles = np.empty(SHOOT_TARGETS)
    bounds = np.empty(SHOOT_TARGETS)
    # each target's angle rates off the goalie (1 and 10 deg) and its centre preference,
    # computed once and read by its bound, its late bound and its scores
    rates = np.empty((SHOOT_TARGETS, 3))
    for i in range(SHOOT_TARGETS):
        ty = ys[i]
        length = norm(tx - state[BX], ty - state[BY])
        angle = direction_deg(tx - state[BX], ty - state[BY])
        lengths[i], angles[i] = length, angle
        delta = abs(normalize_deg(angle - goalie_dir))
        rates[i, 0] = _goalie_rate(delta, 1.0)
        rates[i, 1] = _goalie_rate(delta, 10.0)
        rates[i, 2] = _y_rate(length, ty)
        one_kick = 50.0  # an upper bound: whether one kick suffices needs the speed search
        bounds[i] = max((201.0 + one_kick) * rates[i, 0],
                        (101.0 + one_kick) * rates[i, 1]) * rates[i, 2]
    order = stable_argsort(-bounds)
    best = NOT_FOUND
    best_i = SHOOT_TARGETS
    best_tx = 0.0
    best_ty = 0.0
    best_speed = 0.0
    best_one = 0.0
    probe = 0  # the cycle that caught the last course: the next course's first test
    for j in range(SHOOT_TARGETS):
        i = order[j]
        if bounds[i] < best:
            break  # no later target can beat it (they are visited by their bound)
        ty, length, angle = ys[i], lengths[i], angles[i]
        ux, uy = unit_deg(angle)
        one = one_step_speed
        if one_step_speed < 0.0:
            one = max_speed_along(state[BVX], state[BVY], accel_max, ux, uy)
        speed = max((length + 5.0) * (1.0 - BALL_DECAY), one, SHOOT_MIN_SPEED)
        speed = min(speed, BALL_SPEED_MAX)
        rate_never, rate_maybe, y_rate = rates[i, 0], rates[i, 1], rates[i, 2]
        ignored = left_out or abs(normalize_deg(angle - seen_dir)) > 90.0
        # the most a course of this target scores without the one-kick bonus, in the score's
        # own arithmetic: past the one-kick speed no faster course can beat a better best
        late_bound = max((1.0 + 100.0 + 100.0) * (rate_never * y_rate),
                         (1.0 + 100.0) * (rate_maybe * y_rate))
        while True:
            if speed > one + 0.001 and late_bound < best:
                break
            reach = 0
            if not ignored:
                reach, caught_in = goalie_catch_with(state, p, ux, uy, speed, length, bux, buy,
                                                     turns_max, True, probe)
                if reach == 2:
                    probe = caught_in
            if reach < 2:
                never = reach == 0
                score = 1.0 + 100.0  # no field opponent in 1v1 reaches it
                if speed <= one + 0.001:  # a one-step kick (kick_step_ 1)
                    score += 50.0
                if never:
                    score += 100.0
                score *= (rate_never if never else rate_maybe) * y_rate
                if score > best or (score == best and i < best_i):
                    best = score
                    best_i = i
                    best_tx = tx
                    best_ty = ty
                    best_speed = speed
                    best_one = one
                if never:
                    break
            if speed >= BALL_SPEED_MAX - 1e-9:
                break
            speed = min(speed + SHOOT_SPEED_STEP, BALL_SPEED_MAX)
    return best, best_tx, best_ty, best_speed, best_one


@kernel
def do_shoot(state, p, command):
    """``SamplePlayer::doShoot``: the best course, kicked at once when one kick gives 99 % of
    its speed (at the one-kick maximum), otherwise with ``Body_SmartKick`` in up to three
    kicks (bhv_strict_check_shoot.cpp:54-137). True when a kick was sent."""
    if norm(PITCH_HALF_LENGTH - state[p + PX], state[p + PY]) > SHOOT_RANGE:
        return False
    score, tx, ty, speed, one = best_shot(state, p)
    if score == NOT_FOUND:
        return False
    if one > ONE_KICK_FRACTION * speed:
        _, reached, _, vx, vy = plan_kicks(state, p, tx, ty, one, one * ONE_KICK_FRACTION - 1e-4, 1)
    else:
        _, reached, _, vx, vy = plan_kicks(state, p, tx, ty, speed, speed * ONE_KICK_FRACTION,
                                           SMART_KICK_MAX_KICKS)
        if reached < ONE_KICK_FRACTION * speed - 1e-9:
            return False  # Body_SmartKick fails: its hold kick is overwritten by the chain
    kick_to_velocity(state, p, vx, vy, command)
    return True


# --- the dribble generators -----------------------------------------------------------------
@kernel
def self_positions(state, p, ux, uy, turns, max_dashes, reserve, stop_at_edges, out):
    """librcsc ``createSelfCache``: the player's positions after the kick cycle (row 0), each
    turn and each full-power dash along (ux, uy), the dash power keeping ``reserve`` stamina;
    with ``stop_at_edges`` (the self-pass's cache) also stopping past x = 50 or within 3 m of
    a touchline while heading out. Fills ``out[i] = (x, y)``, returns the rows written."""
    x = state[p + PX] + state[p + PVX]
    y = state[p + PY] + state[p + PVY]
    vx = state[p + PVX] * PLAYER_DECAY
    vy = state[p + PVY] * PLAYER_DECAY
    stamina = state[p + STAMINA]
    out[0, 0] = x
    out[0, 1] = y
    rows = 1
    for _ in range(turns):
        x += vx
        y += vy
        vx *= PLAYER_DECAY
        vy *= PLAYER_DECAY
        out[rows, 0] = x
        out[rows, 1] = y
        rows += 1
    # the first dashes are surely at full power: each takes at most MAX_POWER of stamina, and
    # before the j-th, stamina - reserve >= MAX_POWER + the 1 kept above the sums' rounding.
    # Their power and acceleration are then the constants the general step computes, and the
    # loop's positions no longer wait on the stamina's sums.
    full = int(math.floor((stamina - reserve - MAX_POWER - 1.0) / MAX_POWER)) + 1
    full_accel = MAX_POWER * DASH_POWER_RATE * state[p + EFFORT]
    for j in range(max_dashes):
        if j < full:
            power = MAX_POWER
            accel = full_accel
        else:
            if stop_at_edges and stamina < reserve:
                break
            power = min(MAX_POWER, max(0.0, stamina - reserve))
            accel = power * DASH_POWER_RATE * state[p + EFFORT]
        vx += accel * ux
        vy += accel * uy
        x += vx
        y += vy
        if stop_at_edges:
            if x > PITCH_HALF_LENGTH - RUN_GOAL_LINE_MARGIN:
                break
            if abs(y) > PITCH_HALF_WIDTH - RUN_TOUCHLINE_MARGIN and y * uy > 0.0:
                break
        vx *= PLAYER_DECAY
        vy *= PLAYER_DECAY
        stamina += STAMINA_INC_MAX * state[p + RECOVERY] - power
        out[rows, 0] = x
        out[rows, 1] = y
        rows += 1
    return rows


@kernel
def in_penalty_area(x, y):
    return x > PENALTY_AREA_X and abs(y) < PENALTY_AREA_HALF_WIDTH


@kernel
def goalie_turns_max(state):
    """The most turns the goalie's turn prediction can give it, as it moves now
    (:func:`.intercept.max_turn_cycles`)."""
    return max_turn_cycles(norm(state[KEEPER + PVX], state[KEEPER + PVY]))


@kernel
def _goalie_in_time(state, n_dash, bonus, step, dx, dy, control, back_dash, stale_turns,
                    turns_max):
    """The generators' last goalie test: its ``n_dash`` dashes, its turns towards (dx, dy)
    from its inertia point (plus one cycle when it turns), less its ``bonus``, fit into the
    attacker's ``step`` cycles. A body not seen for more than a cycle (bodyCount > 1) counts
    ``stale_turns`` turns instead of the predicted ones (short_dribble_generator.cpp:788-796,
    self_pass_generator.cpp:681). ``turns_max`` (:func:`goalie_turns_max`) bounds the
    predicted turns: in time with that many, the prediction is not needed."""
    if n_dash - bonus > step:
        return False  # turns only add cycles
    k = KEEPER
    if state[AK_BODY_COUNT] > 1.0:
        n_turn = stale_turns
    else:
        if _turn_steps(n_dash, turns_max) - bonus <= step:
            return True
        n_turn = predict_player_turn_cycle(state[k + BODY],
                                           norm(state[k + PVX], state[k + PVY]),
                                           norm(dx, dy), direction_deg(dx, dy), control,
                                           back_dash)
    return _turn_steps(n_dash, n_turn) - bonus <= step


@kernel
def short_dribble_goalie_first(state, p, tx, ty, step, turns_max):
    """``ShortDribbleGenerator::checkOpponent`` against the goalie (short_dribble_generator.cpp:
    716-865): whether it gets to the trap point (tx, ty) no later than ``step`` cycles. Its
    inertia point after ``step`` cycles is compared with the trap point: control (1.30 m for
    a trap point in the area, else 1.085 m) already covers it, or its turns (back dash
    allowed) and dashes over (distance - control / 2 - 0.2), plus one cycle when it turns,
    less its bonus (+1 for a trap short of x = 30, +1 more short of 0; -5 while tackling)
    fit into ``step``. Goalies more than 20 m from the kicker or 4 m behind the kick are
    ignored."""
    k = KEEPER
    gx, gy = state[k + PX], state[k + PY]
    if norm(gx - state[p + PX], gy - state[p + PY]) > DRIBBLE_OPPONENT_RANGE:
        return False
    kick_x = tx - state[BX]
    kick_y = ty - state[BY]
    if ((gx - state[BX]) * kick_x + (gy - state[BY]) * kick_y) < \
            DRIBBLE_BEHIND * norm(kick_x, kick_y):
        return False
    control = CATCHABLE_REACH if in_penalty_area(tx, ty) else KICKABLE_AREA
    f = player_travel_factor(step)
    ox = gx + state[k + PVX] * f
    oy = gy + state[k + PVY] * f
    target_dist = norm(tx - ox, ty - oy)
    if target_dist - control < 0.001:
        return True
    n_dash = cycles_to_reach_distance(target_dist - 0.5 * control - 0.2)
    bonus = 0
    if tx < 30.0:
        bonus += 1
    if tx < 0.0:
        bonus += 1
    if state[k + FROZEN] > 0.0:
        bonus = -5
    # a goalie seen cycles ago may be nearer: up to 8 count cycles ahead of the kick, 4
    # otherwise (short_dribble_generator.cpp:820-827)
    ahead = ((gx - state[BX]) * kick_x + (gy - state[BY]) * kick_y) > \
        DRIBBLE_AHEAD * norm(kick_x, kick_y)
    bonus += min(state[AK_POS_COUNT], 8.0 if ahead else 4.0)
    return _goalie_in_time(state, n_dash, bonus, step, tx - ox, ty - oy, control, True, 1,
                           turns_max)


@kernel
def self_pass_goalie_first(state, p, tx, ty, step, turns_max):
    """``SelfPassGenerator::checkOpponent`` against the goalie (self_pass_generator.cpp:582-784):
    whether it reaches the receive point (tx, ty) no later than the attacker's ``step``
    cycles. From where it was last seen, with the velocity it was seen with, its inertia
    point after ``step`` cycles; out of reach beyond 1 m/cycle x (step + its position count)
    + control; else its turns (no back dash) and dashes over (distance - control - 0.2 - 1 % of
    its distance from the kicker), plus one cycle when it turns, less its bonus (+1 short of
    x = 27 and +1 when it stands more than 0.8 m ahead along the kick, else no bonus; -5 while
    tackling) fit into ``step``. Goalies more than 4 m behind the kick are ignored."""
    k = KEEPER
    gx, gy = state[k + PX], state[k + PY]
    # where it was last seen, not where it is believed now (``seenPos``, :613-615); the two
    # are one while it is seen every cycle, and always with the "world" perception
    sx, sy = gx, gy
    if state[AK_KNOWN] > 0.0 and state[AK_POS_COUNT] > 0.0:
        sx, sy = state[AK_SEEN_X], state[AK_SEEN_Y]
    control = goalie_control_radius(tx, ty)
    f = player_travel_factor(step)
    ox = sx + state[k + PVX] * f
    oy = sy + state[k + PVY] * f
    target_dist = norm(tx - ox, ty - oy)
    if target_dist > PLAYER_REAL_SPEED_MAX * (step + state[AK_POS_COUNT]) + control:
        return False  # too far to matter (tested first: it needs no trigonometry)
    kick_x = tx - state[BX]
    kick_y = ty - state[BY]
    kick_d = norm(kick_x, kick_y)
    rel_x = ((sx - state[BX]) * kick_x + (sy - state[BY]) * kick_y) / max(kick_d, 1e-12)
    if rel_x < DRIBBLE_BEHIND:
        return False
    if target_dist - control < 0.001:
        return True
    dash_dist = target_dist - control - 0.2
    dash_dist -= 0.01 * norm(gx - state[p + PX], gy - state[p + PY])
    n_dash = cycles_to_reach_distance(dash_dist)
    bonus = 0
    if tx < 27.0:
        bonus += 1
    if state[k + FROZEN] > 0.0:
        bonus = -5
    if rel_x > SELF_PASS_AHEAD:
        bonus += 1 + min(max(0.0, state[AK_POS_COUNT] - 1.0), 8.0)
    else:
        # no offside line in 1 vs 1: the penalty applies beyond x = 35
        # (self_pass_generator.cpp:707-725)
        penalty = 1.0 if tx > SELF_PASS_PENALTY_X else 0.0
        bonus = min(max(0.0, state[AK_POS_COUNT] - penalty), 3.0)
    return _goalie_in_time(state, n_dash, bonus, step, tx - ox, ty - oy, control, False, 0,
                           turns_max)


@kernel
def goalie_controls_next(state, bx, by, ux, uy):
    """``SelfPassGenerator::canKick``'s opponent test: the goalie could control the ball at
    (bx, by) next cycle, standing (control + 0.1) or after one dash along its body, whose
    unit vector is (ux, uy)."""
    k = KEEPER
    control = goalie_control_radius(bx, by)
    nx = state[k + PX] + state[k + PVX]
    ny = state[k + PY] + state[k + PVY]
    if norm(bx - nx, by - ny) < control + 0.1:
        return True
    return norm(bx - nx - MAX_DASH_ACCEL * ux, by - ny - MAX_DASH_ACCEL * uy) < control


@kernel
def inside_field(x, y):
    return abs(x) <= PITCH_HALF_LENGTH - FIELD_MARGIN and abs(y) <= PITCH_HALF_WIDTH - FIELD_MARGIN


@kernel
def kick_velocity_to(state, tx, ty, cycles):
    """Ball velocity right after a kick that brings the ball to (tx, ty) ``cycles`` cycles
    later."""
    f = ball_travel_factor(cycles)
    return (tx - state[BX]) / f, (ty - state[BY]) / f


@kernel
def can_shoot_from(state, x, y):
    """``FieldAnalyzer::can_shoot_from`` for the kicker itself: within 17 m of the goal and
    some direction between the posts (narrowed 0.5 m) at least 20 degrees clear of the
    goalie's hidden cone, whose half-angle is asin(1.2 / its distance) (field_analyzer.cpp:
    565-701)."""
    if norm(PITCH_HALF_LENGTH - x, y) > SHOOT_CHANCE_DISTANCE:
        return False
    k = KEEPER
    half = GOAL_HALF_WIDTH - SHOOT_CHANCE_POST_MARGIN
    a_lo = direction_deg(PITCH_HALF_LENGTH - x, -half - y)
    a_hi = direction_deg(PITCH_HALF_LENGTH - x, half - y)
    g = direction_deg(state[k + PX] - x, state[k + PY] - y)
    lo = normalize_deg(a_lo - g)
    hi = normalize_deg(a_hi - g)
    if hi < lo:
        return True  # the goal interval wraps behind the goalie direction
    # the cone's half-angle lies in [0, 90] deg: decide without it where its bounds do
    if lo <= -(90.0 + SHOOT_CHANCE_CLEAR_ANGLE) or hi >= 90.0 + SHOOT_CHANCE_CLEAR_ANGLE:
        return True
    if lo > -SHOOT_CHANCE_CLEAR_ANGLE and hi < SHOOT_CHANCE_CLEAR_ANGLE:
        return False
    dk = norm(state[k + PX] - x, state[k + PY] - y)
    cone = math.degrees(math.asin(min(1.0, GOALIE_HIDDEN_HALF_WIDTH / max(dk, 1e-9))))
    clear = cone + SHOOT_CHANCE_CLEAR_ANGLE
    return lo <= -clear or hi >= clear


@kernel(inline=True)
def place_value(x, y):
    """:func:`state_value`'s terms of the place alone: x + max(0, 40 - distance to the goal)."""
    return x + max(0.0, GOAL_VALUE_RADIUS - norm(PITCH_HALF_LENGTH - x, y))


@kernel
def state_value(state, x, y):
    """``SampleFieldEvaluator`` of the attacker holding the ball at (x, y): ball x +
    max(0, 40 - distance to the goal) + 10^6 if it can shoot from there + 5 x 10^5 for the
    holder being the player itself (sample_field_evaluator.cpp:100-214)."""
    value = place_value(x, y)
    if can_shoot_from(state, x, y):
        value += SHOOT_CHANCE_BONUS
    return value + SELF_HOLDER_BONUS


# candidate rows of collect_dribbles
C_VALUE, C_VX, C_VY, C_TX, C_TY, C_TURNS, C_DASHES, C_KIND, C_GOAL = range(9)


@kernel
def _add(out, n, value, vx, vy, tx, ty, turns, dashes, kind):
    out[n, C_VALUE] = value
    out[n, C_VX] = vx
    out[n, C_VY] = vy
    out[n, C_TX] = tx
    out[n, C_TY] = ty
    out[n, C_TURNS] = turns
    out[n, C_DASHES] = dashes
    out[n, C_KIND] = kind
    out[n, C_GOAL] = norm(PITCH_HALF_LENGTH - tx, ty)
    return n + 1


# the chain search's bounds while the generators run (float64[3]): the best value so far
# (the current state's, the queued dribble's, the courses found), the best of those that can
# shoot, and a bound on how many courses the generators find without pruning
B_BEST, B_SHOOT, B_COURSES = range(3)
SHOOTABLE = SHOOT_CHANCE_BONUS + SELF_HOLDER_BONUS  # the least value of a state that can shoot


@kernel
def new_bounds(best, best_shoot):
    """Bounds for the generators (``B_*``) before any course is found."""
    bounds = np.empty(3)
    bounds[B_BEST] = best
    bounds[B_SHOOT] = best_shoot
    bounds[B_COURSES] = 0.0
    return bounds


@kernel
def _cannot_win(bounds, x, y):
    """Whether a course ending at (x, y) loses both of the chain search's choices to one
    already found (the best value, and for a state that can shoot the best of those that
    can), told without the shoot test: its value without the shoot bonus is below the best,
    and with it below both, or the place is too far from the goal to shoot from
    (:func:`can_shoot_from`'s first test). Strictly below: a tie goes to the generators'
    order. The values are :func:`state_value`'s sums, term by term."""
    base = place_value(x, y)
    if base + SELF_HOLDER_BONUS >= bounds[B_BEST]:
        return False
    shot = (base + SHOOT_CHANCE_BONUS) + SELF_HOLDER_BONUS
    if shot < bounds[B_BEST] and shot < bounds[B_SHOOT]:
        return True
    return norm(PITCH_HALF_LENGTH - x, y) > SHOOT_CHANCE_DISTANCE


@kernel
def _found(bounds, value):
    """Raise the bounds by a course found with ``value``."""
    bounds[B_BEST] = max(bounds[B_BEST], value)
    if value >= SHOOTABLE:
        bounds[B_SHOOT] = max(bounds[B_SHOOT], value)


@kernel(inline=True)
def short_dribbles(state, p, cache, out, n):
    """``ShortDribbleGenerator::createCourses``: one kick to a trap point 0.525 m ahead of
    the player after its turns (at most 2) and 4, 3 or 2 dashes, in 16 directions off the
    body; rows appended to ``out`` from ``n``. Returns the new count."""
    return short_dribbles_within(state, p, cache, out, n, new_bounds(NOT_FOUND, NOT_FOUND),
                                 False)


@kernel
def short_dribbles_within(state, p, cache, out, n, bounds, prune):
    """:func:`short_dribbles` raising the bounds (``B_*``) by the courses found and counting
    every trap point inside the field; with ``prune``, leaving out the courses that cannot
    win (:func:`_cannot_win`) before their kick and goalie tests."""
    rate = kick_power_rate(state, p)
    body = state[p + BODY]
    slowed = norm(state[p + PVX], state[p + PVY]) * PLAYER_DECAY  # after the kick cycle
    turns_max = goalie_turns_max(state)
    for i in range(DRIBBLE_DIRECTIONS):
        offset = 360.0 * i / DRIBBLE_DIRECTIONS
        angle = normalize_deg(body + offset)
        if state[p + PX] < DRIBBLE_BACK_LIMIT_X and abs(angle) > DRIBBLE_BACK_LIMIT:
            continue
        left = abs(normalize_deg(offset))
        turns = 0
        speed = slowed
        while left > DRIBBLE_TURN_TOLERANCE:
            left = max(0.0, left - MAX_MOMENT / (1.0 + INERTIA_MOMENT * speed))
            speed *= PLAYER_DECAY
            turns += 1
        if turns > DRIBBLE_MAX_TURNS:
            continue
        angle = normalize_deg(angle - left if offset < 180.0 else angle + left)
        ux, uy = unit_deg(angle)
        rows = self_positions(state, p, ux, uy, turns, DRIBBLE_DASHES_MAX,
                              DRIBBLE_STAMINA_RESERVE, False, cache)
        for dashes in range(DRIBBLE_DASHES_MAX, DRIBBLE_DASHES_MIN - 1, -1):
            if turns + dashes >= rows:
                continue
            tx = cache[turns + dashes, 0] + DRIBBLE_TRAP_AHEAD * ux
            ty = cache[turns + dashes, 1] + DRIBBLE_TRAP_AHEAD * uy
            if not inside_field(tx, ty):
                continue
            bounds[B_COURSES] += 1.0
            if prune and _cannot_win(bounds, tx, ty):
                continue
            cycles = 1 + turns + dashes
            vx, vy = kick_velocity_to(state, tx, ty, cycles)
            kick = norm(vx - state[BVX], vy - state[BVY])
            if kick > rate * MAX_POWER or kick > BALL_ACCEL_MAX or norm(vx, vy) > BALL_SPEED_MAX:
                continue
            next_gap = norm(state[BX] + vx - cache[0, 0], state[BY] + vy - cache[0, 1])
            if next_gap < KICK_COLLISION_DISTANCE:
                continue
            if short_dribble_goalie_first(state, p, tx, ty, cycles, turns_max):
                continue
            value = state_value(state, tx, ty)
            _found(bounds, value)
            n = _add(out, n, value, vx, vy, tx, ty, turns, dashes, DECISION_SHORT_DRIBBLE)
    return n


@kernel(inline=True)
def self_passes(state, p, cache, out, n):
    """``SelfPassGenerator::createCourses``: the ball kicked ahead to where the player will
    be after 5..max_dash dashes (at most one turn, 60 directions, at most 10 courses each);
    rows appended to ``out`` from ``n``. Returns the new count."""
    return self_passes_within(state, p, cache, out, n, new_bounds(NOT_FOUND, NOT_FOUND), False)


@kernel(inline=True)
def _self_pass_course(state, p, cache, turns, dashes, accel_max, gux, guy, turns_max):
    """The self-pass generator's tests of the course of ``dashes`` dashes after ``turns``
    (``cache``: :func:`self_positions`), each only when the ones before it pass: the goalie
    does not reach the receive point first, one kick sends the ball there, clear of the
    player, and the goalie does not control it next cycle. Returns (passed, the kick's ball
    velocity; zero when it fails). The source tests the goalie last (``canKick``, then
    ``checkOpponent``: self_pass_generator.cpp:284-292); the tests are pure, so their order
    does not change which courses pass, and the goalie's is the one that fails most (4,990
    of the 5,061 courses that fail in 20 trials), so it goes first."""
    tx = cache[turns + dashes, 0]
    ty = cache[turns + dashes, 1]
    cycles = 1 + turns + dashes
    if self_pass_goalie_first(state, p, tx, ty, cycles, turns_max):
        return False, 0.0, 0.0
    vx, vy = kick_velocity_to(state, tx, ty, cycles)
    first = norm(vx, vy)
    passed = (first <= max_speed_along(state[BVX], state[BVY], accel_max, vx / first, vy / first)
              and norm(state[BX] + vx - cache[0, 0],
                       state[BY] + vy - cache[0, 1]) >= KICK_COLLISION_DISTANCE
              and not goalie_controls_next(state, state[BX] + vx, state[BY] + vy, gux, guy))
    return passed, vx, vy


@kernel
def self_passes_within(state, p, cache, out, n, bounds, prune):
    """:func:`self_passes` raising the bounds (``B_*``) by the courses found and counting
    each direction's courses, at most the 10 it can find; with ``prune``, leaving out the
    courses that cannot win (:func:`_cannot_win`) before their kick and goalie tests. A
    direction stops at its 10th course found, so a course left out still counts toward
    them once a later course of its direction is tested: its tests run then."""
    accel_max = kick_accel_max(state, p)
    body = state[p + BODY]
    slowed = norm(state[p + PVX], state[p + PVY]) * PLAYER_DECAY
    x = state[BX]
    max_dash = 13 if x < 10.0 else (15 if x < 20.0 else SELF_PASS_MAX_DASH)
    max_turn = MAX_MOMENT / (1.0 + INERTIA_MOMENT * slowed)
    gux, guy = unit_deg(state[KEEPER + BODY])
    turns_max = goalie_turns_max(state)
    skipped = np.empty(SELF_PASS_MAX_DASH + 1, np.int64)  # a direction's courses left out
    for i in range(SELF_PASS_DIRECTIONS):
        offset = normalize_deg(360.0 * i / SELF_PASS_DIRECTIONS)
        turns = 0
        if i != 0:
            if abs(offset) > max_turn:
                continue
            turns = 1
        angle = normalize_deg(body + offset)
        if x < SELF_PASS_ANGLE_LIMIT_X and abs(angle) > SELF_PASS_ANGLE_LIMIT:
            continue
        ux, uy = unit_deg(angle)
        rows = self_positions(state, p, ux, uy, turns, max_dash, SELF_PASS_STAMINA_RESERVE,
                              True, cache)
        dashes = rows - 1 - turns
        found = 0
        left_out = 0
        courses = 0
        step = 2
        while dashes >= SELF_PASS_MIN_DASHES and found < SELF_PASS_MAX_COURSES:
            if dashes <= 10:
                step = 1
            courses += 1
            tx = cache[turns + dashes, 0]
            ty = cache[turns + dashes, 1]
            if prune and _cannot_win(bounds, tx, ty):
                skipped[left_out] = dashes
                left_out += 1
            else:
                for k in range(left_out):  # the direction's count as the full search has it
                    if _self_pass_course(state, p, cache, turns, skipped[k], accel_max, gux, guy,
                                         turns_max)[0]:
                        found += 1
                left_out = 0
                if found >= SELF_PASS_MAX_COURSES:
                    break
                passed, vx, vy = _self_pass_course(state, p, cache, turns, dashes, accel_max,
                                                   gux, guy, turns_max)
                if passed:
                    found += 1
                    value = state_value(state, tx, ty)
                    _found(bounds, value)
                    n = _add(out, n, value, vx, vy, tx, ty, turns, dashes, DECISION_SELF_PASS)
            dashes -= step
        bounds[B_COURSES] += min(courses, SELF_PASS_MAX_COURSES)  # the full search finds <= 10
    return n


@kernel
def _sorted_by_goal_distance(out, start, stop):
    """Indices of the rows start..stop-1 by the target's distance to the goal (the
    generators' order, stable)."""
    return start + stable_argsort(out[start:stop, C_GOAL])


@kernel(inline=True)
def chain_search(state, p, queued, qx, qy, out):
    """:func:`chain_search_with` pruned: the attacker's chain search."""
    return chain_search_with(state, p, queued, qx, qy, out, True)


@kernel
def chain_search_with(state, p, queued, qx, qy, out, prune):
    """``ActionChainGraph``'s best-first search over the chains [], [dribble] and
    [dribble, shoot] (action_chain_graph.cpp:395-534): the current state is the baseline,
    a candidate must beat the best so far strictly, the candidates come in the generators'
    order (the queued dribble of an intention first, then short dribbles and self-passes
    each by their target's distance to the goal) until 500 evaluations, and a dribble whose
    end state allows a shot is extended by one ([dribble, shoot], valued as the ball in the
    goal). Returns the chosen row of ``out`` (-1: none beats the current state; -2: the
    queued dribble).

    With ``prune`` the generators leave out the courses that can win neither choice before
    their tests (:func:`_cannot_win`), unless the bound on the courses they find without
    pruning lets the evaluation limit cut them: then, and without ``prune``, every course
    is generated. The choice is the same either way (``tests/test_attacker.py``); the rows of
    ``out`` are not."""
    cache = np.empty((SELF_PASS_MAX_DASH + SELF_PASS_MAX_TURNS + 1, 2))
    best = state_value(state, state[p + PX], state[p + PY])
    chosen = -1
    evaluated = 1
    queued_value = NOT_FOUND
    top = NOT_FOUND  # depth 2's best
    winner = -3
    if queued:
        queued_value = state_value(state, qx, qy)
        evaluated += 1
        if queued_value > best:
            best, chosen = queued_value, -2
        if can_shoot_from(state, qx, qy):
            top, winner = queued_value, -2
    bounds = new_bounds(best, top)
    n_short = short_dribbles_within(state, p, cache, out, 0, bounds, prune)
    n = self_passes_within(state, p, cache, out, n_short, bounds, prune)
    if prune and evaluated + bounds[B_COURSES] > CHAIN_MAX_EVALUATIONS:
        bounds = new_bounds(NOT_FOUND, NOT_FOUND)
        n_short = short_dribbles_within(state, p, cache, out, 0, bounds, False)
        n = self_passes_within(state, p, cache, out, n_short, bounds, False)
    if evaluated + n > CHAIN_MAX_EVALUATIONS:
        # the limit cuts the candidates: only the first ones in the generators' order count
        order = np.concatenate((_sorted_by_goal_distance(out, 0, n_short),
                                _sorted_by_goal_distance(out, n_short, n)))
        for k in range(CHAIN_MAX_EVALUATIONS - evaluated):
            row = order[k]
            if out[row, C_VALUE] > best:
                best, chosen = out[row, C_VALUE], row
        return chosen
    # every candidate is evaluated, so the order only breaks ties: the earlier wins
    for row in range(n):
        value = out[row, C_VALUE]
        if value > best or (value == best and chosen >= 0 and _earlier(out, row, chosen, n_short)):
            best, chosen = value, row
    # depth 2: the chains pop best first; the first whose end state allows a shot wins
    for row in range(n):
        value = out[row, C_VALUE]
        if value >= SHOOTABLE and (value > top or (value == top and winner >= 0
                                                   and _earlier(out, row, winner, n_short))):
            top, winner = value, row
    if winner != -3 and SHOOT_CHAIN_VALUE > best:
        return winner
    return chosen


@kernel
def _earlier(out, a, b, n_short):
    """Whether candidate row ``a`` comes before ``b`` in the generators' order (short
    dribbles first, each generator's by the target's distance to the goal, then by row)."""
    ga, gb = a >= n_short, b >= n_short
    if ga != gb:
        return not ga
    if out[a, C_GOAL] != out[b, C_GOAL]:
        return out[a, C_GOAL] < out[b, C_GOAL]
    return a < b


# --- holding the ball (librcsc Body_HoldBall2008) -------------------------------------------
@kernel
def keep_point_score(state, x, y):
    """``Body_HoldBall2008::evaluateKeepPoint`` (body_hold_ball2008.cpp:534-736): 100 less the
    goalie's threats (:func:`_goalie_threat`), then, for a point more than 1.6 kickable areas
    from the ball, times 1 - 0.5 max(0, (d - (kickable area - 0.4)) / 0.4) with d its distance
    from the attacker's next position (the keep distance threshold, :718-733): a long move to
    the edge of the kickable area is not safe."""
    a = ATTACKER
    score = HOLD_SAFE - _goalie_threat(state, x, y)
    if norm(x - state[BX], y - state[BY]) > HOLD_LONG_MOVE * KICKABLE_AREA:
        d = norm(x - state[a + PX] - state[a + PVX], y - state[a + PY] - state[a + PVY])
        score *= 1.0 - 0.5 * max(0.0, (d - (KICKABLE_AREA - HOLD_KEEP_BUFFER)) / HOLD_KEEP_BUFFER)
    return score


@kernel
def _goalie_threat(state, x, y):
    """What the goalie takes off a keep point's score (body_hold_ball2008.cpp:556-716): 100 /
    50 / 25 when its next position is within half its control / control + 0.1 / tackle
    distance - 0.2 of the point, 20 / 10 when its body line (both ways: Line2D::dist) passes
    within 0.8 control / control, 30 when its tackle there would succeed with more than 0.7,
    20 / 10 when one dash brings it within control / tackle reach; nothing when it is farther
    than tackle distance + 2.05 m from the ball or tackling."""
    k = KEEPER
    score = 0.0
    if norm(state[k + PX] - state[BX], state[k + PY] - state[BY]) > HOLD_OPPONENT_RANGE:
        return score
    if state[k + FROZEN] > 0.0:
        return score
    if state[AK_POS_COUNT] > HOLD_STALE or state[AK_GHOST] > 0.0:
        return score  # stale or a ghost: not considered (body_hold_ball2008.cpp:556-557)
    nx = state[k + PX] + state[k + PVX]
    ny = state[k + PY] + state[k + PVY]
    control = CATCHABLE_REACH if (in_penalty_area(nx, ny) and in_penalty_area(x, y)) else KICKABLE_AREA
    d = norm(x - nx, y - ny)
    if d < 0.5 * control:
        score += 100.0
    elif d < control + 0.1:
        score += 50.0
    elif d < TACKLE_DIST - 0.2:
        score += 25.0
    # its body as believed: seen this cycle, else along a recent velocity, else facing the
    # attacker's next position (body_hold_ball2008.cpp:604-617)
    if state[AK_BODY_COUNT] == 0.0:
        body = state[k + BODY]
    elif state[AK_VEL_COUNT] <= 1.0 and norm(state[k + PVX], state[k + PVY]) > 0.2:
        body = direction_deg(state[k + PVX], state[k + PVY])
    else:
        body = direction_deg(state[ATTACKER + PX] + state[ATTACKER + PVX] - nx,
                             state[ATTACKER + PY] + state[ATTACKER + PVY] - ny)
    ux, uy = unit_deg(body)
    along = (x - nx) * ux + (y - ny) * uy
    across = -(x - nx) * uy + (y - ny) * ux
    if abs(across) < 0.8 * control:
        score += 20.0
    elif abs(across) < control:
        score += 10.0
    if along > 0.0 and 1.0 - ((along / TACKLE_DIST) ** 6 + (abs(across) / TACKLE_WIDTH) ** 6) > 0.7:
        score += 30.0
    if abs(across) < control and along > 0.0 and (
            along < MAX_DASH_ACCEL or norm(along - MAX_DASH_ACCEL, across) < control + 0.1):
        score += 20.0
    elif abs(across) < 0.7 * TACKLE_WIDTH and along > 0.0 and along - MAX_DASH_ACCEL < TACKLE_DIST - 0.25:
        score += 10.0
    return score


@kernel
def hold_ball(state, p, command):
    """``Body_HoldBall2008`` (body_hold_ball2008.cpp:74-119): turn toward (47.5, 0) without
    kicking when the ball stays kickable and its next position is safe; else keep it just in
    front (when safe and one kick does it); else kick it to the best of 60 keep points around
    the player's next position (safe ones by their kick rate, others by their score);
    else stop it."""
    mx = state[p + PX] + state[p + PVX]
    my = state[p + PY] + state[p + PVY]
    bnx = state[BX] + state[BVX]
    bny = state[BY] + state[BVY]
    ball_speed = norm(state[BVX], state[BVY])
    my_speed = norm(state[p + PVX], state[p + PVY])
    margin = KICKABLE_AREA - my_speed * PLAYER_RAND - ball_speed * BALL_RAND - 0.15
    if abs(bnx) <= PITCH_HALF_LENGTH - HOLD_PITCH_MARGIN and \
            abs(bny) <= PITCH_HALF_WIDTH - HOLD_PITCH_MARGIN and \
            norm(bnx - mx, bny - my) <= margin:
        fx = state[p + PX] + state[p + PVX] / (1.0 - PLAYER_DECAY)
        fy = state[p + PY] + state[p + PVY] / (1.0 - PLAYER_DECAY)
        face = direction_deg(HOLD_FACE_X - fx, -fy)
        if abs(normalize_deg(face - state[p + BODY])) > 5.0 and \
                keep_point_score(state, bnx, bny) >= HOLD_SAFE:
            set_command(command, cmd.TURN, turn_moment_for(state, p, normalize_deg(
                face - state[p + BODY])), 0.0)
            return
    accel_max = kick_accel_max(state, p)
    ux, uy = unit_deg(state[p + BODY])
    fx = mx + HOLD_FRONT * ux
    fy = my + HOLD_FRONT * uy
    if abs(fx) <= PITCH_HALF_LENGTH - HOLD_PITCH_MARGIN and \
            abs(fy) <= PITCH_HALF_WIDTH - HOLD_PITCH_MARGIN and \
            norm(fx - state[BX] - state[BVX], fy - state[BY] - state[BVY]) <= accel_max and \
            keep_point_score(state, fx, fy) >= HOLD_SAFE:
        kick_to_velocity(state, p, fx - state[BX], fy - state[BY], command)
        return
    best = NOT_FOUND
    best_x = 0.0
    best_y = 0.0
    # the kick noise scale of the present ball (createKeepPoints, :232-244): its angle off
    # the body and its distance into the kickable margin, and its speed
    ball_dist = norm(state[BX] - state[p + PX], state[BY] - state[p + PY])
    dir_rate = abs(normalize_deg(direction_deg(state[BX] - state[p + PX], state[BY] - state[p + PY])
                                 - state[p + BODY])) / 180.0
    dist_rate = (ball_dist - PLAYER_SIZE - BALL_SIZE) / KICKABLE_MARGIN
    noise_rate = (0.5 + 0.25 * (dir_rate + dist_rate)) \
        + (0.5 + 0.5 * ball_speed / (BALL_SPEED_MAX * BALL_DECAY))
    for i in range(HOLD_DIRECTIONS):  # the source's order: angle, then near / mid / far
        angle = -180.0 + 360.0 * i / HOLD_DIRECTIONS
        cx, cy = unit_deg(angle)
        for r in HOLD_RADII:
            radius = PLAYER_SIZE + BALL_SIZE + r * KICKABLE_MARGIN
            x = mx + radius * cx
            y = my + radius * cy
            if abs(x) >= PITCH_HALF_LENGTH - HOLD_PITCH_MARGIN or \
                    abs(y) >= PITCH_HALF_WIDTH - HOLD_PITCH_MARGIN:
                continue
            move = norm(x - state[BX], y - state[BY])
            accel = norm(x - state[BX] - state[BVX], y - state[BY] - state[BVY])
            if accel > accel_max:
                continue
            rate = kick_rate_at(radius, normalize_deg(angle - state[p + BODY]))
            if move * BALL_DECAY > MAX_POWER * rate:
                continue
            if r > HOLD_RADII[0]:
                # the move noise (:321-333): the kick's own noise scales with its power
                noise = (my_speed * PLAYER_RAND + move * BALL_RAND
                         + KICK_RAND * (accel / accel_max) * noise_rate) * 0.95
                if noise >= KICKABLE_AREA - radius - 0.1:
                    continue
            score = keep_point_score(state, x, y)
            score += rate * 1000.0 if score >= HOLD_SAFE else norm(x - state[BX],
                                                                   y - state[BY])
            if score > best:
                best, best_x, best_y = score, x, y
    if best > NOT_FOUND:
        kick_to_velocity(state, p, best_x - state[BX], best_y - state[BY], command)
        return
    # Body_StopBall: the ball's velocity taken away
    kick_to_velocity(state, p, 0.0, 0.0, command)


# --- turning toward the attack (Bhv_ChainAction::doTurnToForward) -------------------------
@kernel
def turn_to_forward(state, p, command):
    """Facing more than 110 deg away from (42, 0) with the goalie over 4 m away (less its top
    speed for each cycle it has not been seen, up to three): turn toward
    (42, y / 2) when the ball stays kickable, else kick the ball to the keep point around the
    player where the goalie is slowest to reach it, and turn next cycle
    (bhv_chain_action.cpp:355-642). True when it acted."""
    k = KEEPER
    forward = direction_deg(FORWARD_POINT_X - state[p + PX], -state[p + PY])
    if abs(normalize_deg(forward - state[p + BODY])) < FORWARD_TURN_ANGLE:
        return False
    # a goalie seen cycles ago may be nearer by its top speed each (up to 3, :390-391)
    if norm(state[k + PX] - state[p + PX], state[k + PY] - state[p + PY]) - \
            min(max(state[AK_POS_COUNT], 0.0), 3.0) * PLAYER_REAL_SPEED_MAX < \
            FORWARD_CLEAR_DISTANCE:
        return False
    face_x = FORWARD_POINT_X
    face_y = 0.5 * state[p + PY]
    mx = state[p + PX] + state[p + PVX]
    my = state[p + PY] + state[p + PVY]
    margin = (KICKABLE_AREA - norm(state[p + PVX], state[p + PVY]) * PLAYER_RAND
              - norm(state[BVX], state[BVY]) * BALL_RAND - 0.2)
    if norm(state[BX] + state[BVX] - mx, state[BY] + state[BVY] - my) < margin:
        turn_to_point(state, p, face_x, face_y, command)
        return True
    # getKeepBallVel: around the player's position two cycles ahead
    cx = mx + state[p + PVX] * PLAYER_DECAY
    cy = my + state[p + PVY] * PLAYER_DECAY
    accel_max = kick_accel_max(state, p)
    best_reach = -1.0
    best_speed = 0.0
    best_vx = 0.0
    best_vy = 0.0
    for i in range(FORWARD_KEEP_DIRECTIONS):
        ux, uy = unit_deg(360.0 * i / FORWARD_KEEP_DIRECTIONS)
        x = cx + FORWARD_KEEP_DISTANCE * ux
        y = cy + FORWARD_KEEP_DISTANCE * uy
        vx, vy = kick_velocity_to(state, x, y, 2)
        if norm(vx - state[BVX], vy - state[BVY]) > accel_max:
            continue
        reach = norm(x - state[k + PX], y - state[k + PY])  # the goalie's distance
        speed = norm(vx, vy)
        if reach > best_reach + 1e-9 or (abs(reach - best_reach) <= 1e-9 and speed < best_speed):
            best_reach, best_speed, best_vx, best_vy = reach, speed, vx, vy
    if best_reach < 0.0:
        hold_ball(state, p, command)
        return True
    kick_to_velocity(state, p, best_vx, best_vy, command)
    state[INTENTION] = INTENTION_TURN
    state[INT_TX] = face_x
    state[INT_TY] = face_y
    return True


# --- IntentionNormalDribble ---------------------------------------------------------------
@kernel
def dribble_intention_ends(state, p):
    """``IntentionNormalDribble::finished``: nothing queued, the ball and the player both
    within 1 m of the target, or the ball about to cross a boundary (bhv_normal_dribble.cpp:
    116-173)."""
    if state[INT_TURNS] + state[INT_DASHES] <= 0:
        return True
    tx, ty = state[INT_TX], state[INT_TY]
    if norm(state[BX] - tx, state[BY] - ty) < TARGET_REACHED and \
            norm(state[p + PX] - tx, state[p + PY] - ty) < TARGET_REACHED:
        return True
    bnx = state[BX] + state[BVX]
    bny = state[BY] + state[BVY]
    return abs(bnx) > PITCH_HALF_LENGTH - 0.5 or abs(bny) > PITCH_HALF_WIDTH - 0.5


@kernel
def goalie_threatens_dribble(state):
    """``IntentionNormalDribble::checkOpponent`` (bhv_normal_dribble.cpp:329-418): the goalie
    within 1.30 + 1.05 m of the ball with the next ball in the area; within 1.285 m of the
    ball; or within 2.435 m of the next ball with its body line passing within 1.2 m of it
    and itself within 1.8 m of it (only the goalie within 5 m of the kicker counts for the
    last two)."""
    k = KEEPER
    p = ATTACKER
    bnx = state[BX] + state[BVX]
    bny = state[BY] + state[BVY]
    to_ball = norm(state[k + PX] - state[BX], state[k + PY] - state[BY])
    if in_penalty_area(bnx, bny) and to_ball < GOALIE_NEAR_BALL:
        return True
    if norm(state[k + PX] - state[p + PX], state[k + PY] - state[p + PY]) > 5.0:
        return False
    if state[AK_POS_COUNT] > OPPONENT_FRESH:
        return False
    if to_ball < OPPONENT_NEAR_BALL:
        return True
    if norm(state[k + PX] - bnx, state[k + PY] - bny) >= OPPONENT_NEAR_NEXT_BALL:
        return False
    ox = state[k + PX] + state[k + PVX]
    oy = state[k + PY] + state[k + PVY]
    speed = norm(state[k + PVX], state[k + PVY])
    if state[AK_BODY_COUNT] > 0.0 and speed <= 0.2:
        # its direction unknown (bhv_normal_dribble.cpp:402-411)
        return norm(bnx - ox, bny - oy) < OPPONENT_UNKNOWN_CLOSE
    if state[AK_BODY_COUNT] == 0.0:
        ux, uy = unit_deg(state[k + BODY])
    else:
        ux, uy = state[k + PVX] / speed, state[k + PVY] / speed
    line = abs(-(bnx - ox) * uy + (bny - oy) * ux)
    if line > OPPONENT_LINE_CLEAR:
        return False
    return norm(bnx - ox, bny - oy) < OPPONENT_TOO_CLOSE


@kernel
def dribble_step(state, p, command):
    """One step of the queued turns and dashes (``IntentionNormalDribble::doTurn`` /
    ``doDash``, bhv_normal_dribble.cpp:425-548); False, clearing the queue, when the turn is
    no longer needed or the dash would lose the ball."""
    tx, ty = state[INT_TX], state[INT_TY]
    if state[INT_TURNS] > 0:
        state[INT_TURNS] -= 1
        n = int(state[INT_TURNS] + state[INT_DASHES])
        f = player_travel_factor(n)
        ix = state[p + PX] + state[p + PVX] * f
        iy = state[p + PY] + state[p + PVY] * f
        diff = normalize_deg(direction_deg(tx - ix, ty - iy) - state[p + BODY])
        if abs(diff) < max(TURN_DONE_MIN, math.degrees(math.atan2(0.5, norm(tx - ix,
                                                                            ty - iy)))):
            return False
        set_command(command, cmd.TURN, turn_moment_for(state, p, diff), 0.0)
        return True
    state[INT_DASHES] -= 1
    power = safety_dash_power(state, p, MAX_POWER)
    ux, uy = unit_deg(state[p + BODY])
    accel = power * DASH_POWER_RATE * state[p + EFFORT]
    mx = state[p + PX] + state[p + PVX] + accel * ux
    my = state[p + PY] + state[p + PVY] + accel * uy
    dx = state[BX] + state[BVX] - mx
    dy = state[BY] + state[BVY] - my
    rel_x = dx * ux + dy * uy
    rel_y = -dx * uy + dy * ux
    dist = norm(dx, dy)
    if dist < PLAYER_SIZE + BALL_SIZE or abs(rel_y) > KICKABLE_AREA - 0.1:
        return False
    if state[INT_DASHES] <= 0 and dist > KICKABLE_AREA - 0.15:
        return False
    if state[INT_DASHES] > 0 and abs(math.degrees(math.atan2(rel_y, rel_x))) > 90.0 and \
            dist > KICKABLE_AREA - 0.2:
        return False
    set_command(command, cmd.DASH, power, 0.0)
    return True


@kernel
def start_dribble(state, out, row, command):
    """The kick of a chosen dribble, and its intention."""
    p = ATTACKER
    kick_to_velocity(state, p, out[row, C_VX], out[row, C_VY], command)
    state[INTENTION] = INTENTION_DRIBBLE
    state[INT_TX] = out[row, C_TX]
    state[INT_TY] = out[row, C_TY]
    state[INT_TURNS] = out[row, C_TURNS]
    state[INT_DASHES] = out[row, C_DASHES]
    return int(out[row, C_KIND])


# --- the decision ---------------------------------------------------------------------------
@kernel
def execute_chain(state, p, row, out, command):
    """``Bhv_ChainAction::execute`` with the chain search's choice ``row`` (-1: hold): first
    the turn toward the attack, then the chosen dribble's kick, or ``Body_HoldBall``."""
    if turn_to_forward(state, p, command):
        return DECISION_TURN
    if row >= 0:
        return start_dribble(state, out, row, command)
    state[INTENTION] = NO_INTENTION
    hold_ball(state, p, command)
    return DECISION_HOLD


@kernel
def queued_dash(state, p, command):
    """``Bhv_NormalDribble`` re-executing the queued dribble the chain search kept (kick and
    turns done): a full-power dash and the intention with one dash less
    (bhv_normal_dribble.cpp:647-678)."""
    set_command(command, cmd.DASH, MAX_POWER, 0.0)
    state[INTENTION] = INTENTION_DRIBBLE
    state[INT_DASHES] = max(0.0, state[INT_DASHES] - 1.0)
    return DECISION_RUN


@kernel
def believes_kickable(state, p, reach):
    """``SelfObject::isKickable`` after ``updateKickableState`` (self_object.cpp:992-1001,
    1078-1115): the ball inside the kickable area less the sighting's buffer; a ball seen
    this cycle just outside that buffer (but inside the area) still counts when the player
    would need 10 or more cycles to reach it, when the goalie reaches it 7 cycles sooner, or
    when the ball stops off the pitch by the first of their reach cycles. ``reach``: a
    buffer for the interception candidates."""
    if self_kickable(state, p):
        return True
    distance = norm(state[BX] - state[p + PX], state[BY] - state[p + PY])
    if state[AV_BALL_COUNT] > 0.0 or distance >= KICKABLE_AREA - FORCE_KICKABLE_MARGIN:
        return False
    self_intercept(state, p, False, -PITCH_HALF_LENGTH, reach, True)
    self_min = int(reach[0, I_CYCLE])
    opp_min = keeper_reach_for_opponent(state)
    if self_min >= FORCE_KICKABLE_SELF or opp_min < self_min - FORCE_KICKABLE_LEAD:
        return True
    travel = ball_travel_factor(min(self_min, opp_min))
    return abs(state[BX] + state[BVX] * travel) > PITCH_HALF_LENGTH or \
        abs(state[BY] + state[BVY] * travel) > PITCH_HALF_WIDTH


@kernel(inline=True)
def attacker_command(state, command):
    """The attacker's body command for this cycle; returns its decision code (DECISION_*)."""
    return attacker_command_with(state, command, np.empty((INTERCEPT_CANDIDATES, N_FIELDS)))


@kernel
def attacker_command_with(state, command, reach):
    """:func:`attacker_command` with ``reach`` (float64[INTERCEPT_CANDIDATES, N_FIELDS]) for
    its interception candidates, a buffer the caller keeps from cycle to cycle."""
    set_command(command, cmd.NONE, 0.0, 0.0)
    p = ATTACKER
    kickable = believes_kickable(state, p, reach)
    if kickable and do_shoot(state, p, command):
        state[INTENTION] = NO_INTENTION
        return DECISION_SHOOT
    if state[INTENTION] == INTENTION_TURN:
        state[INTENTION] = NO_INTENTION
        if kickable:
            turn_to_point(state, p, state[INT_TX], state[INT_TY], command)
            return DECISION_TURN
    queued_best = False
    if state[INTENTION] == INTENTION_DRIBBLE:
        if not dribble_intention_ends(state, p):
            if kickable and state[INT_TURNS] <= 0:
                out = np.empty((MAX_CANDIDATES, 9))
                row = chain_search(state, p, True, state[INT_TX], state[INT_TY], out)
                if row != -2:
                    state[INTENTION] = NO_INTENTION
                    return execute_chain(state, p, row, out, command)
                queued_best = True
            if not goalie_threatens_dribble(state) and dribble_step(state, p, command):
                return DECISION_RUN
        if queued_best:
            # the chain search of this cycle keeps the queued dribble: Bhv_ChainAction runs it
            if turn_to_forward(state, p, command):
                return DECISION_TURN
            return queued_dash(state, p, command)
        state[INTENTION] = NO_INTENTION
    if kickable:
        out = np.empty((MAX_CANDIDATES, 9))
        return execute_chain(state, p, chain_search(state, p, False, 0.0, 0.0, out), out, command)
    # the reach cycle is the first candidate's (the ball is not kickable): one search serves
    # both it and the interception, as far as Body_Intercept2009 can use it
    opp_min = keeper_reach_for_opponent(state)
    n = self_intercept(state, p, False, -PITCH_HALF_LENGTH, reach, False, opp_min)
    self_min = int(reach[0, I_CYCLE])
    state[AV_SELF_MIN] = self_min  # the intercept neck's view reads this decision's table
    state[AV_OPP_MIN] = opp_min
    if self_min <= 3 or self_min < opp_min + 3:
        intercept_with(state, p, False, -PITCH_HALF_LENGTH, opp_min, reach, n, command)
        return DECISION_INTERCEPT
    tx, ty = ball_rest_position(state)
    if not go_to_point(state, p, tx, ty, KICKABLE_AREA, normal_dash_power(state, p, False),
                       GO_TO_DIR_THRESHOLD, GO_TO_CYCLES, command):
        turn_to_point(state, p, state[BX], state[BY], command)
    return DECISION_GO_TO
