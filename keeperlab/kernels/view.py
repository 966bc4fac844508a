"""The keeper's view width: HFO's ``View_Tactical`` after each decision, and librcsc's see
synchronisation, which decides when a change of width is allowed (``TrialRules.perception``
"world" and "librcsc"; the attacker's view is :mod:`.attacker_view`'s).

- **The request** (HFO src/view_tactical.cpp:87-199, ``doDefault``): WIDE while the ball is
  lost. Otherwise, from the believed ball's inertia point after the first reach cycle (the
  keeper's or the attacker's, librcsc's interception table) and the keeper's next position: a
  goalie that cannot kick the ball, with that point more than 10 m away, outside its penalty
  area or more than 20 m from its goal, widens its view for a ball beyond its neck's reach:
  WIDE when the next ball is more than maxneckang + half the NORMAL width - 3 deg off its next
  body, NORMAL when more than maxneckang + half the NARROW width - 3 deg. Then WIDE beyond
  40 m, NORMAL beyond 20 m, WIDE beyond 10 m with the next ball more than 120 deg off the
  next body; else ``View_Synch``: NARROW for a ``synch_see`` player; for HFO's agent NORMAL
  after a see at 0 ms into the cycle, NARROW after one at 22.5 or 50 ms
  (rcsc/action/view_synch.cpp:45-87).
- **When it is granted** (``PlayerAgent::doChangeView``, player_agent.cpp:3253-3287): only in
  a cycle with a see (``SeeState::canChangeViewTo``, see_state.cpp:354-395); for HFO's agent
  NARROW not after a see at 0 ms and NORMAL not after one at 22.5 ms, which would move the
  next see past the decision (see_state.cpp:56-119: the next see comes one period later,
  :func:`.world_model.see_period`). So the agent's sees arrive every cycle while it asks for
  NARROW, its view NORMAL one cycle in three (the real keeper's recorded widths cycle 90,
  45, 45 degrees).

The queued next position and body are this cycle's command's expected effect without noise
(``ActionEffector::queuedNextSelfPos`` / ``queuedNextSelfBody``). Global frame, metres.
"""


from ..constants import (
    DASH_ANGLE_STEP,
    DASH_POWER_RATE,
    INERTIA_MOMENT,
    PENALTY_AREA_X,
    PITCH_HALF_LENGTH,
    PLAYER_ACCEL_MAX,
)
from . import commands as cmd
from .geometry import direction_deg, norm, normalize_deg, unit_deg
from .intercept import ball_travel_factor
from .intercept_table import opponent_reach, self_reach
from .jit import kernel
from .physics import dash_direction_rate
from .state import (
    BODY,
    BVX,
    BVY,
    BX,
    BY,
    EFFORT,
    KEEPER,
    PVX,
    PVY,
    PX,
    PY,
    WM_BALL_COUNT,
    WM_LOST,
    WM_NEXT_SEE,
    WM_SAW,
    WM_SEE_MS,
    WM_VIEW,
)
from .world_model import (
    AGENT_CONE,
    NARROW,
    NECK_RANGE,
    NORMAL,
    NORMAL_DISTANCE,
    SYNCH_CONE,
    WIDE,
    WIDE_BEHIND_ANGLE,
    WIDE_BEHIND_DISTANCE,
    WIDE_DISTANCE,
    believes_self_kickable,
    see_period,
)

GOALIE_VIEW_DISTANCE = 10.0  # m, View_Tactical's goalie branch (view_tactical.cpp:109-115)
GOALIE_VIEW_GOAL_DISTANCE = 20.0  # m
VIEW_ANGLE_MARGIN = 3.0  # deg
SYNCHED_SEE_MS = 0.0  # SeeState::TIME_0_00
HALF_SEE_MS = 50.0  # SeeState::TIME_50_0 (librcsc's TIME_22_5 is 50 + 75 - 100 = 25 ms here)


