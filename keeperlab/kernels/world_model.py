"""The keeper's world model: what it believes about the ball and the attacker, cycle by cycle,
from what rcssserver lets it see (``TrialRules.perception = "world"``; model §1, §4).

A real player never gets the true state (HFO runs without ``fullstate``). It sees through
see messages, at the server's timing, within a view cone its neck points, with quantised
distances and directions, and in between it predicts. keeperlab models that for the keeper,
the side whose decisions the studies compare:

- **When it sees.** The Agent2D goalie is an NPC with ``synch_see`` (HFO
  bin/teams/base/config/player.conf): a see 1 / 2 / 3 cycles after the last for NARROW /
  NORMAL / WIDE. The keeper behind HFO's agent interface is not (HFO src/HFO.cpp never loads
  player.conf): a see 75 / 150 / 300 ms after the last (rcssserver player.cpp:1579-1655),
  which librcsc keeps synchronised with the cycle, arriving 0, 22.5 or 50 ms into one
  (:mod:`.view`). The view width, chosen by View_Tactical after each decision, may change
  only in a cycle with a see (:mod:`.view`).
- **Where it looks.** The neck turns at most 90 deg to either side of the body
  (maxneckang), so the cone covers the ball only while it is within 90 deg + half the cone
  of the body direction. The HFO agent's neck is Neck_TurnToBallOrScan (HFO src/agent.cpp:
  256-266): it scans the cycle after it saw the ball and turns back to the ball after a cycle
  without it, so with a NARROW or NORMAL cone the ball is in view every other cycle; a WIDE
  cone keeps it in view. The goalie's Neck_GoalieTurnNeck looks at the ball, and scans (as
  above) only with the ball more than 15 m to a side (HFO src/neck_goalie_turn_neck.cpp).
  Anything within 3 m is sensed with every see, whatever the neck does (visible_distance).
- **What it sees.** Distances quantised as rcssserver does (log steps of 0.1, then 0.1 m;
  about +-5 %), directions to whole degrees (:func:`~keeperlab.kernels.perception.
  seen_position`). A seen ball within 20 m comes with its velocity, as the radial and
  angular change quantised to 0.02 of the distance and 0.1 deg per cycle; between 20 and 40 m
  with probability (40 - d) / 20; beyond, never (visualsenderplayer.cpp:312-359, 610-643).
  Without it, a ball seen within 3 m in two consecutive cycles gets the velocity of its
  position change; otherwise the believed velocity is kept.
- **In between.** The believed ball moves with its believed velocity and decays (librcsc
  BallObject::updateByGame); the believed attacker moves with its believed velocity without
  decay (PlayerObject). The attacker is seen with the ball when it stands within the cone
  around the ball's direction, or within 3 m.

- **A kickable opponent stops the ball.** Just before every decision librcsc sets the
  believed ball's velocity to zero while the player believes the other can kick it and
  cannot itself (world_model.cpp:1724-1733); the zero stays in the belief until a see brings
  the ball's velocity (:func:`keeper_opponent_control`, :func:`attacker_opponent_control`;
  ``TrialRules.opponent_control``). The keeper counts the cycles since it saw the ball and
  the attacker for that test.

- **Ghosts.** Nothing tells a player that the server placed the ball anew at a trial's
  reset: it goes on believing it where it was. A believed ball that should be in view and
  is not there in two sees is forgotten (librcsc's ghost check), and the player scans for it
  with a WIDE view (the neck over its range, one side and then the other).

The keeper's own position, velocity and body are taken as known (its self-localisation
error is a few centimetres on the real server's traces).

The attacker's belief of the ball is modelled too (its belief of the keeper is the true
state): an NPC with synch_see whose neck follows the believed ball. At a trial's reset it
still believes the ball where it last saw it; a believed ball that should be in view and is
not there in two sees is forgotten, and the attacker searches for it with a WIDE view. Global
frame, metres.
"""

import math

