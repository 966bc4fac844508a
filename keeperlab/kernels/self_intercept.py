"""How a player intercepts a moving ball: librcsc's ``SelfInterceptV13`` (the candidate ways
to reach the ball, rcsc/player/self_intercept_v13.cpp) and ``Body_Intercept2009`` (which one
to take, and the command it gives, rcsc/action/body_intercept2009.cpp); model §3.1, §4.5.

Candidates are found cycle by cycle along the ball's path (no kicks, no noise) for up to
``MAX_CYCLE`` cycles, each a row of ``out``: the cycle, the turns and dashes, the dash power
(negative: a back dash), the ball's position then, and how far the player ends up from it.

- **one cycle**: the ball comes within reach without a dash (control - 0.15 - 5 % of the
  ball's speed, and a kick could stop it), or with one dash in one of the eight 45-degree
  directions, forward or back, as ``predictOneDash`` chooses it (:func:`_one_dash`);
- **more cycles**: the turns needed to face the ball's position then (within max(12.5 deg,
  asin(control - 0.25 / distance)), each turn at most 162 / (1 + 5 v) deg, the noise taken
  off), then full-power dashes; a success ends within control - 0.15 of the ball (cycles
  2-5, with control - 0.4 preferred) or control - 0.2 less the noise terms, at most 0.225
  (later); or runs past it: in cycles 2-5 within reach of the dash line, later past the ball's
  point along the dash line whatever the lateral offset (librcsc leaves it out: the turn
  margin is meant to keep it small). A back dash is tried when the ball is 100 deg or more off the
  body, for a goalie after the opponent's kick up to 15 cycles and within 21 m of its goal,
  for others up to 5 cycles;
- if nothing is found, the ball's rest point.

The control area is the kickable area, or for a goalie with the ball in its penalty area the
catchable reach (the last kick is always the attacker's in 1v1). Dashes keep stamina above
the recovery threshold (save recovery). Global frame; the goalie's own-frame rules are
written with ``toward_goal``: the defended goal is at x = +52.5 for the keeper.
"""

import math

import numpy as np

from ..constants import (
    BALL_DECAY,
    BALL_RAND,
    BALL_SIZE,
    BALL_SPEED_MAX,
    CATCHABLE_REACH,
    DASH_ANGLE_STEP,
    DASH_POWER_RATE,
    INERTIA_MOMENT,
    KICKABLE_AREA,
    KICKABLE_MARGIN,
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
    PLAYER_SPEED_MAX,
    RECOVER_DEC_THR,
    STAMINA_MAX,
)
from . import commands as cmd
from .geometry import direction_deg, norm, normalize_deg, unit_deg
from .intercept import (
    DASH_TABLE,
    ball_decay_power_of,
    ball_rest_position,
    ball_travel_factor,
    cycles_to_reach_distance,
    player_decay_power,
    player_decay_power_of,
    player_travel_factor,
)
from .jit import kernel
from .physics import dash_direction_rate, kick_rate_at
from .skills import (
    GO_TO_CYCLES,
    GO_TO_DIR_THRESHOLD,
    go_to_point,
    set_command,
    turn_moment_for,
    turn_to_point,
)
from .state import BODY, BVX, BVY, BX, BY, EFFORT, PVX, PVY, PX, PY, STAMINA

MAX_CYCLE = 30  # InterceptTable MAX_CYCLE
OPPONENT_RATE = 0.7  # Body_Intercept2009 leaves out candidates from 0.7 x opp_min on
NO_OPPONENT = 1000  # an opponent's reach beyond any search: self_intercept searches in full
CONTROL_BUFFER = 0.15  # m, control_area_buf
SHORT_STEPS = 5  # MAX_SHORT_STEP
MIN_TURN_THRESHOLD = 12.5  # deg, MIN_TURN_THR
# cos(12.5 deg) and a margin far above the rounding of the angles (1e-9 in the cosine, about
# 3e-7 deg): a direction whose cosine to the body exceeds it is within MIN_TURN_THRESHOLD
FACING_COS = math.cos(math.radians(MIN_TURN_THRESHOLD)) + 1e-9
# sin(12.5 deg) less a relative 1e-12, far above the rounding of asin and degrees (about 1e-15):
# a turn margin ratio at most this has its arc sine below MIN_TURN_THRESHOLD
TURN_MARGIN_SIN = math.sin(math.radians(MIN_TURN_THRESHOLD)) * (1.0 - 1e-12)
BACK_DASH_ANGLE = 100.0  # deg, BACK_DASH_THR_ANGLE
GOALIE_BACK_DASH_CYCLES = 15
GOALIE_BACK_DASH_GOAL_DISTANCE = 21.0  # m
BACK_DASH_CYCLES = 5
SEARCH_AFTER_FIRST = 10  # long steps stop 10 cycles after the first solution
STAMINA_SAFETY = RECOVER_DEC_THR * STAMINA_MAX + 1.0  # 2401
TURN_MOMENT = MAX_MOMENT * (1.0 - PLAYER_RAND)  # 162 deg, the noise taken off
RUN_OVER_NOISE_RATE = 1.0 - PLAYER_RAND * 0.01  # PLAYER_NOISE_RATE (self_intercept_v13.cpp:2216)
RUN_OVER_MARGIN = 0.1  # m (self_intercept_v13.cpp:2403)

