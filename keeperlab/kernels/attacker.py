"""The lone Agent2D attacker (LARG/HFO ``sample_player`` as unum 11, ``RoleCenterForward``;
model §5). Global frame: it attacks +x toward the goal centre (52.5, 0).

With the ball kickable it shoots when, within 30 m of the goal, one of the 25 goal-line targets
can be reached at a speed the goalie cannot intercept (librcsc ``ShootGenerator`` scoring);
otherwise it picks the best short dribble or self-pass by the value of the state it leads to
(``Bhv_ChainAction``, searched one action deep), or holds the ball when nothing is safe.
Without the ball it finishes its queued dribble run, else intercepts (``Bhv_BasicMove``).
The attacker's decisions are deterministic given the state; all randomness is the server's.
"""

import math

import numpy as np

from ..constants import (
    BALL_ACCEL_MAX,
    BALL_DECAY,
    BALL_SPEED_MAX,
    DASH_POWER_RATE,
    GOAL_HALF_WIDTH,
    INERTIA_MOMENT,
    INTERCEPT_MAX_CYCLES,
    KICKABLE_AREA,
    MAX_DASH_ACCEL,
    MAX_MOMENT,
    MAX_POWER,
    PITCH_HALF_LENGTH,
    PITCH_HALF_WIDTH,
    PLAYER_DECAY,
    PLAYER_REAL_SPEED_MAX,
    STAMINA_INC_MAX,
)
from . import commands as cmd
from .geometry import direction_deg, normalize_deg, unit_deg
from .intercept import (
    MIN_TURN_TOLERANCE,
    ball_rest_position,
    ball_travel_factor,
    can_reach_point,
    dash_cycles,
    player_travel_factor,
    reach_cycles,
    turn_cycles,
)
from .jit import kernel
from .keeper_actions import goalie_control_radius, keeper_self_min
from .physics import kick_power_rate, kick_rate_at
from .skills import (
    GO_TO_DIR_THRESHOLD,
    go_to_point,
    intercept_at,
    normal_dash_power,
    safety_dash_power,
    set_command,
    turn_to_angle,
    turn_to_point,
)
from .state import (
    ATTACKER,
    BODY,
    BVX,
    BVY,
    BX,
    BY,
    EFFORT,
    FROZEN,
    INT_DASHES,
    INT_DIR,
    INT_KICKS,
    INT_SPEED,
    INT_TURNS,
    INT_TX,
    INT_TY,
    INTENTION,
    INTENTION_RUN,
    INTENTION_SHOOT,
    KEEPER,
    NO_INTENTION,
    PVX,
    PVY,
    PX,
    PY,
    RECOVERY,
    STAMINA,
)

# --- shoot generator (librcsc ShootGenerator, Bhv_StrictCheckShoot; model §5.1) --------------
SHOOT_RANGE = 30.0  # m from the goal centre
SHOOT_TARGETS = 25
SHOOT_MIN_SPEED = 1.5  # m/cycle
SHOOT_SPEED_STEP = 0.3  # m/cycle
SHOOT_GOALIE_BUFFER = 0.15  # m added to the goalie's control radius
SHOOT_MAYBE_CYCLES = 1  # cycles of slack that make a goalie reach "maybe" [I: full state]
SHOOT_CLOSE_X = 51.5  # m, targets move behind the line when the ball is this close
SHOOT_CLOSE_TARGET_DX = 1.5
ONE_KICK_FRACTION = 0.99  # one kick is enough when it gives 99 % of the chosen speed
SMART_KICK_MAX_KICKS = 3  # Body_SmartKick
KEEP_DISTANCE = 0.6  # m from the player where a positioning kick leaves the ball [I]
KEEP_CANDIDATES = 16
KICK_ACCEL_MARGIN = 0.95  # positioning kicks plan within 95 % of the available acceleration [I]

