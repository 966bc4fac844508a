"""The attacker's view, neck and belief of the keeper, as librcsc and Agent2D have them
(``TrialRules.perception = "librcsc"``; with "world" the attacker decides on the keeper's
true state and looks at its believed ball).

HFO's server runs without fullstate (LARG/HFO bin/HFO:74, 195), so the Agent2D attacker
decides on its world model. This module keeps the part of it that decides duels:

- **When it sees** (synch_see: rcssserver player.cpp:2150-2177, visualsenderplayer.cpp:95-106):
  a see when the cycles since the last one reach 1, 2 or 3 for a NARROW, NORMAL or WIDE view
  (cones of 60, 120 and 180 deg); the width changes only in a cycle with a see
  (rcsc/player/see_state.cpp:354-365).
- **Which view it asks for**: NARROW with the ball kickable (View_Tactical -> View_Synch);
  NORMAL after a dribble kick of three or more steps and for a self-pass
  (bhv_normal_dribble.cpp:680-690), and during the dribble intention while more than one step
  is left (:280-295); not kickable, View_Tactical from the believed ball
  (:func:`keeperlab.kernels.world_model.attacker_view_width`).
- **Where its neck points** (the face is the next body plus the neck, the neck within
  +-90 deg: action_effector.cpp:1159-1220): :func:`neck_face` by the decision, after
  Bhv_ChainAction, Bhv_NormalDribble, Bhv_StrictCheckShoot, Bhv_BasicMove
  (see :func:`neck_face` for each).
- **What it believes of the keeper** (rcsc/player/player_object.cpp, world_model.cpp): seen in
  the cone, its position quantised, its velocity and body with it within 20 m
  (unum_far_length); felt within 3 m outside the cone, its position only, matched to the
  keeper within 1.155 posCount + 2 quantisation errors + 0.2 m
  (world_model.cpp:2985-2995), its velocity from a sighting one or two cycles before
  (x 0.4) or none, its body from its movement or stale (player_object.cpp:204-330); in
  between, moved by its last velocity, undecayed, while velCount < 5, every count one more a
  cycle (player_object.cpp:162-197), forgotten at posCount 30 (world_model.cpp:672-685);
  believed in view and not there: a ghost, never erased once seen by number
  (world_model.cpp:4537-4562).

- **Its own kick.** Between sees the believed ball moves with the attacker's own kick, as
  librcsc predicts it from the queued command (without the noise): in a NORMAL view the
  attacker sees the ball it dribbles every other cycle.

Simplified *[I]*: the 20-40 m band where velocity comes with probability is taken as
beyond 20 m; a felt keeper that matches no belief updates the keeper's belief (librcsc makes
it an unknown player); by default Neck_OffensiveInterceptNeck is its goalie-or-scan branch
near the goal and ball-or-scan elsewhere, without its own view rules, and in full
(:func:`intercept_look`) with ``TrialRules(intercept_neck=True)``; the wide view's pitch-edge
scan is left out. Global frame, metres, degrees.
"""

import math

import numpy as np

from ..constants import (
    BALL_DECAY,
    BALL_SPEED_MAX,
    GOAL_HALF_WIDTH,
    INERTIA_MOMENT,
    KICKABLE_AREA,
    MAX_POWER,
    PITCH_HALF_LENGTH,
    PITCH_HALF_WIDTH,
    PLAYER_DECAY,
)
from . import commands as cmd
from .attacker import (
    DECISION_GO_TO,
    DECISION_HOLD,
    DECISION_INTERCEPT,
    DECISION_RUN,
    DECISION_SELF_PASS,
    DECISION_SHOOT,
    DECISION_SHORT_DRIBBLE,
    DECISION_TURN,
    NOT_FOUND,
    best_shot_from,
)
from .geometry import (
    direction_deg,
    norm,
    normalize_deg,
    rcsc_is_left_of,
    rcsc_normalize_deg,
    unit_deg,
)
from .jit import kernel
from .perception import seen_position_at
from .physics import kick_rate_at
from .state import (
    AK_BODY,
    AK_BODY_COUNT,
    AK_GHOST,
    AK_KNOWN,
    AK_POS_COUNT,
    AK_SEEN_COUNT,
    AK_SEEN_X,
    AK_SEEN_Y,
    AK_VEL_COUNT,
    AK_VX,
    AK_VY,
    AK_X,
    AK_Y,
    ATTACKER,
    AV_BALL_COUNT,
    AV_BALL_VEL_COUNT,
    AV_FACE,
    AV_OPP_MIN,
    AV_SAW,
    AV_SELF_MIN,
    AV_SINCE_SEE,
    AWM_BVX,
    AWM_BVY,
    AWM_BX,
    AWM_BY,
    AWM_LOST,
    AWM_VIEW,
    BODY,
    BVX,
    BVY,
    BX,
    BY,
    COUNT_CAP,
    DIR_COUNT,
    FROZEN,
    INT_DASHES,
    INT_TURNS,
    INT_TX,
    INT_TY,
    KEEPER,
    N_DIR_BINS,
    PVX,
    PVY,
    PX,
    PY,
)
from .world_model import (
    NARROW,
    NECK_RANGE,
    NORMAL,
    SYNCH_CONE,
    SYNCH_INTERVAL,
    VISIBLE_DISTANCE,
    WIDE,
    attacker_believed_state,
    attacker_sees_ball,
    believes_opponent_kickable,
)