# candidate rows
I_CYCLE, I_TURNS, I_DASHES, I_POWER, I_DIR, I_BX, I_BY, I_GAP, I_SX, I_SY, I_FINAL = range(11)
N_FIELDS = 11
MAX_CANDIDATES = 2 * MAX_CYCLE + 20
# the one-dash step (predictOneDash, self_intercept_v13.cpp:310-862)
ONE_DASH_CONTROL_MARGIN = 0.075  # m inside the control area (predictOneDashAdjust)
ONE_DASH_STOP_MARGIN = 1.1  # predictNoDash: the kick must beat the ball's speed by 10 %
TRAP_FORWARD = PLAYER_SIZE + 0.5 * KICKABLE_MARGIN + BALL_SIZE  # 0.735 m, best_ctrl_dist_forward
TRAP_BACKWARD = PLAYER_SIZE + 0.3 * KICKABLE_MARGIN + BALL_SIZE  # 0.595 m, best_ctrl_dist_backward
_H = math.sqrt(0.5)
# (cos, sin) of the eight one-dash directions off the body, -180 to 135 deg
ONE_DASH_TURNS = ((-1.0, 0.0), (-_H, -_H), (0.0, -1.0), (_H, -_H), (1.0, 0.0), (_H, _H),
                  (0.0, 1.0), (-_H, _H))


@kernel
def control_radius(x, y, goalie):
    """The player's control radius for a ball at (x, y)."""
    if goalie and x > PENALTY_AREA_X and abs(y) < PENALTY_AREA_HALF_WIDTH:
        return CATCHABLE_REACH
    return KICKABLE_AREA


@kernel
def _row(out, n, cycle, turns, dashes, power, direction, bx, by, gap, sx, sy, final=False):
    out[n, I_FINAL] = 1.0 if final else 0.0
    out[n, I_CYCLE] = cycle
    out[n, I_TURNS] = turns
    out[n, I_DASHES] = dashes
    out[n, I_POWER] = power
    out[n, I_DIR] = direction
    out[n, I_BX] = bx
    out[n, I_BY] = by
    out[n, I_GAP] = gap
    out[n, I_SX] = sx
    out[n, I_SY] = sy
    return n + 1


@kernel
def _dash_cost(power):
    """The stamina a dash of ``power`` takes (a back dash twice its power)."""
    return power if power > 0.0 else -2.0 * power


@kernel
def _turns_needed(angle, speed, margin):
    """Turns (at 162 / (1 + 5 v) each, v decaying) to bring an angle error within
    ``margin``; and the speed left."""
    turns = 0
    while angle > margin and turns < 10:
        angle -= TURN_MOMENT / (1.0 + INERTIA_MOMENT * speed)
        speed *= PLAYER_DECAY
        turns += 1
    return turns, speed


@kernel
def _after_dashes(x, y, vx, vy, stamina, effort, turns, dashes, ux, uy, power):
    """The position of a player at (x, y) moving at (vx, vy) with ``stamina`` and ``effort``
    after ``turns`` cycles of coasting and ``dashes`` dashes of ``power`` along the body's unit
    vector (ux, uy) (negative power dashes backward). Powers are cut to keep stamina above the
    recovery threshold. With stamina to spare the dashes are the dash table's (closed form:
    full power never reaches the speed cap). (Scalars, not the state: an array argument costs
    each call two atomic reference counts.)"""
    cost = _dash_cost(power)
    if stamina - STAMINA_SAFETY >= cost * dashes and abs(power) >= MAX_POWER:
        coast = player_travel_factor(turns)
        slowed = player_decay_power(turns)
        f = coast + slowed * player_travel_factor(dashes)
        run = DASH_TABLE[dashes] * effort * (1.0 if power > 0.0 else -1.0)
        return x + vx * f + run * ux, y + vy * f + run * uy
    for _ in range(turns):
        x += vx
        y += vy
        vx *= PLAYER_DECAY
        vy *= PLAYER_DECAY
    for _ in range(dashes):
        available = max(0.0, stamina - STAMINA_SAFETY)
        used = min(cost, available)
        signed = used if power > 0.0 else -0.5 * used
        accel = signed * DASH_POWER_RATE * effort
        vx += accel * ux
        vy += accel * uy
        speed = norm(vx, vy)
        if speed > PLAYER_SPEED_MAX:
            vx *= PLAYER_SPEED_MAX / speed
            vy *= PLAYER_SPEED_MAX / speed
        x += vx
        y += vy
        vx *= PLAYER_DECAY
        vy *= PLAYER_DECAY
        stamina -= used
    return x, y