@kernel
def queued_next_self(state, command):
    """The keeper's next position and body after ``command`` (no noise): inertia plus a
    dash's acceleration (capped at player_accel_max), a turn's moment over its inertia."""
    k = KEEPER
    x = state[k + PX] + state[k + PVX]
    y = state[k + PY] + state[k + PVY]
    body = state[k + BODY]
    if command[0] == cmd.DASH:
        power, direction = command[1], command[2]
        direction = DASH_ANGLE_STEP * round(normalize_deg(direction) / DASH_ANGLE_STEP)
        accel = min(PLAYER_ACCEL_MAX, abs(state[k + EFFORT] * power * dash_direction_rate(direction)
                                          * DASH_POWER_RATE))
        ux, uy = unit_deg(body + direction + (180.0 if power < 0.0 else 0.0))
        x += accel * ux
        y += accel * uy
    elif command[0] == cmd.TURN:
        body += command[1] / (1.0 + INERTIA_MOMENT * norm(state[k + PVX], state[k + PVY]))
    return x, y, normalize_deg(body)


@kernel
def tactical_view(seen, command, synch, see_ms, table):
    """``View_Tactical::doDefault`` for the keeper on its believed state ``seen`` after its
    body ``command``, the reach cycles from the decision's interception table ``table``:
    the width it asks for (NARROW, NORMAL, WIDE)."""
    if seen[WM_LOST] > 0.0:
        return WIDE
    reach = min(self_reach(seen, table), opponent_reach(seen, table))
    f = ball_travel_factor(reach)
    px, py = seen[BX] + seen[BVX] * f, seen[BY] + seen[BVY] * f
    sx, sy, body = queued_next_self(seen, command)
    ball_dist = norm(px - sx, py - sy)
    ball_angle = abs(normalize_deg(direction_deg(seen[BX] + seen[BVX] - sx,
                                                 seen[BY] + seen[BVY] - sy) - body))
    k = KEEPER
    if not believes_self_kickable(seen[k + PX], seen[k + PY], seen[BX], seen[BY],
                                  seen[WM_BALL_COUNT]):
        if (ball_dist > GOALIE_VIEW_DISTANCE or px < PENALTY_AREA_X
                or norm(px - PITCH_HALF_LENGTH, py) > GOALIE_VIEW_GOAL_DISTANCE):
            cones = SYNCH_CONE if synch else AGENT_CONE
            beyond = ball_angle - NECK_RANGE
            if beyond > 0.5 * cones[NORMAL] - VIEW_ANGLE_MARGIN:
                return WIDE
            if beyond > 0.5 * cones[NARROW] - VIEW_ANGLE_MARGIN:
                return NORMAL
    if ball_dist > WIDE_DISTANCE:
        return WIDE
    if ball_dist > NORMAL_DISTANCE:
        return NORMAL
    if ball_dist > WIDE_BEHIND_DISTANCE and ball_angle > WIDE_BEHIND_ANGLE:
        return WIDE
    if synch:
        return NARROW
    return NORMAL if see_ms == SYNCHED_SEE_MS else NARROW


@kernel
def may_change_view(width, synch, see_ms):
    """``SeeState::canChangeViewTo`` in a cycle with a see: always for a ``synch_see`` player;
    for HFO's agent NARROW not after a see at 0 ms, NORMAL not after one at 22.5 ms."""
    if synch or width == WIDE:
        return True
    if width == NARROW:
        return see_ms != SYNCHED_SEE_MS
    return see_ms == SYNCHED_SEE_MS or see_ms == HALF_SEE_MS


@kernel
def choose_view(state, seen, command, synch, table):
    """After the keeper's decision, which read the interception table ``table`` on ``seen``:
    the width View_Tactical asks for, granted in a cycle with a see as librcsc allows, and
    the next see rescheduled one period of the new width after this cycle's see."""
    if state[WM_SAW] <= 0.0:
        return
    see_ms = state[WM_SEE_MS]
    width = tactical_view(seen, command, synch, see_ms, table)
    if width != int(state[WM_VIEW]) and may_change_view(width, synch, see_ms):
        state[WM_VIEW] = width
        state[WM_NEXT_SEE] = see_ms + see_period(width, synch)