# --- dribble / self-pass generators and the chain evaluator (model §5.1; LARG/HFO
# src/chain_action/short_dribble_generator.cpp, self_pass_generator.cpp) --------------------
DRIBBLE_DIRECTIONS = 16  # 22.5 deg steps relative to the body
DRIBBLE_BACK_LIMIT = 100.0  # deg off the attacking axis excluded while the player's x < 16
DRIBBLE_BACK_LIMIT_X = 16.0  # m
DRIBBLE_DASHES_MAX = 4
DRIBBLE_DASHES_MIN = 2
DRIBBLE_TURN_TOLERANCE = 10.0  # deg left for the dash direction to absorb
DRIBBLE_MAX_TURNS = 2
DRIBBLE_TRAP_AHEAD = 0.525  # m, player_size + 0.2 kickable_margin + ball_size
FIELD_MARGIN = 1.0  # m, trap points stay inside |x| <= 51.5, |y| <= 33
KICK_COLLISION_DISTANCE = 0.485  # m, ball and player next positions: sizes + 0.1
SELF_PASS_DIRECTIONS = 60  # 6 deg steps relative to the body, at most one turn
SELF_PASS_ANGLE_LIMIT = 85.0  # deg off the axis while ball x < 41
SELF_PASS_ANGLE_LIMIT_X = 41.0  # m, their penalty-area line + 5
SELF_PASS_MIN_DASHES = 5
SELF_PASS_MAX_DASH = 20  # dashes when ball x >= 20 (13 below 10, 15 below 20)
SELF_PASS_MAX_TURNS = 1
SELF_PASS_MAX_COURSES = 10  # courses kept per direction
RUN_STAMINA_RESERVE = 2400.0 + 350.0  # recover_dec_thr x stamina_max + 350
RUN_GOAL_LINE_MARGIN = 2.5  # m, runs stop past x = 50
RUN_TOUCHLINE_MARGIN = 3.0  # m
SHOOT_CHANCE_DISTANCE = 17.0  # m, "can shoot from" radius of the chain evaluator
SHOOT_CHANCE_POST_MARGIN = 0.5  # m each side
SHOOT_CHANCE_CLEAR_ANGLE = 20.0  # deg beyond the goalie's hidden cone
GOALIE_HIDDEN_HALF_WIDTH = 1.2  # m, the cone half-angle is asin(1.2 / distance)
SHOOT_CHANCE_BONUS = 1.0e6
GOAL_VALUE_RADIUS = 40.0  # m: value = x + max(0, 40 - distance to goal)

NOT_FOUND = -1.0e300

# what the attacker decided this cycle (attacker_command's return value)
DECISION_SHOOT, DECISION_SHORT_DRIBBLE, DECISION_SELF_PASS, DECISION_HOLD = 1, 2, 3, 4
DECISION_RUN, DECISION_INTERCEPT, DECISION_GO_TO = 5, 6, 7
DECISION_NAMES = ("", "shoot", "short dribble", "self-pass", "hold", "dribble run",
                  "intercept", "go to ball")


# --- kick helpers ---------------------------------------------------------------------------
@kernel
def max_speed_along(vx, vy, accel, ux, uy):
    """Largest speed s with |s u - v| <= accel (one kick from ball velocity v), capped at 3.0;
    0 when no kick can send the ball along u."""
    along = vx * ux + vy * uy
    perp2 = vx * vx + vy * vy - along * along
    if accel * accel < perp2:
        return 0.0
    return min(along + math.sqrt(accel * accel - perp2), BALL_SPEED_MAX)


@kernel
def kick_accel_max(state, p):
    return min(MAX_POWER * kick_power_rate(state, p), BALL_ACCEL_MAX)


@kernel
def one_kick_max_speed(state, p, angle):
    ux, uy = unit_deg(angle)
    return max_speed_along(state[BVX], state[BVY], kick_accel_max(state, p), ux, uy)


@kernel
def kick_to_velocity(state, p, vx, vy, command):
    """The kick that changes the ball velocity to (vx, vy), clipped at full power."""
    rate = kick_power_rate(state, p)
    ax = vx - state[BVX]
    ay = vy - state[BVY]
    power = math.hypot(ax, ay) / rate if rate > 0.0 else 0.0
    direction = normalize_deg(direction_deg(ax, ay) - state[p + BODY])
    set_command(command, cmd.KICK, min(power, MAX_POWER), direction)