@kernel
def _can_stop(state, bx, by, mx, my, body, gap):
    """``predictNoDash``'s kick check (self_intercept_v13.cpp:262-280): a player that is not a
    goalie must be able to stop the ball it lets come to it."""
    if gap <= PLAYER_SIZE + BALL_SIZE:
        return True
    rate = kick_rate_at(gap, normalize_deg(direction_deg(bx - mx, by - my) - body))
    speed = norm(state[BVX], state[BVY]) * BALL_DECAY
    return MAX_POWER * rate > speed * BALL_DECAY * ONE_DASH_STOP_MARGIN


@kernel
def _capped_accel(vx, vy, ax, ay):
    """``PlayerType::normalizeAccel`` (player_type.cpp:743-760): a dash acceleration cut so
    that the new velocity stays within player_speed_max."""
    if (vx + ax) ** 2 + (vy + ay) ** 2 <= PLAYER_SPEED_MAX**2 + 0.0001:
        return ax, ay
    length = norm(ax, ay)
    ux, uy = ax / length, ay / length
    along = vx * ux + vy * uy
    across = -vx * uy + vy * ux
    x = math.sqrt(PLAYER_SPEED_MAX**2 - across * across) - along
    return ux * x, uy * x


@kernel
def _segment_distance(ax, bx, px, py):
    """Distance from (px, py) to the segment from (ax, 0) to (bx, 0)."""
    lo, hi = min(ax, bx), max(ax, bx)
    x = min(max(px, lo), hi)
    return norm(px - x, py)


@kernel
def _trap_power(rel_x, rel_y, global_angle, effort, body, forward_x, back_x):
    """``getOneStepDashPower`` (self_intercept_v13.cpp:706-862): the least power, over six
    accelerations from the one leaving the ball 0.735 m ahead to the one leaving it 0.595 m
    behind, that one dash can give; else the front or the back one, the front first for a
    player facing the opponent's half (|body| < 45), else the nearer. Its dash rate is taken
    at the *global* dash angle (``dashDirRate(dash_angle.degree())``, as the source has it), so a
    player facing its own goal asks for up to 1 / 0.6 of the power it needs (the server cuts
    the command at 100). -1000 when none."""
    angle = DASH_ANGLE_STEP * np.rint(normalize_deg(global_angle) / DASH_ANGLE_STEP)
    rate = DASH_POWER_RATE * effort * dash_direction_rate(angle)
    if abs(rel_y) > TRAP_FORWARD:
        return rel_x / rate
    front = rel_x - math.sqrt(TRAP_FORWARD**2 - rel_y**2)
    # past 0.595 m sideways the source's square root of a negative is NaN: no trap behind
    behind_ok = abs(rel_y) <= TRAP_BACKWARD
    back = rel_x + math.sqrt(TRAP_BACKWARD**2 - rel_y**2) if behind_ok else 0.0
    if behind_ok:
        best = 10000.0
        step = (back - front) / 5.0
        accel = front
        while accel < back + 0.01:
            if (accel >= 0.0 and forward_x > accel) or (accel < 0.0 and back_x < accel):
                power = accel / rate
                if abs(power) < abs(best):
                    best = power
            accel += step
            if step <= 0.0:
                break
        if best < 1000.0:
            return best
    first, second = front, back
    if behind_ok:
        if abs(normalize_deg(body)) < 45.0:
            if back > front:
                first, second = back, front
        elif abs(back) < abs(front):
            first, second = back, front
    for i in range(2 if behind_ok else 1):
        x = first if i == 0 else second
        if x >= 0.0 and forward_x > x:
            return x / rate
        if x < 0.0 and back_x < x:
            return x / rate
    return -1000.0