UNUM_FAR = 20.0  # m: velocity and body come with a sighting this close (unum_far_length)
VEL_VALID = 5.0  # velCount below this moves the belief (player_config.cpp:110-112)
FORGET_COUNT = 30.0  # posCount at which a player is deleted (player_object.h:346-357)
FELT_MATCH_RATE = 1.155  # m per count: 1.1 x the default player's speed max
FELT_MATCH_BUFFER = 0.2  # m (world_model.cpp:2985-2995)
SEEN_SPEED_MAX = 1.05  # m/cycle, the clip of a velocity from two positions
BODY_FROM_MOVE = 0.2  # m: a longer move gives the body (player_object.cpp:287-308)
DIR_STEP = 5.0  # deg per direction bin (world_model.h:71)
DIR_COUNT_CAP = 10.0
DIR_BUFFER = 2.5  # deg inside each side of the cone (updateDirCount, world_model.cpp:4606-4610)
DIR_BUFFER_MOVING = 1.0  # deg more after a move of more than LAST_MOVE_FAST
LAST_MOVE_FAST = 0.5  # m
SENSE_SPEED_STEP = 0.01  # m/cycle: sense_body's speed quantisation (rcssserver bodysender.cpp:225)
SCAN_CANDIDATES = 38  # Neck_ScanField's faces, 5 deg apart (neck_scan_field.cpp:166-339)
SCAN_WINDOW = (10, 22, 34)  # bins summed per face: rint((width - 7.5) / 5)
SCAN_PITCH_DISTANCE = 20.0  # m: the pitch test's look-ahead
SCAN_EDGE_MARGIN = 3.0  # m beyond the lines for the cone's edges
GOALIE_RECT = (49.5, 59.5, 15.0)  # x min, x max, |y| max (neck_scan_field.cpp:276-313)
GOALIE_LOOK_NEAR = 13.0  # m from (52.5, 0): a dribble kick looks at the goalie always
GOALIE_LOOK_FAR = 18.0  # m: ... when it was not seen this cycle (bhv_chain_action.cpp:258-266)
GOALIE_TOO_CLOSE = 2.0  # m: visible_distance - 1 (neck_turn_to_goalie_or_scan.cpp:86-97)
GOALIE_EDGE = 7.0  # deg inside the cone's edge
GOAL_POST_X, GOAL_POST_Y = 51.5, 7.01  # m: the goal side Neck_TurnToGoalieOrScan looks at
INTERCEPT_GOALIE_X, INTERCEPT_GOALIE_Y = 34.0, 17.0  # m: next ball here -> look at the goalie
FAR_AWAY = -1.0e4  # m: where a forgotten keeper is put in the believed state
GO_TO_LOOK_BALL_DISTANCE = 18.0  # m: Bhv_BasicMove looks at the ball a kickable keeper holds
NEAREST_OPPONENT_COUNT = 10.0  # getOpponentNearestTo's count threshold (intercept neck, :95)
TRAP_DECAY = BALL_DECAY ** 5  # the intercept neck's trap speed: five cycles' decay (:117)
FAST_TRAP_RATE = 1.7  # x kickable area: a ball this fast at 5 cycles is watched (:196)
SHOOT_CONSIDER_DISTANCE = 30.0  # m from the goal: ShootGenerator's range (:136)
ARRIVING_ONE_KICK_SPEED = 0.1  # m/cycle: a not yet kickable ball's one-step speed (:246)
SHOOT_POINT_BUFFER = 10.0  # deg: doTurnNeckToShootPoint's angle_buf (:309)

# the attacker's decisions this module tells apart
SHOOT, SHORT_DRIBBLE, SELF_PASS = DECISION_SHOOT, DECISION_SHORT_DRIBBLE, DECISION_SELF_PASS
HOLD, RUN, INTERCEPT, TURN = DECISION_HOLD, DECISION_RUN, DECISION_INTERCEPT, DECISION_TURN
GO_TO = DECISION_GO_TO


# --- direction counts (WorldModel::dirCount, updateDirCount) --------------------------------
@kernel
def dir_index(angle):
    """librcsc's bin of a direction (``WorldModel::dirCount``, world_model.h:1072-1083): the
    angle normalised as ``AngleDeg`` holds it, then int((angle - 0.5 + 180) / 5), truncated
    toward zero; an index off the 72 bins reads bin 0."""
    idx = int((rcsc_normalize_deg(angle) - 0.5 + 180.0) / DIR_STEP)
    if idx < 0 or idx > N_DIR_BINS - 1:
        return 0
    return idx


@kernel
def dir_count(state, angle):
    return state[DIR_COUNT + dir_index(angle)]


@kernel
def dir_range_count(state, centre, width):
    """WorldModel::dirRangeCount (world_model.cpp:4679-4730): the counts of the width / 5
    bins from centre - width / 2, an ``AngleDeg`` stepped by 5 deg."""
    total = 0.0
    angle = rcsc_normalize_deg(centre)
    if width > DIR_STEP:
        angle = rcsc_normalize_deg(angle - 0.5 * width)
    added = 0.0
    while added < width:
        total += dir_count(state, angle)
        added += DIR_STEP
        angle = rcsc_normalize_deg(angle + DIR_STEP)
    return total


# --- the belief, cycle by cycle --------------------------------------------------------------
@kernel
def reset_view(state):
    """The first trial of a run: the keeper seen, every direction seen, the face the body."""
    k = KEEPER
    state[AK_X], state[AK_Y] = state[k + PX], state[k + PY]
    state[AK_VX], state[AK_VY] = state[k + PVX], state[k + PVY]
    state[AK_BODY] = state[k + BODY]
    state[AK_SEEN_X], state[AK_SEEN_Y] = state[k + PX], state[k + PY]
    state[AK_POS_COUNT] = state[AK_VEL_COUNT] = state[AK_BODY_COUNT] = 0.0
    state[AK_SEEN_COUNT] = state[AK_GHOST] = 0.0
    state[AK_KNOWN] = 1.0
    state[AV_FACE] = state[ATTACKER + BODY]
    state[AV_SINCE_SEE] = 0.0
    state[AV_SAW] = 0.0
    state[AV_BALL_COUNT] = 0.0
    state[AV_BALL_VEL_COUNT] = 0.0
    state[AV_SELF_MIN] = state[AV_OPP_MIN] = 0.0
    for i in range(N_DIR_BINS):
        state[DIR_COUNT + i] = DIR_COUNT_CAP