# --- shooting -------------------------------------------------------------------------------
@kernel
def goalie_reach_on_course(state, angle, speed, length):
    """Whether the goalie reaches a shot along ``angle`` at ``speed`` before it has travelled
    ``length``: 0 never, 1 maybe (within SHOOT_MAYBE_CYCLES of slack), 2 reaches. The control
    radius is the catchable reach inside the penalty area, else the kickable area, plus a
    0.15 m buffer."""
    ux, uy = unit_deg(angle)
    k = KEEPER
    gvx = state[k + PVX]
    gvy = state[k + PVY]
    gspeed = math.hypot(gvx, gvy)
    maybe = 0
    for n in range(1, INTERCEPT_MAX_CYCLES + 1):
        player_f = player_travel_factor(n)
        travelled = speed * ball_travel_factor(n)
        bx = state[BX] + ux * travelled
        by = state[BY] + uy * travelled
        radius = SHOOT_GOALIE_BUFFER + goalie_control_radius(bx, by)
        ix = state[k + PX] + gvx * player_f
        iy = state[k + PY] + gvy * player_f
        if maybe == 0 and can_reach_point(ix, iy, state[k + BODY], gspeed, bx, by, radius,
                                          n + SHOOT_MAYBE_CYCLES):
            maybe = 1
        if maybe == 1 and can_reach_point(ix, iy, state[k + BODY], gspeed, bx, by, radius, n):
            return 2
        if travelled >= length:
            break
    return maybe


@kernel
def shoot_targets_y(state, i):
    """y of the i-th of 25 targets between the posts, each post narrowed by
    min(1.5, 0.6 + 0.042 x distance from the ball to that post)."""
    d_left = math.hypot(PITCH_HALF_LENGTH - state[BX], -GOAL_HALF_WIDTH - state[BY])
    d_right = math.hypot(PITCH_HALF_LENGTH - state[BX], GOAL_HALF_WIDTH - state[BY])
    lo = -GOAL_HALF_WIDTH + min(1.5, 0.6 + 0.042 * d_left)
    hi = GOAL_HALF_WIDTH - min(1.5, 0.6 + 0.042 * d_right)
    return lo + (hi - lo) * i / (SHOOT_TARGETS - 1)