@kernel
def _one_dash(state, p, control, bx, by, out, n):
    """``predictOneDash`` with ``predictOneDashAdjust`` (self_intercept_v13.cpp:310-704): in each
    of the eight 45-degree dash directions (from -180), with the forward and back
    accelerations that keep stamina above the recovery threshold (and at full power when
    those fail), the dash that brings the ball (its next position) within control - 0.075:
    the ball beside the dash line within one dash's reach by :func:`_trap_power`, else the
    full acceleration that reaches it, else the one that matches it along the line. Of those,
    while both leave the ball within max(control - 0.2 - ball noise, 0.665 m) the one saving
    more stamina, else the one ending nearer the ball (the first in order on a tie). Appends
    the candidate row and returns the new count."""
    px, py = state[p + PX], state[p + PY]
    vx, vy = state[p + PVX], state[p + PVY]
    body = state[p + BODY]
    effort = state[p + EFFORT]
    stamina = state[p + STAMINA]
    mx, my = px + vx, py + vy
    control_buf = control - ONE_DASH_CONTROL_MARGIN
    found = False
    best_power = best_dir = best_dist = best_stamina = best_x = best_y = 0.0
    safety = max(control - 0.2 - norm(state[BVX], state[BVY]) * BALL_RAND,
                 PLAYER_SIZE + BALL_SIZE + 0.4 * KICKABLE_MARGIN)
    cb, sb = unit_deg(body)
    for k in range(8):
        # a direction whose line passes the ball farther than any power can reach is left
        # out on the body's unit vector turned by k x 45 deg, which differs from the exact
        # one by rounding only (far below the 1e-9 m kept as a margin)
        rc, rs = ONE_DASH_TURNS[k]
        if abs(-(bx - mx) * (cb * rs + sb * rc) + (by - my) * (cb * rc - sb * rs)) > \
                control_buf + 1e-9:
            continue
        direction = -180.0 + DASH_ANGLE_STEP * k
        angle = body + direction
        rate = DASH_POWER_RATE * effort * dash_direction_rate(direction)
        ux, uy = unit_deg(angle)
        rel_x = (bx - mx) * ux + (by - my) * uy
        rel_y = -(bx - mx) * uy + (by - my) * ux
        if abs(rel_y) > control_buf:
            continue  # too far off this dash line for any power (both attempts below skip it)
        forward = min(max(stamina - STAMINA_SAFETY, 0.0), MAX_POWER)
        back = min(max((stamina - STAMINA_SAFETY) * -0.5, -MAX_POWER), 0.0)
        power = -1000.0
        for attempt in range(2):
            if attempt == 1:
                if abs(forward - MAX_POWER) < 1.0 and abs(back + MAX_POWER) < 1.0:
                    break
                forward, back = MAX_POWER, -MAX_POWER
            fx, fy = _capped_accel(vx, vy, forward * rate * ux, forward * rate * uy)
            gx, gy = _capped_accel(vx, vy, back * rate * ux, back * rate * uy)
            forward_x = fx * ux + fy * uy
            back_x = gx * ux + gy * uy
            if _segment_distance(forward_x, back_x, rel_x, rel_y) > control_buf:
                continue
            if back_x < rel_x < forward_x:
                power = _trap_power(rel_x, rel_y, angle, effort, body, forward_x, back_x)
            if power < -999.0 and forward_x < rel_x and \
                    norm(rel_x - forward_x, rel_y) < control_buf:
                power = forward_x / rate
            if power < -999.0 and rel_x < back_x and norm(rel_x - back_x, rel_y) < control_buf:
                power = back_x / rate
            if power < -999.0 and back_x < rel_x < forward_x:
                power = rel_x / rate
            if power >= -999.0:
                break
        if power < -999.0:
            continue
        sx = mx + power * rate * ux
        sy = my + power * rate * uy
        dist = norm(sx - bx, sy - by)
        left = stamina - _dash_cost(power)
        if not found:
            better = True
        elif best_dist < safety and dist < safety:
            better = best_stamina < left
        else:
            better = best_dist > dist or (abs(best_dist - dist) < 0.001 and best_stamina < left)
        if better:
            found = True
            best_power, best_dir, best_dist, best_stamina = power, direction, dist, left
            best_x, best_y = sx, sy
    if found:
        n = _row(out, n, 1, 0, 1, best_power, best_dir, bx, by, best_dist, best_x, best_y)
    return n


@kernel
def unused_from(cycle, goalie, opp_min):
    """Whether :func:`best_intercept`, given the opponent's reach ``opp_min``, takes no
    candidate of ``cycle`` or later but the first: it leaves out every candidate from
    0.7 x opp_min on, except, for a goalie, those it may take in its box (before
    opp_min - 1) or aggressively (before opp_min - 5)."""
    if cycle < opp_min * OPPONENT_RATE:
        return False
    return not goalie or cycle >= opp_min - 1


@kernel
def self_intercept(state, p, goalie, toward_goal, out, first_only=False, opp_min=NO_OPPONENT):
    """The candidates (rows of ``out``) of player block ``p``; returns how many, ordered by
    cycle then turns. ``toward_goal`` is the defended goal's x (+52.5 for the keeper) for the
    goalie's back-dash rule. With ``first_only`` the search stops at the first candidate
    (all the reach cycle needs); given the opponent's reach ``opp_min`` it stops, once it
    has a candidate, at the first cycle whose candidates Body_Intercept2009 would not take
    (:func:`unused_from`): the rows it leaves out are never read."""
    n = 0
    px, py = state[p + PX], state[p + PY]
    pvx, pvy = state[p + PVX], state[p + PVY]
    body = state[p + BODY]
    ball_speed = norm(state[BVX], state[BVY])
    # one cycle
    bx = state[BX] + state[BVX]
    by = state[BY] + state[BVY]
    mx, my = px + pvx, py + pvy
    control = control_radius(bx, by, goalie)
    gap = norm(bx - mx, by - my)
    if norm(state[BX] - px, state[BY] - py) <= BALL_SPEED_MAX + PLAYER_REAL_SPEED_MAX + control:
        if gap <= control - CONTROL_BUFFER - BALL_RAND * ball_speed and \
                (control > KICKABLE_AREA or _can_stop(state, bx, by, mx, my, body, gap)):
            n = _row(out, n, 1, 1, 0, 0.0, 0.0, bx, by, gap, mx, my)
        else:
            n = _one_dash(state, p, control, bx, by, out, n)
    if first_only and n > 0:
        return n
    return _more_cycles(state, p, goalie, toward_goal, out, n, 2, 0, first_only, opp_min)