@kernel
def predict_keeper(state):
    """PlayerObject::update and the counts: between sees (player_object.cpp:162-197)."""
    if state[AK_VEL_COUNT] < VEL_VALID:
        state[AK_X] += state[AK_VX]
        state[AK_Y] += state[AK_VY]
    state[AK_POS_COUNT] = min(COUNT_CAP, state[AK_POS_COUNT] + 1.0)
    state[AK_VEL_COUNT] = min(COUNT_CAP, state[AK_VEL_COUNT] + 1.0)
    state[AK_BODY_COUNT] = min(COUNT_CAP, state[AK_BODY_COUNT] + 1.0)
    state[AK_SEEN_COUNT] = min(COUNT_CAP, state[AK_SEEN_COUNT] + 1.0)
    if state[AK_POS_COUNT] >= FORGET_COUNT:
        state[AK_KNOWN] = 0.0
    for i in range(N_DIR_BINS):
        state[DIR_COUNT + i] = min(DIR_COUNT_CAP, state[DIR_COUNT + i] + 1.0)
    state[AV_SINCE_SEE] += 1.0


@kernel
def sees_now(state):
    """Whether this cycle has a see (synch_see: every 1 / 2 / 3 cycles by the width)."""
    return state[AV_SINCE_SEE] >= SYNCH_INTERVAL[int(state[AWM_VIEW])]


@kernel
def quantise_error(seen_d):
    """unquantize_error (rcsc/util/soccer_math.cpp:89-102) of a seen distance."""
    return abs((seen_d + 0.05) * math.exp(0.05) - (seen_d - 0.05) * math.exp(-0.05))


@kernel
def _seen_keeper(state, x, y, with_motion):
    """PlayerObject::updateBySee with the seen position (x, y), and its velocity and body
    when ``with_motion`` (player_object.cpp:204-330)."""
    k = KEEPER
    state[AK_GHOST] = 0.0
    if with_motion:
        state[AK_VX], state[AK_VY] = state[k + PVX], state[k + PVY]
        state[AK_VEL_COUNT] = 0.0
    elif 0.0 < state[AK_POS_COUNT] <= 2.0:
        count = max(1.0, state[AK_SEEN_COUNT])
        vx, vy = (x - state[AK_SEEN_X]) / count, (y - state[AK_SEEN_Y]) / count
        speed = norm(vx, vy)
        if speed > SEEN_SPEED_MAX:
            vx, vy = vx * SEEN_SPEED_MAX / speed, vy * SEEN_SPEED_MAX / speed
        state[AK_VX], state[AK_VY] = vx * PLAYER_DECAY, vy * PLAYER_DECAY
        state[AK_VEL_COUNT] = state[AK_SEEN_COUNT]
    else:
        state[AK_VX] = state[AK_VY] = 0.0
        state[AK_VEL_COUNT] = COUNT_CAP
    if with_motion:
        state[AK_BODY] = state[k + BODY]
        state[AK_BODY_COUNT] = 0.0
    else:
        mx, my = x - state[AK_SEEN_X], y - state[AK_SEEN_Y]
        if state[AK_SEEN_COUNT] <= 2.0 and norm(mx, my) > BODY_FROM_MOVE:
            state[AK_BODY] = direction_deg(mx, my)
            state[AK_BODY_COUNT] = max(0.0, state[AK_SEEN_COUNT] - 1.0)
        elif state[AK_VEL_COUNT] < VEL_VALID and norm(state[AK_VX], state[AK_VY]) > 0.2:
            state[AK_BODY] = direction_deg(state[AK_VX], state[AK_VY])
            state[AK_BODY_COUNT] = state[AK_VEL_COUNT]
    state[AK_X], state[AK_Y] = x, y
    state[AK_SEEN_X], state[AK_SEEN_Y] = x, y
    state[AK_POS_COUNT] = state[AK_SEEN_COUNT] = 0.0
    state[AK_KNOWN] = 1.0


@kernel
def see_keeper(state, face, width):
    """One see's update of the keeper's belief, the cone pointing at ``face`` (deg) with
    ``width`` (deg): seen, felt, or a ghost where it is believed and not there."""
    a, k = ATTACKER, KEEPER
    ax, ay = state[a + PX], state[a + PY]
    dx, dy = state[k + PX] - ax, state[k + PY] - ay
    d = norm(dx, dy)
    direction = direction_deg(dx, dy)
    in_cone = abs(normalize_deg(direction - face)) < 0.5 * width
    if in_cone:
        x, y = seen_position_at(ax, ay, state[k + PX], state[k + PY], d, direction)
        _seen_keeper(state, x, y, d <= UNUM_FAR)
        return
    if d <= VISIBLE_DISTANCE:
        x, y = seen_position_at(ax, ay, state[k + PX], state[k + PY], d, direction)
        if state[AK_KNOWN] > 0.0:
            gap = norm(x - state[AK_X], y - state[AK_Y])
            seen_d = norm(x - ax, y - ay)
            if gap > FELT_MATCH_RATE * state[AK_POS_COUNT] + 2.0 * quantise_error(seen_d) + \
                    FELT_MATCH_BUFFER:
                state[AK_VEL_COUNT] = COUNT_CAP  # not matched: nothing of it is known
                state[AK_BODY_COUNT] = COUNT_CAP
                state[AK_SEEN_COUNT] = COUNT_CAP
        _seen_keeper(state, x, y, False)
        return
    if state[AK_KNOWN] > 0.0 and state[AK_POS_COUNT] > 0.0:
        bx, by = state[AK_X] - ax, state[AK_Y] - ay
        believed_in_view = (norm(bx, by) < VISIBLE_DISTANCE - 0.25
                            or abs(normalize_deg(direction_deg(bx, by) - face))
                            < 0.5 * width - 1.0)
        if believed_in_view:
            state[AK_GHOST] += 1.0  # marked, never erased (world_model.cpp:4537-4562)