@kernel
def best_shot(state, p):
    """The best shoot course: (score, target x, target y, first speed, one-kick max speed).
    score is ``NOT_FOUND`` when every course is reached by the goalie."""
    best = NOT_FOUND
    best_tx = 0.0
    best_ty = 0.0
    best_speed = 0.0
    best_one = 0.0
    k = KEEPER
    tx = PITCH_HALF_LENGTH
    if state[BX] > SHOOT_CLOSE_X and abs(state[BY]) < GOAL_HALF_WIDTH:
        tx = state[p + PX] + SHOOT_CLOSE_TARGET_DX
    goalie_dir = direction_deg(state[k + PX] - state[BX], state[k + PY] - state[BY])
    for i in range(SHOOT_TARGETS):
        ty = shoot_targets_y(state, i)
        length = math.hypot(tx - state[BX], ty - state[BY])
        angle = direction_deg(tx - state[BX], ty - state[BY])
        one = one_kick_max_speed(state, p, angle)
        speed = max((length + 5.0) * (1.0 - BALL_DECAY), one, SHOOT_MIN_SPEED)
        speed = min(speed, BALL_SPEED_MAX)
        while True:
            reach = goalie_reach_on_course(state, angle, speed, length)
            if reach < 2:
                never = reach == 0
                score = 1.0 + 100.0  # no field opponent in 1v1 reaches it
                if one >= ONE_KICK_FRACTION * speed:
                    score += 50.0
                if never:
                    score += 100.0
                sigma = 1.0 if never else 10.0
                delta = abs(normalize_deg(angle - goalie_dir))
                score *= 1.0 - math.exp(-delta * delta / (2.0 * sigma * sigma))
                if length > 8.0:
                    excess = max(0.0, abs(ty) - 4.0)
                    score *= math.exp(-excess * excess / (2.0 * 5.51 * 5.51))
                if score > best:
                    best = score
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
def smart_kick(state, p, angle, speed, kicks_left, command):
    """``Body_SmartKick`` reduced to a search over one positioning kick [I]: kick now when a
    single kick reaches 99 % of ``speed`` (or when this is the last kick allowed); otherwise
    leave the ball at the point around the player's next position from which the next kick
    can reach the highest speed along ``angle``, if that beats kicking now.
    Returns True when this kick is the final one."""
    ux, uy = unit_deg(angle)
    accel_now = kick_accel_max(state, p)
    now = max_speed_along(state[BVX], state[BVY], accel_now, ux, uy)
    if now >= ONE_KICK_FRACTION * speed or kicks_left <= 1:
        s = min(now, speed)
        kick_to_velocity(state, p, ux * s, uy * s, command)
        return True
    nx = state[p + PX] + state[p + PVX]
    ny = state[p + PY] + state[p + PVY]
    best = now
    best_vx = 0.0
    best_vy = 0.0
    body = state[p + BODY]
    for i in range(KEEP_CANDIDATES):
        cx, cy = unit_deg(360.0 * i / KEEP_CANDIDATES)
        qx = nx + KEEP_DISTANCE * cx
        qy = ny + KEEP_DISTANCE * cy
        vx = qx - state[BX]
        vy = qy - state[BY]
        if math.hypot(vx - state[BVX], vy - state[BVY]) > KICK_ACCEL_MARGIN * accel_now:
            continue
        rate = kick_rate_at(KEEP_DISTANCE, normalize_deg(360.0 * i / KEEP_CANDIDATES - body))
        later = max_speed_along(BALL_DECAY * vx, BALL_DECAY * vy,
                                min(MAX_POWER * rate, BALL_ACCEL_MAX), ux, uy)
        if later > best:
            best = later
            best_vx = vx
            best_vy = vy
    if best <= now:
        kick_to_velocity(state, p, ux * now, uy * now, command)
        return True
    kick_to_velocity(state, p, best_vx, best_vy, command)
    return False


# --- dribbling ------------------------------------------------------------------------------
@kernel
def self_positions(state, p, ux, uy, turns, max_dashes, out):
    """librcsc ``createSelfCache``: the player's positions after the kick cycle (row 0), each
    turn and each full-power dash along (ux, uy), stopping when stamina would fall under the
    recovery threshold + 350, past x = 50, or within 3 m of a touchline while heading out.
    Fills ``out[i] = (x, y)`` and returns the number of rows written."""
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
    for _ in range(max_dashes):
        if stamina < RUN_STAMINA_RESERVE:
            break
        power = min(MAX_POWER, stamina - RUN_STAMINA_RESERVE)
        accel = power * DASH_POWER_RATE * state[p + EFFORT]
        vx += accel * ux
        vy += accel * uy
        x += vx
        y += vy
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
def goalie_reaches_first(state, p, tx, ty, self_step):
    """librcsc ``SelfPassGenerator::checkOpponent`` against the goalie: whether it can reach
    (tx, ty) no later than the attacker's ``self_step`` cycles, given its bonus steps (one for
    a target short of x = 27 and one when the goalie stands ahead along the kick; with full
    state the position-count bonuses are zero, and a tackling goalie loses five cycles)."""
    k = KEEPER
    gx = state[k + PX]
    gy = state[k + PY]
    control = goalie_control_radius(tx, ty)
    f = player_travel_factor(self_step)
    ox = gx + state[k + PVX] * f
    oy = gy + state[k + PVY] * f
    target_dist = math.hypot(tx - ox, ty - oy)
    if target_dist > PLAYER_REAL_SPEED_MAX * self_step + control:
        return False  # too far to matter (tested first: it needs no trigonometry)
    ux, uy = unit_deg(direction_deg(tx - state[BX], ty - state[BY]))
    rel_x = (gx - state[BX]) * ux + (gy - state[BY]) * uy
    if rel_x < -4.0:
        return False  # far behind the ball: ignored
    if target_dist - control < 0.001:
        return True
    dash_dist = target_dist - control - 0.2
    dash_dist -= 0.01 * math.hypot(gx - state[p + PX], gy - state[p + PY])
    opp_dash = dash_cycles(dash_dist)
    error = abs(normalize_deg(direction_deg(tx - ox, ty - oy) - state[k + BODY]))
    tolerance = max(MIN_TURN_TOLERANCE, math.degrees(math.asin(min(1.0, control / target_dist))))
    opp_turn = 0
    if error > tolerance:
        opp_turn = turn_cycles(error - tolerance, math.hypot(state[k + PVX], state[k + PVY]))
    opp_step = opp_dash + opp_turn + (1 if opp_turn > 0 else 0)
    bonus = 0
    if tx < 27.0:
        bonus += 1
    if state[k + FROZEN] > 0.0:
        bonus = -5
    if rel_x > 0.8:
        bonus += 1
    else:
        bonus = 0
    return opp_step - bonus <= self_step