@kernel
def resume_intercept(state, p, goalie, toward_goal, out, n, opp_min):
    """Go on with a ``first_only`` search whose ``n`` rows are in ``out``: the rows, and the
    count, of the search :func:`self_intercept` makes without ``first_only``."""
    if out[n - 1, I_FINAL] > 0.0:
        return n  # nothing within reach: the whole search ends the same way
    last = int(out[n - 1, I_CYCLE])
    if last == 1:  # found in the one-cycle step: the cycles from 2 are still to search
        return _more_cycles(state, p, goalie, toward_goal, out, n, 2, 0, False, opp_min)
    return _more_cycles(state, p, goalie, toward_goal, out, n, last + 1, last, False, opp_min)


# m: how much farther than its reach a bound must put the ball to pass a cycle over; far
# above the rounding of the ball's path and of the distance (about 1e-13 m on the pitch)
REACH_BOUND_MARGIN = 1e-6


@kernel
def first_within_reach(state, px, py, start, goalie):
    """The first cycle from ``start`` (at most ``MAX_CYCLE`` + 1) whose ball may lie within
    the player's reach: the control radius plus a full-speed run of one metre a cycle from
    (px, py), the test by which :func:`_more_cycles` passes a cycle over. Every earlier
    cycle's ball is farther by ``REACH_BOUND_MARGIN`` at least, by the ball line's
    geometry: its distance is the hypotenuse of the lateral distance from the line and the
    distance along it, against the largest control radius. Squares, no square root."""
    control = max(CATCHABLE_REACH, KICKABLE_AREA) if goalie else KICKABLE_AREA
    bvx, bvy = state[BVX], state[BVY]
    speed = norm(bvx, bvy)
    ux, uy = (bvx / speed, bvy / speed) if speed > 0.0 else (1.0, 0.0)
    dx, dy = state[BX] - px, state[BY] - py
    lateral = -dx * uy + dy * ux
    lateral2 = lateral * lateral
    along0 = dx * ux + dy * uy
    for cycle in range(start, MAX_CYCLE + 1):
        along = along0 + speed * ball_travel_factor(cycle)
        reach = control + cycle * PLAYER_REAL_SPEED_MAX + REACH_BOUND_MARGIN
        if lateral2 + along * along <= reach * reach:
            return cycle
    return MAX_CYCLE + 1


@kernel(inline=True)
def turn_margin(control, d):
    """``predictTurnCycle``'s turn margin for a ball point ``d`` m away
    (self_intercept_v13.cpp:2049-2061): max(12.5 deg, asin(max(0.5, control - 0.25) / d)),
    the ratio capped at 1 (the search asks only for points beyond control - 0.15, where the
    source's 180 deg for a point within the buffer cannot arise). The arc sine is taken
    only where it may exceed 12.5 deg, beyond :data:`TURN_MARGIN_SIN`: below it the max is
    12.5 whatever the arc sine's rounding."""
    ratio = min(1.0, max(0.5, control - 0.25) / max(d, 1e-9))
    if ratio <= TURN_MARGIN_SIN:
        return MIN_TURN_THRESHOLD
    return max(MIN_TURN_THRESHOLD, math.degrees(math.asin(ratio)))