@kernel
def clear_seen_directions(state, face, width):
    """updateDirCount (world_model.cpp:4604-4672): the bins of the grid directions -180 + 5 i
    inside the cone, less a buffer of 2.5 deg on each side (3.5 deg after a move of more
    than 0.5 m, ``lastMove``: the sensed speed, quantised to 0.01 m/cycle, over the decay),
    were seen now. A grid direction's bin is its own index less one (the bins start 0.5 deg
    past the grid). (librcsc drops the last move after a collision it estimates; that, and
    the 3.5 deg it would then not add, is not modelled.)"""
    a = ATTACKER
    sensed = np.rint(norm(state[a + PVX], state[a + PVY]) / SENSE_SPEED_STEP) * SENSE_SPEED_STEP
    buf = DIR_BUFFER + (DIR_BUFFER_MOVING if sensed / PLAYER_DECAY > LAST_MOVE_FAST else 0.0)
    face = rcsc_normalize_deg(face)
    left_dir = rcsc_normalize_deg(face - 0.5 * width)
    left_limit = rcsc_normalize_deg(left_dir + buf)
    right_limit = rcsc_normalize_deg(rcsc_normalize_deg(face + 0.5 * width) - buf)
    # the grid direction -180 + 5 m, m in 0..72, stepped by 5 deg as an AngleDeg: every
    # value is a multiple of 5 and exact, so it is kept as m (m = 72 steps to 1: 185 is -175),
    # and its bin is dir_index's, max(m - 1, 0), without the division (a test checks all 73)
    m = dir_index(left_dir)
    while rcsc_is_left_of(-180.0 + DIR_STEP * m, left_limit):
        m = m + 1 if m < N_DIR_BINS else 1
    while rcsc_is_left_of(-180.0 + DIR_STEP * m, right_limit):
        state[DIR_COUNT + grid_bin(m)] = 0.0
        m = m + 1 if m < N_DIR_BINS else 1


@kernel
def grid_bin(m):
    """:func:`dir_index` of the grid direction -180 + 5 m (m in 0..72): its own index less
    one, bin 0 for -180 (int(m - 0.1) truncated toward zero)."""
    return max(m - 1, 0)


@kernel
def believed_keeper(state, out):
    """The keeper in ``out`` where the attacker believes it (far away once forgotten)."""
    k = KEEPER
    if state[AK_KNOWN] > 0.0:
        out[k + PX], out[k + PY] = state[AK_X], state[AK_Y]
        out[k + PVX], out[k + PVY] = state[AK_VX], state[AK_VY]
        out[k + BODY] = state[AK_BODY]
    else:
        out[k + PX], out[k + PY] = FAR_AWAY, 0.0
        out[k + PVX] = out[k + PVY] = 0.0


# --- the neck ---------------------------------------------------------------------------------
@kernel
def _neck_clip(next_body, face):
    """The face a neck can reach from ``next_body``: within +-90 deg of it."""
    return next_body + min(max(normalize_deg(face - next_body), -NECK_RANGE), NECK_RANGE)


@kernel
def _pitch_ok(mx, my, angle, width):
    """Neck_ScanField's pitch test: 20 m along ``angle`` inside the pitch or the goalie's
    area, and both edges of the cone inside the pitch 3 m beyond its lines or that area."""
    gx0, gx1, gy = GOALIE_RECT
    for k in range(3):
        a = angle if k == 0 else rcsc_normalize_deg(angle + (-0.5 if k == 1 else 0.5) * width)
        ux, uy = unit_deg(a)
        x, y = mx + SCAN_PITCH_DISTANCE * ux, my + SCAN_PITCH_DISTANCE * uy
        margin = 0.0 if k == 0 else SCAN_EDGE_MARGIN
        inside = abs(x) <= PITCH_HALF_LENGTH + margin and abs(y) <= PITCH_HALF_WIDTH + margin
        if not inside and not (gx0 <= x <= gx1 and abs(y) <= gy):
            return False
    return True


# cos and sin of 5 deg and of each view's half width: the faces' unit vectors are turned by
# them, to within rounding, for the pitch test's sure cases (:func:`_pitch_verdict`)
SCAN_STEP_TURN = (math.cos(math.radians(DIR_STEP)), math.sin(math.radians(DIR_STEP)))
SCAN_EDGE_TURN = tuple([(math.cos(math.radians(0.5 * w)), math.sin(math.radians(0.5 * w)))
                        for w in SYNCH_CONE])
PITCH_TEST_MARGIN = 1e-9  # m: far above the rounding of a turned unit vector times 20 m


@kernel
def _point_verdict(x, y, margin):
    """Whether the pitch test's point (x, y) lies inside the pitch ``margin`` m beyond its
    lines or inside the goalie's area: 1 surely, 0 surely not, -1 too near an edge to say."""
    gx0, gx1, gy = GOALIE_RECT
    e = PITCH_TEST_MARGIN
    ax, ay = abs(x), abs(y)
    length, width = PITCH_HALF_LENGTH + margin, PITCH_HALF_WIDTH + margin
    if (ax <= length - e and ay <= width - e) or (gx0 + e <= x <= gx1 - e and ay <= gy - e):
        return 1
    if (ax > length + e or ay > width + e) and (x < gx0 - e or x > gx1 + e or ay > gy + e):
        return 0
    return -1


@kernel
def _pitch_verdict(mx, my, cx, cy, cw, sw):
    """:func:`_pitch_ok` for a face whose unit vector is (cx, cy), the cone's edges turned
    from it by the half width's (cw, sw): 1 or 0 where no point is too near an edge to say,
    else -1 (the caller then runs :func:`_pitch_ok`)."""
    d = SCAN_PITCH_DISTANCE
    centre = _point_verdict(mx + d * cx, my + d * cy, 0.0)
    left = _point_verdict(mx + d * (cx * cw + cy * sw), my + d * (cy * cw - cx * sw),
                          SCAN_EDGE_MARGIN)
    right = _point_verdict(mx + d * (cx * cw - cy * sw), my + d * (cy * cw + cx * sw),
                           SCAN_EDGE_MARGIN)
    if centre == 0 or left == 0 or right == 0:
        return 0
    if centre == 1 and left == 1 and right == 1:
        return 1
    return -1