@kernel
def goalie_controls_next(state, bx, by):
    """The goalie could control the ball at (bx, by) next cycle, standing or after one dash."""
    k = KEEPER
    control = goalie_control_radius(bx, by)
    nx = state[k + PX] + state[k + PVX]
    ny = state[k + PY] + state[k + PVY]
    if math.hypot(bx - nx, by - ny) < control + 0.1:
        return True
    ux, uy = unit_deg(state[k + BODY])
    return math.hypot(bx - nx - MAX_DASH_ACCEL * ux, by - ny - MAX_DASH_ACCEL * uy) < control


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
    """The chain evaluator's shoot chance: within 17 m of the goal and some direction between
    the posts (narrowed 0.5 m) at least 20 degrees clear of the goalie's hidden cone."""
    if math.hypot(PITCH_HALF_LENGTH - x, y) > SHOOT_CHANCE_DISTANCE:
        return False
    k = KEEPER
    half = GOAL_HALF_WIDTH - SHOOT_CHANCE_POST_MARGIN
    a_lo = direction_deg(PITCH_HALF_LENGTH - x, -half - y)
    a_hi = direction_deg(PITCH_HALF_LENGTH - x, half - y)
    g = direction_deg(state[k + PX] - x, state[k + PY] - y)
    dk = math.hypot(state[k + PX] - x, state[k + PY] - y)
    cone = math.degrees(math.asin(min(1.0, GOALIE_HIDDEN_HALF_WIDTH / max(dk, 1e-9))))
    clear = cone + SHOOT_CHANCE_CLEAR_ANGLE
    lo = normalize_deg(a_lo - g)
    hi = normalize_deg(a_hi - g)
    if hi < lo:
        return True  # the goal interval wraps behind the goalie direction
    return lo <= -clear or hi >= clear


@kernel
def state_value(state, x, y):
    """Chain evaluation of the ball ending at (x, y) with the attacker (model §5.1)."""
    value = x + max(0.0, GOAL_VALUE_RADIUS - math.hypot(PITCH_HALF_LENGTH - x, y))
    if can_shoot_from(state, x, y):
        value += SHOOT_CHANCE_BONUS
    return value