from ..constants import KICKABLE_AREA
from .geometry import direction_deg, norm, normalize_deg
from .intercept import (
    KICKABLE_BUFFER_SEEN,
    KICKABLE_BUFFER_UNSEEN,
    KICKABLE_ERROR_MAX,
    KICKABLE_ERROR_RATE,
)
from .jit import kernel
from .perception import copy_state, quantise, seen_distance, seen_position_at
from .state import (
    AK_KNOWN,
    AK_POS_COUNT,
    AK_X,
    AK_Y,
    ATTACKER,
    AV_BALL_COUNT,
    AV_BALL_VEL_COUNT,
    AWM_BVX,
    AWM_BVY,
    AWM_BX,
    AWM_BY,
    AWM_LOST,
    AWM_MISSES,
    AWM_VIEW,
    BODY,
    BVX,
    BVY,
    BX,
    BY,
    COUNT_CAP,
    FROZEN,
    KEEPER,
    PVX,
    PVY,
    PX,
    PY,
    WM_ATT_COUNT,
    WM_AVX,
    WM_AVY,
    WM_AX,
    WM_AY,
    WM_BALL_COUNT,
    WM_BALL_SEEN,
    WM_BVX,
    WM_BVY,
    WM_BX,
    WM_BY,
    WM_LOOKING,
    WM_LOST,
    WM_MISSES,
    WM_NEXT_SEE,
    WM_SAW,
    WM_SEE_MS,
    WM_VIEW,
)

NARROW, NORMAL, WIDE = 0, 1, 2
SYNCH_CONE = (60.0, 120.0, 180.0)  # deg, synch_see (player.cpp:2150-2177)
SYNCH_INTERVAL = (1, 2, 3)  # cycles
AGENT_CONE = (45.0, 90.0, 180.0)  # deg, standard timer (player.cpp:1579-1655)
AGENT_PERIOD = (75.0, 150.0, 300.0)  # ms between sees, standard timer (player.cpp:1579-1655)
CYCLE_MS = 100.0
SYNCH_PERIOD = tuple(CYCLE_MS * n for n in SYNCH_INTERVAL)  # ms, synch_see
# a fresh run's first see: librcsc's see synchronisation leaves the agent NARROW with its sees
# 50 ms into the cycle (adjustSeeSynchSynchMode, player_agent.cpp:2910-2935)
FIRST_SEE_MS = 50.0
VISIBLE_DISTANCE = 3.0  # m, visible_distance
VELOCITY_NEAR = 20.0  # m: a seen ball always comes with its velocity within this
VELOCITY_FAR = 40.0  # m: and never beyond this
DIST_CHANGE_STEP = 0.02  # of the distance per cycle
DIR_CHANGE_STEP = 0.1  # deg per cycle
CLOSE_VELOCITY = 3.15  # m: position differences give the ball's velocity this close
WIDE_DISTANCE = 40.0  # m, View_Tactical
NORMAL_DISTANCE = 20.0
WIDE_BEHIND_DISTANCE = 10.0
WIDE_BEHIND_ANGLE = 120.0  # deg off the body
GOALIE_SCAN_Y = 15.0  # m: Neck_GoalieTurnNeck scans with the ball this far to a side
BALL_DECAY_BELIEF = 0.94
NECK_RANGE = 90.0  # deg, maxneckang / -minneckang (rcssserver serverparam.cpp)
GHOST_SEES = 2  # sees with the believed ball in view but not there: it is forgotten