@kernel
def scan_field(state, next_body, mx, my, view, pitch):
    """Neck_ScanField::calcAngleDefault (neck_scan_field.cpp:166-339): the face whose cone
    covers the stalest directions, first best of 38 faces 5 deg apart, passing the pitch
    test when ``pitch``; the next body when none does. The window of bins is slid with an
    ``AngleDeg`` stepped by 5 deg, as the source does it: it pops its first bin and pushes
    the one after the next, so one bin of the first window is never summed again (:325-328).
    (The player scan needs 22 players and never applies; the wide view's pitch-edge rule,
    which only the intercept neck option's WIDE views could reach, is left out.)

    The pitch test is decided on each face's unit vector turned 5 deg from the last one's
    where its points lie more than 1e-9 m from every edge, and by :func:`_pitch_ok` itself
    where they do not: the same answer, with one sincos for the 38 faces."""
    width = SYNCH_CONE[view]
    size = SCAN_WINDOW[view]
    half_range = 0.5 * (width - 7.5)
    angle = rcsc_normalize_deg(rcsc_normalize_deg(next_body) + (-NECK_RANGE - 0.5 * width))
    # the walk's angles and the count of each, read before it: face k's window pops count k
    # (k + 1 once the first window is gone) and pushes count size + k + 1, the values and
    # the order of the source's ring
    n = size + SCAN_CANDIDATES + 1
    walk = np.empty((2, n))
    for j in range(n):
        walk[0, j] = angle
        walk[1, j] = dir_count(state, angle)
        angle = rcsc_normalize_deg(angle + DIR_STEP)
    total = 0.0
    for j in range(size):
        total += walk[1, j]
    best = 0.0
    face = next_body
    cw, sw = SCAN_EDGE_TURN[view]
    c5, s5 = SCAN_STEP_TURN
    cx, cy = unit_deg(rcsc_normalize_deg(walk[0, size] - half_range)) if pitch else (1.0, 0.0)
    for k in range(SCAN_CANDIDATES):
        if total > best:
            candidate = rcsc_normalize_deg(walk[0, size + k] - half_range)
            ok = True
            if pitch:
                verdict = _pitch_verdict(mx, my, cx, cy, cw, sw)
                ok = verdict == 1 or (verdict < 0 and _pitch_ok(mx, my, candidate, width))
            if ok:
                best = total
                face = candidate
        if pitch:
            cx, cy = cx * c5 - cy * s5, cx * s5 + cy * c5  # the next face's
        total -= walk[1, k if k < size else k + 1]
        total += walk[1, size + k + 1]
    return face


@kernel
def scan(state, next_body, mx, my, view):
    """Neck_ScanField::execute: with the pitch test, unless its face is within 5 deg of the
    present one (neck_scan_field.cpp:139-147)."""
    face = scan_field(state, next_body, mx, my, view, True)
    if abs(normalize_deg(face - state[AV_FACE])) < 5.0:
        face = scan_field(state, next_body, mx, my, view, False)
    return _neck_clip(next_body, face)


@kernel
def turn_to_ball(state, next_body, mx, my, view):
    """Neck_TurnToBall (basic_actions.cpp:279-468): the ball's next position off the cone's
    centre by half the cone less 10 deg, on the side seen longer ago."""
    width = SYNCH_CONE[view]
    bx, by = state[AWM_BX] + state[AWM_BVX], state[AWM_BY] + state[AWM_BVY]
    rel = normalize_deg(direction_deg(bx - mx, by - my) - next_body)
    if abs(rel) > NECK_RANGE + 0.5 * width:
        return scan(state, next_body, mx, my, view)
    buf = max(0.0, 0.5 * width - 10.0)
    left = min(max(rel - buf, -NECK_RANGE), NECK_RANGE)
    right = min(max(rel + buf, -NECK_RANGE), NECK_RANGE)
    if dir_range_count(state, next_body + left, width) > \
            dir_range_count(state, next_body + right, width):
        return next_body + left
    return next_body + right


@kernel
def turn_to_ball_or_scan(state, next_body, mx, my, view, count_threshold):
    """Neck_TurnToBallOrScan (neck_turn_to_ball_or_scan.cpp:52-96): scan when the ball was
    seen within ``count_threshold`` cycles, seen this cycle and its next position within
    the visible distance less 0.2 m, or out of the neck's reach; else the ball."""
    width = SYNCH_CONE[view]
    if state[AV_BALL_COUNT] <= count_threshold:
        return scan(state, next_body, mx, my, view)
    bx, by = state[AWM_BX] + state[AWM_BVX], state[AWM_BY] + state[AWM_BVY]
    if state[AV_BALL_COUNT] <= 0.0 and norm(bx - mx, by - my) < VISIBLE_DISTANCE - 0.2:
        return scan(state, next_body, mx, my, view)
    if abs(normalize_deg(direction_deg(bx - mx, by - my) - next_body)) > \
            NECK_RANGE + 0.5 * width + 2.0:
        return scan(state, next_body, mx, my, view)
    return turn_to_ball(state, next_body, mx, my, view)


@kernel
def turn_to_point(state, next_body, mx, my, view, x, y):
    """Neck_TurnToPoint (basic_actions.cpp:240-270): the point, if the cone can reach it."""
    rel = normalize_deg(direction_deg(x - mx, y - my) - next_body)
    if abs(rel) < NECK_RANGE + 0.5 * SYNCH_CONE[view] - 5.0:
        return _neck_clip(next_body, next_body + rel)
    return scan(state, next_body, mx, my, view)