@kernel
def best_dribble(state, p):
    """Best short dribble or self-pass by the value of its end state (librcsc
    ``ShortDribbleGenerator`` and ``SelfPassGenerator`` scored by the chain evaluator, one
    action deep): (value, ball vx, ball vy, run angle, turns, dashes, decision code); value is
    ``NOT_FOUND`` when no course is kickable and safe from the goalie."""
    best = NOT_FOUND
    best_vx = 0.0
    best_vy = 0.0
    best_angle = 0.0
    best_turns = 0
    best_dashes = 0
    best_kind = DECISION_HOLD
    rate = kick_power_rate(state, p)
    accel_max = kick_accel_max(state, p)
    body = state[p + BODY]
    cache = np.empty((SELF_PASS_MAX_DASH + SELF_PASS_MAX_TURNS + 1, 2))
    slowed = math.hypot(state[p + PVX], state[p + PVY]) * PLAYER_DECAY  # after the kick cycle
    # short dribbles: one kick to a trap point 0.525 m ahead after the turns and 2-4 dashes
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
        rows = self_positions(state, p, ux, uy, turns, DRIBBLE_DASHES_MAX, cache)
        for dashes in range(DRIBBLE_DASHES_MAX, DRIBBLE_DASHES_MIN - 1, -1):
            if turns + dashes >= rows:
                continue
            tx = cache[turns + dashes, 0] + DRIBBLE_TRAP_AHEAD * ux
            ty = cache[turns + dashes, 1] + DRIBBLE_TRAP_AHEAD * uy
            if not inside_field(tx, ty):
                continue
            cycles = 1 + turns + dashes
            vx, vy = kick_velocity_to(state, tx, ty, cycles)
            kick = math.hypot(vx - state[BVX], vy - state[BVY])
            if kick > rate * MAX_POWER or kick > BALL_ACCEL_MAX or math.hypot(vx, vy) > BALL_SPEED_MAX:
                continue
            next_gap = math.hypot(state[BX] + vx - cache[0, 0], state[BY] + vy - cache[0, 1])
            if next_gap < KICK_COLLISION_DISTANCE:
                continue
            if goalie_reaches_first(state, p, tx, ty, cycles):
                continue
            value = state_value(state, tx, ty)
            if value > best:
                best, best_vx, best_vy = value, vx, vy
                best_angle, best_turns, best_dashes = angle, turns, dashes
                best_kind = DECISION_SHORT_DRIBBLE
    # self-passes: the ball kicked ahead to where the player will be after 5..max_dash dashes
    x = state[BX]
    max_dash = 13 if x < 10.0 else (15 if x < 20.0 else SELF_PASS_MAX_DASH)
    max_turn = MAX_MOMENT / (1.0 + INERTIA_MOMENT * slowed)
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
        rows = self_positions(state, p, ux, uy, turns, max_dash, cache)
        dashes = rows - 1 - turns
        found = 0
        step = 2
        while dashes >= SELF_PASS_MIN_DASHES and found < SELF_PASS_MAX_COURSES:
            if dashes <= 10:
                step = 1
            tx = cache[turns + dashes, 0]
            ty = cache[turns + dashes, 1]
            cycles = 1 + turns + dashes
            vx, vy = kick_velocity_to(state, tx, ty, cycles)
            first = math.hypot(vx, vy)
            reachable = first <= max_speed_along(state[BVX], state[BVY], accel_max, vx / first,
                                                 vy / first)
            next_gap = math.hypot(state[BX] + vx - cache[0, 0], state[BY] + vy - cache[0, 1])
            if (reachable
                    and next_gap >= KICK_COLLISION_DISTANCE
                    and not goalie_controls_next(state, state[BX] + vx, state[BY] + vy)
                    and not goalie_reaches_first(state, p, tx, ty, cycles)):
                found += 1
                value = state_value(state, tx, ty)
                if value > best:
                    best, best_vx, best_vy = value, vx, vy
                    best_angle, best_turns, best_dashes = angle, turns, dashes
                    best_kind = DECISION_SELF_PASS
            dashes -= step
    return best, best_vx, best_vy, best_angle, best_turns, best_dashes, best_kind


@kernel
def hold_ball(state, p, command):
    """Keep the ball next to the player on the side away from the goalie (the hold branch of
    ``Bhv_BasicOffensiveKick``)."""
    k = KEEPER
    nx = state[p + PX] + state[p + PVX]
    ny = state[p + PY] + state[p + PVY]
    away = direction_deg(state[p + PX] - state[k + PX], state[p + PY] - state[k + PY])
    ux, uy = unit_deg(away)
    kick_to_velocity(state, p, nx + KEEP_DISTANCE * ux - state[BX],
                     ny + KEEP_DISTANCE * uy - state[BY], command)