@kernel
def reset_beliefs(state, fresh):
    """The keeper's beliefs at a trial's reset. Nothing tells it that the server placed the
    ball and the attacker anew: it goes on believing what it believed (the ball in the goal
    after a goal, ...) until it sees otherwise. In a run's first trial (``fresh``) it has
    seen the layout before the kick-off."""
    if fresh:
        state[WM_BX], state[WM_BY] = state[BX], state[BY]
        state[WM_BVX], state[WM_BVY] = state[BVX], state[BVY]
        state[WM_AX], state[WM_AY] = state[ATTACKER + PX], state[ATTACKER + PY]
        state[WM_AVX], state[WM_AVY] = state[ATTACKER + PVX], state[ATTACKER + PVY]
        state[WM_BALL_SEEN] = 1.0
        state[WM_LOOKING] = 1.0
        state[WM_VIEW] = NARROW
        state[WM_MISSES] = 0.0
        state[WM_LOST] = 0.0
        state[WM_BALL_COUNT] = 0.0
        state[WM_ATT_COUNT] = 0.0
        state[WM_NEXT_SEE] = CYCLE_MS + FIRST_SEE_MS
        state[WM_SEE_MS] = FIRST_SEE_MS
        state[WM_SAW] = 0.0


@kernel
def see_period(width, synch):
    """Milliseconds from one see to the next in view ``width``: 100 / 200 / 300 for a
    ``synch_see`` player (the NPC goalie), 75 / 150 / 300 for HFO's agent."""
    return SYNCH_PERIOD[width] if synch else AGENT_PERIOD[width]


@kernel
def next_see(state, synch):
    """Advance the keeper's see clock by a cycle: whether a see arrives this cycle, and if so
    its time is the see timing (``WM_SEE_MS``) and the next see is scheduled one period of the
    present width later (the view chosen after the decision may reschedule it)."""
    state[WM_NEXT_SEE] -= CYCLE_MS
    see = state[WM_NEXT_SEE] < CYCLE_MS
    if see:
        state[WM_SEE_MS] = state[WM_NEXT_SEE]
        state[WM_NEXT_SEE] += see_period(int(state[WM_VIEW]), synch)
    state[WM_SAW] = 1.0 if see else 0.0
    return see


@kernel
def _seen_velocity(kx, ky, kvx, kvy, x, y, vx, vy):
    """The velocity a see's distance and direction change give (quantised)."""
    dx, dy = x - kx, y - ky
    d = norm(dx, dy)
    if d <= 1e-9:
        return vx, vy
    ex, ey = dx / d, dy / d
    rvx, rvy = vx - kvx, vy - kvy
    seen_d = seen_distance(d)
    dist_chg = seen_d * quantise((rvx * ex + rvy * ey) / d, DIST_CHANGE_STEP)
    dir_chg = quantise(math.degrees((rvy * ex - rvx * ey) / d), DIR_CHANGE_STEP)
    lateral = math.radians(dir_chg) * seen_d
    return kvx + dist_chg * ex - lateral * ey, kvy + dist_chg * ey + lateral * ex