@kernel
def turn_to_goalie_or_scan(state, next_body, mx, my, view, count_threshold):
    """Neck_TurnToGoalieOrScan (neck_turn_to_goalie_or_scan.cpp:54-144): the believed goalie,
    seen this cycle at the cone's edge toward the goal; else ball-or-scan."""
    width = SYNCH_CONE[view]
    if state[AK_KNOWN] <= 0.0 or state[AK_POS_COUNT] <= count_threshold or (
            state[AK_GHOST] > 0.0 and state[AK_POS_COUNT] >= 3.0):
        return turn_to_ball_or_scan(state, next_body, mx, my, view, 0.0)
    gx, gy = state[AK_X] + state[AK_VX], state[AK_Y] + state[AK_VY]
    goalie_angle = direction_deg(gx - mx, gy - my)
    if norm(gx - mx, gy - my) < GOALIE_TOO_CLOSE or abs(normalize_deg(
            goalie_angle - next_body)) > NECK_RANGE + 0.5 * width - GOALIE_EDGE:
        return turn_to_ball_or_scan(state, next_body, mx, my, view, 0.0)
    if state[AK_POS_COUNT] == 0.0:
        edge = 0.5 * width - GOALIE_EDGE
        target = goalie_angle - edge if gy < my else goalie_angle + edge
        if abs(normalize_deg(target - next_body)) < NECK_RANGE:
            return target
        goal_y = -GOAL_POST_Y if gy < my else GOAL_POST_Y
        goal_angle = direction_deg(GOAL_POST_X - mx, goal_y - my)
        between = normalize_deg(goal_angle - goalie_angle)
        if abs(normalize_deg(goal_angle - next_body)) < NECK_RANGE + 0.5 * width and \
                abs(between) < width - 10.0:
            return _neck_clip(next_body, goalie_angle + 0.5 * between)
    return turn_to_point(state, next_body, mx, my, view, gx, gy)


@kernel
def neck_face(state, decision, next_body, view):
    """Where the next see's cone points after this cycle's decision (``view``: the width it
    will have):

    - a shot: Neck_TurnToGoalieOrScan(-1) (bhv_strict_check_shoot.cpp:116);
    - a dribble kick or self-pass toward a target within 13 m of (52.5, 0): the goalie
      always, within 18 m: the goalie unless seen this cycle, else a scan
      (bhv_chain_action.cpp:258-266, bhv_normal_dribble.cpp:692-699);
    - holding, turning forward: Neck_ScanField (bhv_chain_action.cpp:301, 421);
    - a step of the dribble intention: Neck_TurnToBallOrScan(0) (bhv_normal_dribble.cpp:304);
    - intercepting with the next ball near the goal (x > 34, |y| < 17): the goalie
      (Neck_OffensiveInterceptNeck, :217-241), else ball-or-scan (:func:`intercept_look`
      has the whole of it, as an option); moving: the ball while it believes the keeper can
      kick it within 18 m, else ball-or-scan (bhv_basic_move.cpp:121-128)."""
    a = ATTACKER
    mx, my = state[a + PX] + state[a + PVX], state[a + PY] + state[a + PVY]
    if decision == SHOOT:
        return turn_to_goalie_or_scan(state, next_body, mx, my, view, -1.0)
    if decision == SHORT_DRIBBLE or decision == SELF_PASS:
        d = norm(PITCH_HALF_LENGTH - state[INT_TX], state[INT_TY])
        if d < GOALIE_LOOK_NEAR:
            return turn_to_goalie_or_scan(state, next_body, mx, my, view, -1.0)
        if d < GOALIE_LOOK_FAR:
            return turn_to_goalie_or_scan(state, next_body, mx, my, view, 0.0)
        return scan(state, next_body, mx, my, view)
    if decision == HOLD or decision == TURN:
        return scan(state, next_body, mx, my, view)
    if decision == INTERCEPT:
        bx, by = state[AWM_BX] + state[AWM_BVX], state[AWM_BY] + state[AWM_BVY]
        if bx > INTERCEPT_GOALIE_X and abs(by) < INTERCEPT_GOALIE_Y:
            return turn_to_goalie_or_scan(state, next_body, mx, my, view, 0.0)
    if decision == GO_TO and keeper_kickable_belief(state):
        bx, by = state[AWM_BX], state[AWM_BY]
        if norm(bx - state[a + PX], by - state[a + PY]) < GO_TO_LOOK_BALL_DISTANCE:
            return turn_to_ball(state, next_body, mx, my, view)
    return turn_to_ball_or_scan(state, next_body, mx, my, view, 0.0)


# --- Neck_OffensiveInterceptNeck, the intercepting attacker's neck and view ------------------
@kernel
def keeper_kickable_belief(state):
    """``WorldModel::existKickableOpponent`` on the attacker's belief of the keeper."""
    if state[AK_KNOWN] <= 0.0 or state[AWM_LOST] > 0.0:
        return False
    a = ATTACKER
    return believes_opponent_kickable(state[a + PX], state[a + PY], state[AK_X], state[AK_Y],
                                      state[AK_POS_COUNT], state[AWM_BX], state[AWM_BY],
                                      state[AV_BALL_COUNT], state[KEEPER + FROZEN] > 0.0)


@kernel
def turn_to_ball_and_keeper(state, next_body, mx, my, view):
    """Neck_TurnToBallAndPlayer with the keeper (neck_turn_to_ball_and_player.cpp:55-170):
    both next positions in one cone, bisected, when the neck can face both and they are less
    than the width less 5 deg apart; the one it can face otherwise (the keeper by
    Neck_TurnToPlayerOrScan(0)); a scan when neither."""
    if state[AK_GHOST] > 0.0:
        return turn_to_ball(state, next_body, mx, my, view)
    width = SYNCH_CONE[view]
    reach = NECK_RANGE + 0.5 * width - 2.0
    ball = direction_deg(state[AWM_BX] + state[AWM_BVX] - mx, state[AWM_BY] + state[AWM_BVY] - my)
    px, py = state[AK_X] + state[AK_VX], state[AK_Y] + state[AK_VY]
    keeper = direction_deg(px - mx, py - my)
    face_ball = abs(normalize_deg(ball - next_body)) < reach
    face_keeper = abs(normalize_deg(keeper - next_body)) < reach
    if not face_ball and not face_keeper:
        return scan(state, next_body, mx, my, view)
    if not face_keeper:
        return turn_to_ball(state, next_body, mx, my, view)
    if not face_ball:
        if state[AK_POS_COUNT] <= 0.0:
            return scan(state, next_body, mx, my, view)
        return turn_to_point(state, next_body, mx, my, view, px, py)
    gap = normalize_deg(keeper - ball)
    if abs(gap) > width - 5.0:
        return turn_to_ball(state, next_body, mx, my, view)
    return _neck_clip(next_body, ball + 0.5 * gap)