@kernel
def _more_cycles(state, p, goalie, toward_goal, out, n, start, first, first_only, opp_min):
    """:func:`self_intercept`'s search from cycle ``start`` on, ``n`` rows found so far and
    ``first`` the cycle of the first found after the one-cycle step (0: none yet); then the
    ball's rest point if nothing was found. Returns the row count."""
    px, py = state[p + PX], state[p + PY]
    pvx, pvy = state[p + PVX], state[p + PVY]
    body = state[p + BODY]
    speed = norm(pvx, pvy)
    body_x, body_y = unit_deg(body)  # the dash direction of candidates that do not turn
    # the cycles before the first the player may reach are passed over at once: each would
    # be too far (below), and the loop's stops are each for good once met (a later cycle,
    # an opponent's reach, the ball, which starts within the pitch's 5 m margin, beyond it)
    if abs(state[BX]) <= PITCH_HALF_LENGTH + 5.0 and abs(state[BY]) <= PITCH_HALF_WIDTH + 5.0:
        start = first_within_reach(state, px, py, start, goalie)
    for cycle in range(start, MAX_CYCLE + 1):
        if first > 0 and cycle > first + SEARCH_AFTER_FIRST:
            break
        if n > 0 and unused_from(cycle, goalie, opp_min):
            break
        f = ball_travel_factor(cycle)
        bx = state[BX] + state[BVX] * f
        by = state[BY] + state[BVY] * f
        if abs(bx) > PITCH_HALF_LENGTH + 5.0 or abs(by) > PITCH_HALF_WIDTH + 5.0:
            break
        control = control_radius(bx, by, goalie)
        if norm(bx - px, by - py) > control + cycle * PLAYER_REAL_SPEED_MAX:
            continue  # too far ever to reach (self_intercept_v13.cpp:922, 1854)
        pf = (1.0 - player_decay_power(cycle)) / (1.0 - PLAYER_DECAY)
        ix, iy = px + pvx * pf, py + pvy * pf
        d = norm(bx - ix, by - iy)
        long_step = cycle > SHORT_STEPS
        # canReachAfterDash's noise terms (self_intercept_v13.cpp:2230-2233, 2457-2471)
        ball_noise = norm(bx - state[BX], by - state[BY]) * BALL_RAND * 0.5
        if d <= control - CONTROL_BUFFER:
            n = _row(out, n, cycle, 0, 0, 0.0, 0.0, bx, by, d, ix, iy)
            first = first or cycle
            if first_only:
                return n
            continue
        if (bx - ix) * body_x + (by - iy) * body_y > d * FACING_COS:
            # the ball's point lies within 12.5 deg of the body by a margin no rounding
            # reaches: no turn and no back dash, the direction itself is not needed
            target = body
            error = 0.0
        else:
            target = direction_deg(bx - ix, by - iy)
            error = abs(normalize_deg(target - body))
        margin = MIN_TURN_THRESHOLD  # enough for a ball within it: no turn, no back dash
        if error > MIN_TURN_THRESHOLD:
            margin = turn_margin(control, d)
        # forward and back: the one needing fewer turns, else the one ending closer
        best_turns = -1
        best_gap = 0.0
        best_power = 0.0
        best_sx = 0.0
        best_sy = 0.0
        for side in range(2):  # not a loop over (False, True): numba made the search 15 % slower
            back = side == 1
            if back:
                if error < BACK_DASH_ANGLE:
                    continue
                if goalie:
                    if cycle >= GOALIE_BACK_DASH_CYCLES or \
                            norm(toward_goal - bx, by) > GOALIE_BACK_DASH_GOAL_DISTANCE:
                        continue
                elif cycle >= BACK_DASH_CYCLES:
                    continue
                angle = 180.0 - error
                power = -MAX_POWER
            else:
                angle = error
                power = MAX_POWER
            turns, _ = _turns_needed(angle, speed, margin)
            if turns >= cycle:
                continue
            # the body while dashing: as it is, or turned to face (back: turn its back to) it
            dash_body = body if turns == 0 else (target if not back else target + 180.0)
            hx, hy = (body_x, body_y) if turns == 0 else unit_deg(dash_body)
            sx, sy = _after_dashes(px, py, pvx, pvy, state[p + STAMINA], state[p + EFFORT],
                                   turns, cycle - turns, hx, hy, power)
            gap = norm(bx - sx, by - sy)
            ux, uy = (hx, hy) if not back else unit_deg(dash_body + 180.0)
            if long_step:
                # the long step's run-over test is along the dash line only: "it is not
                # necessary to consider about Y difference" (self_intercept_v13.cpp:2398-2403)
                travel = (sx - px) * ux + (sy - py) * uy
                ball_along = (bx - px) * ux + (by - py) * uy
                passed = travel * RUN_OVER_NOISE_RATE + RUN_OVER_MARGIN > ball_along + ball_noise
                player_noise = norm(sx - px, sy - py) * PLAYER_RAND * 0.5
                near = gap < max(control - 0.225, control - (0.2 + player_noise + ball_noise))
            else:
                along = (bx - sx) * ux + (by - sy) * uy
                across = abs(-(bx - sx) * uy + (by - sy) * ux)
                passed = along < 0.0 and across < control - CONTROL_BUFFER
                near = False
            if gap <= control - CONTROL_BUFFER or near or passed:
                if best_turns < 0 or turns < best_turns or (turns == best_turns and gap < best_gap):
                    best_turns, best_gap, best_power, best_sx, best_sy = turns, gap, power, sx, sy
        if best_turns >= 0:
            n = _row(out, n, cycle, best_turns, cycle - best_turns, best_power, 0.0, bx, by,
                     best_gap, best_sx, best_sy)
            first = first or cycle
            if first_only:
                return n
        if n >= MAX_CANDIDATES - 2:
            break
    if n == 0:
        rx, ry = ball_rest_position(state)
        d = norm(rx - px, ry - py)
        error = abs(normalize_deg(direction_deg(rx - px, ry - py) - body))
        turns, _ = _turns_needed(error, speed, MIN_TURN_THRESHOLD)
        dashes = cycles_to_reach_distance(d - control_radius(rx, ry, goalie))
        n = _row(out, n, max(MAX_CYCLE + 1, turns + dashes), turns, dashes, MAX_POWER, 0.0, rx,
                 ry, d, px, py, True)
    return n