@kernel
def update_beliefs(state, cycle, synch, world_rng):
    """One cycle of the keeper's perception, before it decides: see (or not) the ball and
    the attacker, else predict them. ``synch``: the keeper is the Agent2D NPC (synch_see)."""
    k = KEEPER
    kx, ky = state[k + PX], state[k + PY]
    width = int(state[WM_VIEW])
    see = next_see(state, synch)
    cone = SYNCH_CONE[width] if synch else AGENT_CONE[width]
    ball_d = norm(state[BX] - kx, state[BY] - ky)
    body = state[k + BODY]
    lost = state[WM_LOST] > 0.0
    believed_dir = 0.0
    if lost:
        # Neck_ScanField over the neck's range: one side of the body, then the other
        centre = body + (NECK_RANGE if int(cycle) % 2 == 0 else -NECK_RANGE)
        looking = True
    else:
        looking = state[WM_LOOKING] > 0.0 or width == WIDE
        centre = 0.0
        if see and looking:
            # the neck points at the believed ball, as far as it turns (maxneckang)
            believed_dir = direction_deg(state[WM_BX] - kx, state[WM_BY] - ky)
            centre = body + min(max(normalize_deg(believed_dir - body), -NECK_RANGE), NECK_RANGE)
    # the cone is read only in a cycle with a see (its directions are left out otherwise)
    ball_dir = 0.0
    in_view = False
    if see and looking:
        ball_dir = direction_deg(state[BX] - kx, state[BY] - ky)
        in_view = abs(normalize_deg(ball_dir - centre)) < 0.5 * cone
    # every visual, the 3 m all-round sense included, comes with a see message
    seen_ball = see and (in_view or ball_d <= VISIBLE_DISTANCE)
    if see and not seen_ball and looking and not lost:
        believed_d = norm(state[WM_BX] - kx, state[WM_BY] - ky)
        believed_off = abs(normalize_deg(believed_dir - centre))
        if believed_d <= VISIBLE_DISTANCE or believed_off < 0.5 * cone:
            state[WM_MISSES] += 1.0  # it should be there, and is not: a ghost
            if state[WM_MISSES] >= GHOST_SEES:
                state[WM_LOST] = 1.0
    if seen_ball:
        state[WM_MISSES] = 0.0
        state[WM_LOST] = 0.0
    previous_x, previous_y = state[WM_BX], state[WM_BY]
    if seen_ball:
        if not (see and looking):  # seen by the all-round sense, its direction not yet taken
            ball_dir = direction_deg(state[BX] - kx, state[BY] - ky)
        bx, by = seen_position_at(kx, ky, state[BX], state[BY], ball_d, ball_dir)
        in_cone = in_view
        with_velocity = False
        if in_cone and ball_d < VELOCITY_FAR:
            with_velocity = ball_d < VELOCITY_NEAR or world_rng.random() < (
                VELOCITY_FAR - ball_d) / (VELOCITY_FAR - VELOCITY_NEAR)
        if with_velocity:
            vx, vy = _seen_velocity(kx, ky, state[k + PVX], state[k + PVY], state[BX],
                                    state[BY], state[BVX], state[BVY])
        elif state[WM_BALL_SEEN] > 0.0 and ball_d < CLOSE_VELOCITY:
            vx = (bx - previous_x) * BALL_DECAY_BELIEF
            vy = (by - previous_y) * BALL_DECAY_BELIEF
        else:
            vx = state[WM_BVX] * BALL_DECAY_BELIEF
            vy = state[WM_BVY] * BALL_DECAY_BELIEF
        state[WM_BX], state[WM_BY], state[WM_BVX], state[WM_BVY] = bx, by, vx, vy
    else:
        state[WM_BX] += state[WM_BVX]
        state[WM_BY] += state[WM_BVY]
        state[WM_BVX] *= BALL_DECAY_BELIEF
        state[WM_BVY] *= BALL_DECAY_BELIEF
    # the attacker: seen within 3 m, or with the ball when it stands in the cone around it
    a = ATTACKER
    att_d = norm(state[a + PX] - kx, state[a + PY] - ky)
    seen_attacker = see and att_d <= VISIBLE_DISTANCE
    att_dir = 0.0  # taken where the cone test or the seen position needs it
    if seen_attacker or (see and in_view):
        att_dir = direction_deg(state[a + PX] - kx, state[a + PY] - ky)
        if not seen_attacker:
            seen_attacker = width == WIDE or abs(normalize_deg(att_dir - ball_dir)) < 0.5 * cone
    if seen_attacker:
        ax, ay = seen_position_at(kx, ky, state[a + PX], state[a + PY], att_d, att_dir)
        if att_d < VELOCITY_NEAR:
            vx, vy = _seen_velocity(kx, ky, state[k + PVX], state[k + PVY], state[a + PX],
                                    state[a + PY], state[a + PVX], state[a + PVY])
        else:
            vx, vy = state[WM_AVX], state[WM_AVY]
        state[WM_AX], state[WM_AY], state[WM_AVX], state[WM_AVY] = ax, ay, vx, vy
        state[WM_ATT_COUNT] = 0.0
    else:
        state[WM_AX] += state[WM_AVX]
        state[WM_AY] += state[WM_AVY]
        state[WM_ATT_COUNT] = min(COUNT_CAP, state[WM_ATT_COUNT] + 1.0)
    # the neck for the next cycle, and the view the decision asks for
    scans = (not synch) or abs(state[WM_BY]) > GOALIE_SCAN_Y
    state[WM_LOOKING] = 0.0 if (seen_ball and scans) else 1.0
    state[WM_BALL_SEEN] = 1.0 if seen_ball else 0.0
    state[WM_BALL_COUNT] = 0.0 if seen_ball else min(COUNT_CAP, state[WM_BALL_COUNT] + 1.0)