@kernel
def intercept_view(state, next_body, mx, my):
    """The view Neck_OffensiveInterceptNeck asks for (neck_offensive_intercept_neck.cpp:
    71-162), from this decision's reach cycles (``AV_SELF_MIN``, ``AV_OPP_MIN``): WIDE when
    the attacker reaches the ball in 4 cycles and the keeper not before 3 (the ball seen now
    or slow: trapped within the kickable area after five cycles' decay), NORMAL at 3 against
    2 (the ball seen within a cycle or slow); else, with the next ball out of sight (farther
    than 2.5 m, or near the keeper), WIDE / NORMAL when it reaches it in 4 / 3 or more
    cycles and the next ball lies more than half the NORMAL / NARROW width less 3 deg beyond
    the neck's reach; else NORMAL beyond 10 cycles, View_Synch (NARROW) within 6, and
    nothing (the View_Tactical width) between. Returns (view or -1, the next ball in sight,
    the ball safe)."""
    self_min, opp_min = state[AV_SELF_MIN], state[AV_OPP_MIN]
    bx, by = state[AWM_BX] + state[AWM_BVX], state[AWM_BY] + state[AWM_BVY]
    safety = True
    visible = False
    if norm(bx - mx, by - my) < VISIBLE_DISTANCE - 0.5:
        visible = True
        if opp_min <= 1.0:
            safety = False
            visible = False
        elif state[AK_KNOWN] > 0.0 and state[AK_POS_COUNT] <= NEAREST_OPPONENT_COUNT and \
                norm(bx - state[AK_X] - state[AK_VX], by - state[AK_Y] - state[AK_VY]) < \
                KICKABLE_AREA + 0.3:
            safety = False
            visible = False
    angle_diff = abs(normalize_deg(direction_deg(bx - mx, by - my) - next_body)) - NECK_RANGE
    trap = norm(state[AWM_BVX], state[AWM_BVY]) * TRAP_DECAY
    seen = state[AV_BALL_COUNT]
    if self_min == 4.0 and opp_min >= 3.0 and (seen == 0.0 or trap < KICKABLE_AREA):
        return WIDE, visible, safety
    if self_min == 3.0 and opp_min >= 2.0 and (seen <= 1.0 or trap < KICKABLE_AREA):
        return NORMAL, visible, safety
    if not visible and self_min >= 4.0 and angle_diff > 0.5 * SYNCH_CONE[NORMAL] - 3.0:
        return WIDE, visible, safety
    if not visible and self_min >= 3.0 and angle_diff > 0.5 * SYNCH_CONE[NARROW] - 3.0:
        return NORMAL, visible, safety
    if self_min > 10.0:
        return NORMAL, visible, safety
    if self_min <= 6.0:
        return NARROW, visible, safety
    return -1, visible, safety


@kernel
def shoot_point_face(state, next_body, mx, my, view, view_now):
    """``doTurnNeckToShootPoint`` (neck_offensive_intercept_neck.cpp:283-340): with the ball
    reached within a cycle and the attacker within 30 m of the goal, the target of the best
    shoot course from the ball's next position (ShootGenerator for a ball not yet kickable,
    shoot_generator.cpp:119-145, 240-246), when a see comes next cycle, the neck can bring
    it into the cone less 10 deg (``queuedNextCanSeeWithTurnNeck``, which compares with the
    whole width) and this cycle's see did not already hold it that far inside. Returns the
    face, or NaN when the branch does not apply."""
    a = ATTACKER
    if state[AV_SELF_MIN] > 1.0 or norm(PITCH_HALF_LENGTH - state[a + PX],
                                        state[a + PY]) > SHOOT_CONSIDER_DISTANCE:
        return math.nan
    if state[AV_SINCE_SEE] + 1.0 < SYNCH_INTERVAL[view]:
        return math.nan
    seen = np.empty_like(state)  # attacker_believed_state fills it
    attacker_believed_state(state, seen)
    believed_keeper(state, seen)
    seen[BX] += seen[BVX]
    seen[BY] += seen[BVY]
    score, tx, ty, _, _ = best_shot_from(seen, a, ARRIVING_ONE_KICK_SPEED)
    if score == NOT_FOUND:
        return math.nan
    rel = normalize_deg(direction_deg(tx - mx, ty - my) - next_body)
    if abs(rel) > NECK_RANGE + SYNCH_CONE[view] - SHOOT_POINT_BUFFER:
        return math.nan
    if state[AV_SAW] > 0.0:
        now = direction_deg(tx - state[a + PX], ty - state[a + PY])
        if abs(normalize_deg(now - state[AV_FACE])) < 0.5 * SYNCH_CONE[view_now] - \
                SHOOT_POINT_BUFFER:
            return math.nan
    return turn_to_point(state, next_body, mx, my, view, tx, ty)