# --- Body_Intercept2009 -----------------------------------------------------------------
GOALIE_BOX_X = 37.0  # m: x' < -37 in the goalie's own frame (the box shrunk by 1 m)
GOALIE_BOX_HALF_WIDTH = 19.16  # m
GOALIE_BEST_GAP = 0.5 * CATCHABLE_REACH  # m, 0.65
GOALIE_AGGRESSIVE_GAP = 0.5 * KICKABLE_AREA  # m, 0.5425
FACE_X = 50.5  # m: with no dash needed, face (50.5, 0.75 y) in the own frame
FINAL_POINT_TOLERANCE = 2.0  # m


@kernel
def in_kickable_area(state, p):
    """The ball within player block ``p``'s kickable area (the true distance)."""
    return norm(state[BX] - state[p + PX], state[BY] - state[p + PY]) <= KICKABLE_AREA


@kernel
def reach_from(state, p, out):
    """``InterceptTable::selfReachCycle`` from the candidate rows ``out`` of a search: 0 when
    the ball is kickable (``out`` is not read), else the first candidate's cycle."""
    if in_kickable_area(state, p):
        return 0
    return int(out[0, I_CYCLE])


@kernel
def self_reach_cycle(state, p, goalie, toward_goal):
    """``InterceptTable::selfReachCycle``: the first candidate's cycle (0 when kickable)."""
    out = np.empty((2, N_FIELDS))
    if not in_kickable_area(state, p):
        self_intercept(state, p, goalie, toward_goal, out, True)
    return reach_from(state, p, out)


@kernel
def best_intercept(state, p, goalie, toward_goal, opp_min, out, n):
    """``Body_Intercept2009::getBestIntercept`` (body_intercept2009.cpp:224-754): the row of
    ``out[:n]`` to take. ``toward_goal`` (+52.5 for the keeper, -52.5 for the attacker) turns
    the own-frame rules into the global frame: forward = away from it."""
    forward_sign = -1.0 if toward_goal > 0.0 else 1.0  # +x' in global terms
    aggressive = -1
    aggressive_score = -1.0e9
    goalie_best = -1
    goalie_score = -1.0e9
    noturn = -1
    forward = -1
    forward_score = -1.0e9
    nearest = -1
    nearest_d2 = 1.0e18
    for i in range(n):
        cycle = out[i, I_CYCLE]
        if out[i, I_FINAL] > 0.0:
            continue
        bx, by = out[i, I_BX], out[i, I_BY]
        if abs(bx) > PITCH_HALF_LENGTH - 1.0 or abs(by) > PITCH_HALF_WIDTH - 1.0:
            continue
        gap = out[i, I_GAP]
        no_turn = out[i, I_TURNS] == 0
        if goalie:
            in_box = forward_sign * bx < -GOALIE_BOX_X and abs(by) < GOALIE_BOX_HALF_WIDTH
            if in_box and cycle < opp_min - 1 and ((no_turn and gap < GOALIE_BEST_GAP) or gap < 0.01):
                score = (bx - toward_goal) ** 2 + by * by
                if score > goalie_score:
                    goalie_best, goalie_score = i, score
            if not in_box and cycle < opp_min - 5 and ((no_turn and gap < GOALIE_AGGRESSIVE_GAP)
                                                        or gap < 0.01):
                score = forward_sign * bx
                if score > aggressive_score:
                    aggressive, aggressive_score = i, score
        if cycle >= opp_min * OPPONENT_RATE:
            continue
        ball_vx = state[BVX] * ball_decay_power_of(cycle)
        ball_vy = state[BVY] * ball_decay_power_of(cycle)
        ball_speed = norm(ball_vx, ball_vy)
        if no_turn:
            if noturn < 0:
                noturn = i
        elif forward_sign * ball_vx > 0.1 and cycle <= opp_min - 5 and ball_speed > 0.6:
            score = 10000.0 - min(10000.0, (bx - forward_sign * 65.0) ** 2 + by * by)
            if score > forward_score:
                forward, forward_score = i, score
        else:
            pf = (1.0 - player_decay_power_of(cycle)) / (1.0 - PLAYER_DECAY)
            ix = state[p + PX] + state[p + PVX] * pf
            iy = state[p + PY] + state[p + PVY] * pf
            d2 = (bx - ix) ** 2 + (by - iy) ** 2
            if d2 < nearest_d2:
                nearest, nearest_d2 = i, d2
    if aggressive >= 0:
        return aggressive
    if goalie_best >= 0:
        return goalie_best
    if noturn >= 0 and forward >= 0:
        c = out[noturn, I_CYCLE]
        vx = state[BVX] * BALL_DECAY ** c
        speed = norm(vx, state[BVY] * BALL_DECAY ** c)
        if forward_sign * vx > 0.1 and (speed > 0.9 or c <= out[forward, I_CYCLE] + 2):
            return noturn
        return forward
    if forward >= 0:
        return forward
    fastest_x = forward_sign * out[0, I_BX]
    c0 = out[0, I_CYCLE]
    fastest_speed = norm(state[BVX], state[BVY]) * BALL_DECAY ** min(c0, 100.0)
    if (fastest_x > -33.0 or abs(out[0, I_BY]) > 20.0) and (c0 >= 10 or fastest_speed < 1.2):
        return 0
    if noturn >= 0 and nearest >= 0:
        if out[noturn, I_GAP] <= out[nearest, I_GAP]:
            return noturn
        c = out[nearest, I_CYCLE]
        speed = norm(state[BVX], state[BVY]) * BALL_DECAY ** c
        if c <= out[noturn, I_CYCLE] + 2 and speed < 0.7:
            return nearest
        return noturn
    if noturn >= 0:
        return noturn
    if nearest >= 0:
        return nearest
    return 0