@kernel
def believed_state(state, out):
    """``state`` with the ball and the attacker where the keeper believes they are."""
    copy_state(state, out)
    out[BX], out[BY], out[BVX], out[BVY] = state[WM_BX], state[WM_BY], state[WM_BVX], state[WM_BVY]
    out[ATTACKER + PX], out[ATTACKER + PY] = state[WM_AX], state[WM_AY]
    out[ATTACKER + PVX], out[ATTACKER + PVY] = state[WM_AVX], state[WM_AVY]


# --- the attacker's belief of the ball ------------------------------------------------------


@kernel
def attacker_view_width(state):
    """View_Tactical for the attacker from its believed ball: WIDE beyond 40 m or while
    searching, NORMAL beyond 20 m or beyond 10 m with nobody within 5 m of the ball, WIDE
    beyond 10 m with the ball more than 120 deg off the body, else NARROW (View_Synch)."""
    if state[AWM_LOST] > 0.0:
        return WIDE
    a = ATTACKER
    dx, dy = state[AWM_BX] - state[a + PX], state[AWM_BY] - state[a + PY]
    d = norm(dx, dy)
    if d > WIDE_DISTANCE:
        return WIDE
    if d > NORMAL_DISTANCE:
        return NORMAL
    if d > WIDE_BEHIND_DISTANCE:
        if abs(normalize_deg(direction_deg(dx, dy) - state[a + BODY])) > WIDE_BEHIND_ANGLE:
            return WIDE
        keeper_near = norm(state[KEEPER + PX] - state[AWM_BX],
                           state[KEEPER + PY] - state[AWM_BY]) < 5.0
        if not keeper_near:
            return NORMAL
    return NARROW


@kernel
def reset_attacker_belief(state, fresh):
    """At a trial's reset the attacker still believes the ball where it last saw it (the
    server places the ball anew; nothing tells the player); in the first trial of a run it
    has seen the ball before the kick-off (``fresh``)."""
    if fresh:
        state[AWM_BX], state[AWM_BY] = state[BX], state[BY]
        state[AWM_BVX], state[AWM_BVY] = state[BVX], state[BVY]
        state[AWM_MISSES] = 0.0
        state[AWM_LOST] = 0.0
        state[AWM_VIEW] = NARROW


@kernel
def attacker_cone_direction(state):
    """Where the attacker's view cone points: at the believed ball, as far as the neck
    turns, or along the body while it searches for the ball."""
    a = ATTACKER
    body = state[a + BODY]
    if state[AWM_LOST] > 0.0:
        return body
    off = normalize_deg(direction_deg(state[AWM_BX] - state[a + PX],
                                      state[AWM_BY] - state[a + PY]) - body)
    return body + min(max(off, -NECK_RANGE), NECK_RANGE)