@kernel
def intercept_look(state, next_body, tactical):
    """Neck_OffensiveInterceptNeck (neck_offensive_intercept_neck.cpp:64-275), after
    Bhv_BasicMove's Body_Intercept: sets the view (with a see) and the face of the next see.
    In its order: a keeper the attacker believes can kick the ball, ball and keeper
    (the View_Tactical width); the shoot point (that width); then, with the view of
    :func:`intercept_view`: a fast ball reached in 5 cycles, the ball; the next ball near
    the goal (x > 34, |y| < 17) in sight or seen within a cycle and safe, the goalie
    (Neck_TurnToGoalieOrScan, -1 near the goal's corners); the ball seen within a cycle,
    Neck_TurnToLowConfTeammate, which with no teammate scans the field; else ball-or-scan
    (-1 when it reaches the ball within 5 cycles, not seen for 2, with a wide or normal view
    queued or its velocity not seen for 2)."""
    a = ATTACKER
    mx, my = state[a + PX] + state[a + PVX], state[a + PY] + state[a + PVY]
    view_now = int(state[AWM_VIEW])
    if state[AV_SAW] > 0.0:
        state[AWM_VIEW] = tactical
    queued = int(state[AWM_VIEW])
    if keeper_kickable_belief(state):
        state[AV_FACE] = normalize_deg(turn_to_ball_and_keeper(state, next_body, mx, my, queued))
        return
    view, visible, safety = intercept_view(state, next_body, mx, my)
    face = shoot_point_face(state, next_body, mx, my, queued, view_now)
    if not math.isnan(face):
        state[AV_FACE] = normalize_deg(face)
        return
    if view >= 0 and state[AV_SAW] > 0.0:
        state[AWM_VIEW] = view
    width = int(state[AWM_VIEW])
    bx, by = state[AWM_BX] + state[AWM_BVX], state[AWM_BY] + state[AWM_BVY]
    trap = norm(state[AWM_BVX], state[AWM_BVY]) * TRAP_DECAY
    if state[AV_SELF_MIN] == 5.0 and trap > FAST_TRAP_RATE * KICKABLE_AREA:
        face = turn_to_ball(state, next_body, mx, my, width)
    elif bx > INTERCEPT_GOALIE_X and abs(by) < INTERCEPT_GOALIE_Y and (
            visible or (state[AV_BALL_COUNT] <= 1.0 and safety)):
        threshold = 0.0
        if norm(PITCH_HALF_LENGTH - bx, by) < GOALIE_LOOK_NEAR and \
                bx > PITCH_HALF_LENGTH - 7.0 and abs(by) > GOAL_HALF_WIDTH + 3.0:
            threshold = -1.0
        face = turn_to_goalie_or_scan(state, next_body, mx, my, width, threshold)
    elif state[AV_BALL_COUNT] <= 1.0:
        face = scan(state, next_body, mx, my, width)
    else:
        threshold = 0.0
        if state[AV_SELF_MIN] <= 5.0 and (queued != NARROW or state[AV_BALL_VEL_COUNT] >= 2.0):
            threshold = -1.0
        face = turn_to_ball_or_scan(state, next_body, mx, my, width, threshold)
    state[AV_FACE] = normalize_deg(face)


@kernel
def requested_view(state, decision, tactical):
    """The width the decision asks for: NORMAL for a dribble kick of three or more steps
    (every self-pass) and during the intention while more than one step is left; the
    View_Tactical width ``tactical`` otherwise (NARROW with the ball kickable)."""
    steps = state[INT_TURNS] + state[INT_DASHES]
    if decision == SHORT_DRIBBLE or decision == SELF_PASS:
        return NORMAL if steps >= 3.0 else NARROW
    if decision == RUN:
        return NORMAL if steps > 1.0 else NARROW
    if decision == SHOOT or decision == HOLD or decision == TURN:
        return NARROW
    return tactical


@kernel
def own_kick(state, command):
    """The attacker's belief of the ball takes its own kick: librcsc predicts the next ball
    with the queued kick's acceleration (ActionEffector's kick effect in BallObject::update),
    from the believed ball, without the noise."""
    if command[0] != cmd.KICK:
        return
    a = ATTACKER
    dx, dy = state[AWM_BX] - state[a + PX], state[AWM_BY] - state[a + PY]
    d = norm(dx, dy)
    if d > KICKABLE_AREA:
        return
    rate = kick_rate_at(d, normalize_deg(direction_deg(dx, dy) - state[a + BODY]))
    power = min(max(command[1], 0.0), MAX_POWER)
    ux, uy = unit_deg(state[a + BODY] + command[2])
    vx = state[AWM_BVX] + power * rate * ux
    vy = state[AWM_BVY] + power * rate * uy
    speed = norm(vx, vy)
    if speed > BALL_SPEED_MAX:
        vx, vy = vx * BALL_SPEED_MAX / speed, vy * BALL_SPEED_MAX / speed
    state[AWM_BVX], state[AWM_BVY] = vx, vy


@kernel
def look(state, decision, next_body, tactical, intercept_neck):
    """After the decision: the view for the next cycles (changed only in a cycle with a see)
    and the face of the next see; an intercept decision by :func:`intercept_look` when
    ``intercept_neck`` (``TrialRules.intercept_neck``)."""
    if state[AWM_LOST] > 0.0:
        # searching for the ball: View_Tactical's WIDE view along the body
        if state[AV_SAW] > 0.0:
            state[AWM_VIEW] = tactical
        state[AV_FACE] = next_body
        return
    if decision == INTERCEPT and intercept_neck:
        intercept_look(state, next_body, tactical)
        return
    if state[AV_SAW] > 0.0:
        state[AWM_VIEW] = requested_view(state, decision, tactical)
    state[AV_FACE] = normalize_deg(neck_face(state, decision, next_body, int(state[AWM_VIEW])))


@kernel
def next_body_after(state, command):
    """The attacker's body after ``command`` (a turn's expected effect, without its noise):
    what the neck is turned relative to (ActionEffector::queuedNextSelfBody)."""
    a = ATTACKER
    body = state[a + BODY]
    if command[0] == cmd.TURN:
        speed = norm(state[a + PVX], state[a + PVY])
        body += command[1] / (1.0 + INERTIA_MOMENT * speed)
    return normalize_deg(body)


@kernel
def update_attacker_view(state):
    """The attacker's perception this cycle, before it decides: its belief of the keeper
    predicted, then, with a see, the ball and the keeper seen through the cone its last neck
    pointed (``AV_FACE``) and the directions in it marked seen."""
    predict_keeper(state)
    see = sees_now(state)
    state[AV_SAW] = 1.0 if see else 0.0
    if see:
        state[AV_SINCE_SEE] = 0.0
    width = SYNCH_CONE[int(state[AWM_VIEW])]
    face = state[AV_FACE]
    attacker_sees_ball(state, see, face, 0.5 * width)
    if see:
        see_keeper(state, face, width)
        clear_seen_directions(state, face, width)