@kernel
def intercept_command(state, p, goalie, toward_goal, opp_min, command):
    """``Body_Intercept2009::execute`` after its opponent check (body_intercept2009.cpp:
    60-180, 931-1116): to the ball's rest point when nothing is reachable; a turn to face
    forward when no dash is needed; the candidate's turn (its back toward the ball for a back
    dash); else its dash, with the exact power near a slow ball, or a look turn when a far
    interception needs almost no dash. Returns the reach cycle used."""
    out = np.empty((MAX_CANDIDATES, N_FIELDS))
    n = self_intercept(state, p, goalie, toward_goal, out, False, opp_min)
    return intercept_with(state, p, goalie, toward_goal, opp_min, out, n, command)


@kernel
def intercept_with(state, p, goalie, toward_goal, opp_min, out, n, command):
    """:func:`intercept_command` with the candidates ``out[:n]`` of :func:`self_intercept`
    already found (a caller that needed the reach cycle first searches once)."""
    i = best_intercept(state, p, goalie, toward_goal, opp_min, out, n)
    cycle = int(out[i, I_CYCLE])
    if out[i, I_FINAL] > 0.0:
        # Body_GoToPoint(final point, 2.0, max power) whatever it does (:77-91)
        go_to_point(state, p, out[i, I_BX], out[i, I_BY], FINAL_POINT_TOLERANCE, MAX_POWER,
                    GO_TO_DIR_THRESHOLD, GO_TO_CYCLES, command)
        return cycle
    face_x = -FACE_X if toward_goal > 0.0 else FACE_X
    if out[i, I_DASHES] == 0:
        turn_to_point(state, p, face_x, 0.75 * state[p + PY], command)
        return cycle
    bx, by = out[i, I_BX], out[i, I_BY]
    pf = (1.0 - PLAYER_DECAY**cycle) / (1.0 - PLAYER_DECAY)
    ix = state[p + PX] + state[p + PVX] * pf
    iy = state[p + PY] + state[p + PVY] * pf
    if out[i, I_TURNS] > 0:
        target = direction_deg(bx - ix, by - iy)
        if out[i, I_POWER] < 0.0:
            target += 180.0
        set_command(command, cmd.TURN, turn_moment_for(state, p, normalize_deg(
            target - state[p + BODY])), 0.0)
        return cycle
    if cycle == 1:
        # save recovery (body_intercept2009.cpp:159-173): a dash that would take stamina
        # below the threshold is a turn of 0 instead
        if state[p + STAMINA] - _dash_cost(out[i, I_POWER]) < STAMINA_SAFETY:
            set_command(command, cmd.TURN, 0.0, 0.0)
        else:
            set_command(command, cmd.DASH, out[i, I_POWER], out[i, I_DIR])
        return cycle
    power = out[i, I_POWER]
    ux, uy = unit_deg(state[p + BODY])
    rel_x = (bx - state[p + PX]) * ux + (by - state[p + PY]) * uy
    ball_speed = norm(state[BVX], state[BVY]) * BALL_DECAY ** cycle
    if ball_speed < 1.5 * KICKABLE_AREA and abs(rel_x) < KICKABLE_AREA + DASH_POWER_RATE * 80.0:
        first = rel_x * (1.0 - PLAYER_DECAY) / (1.0 - PLAYER_DECAY**cycle)
        first = min(max(first, -PLAYER_SPEED_MAX), PLAYER_SPEED_MAX)
        vel_x = state[p + PVX] * ux + state[p + PVY] * uy
        power = (first - vel_x) / (DASH_POWER_RATE * state[p + EFFORT])
        power = min(max(power, -MAX_POWER), MAX_POWER)
    if cycle >= 4 and (abs(rel_x) < 0.5 or abs(power) < 5.0):
        turn_to_point(state, p, face_x, 0.75 * state[p + PY], command)
        return cycle
    cost = _dash_cost(power)
    available = max(0.0, state[p + STAMINA] - STAMINA_SAFETY)
    if cost > available:
        power = available if power > 0.0 else -0.5 * available
    set_command(command, cmd.DASH, power, 0.0)
    return cycle