# --- the decision ---------------------------------------------------------------------------
@kernel
def start_shot(state, p, tx, ty, speed, command):
    angle = direction_deg(tx - state[BX], ty - state[BY])
    final = smart_kick(state, p, angle, speed, SMART_KICK_MAX_KICKS, command)
    if final:
        state[INTENTION] = NO_INTENTION
    else:
        state[INTENTION] = INTENTION_SHOOT
        state[INT_TX] = tx
        state[INT_TY] = ty
        state[INT_SPEED] = speed
        state[INT_KICKS] = SMART_KICK_MAX_KICKS - 1


@kernel
def with_ball(state, command):
    """The attacker's kick decision when the ball is kickable; returns its decision code."""
    p = ATTACKER
    if state[INTENTION] == INTENTION_SHOOT and state[INT_KICKS] > 0:
        angle = direction_deg(state[INT_TX] - state[BX], state[INT_TY] - state[BY])
        final = smart_kick(state, p, angle, state[INT_SPEED], int(state[INT_KICKS]), command)
        state[INT_KICKS] -= 1
        if final:
            state[INTENTION] = NO_INTENTION
        return DECISION_SHOOT
    state[INTENTION] = NO_INTENTION
    if math.hypot(PITCH_HALF_LENGTH - state[p + PX], state[p + PY]) <= SHOOT_RANGE:
        score, tx, ty, speed, one = best_shot(state, p)
        if score > NOT_FOUND:
            if one >= ONE_KICK_FRACTION * speed:
                speed = one  # one kick suffices: kick at the one-kick maximum
            start_shot(state, p, tx, ty, speed, command)
            return DECISION_SHOOT
    value, vx, vy, angle, turns, dashes, kind = best_dribble(state, p)
    if value > NOT_FOUND:
        kick_to_velocity(state, p, vx, vy, command)
        state[INTENTION] = INTENTION_RUN
        state[INT_DIR] = angle
        state[INT_TURNS] = turns
        state[INT_DASHES] = dashes
        return kind
    hold_ball(state, p, command)
    return DECISION_HOLD


@kernel
def without_ball(state, command):
    """Queued dribble run (turns, then full dashes), else ``Bhv_BasicMove``: intercept when
    self_min <= 3 or self_min < opp_min + 3; otherwise head for the ball's rest point.
    Returns the decision code."""
    p = ATTACKER
    if state[INTENTION] == INTENTION_RUN:
        if state[INT_TURNS] > 0:
            turn_to_angle(state, p, state[INT_DIR], command)
            state[INT_TURNS] -= 1
            return DECISION_RUN
        if state[INT_DASHES] > 0:
            error = normalize_deg(state[INT_DIR] - state[p + BODY])
            set_command(command, cmd.DASH, safety_dash_power(state, p, MAX_POWER), error)
            state[INT_DASHES] -= 1
            return DECISION_RUN
    state[INTENTION] = NO_INTENTION
    self_min = reach_cycles(state, p, KICKABLE_AREA, INTERCEPT_MAX_CYCLES)
    if self_min <= 3 or self_min < keeper_self_min(state) + 3:
        intercept_at(state, p, KICKABLE_AREA, self_min, command)
        return DECISION_INTERCEPT
    tx, ty = ball_rest_position(state)
    if not go_to_point(state, p, tx, ty, KICKABLE_AREA, normal_dash_power(state, p),
                       GO_TO_DIR_THRESHOLD, False, command):
        turn_to_point(state, p, state[BX], state[BY], command)
    return DECISION_GO_TO


@kernel
def attacker_command(state, command):
    """The attacker's body command for this cycle; returns its decision code (DECISION_*)."""
    set_command(command, cmd.NONE, 0.0, 0.0)
    p = ATTACKER
    if math.hypot(state[BX] - state[p + PX], state[BY] - state[p + PY]) <= KICKABLE_AREA:
        return with_ball(state, command)
    return without_ball(state, command)