@kernel
def attacker_sees_ball(state, see, cone_dir, half):
    """The attacker's belief of the ball after this cycle, with a see (``see``) through a cone
    of half-width ``half`` pointing at ``cone_dir`` (deg) or none: seen within 3 m or in the
    cone, quantised; a ghost twice is forgotten; else predicted. Its ball count
    (``AV_BALL_COUNT``) counts the cycles since it was seen, ``AV_BALL_VEL_COUNT`` those since
    its velocity was (BallObject's seenVelCount: 0 for a seen velocity, 1 for one from the
    change of position, ball_object.cpp:425-442, world_model.cpp estimateBallVelByPosDiff).
    True when seen."""
    state[AV_BALL_COUNT] = min(COUNT_CAP, state[AV_BALL_COUNT] + 1.0)
    state[AV_BALL_VEL_COUNT] = min(COUNT_CAP, state[AV_BALL_VEL_COUNT] + 1.0)
    a = ATTACKER
    ax, ay = state[a + PX], state[a + PY]
    true_d = norm(state[BX] - ax, state[BY] - ay)
    true_dir = true_off = 0.0  # read only in a cycle with a see
    if see:
        true_dir = direction_deg(state[BX] - ax, state[BY] - ay)
        true_off = abs(normalize_deg(true_dir - cone_dir))
    if see and (true_d <= VISIBLE_DISTANCE or true_off < half):
        bx, by = seen_position_at(ax, ay, state[BX], state[BY], true_d, true_dir)
        if true_d < VELOCITY_NEAR and true_off < half:
            vx, vy = _seen_velocity(ax, ay, state[a + PVX], state[a + PVY], state[BX], state[BY],
                                    state[BVX], state[BVY])
            state[AV_BALL_VEL_COUNT] = 0.0
        elif true_d < CLOSE_VELOCITY and state[AWM_MISSES] == 0.0 and state[AWM_LOST] == 0.0:
            vx = (bx - state[AWM_BX]) * BALL_DECAY_BELIEF
            vy = (by - state[AWM_BY]) * BALL_DECAY_BELIEF
            state[AV_BALL_VEL_COUNT] = 1.0  # estimateBallVelByPosDiff's vel_count
        else:
            vx, vy = state[AWM_BVX] * BALL_DECAY_BELIEF, state[AWM_BVY] * BALL_DECAY_BELIEF
        state[AWM_BX], state[AWM_BY], state[AWM_BVX], state[AWM_BVY] = bx, by, vx, vy
        state[AWM_MISSES] = 0.0
        state[AWM_LOST] = 0.0
        state[AV_BALL_COUNT] = 0.0
        return True
    if see and state[AWM_LOST] == 0.0:
        bel_d = norm(state[AWM_BX] - ax, state[AWM_BY] - ay)
        bel_off = abs(normalize_deg(direction_deg(state[AWM_BX] - ax, state[AWM_BY] - ay)
                                    - cone_dir))
        if bel_d <= VISIBLE_DISTANCE or bel_off < half:
            state[AWM_MISSES] += 1.0
            if state[AWM_MISSES] >= GHOST_SEES:
                state[AWM_LOST] = 1.0
    state[AWM_BX] += state[AWM_BVX]
    state[AWM_BY] += state[AWM_BVY]
    state[AWM_BVX] *= BALL_DECAY_BELIEF
    state[AWM_BVY] *= BALL_DECAY_BELIEF
    return False


@kernel
def update_attacker_belief(state, cycle):
    """One cycle of the attacker's perception of the ball (the Agent2D NPC: synch_see,
    View_Tactical, the neck on the believed ball): seen within 3 m or in the cone, quantised;
    a believed ball that should be in view and is not there twice is forgotten, and the
    attacker searches (rcsc/player/world_model.cpp ghost check; SamplePlayer::doPreprocess
    searches once the ball is lost); otherwise the belief is predicted."""
    width = int(state[AWM_VIEW])
    see = cycle % SYNCH_INTERVAL[width] == 0
    attacker_sees_ball(state, see, attacker_cone_direction(state), 0.5 * SYNCH_CONE[width])
    state[AWM_VIEW] = attacker_view_width(state)


@kernel
def attacker_believed_state(state, out):
    """``state`` with the ball where the attacker believes it is."""
    copy_state(state, out)
    out[BX], out[BY] = state[AWM_BX], state[AWM_BY]
    out[BVX], out[BVY] = state[AWM_BVX], state[AWM_BVY]


# --- librcsc's kickable-opponent effect -----------------------------------------------------


@kernel
def believes_opponent_kickable(sx, sy, ox, oy, opponent_count, bx, by, ball_count, tackling):
    """librcsc ``check_player_kickable`` for a player at (sx, sy) whose world model holds one
    opponent at (ox, oy) and the ball at (bx, by), with their position counts: the opponent
    kicks the ball, in that belief, when it is within its kickable area plus 2 % of each
    object's distance from the player (at most 0.25 m each); a tackling opponent or one seen
    more than a cycle before the ball is passed over (world_model.cpp:116-148, :3567-3572)."""
    if tackling or opponent_count > ball_count + 1.0:
        return False
    gap = norm(ox - bx, oy - by)
    if gap >= KICKABLE_AREA + 2.0 * KICKABLE_ERROR_MAX:
        return False  # beyond any margin: the two distances are not needed
    margin = min(KICKABLE_ERROR_MAX, KICKABLE_ERROR_RATE * norm(bx - sx, by - sy)) + \
        min(KICKABLE_ERROR_MAX, KICKABLE_ERROR_RATE * norm(ox - sx, oy - sy))
    return gap < KICKABLE_AREA + margin


@kernel
def believes_self_kickable(sx, sy, bx, by, ball_count):
    """librcsc ``SelfObject::isKickable`` from the believed ball: within the kickable area
    less 0.055 m for a ball seen this cycle, 0.155 m otherwise (self_object.cpp:992-1001)."""
    buffer = KICKABLE_BUFFER_SEEN if ball_count <= 0.0 else KICKABLE_BUFFER_UNSEEN
    return norm(bx - sx, by - sy) <= KICKABLE_AREA - buffer


@kernel
def believes_opponent_controls(sx, sy, bx, by, ball_count, ox, oy, opponent_count, tackling):
    """The condition of the kickable-opponent effect in one player's belief: it cannot kick the
    ball itself and the opponent can (world_model.cpp:1727-1728)."""
    if believes_self_kickable(sx, sy, bx, by, ball_count):
        return False
    return believes_opponent_kickable(sx, sy, ox, oy, opponent_count, bx, by, ball_count,
                                      tackling)


@kernel
def keeper_opponent_control(state):
    """The keeper's believed ball stops while it believes the attacker can kick it and cannot
    itself: ``WorldModel::updateJustBeforeDecision`` sets the ball's velocity to zero then
    (``BallObject::setOpponentControlEffect``, world_model.cpp:1724-1733, ball_object.cpp:
    447-458), before the interception table is built, and the zero is what the belief is
    predicted with until the ball is seen with a velocity again. Nothing while the ball is
    lost (its position is invalid: ``updatePlayerStateCache`` returns early, :3449-3453)."""
    if state[WM_LOST] > 0.0:
        return
    k = KEEPER
    if believes_opponent_controls(state[k + PX], state[k + PY], state[WM_BX], state[WM_BY],
                                  state[WM_BALL_COUNT], state[WM_AX], state[WM_AY],
                                  state[WM_ATT_COUNT], state[ATTACKER + FROZEN] > 0.0):
        state[WM_BVX] = 0.0
        state[WM_BVY] = 0.0


@kernel
def attacker_opponent_control(state, librcsc):
    """The same effect in the attacker's world model: its believed ball stops while it believes
    the keeper can kick it and cannot itself. Its belief of the keeper is the true state
    (position count 0), or with ``librcsc`` its modelled belief (``AK_*``, while it holds one)."""
    if state[AWM_LOST] > 0.0:
        return
    if librcsc:
        if state[AK_KNOWN] <= 0.0:
            return
        ox, oy, o_count = state[AK_X], state[AK_Y], state[AK_POS_COUNT]
    else:
        ox, oy, o_count = state[KEEPER + PX], state[KEEPER + PY], 0.0
    a = ATTACKER
    if believes_opponent_controls(state[a + PX], state[a + PY], state[AWM_BX], state[AWM_BY],
                                  state[AV_BALL_COUNT], ox, oy, o_count,
                                  state[KEEPER + FROZEN] > 0.0):
        state[AWM_BVX] = 0.0
        state[AWM_BVY] = 0.0
