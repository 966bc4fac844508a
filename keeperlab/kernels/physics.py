"""rcssserver physics for one ball and two players (model §1.3-1.4, ``player.cpp``, ``object.cpp``,
``stadium.cpp``).

Commands (dash, turn, kick, catch, tackle) act on the start-of-cycle state and only accumulate
accelerations or change angles; :func:`advance` then moves every object (acceleration and speed
caps, velocity noise, goal posts, move, decay), :func:`resolve_collisions` separates overlapping
objects from their end positions, and :func:`recover_stamina` runs the end-of-cycle stamina
model. Units: metres, metres per cycle, degrees; global frame.
"""

import math

from ..constants import (
    BACK_DASH_RATE,
    BALL_ACCEL_MAX,
    BALL_DECAY,
    BALL_PLAYER_COLLIDE,
    BALL_RAND,
    BALL_SIZE,
    BALL_SPEED_MAX,
    CATCH_BAN_CYCLE,
    CATCHABLE_AREA_L,
    CATCHABLE_AREA_W,
    COLLISION_VELOCITY_FACTOR,
    DASH_ANGLE_STEP,
    DASH_POWER_RATE,
    EFFORT_DEC,
    EFFORT_DEC_THR,
    EFFORT_INC,
    EFFORT_INC_THR,
    EFFORT_INIT,
    EFFORT_MAX,
    EFFORT_MIN,
    EXTRA_STAMINA,
    GOAL_POST_RADIUS,
    GOAL_POST_X,
    GOAL_POST_Y,
    INERTIA_MOMENT,
    KICK_POWER_RATE,
    KICK_RAND,
    KICKABLE_AREA,
    KICKABLE_MARGIN,
    MAX_MOMENT,
    MAX_POWER,
    MAX_TACKLE_POWER,
    MIN_POWER,
    PLAYER_ACCEL_MAX,
    PLAYER_DECAY,
    PLAYER_PLAYER_COLLIDE,
    PLAYER_RAND,
    PLAYER_SIZE,
    PLAYER_SPEED_MAX,
    RECOVER_DEC,
    RECOVER_DEC_THR,
    RECOVER_INIT,
    RECOVER_MIN,
    SIDE_DASH_RATE,
    STAMINA_CAPACITY,
    STAMINA_INC_MAX,
    STAMINA_MAX,
    TACKLE_BACK_DIST,
    TACKLE_CYCLES,
    TACKLE_DIST,
    TACKLE_EXPONENT,
    TACKLE_POWER_RATE,
    TACKLE_WIDTH,
)
from . import commands as cmd
from .geometry import direction_deg, norm, normalize_deg, polar_noise, unit_deg
from .jit import kernel
from .state import (
    ATTACKER,
    BAX,
    BAY,
    BODY,
    BVX,
    BVY,
    BX,
    BY,
    CAPACITY,
    CATCH_BAN,
    EFFORT,
    FROZEN,
    KEEPER,
    PAX,
    PAY,
    PVX,
    PVY,
    PX,
    PY,
    RECOVERY,
    STAMINA,
)

VECTOR_EPS = 1.0e-10  # rcssserver's EPS (utility.h:53), the floor of PVector::normalize's length


# --- per-command models ---------------------------------------------------------------------
@kernel
def dash_direction_rate(direction):
    """Power factor of a dash ``direction`` degrees off the body (rcssserver 15 dash model)."""
    a = abs(direction)
    if a > 90.0:
        return BACK_DASH_RATE - (BACK_DASH_RATE - SIDE_DASH_RATE) * (1.0 - (a - 90.0) / 90.0)
    return SIDE_DASH_RATE + (1.0 - SIDE_DASH_RATE) * (1.0 - a / 90.0)


@kernel
def dash(state, p, power, direction):
    """Dash with ``power`` in [-100, 100] toward ``direction`` degrees relative to the body.

    The direction is rounded to the 45 degree dash-angle step; a backward (negative) dash
    costs twice its power in stamina; the stamina spent is capped at stamina + extra_stamina.
    """
    power = min(max(power, MIN_POWER), MAX_POWER)
    direction = min(max(normalize_deg(direction), -180.0), 180.0)
    direction = DASH_ANGLE_STEP * round(direction / DASH_ANGLE_STEP)
    back = power < 0.0
    need = -2.0 * power if back else power
    available = state[p + STAMINA] + EXTRA_STAMINA
    if need > available:
        need = available
        power = -0.5 * need if back else need
    state[p + STAMINA] = max(0.0, state[p + STAMINA] - need)
    accel = abs(state[p + EFFORT] * power * dash_direction_rate(direction) * DASH_POWER_RATE)
    if back:
        direction += 180.0
    ux, uy = unit_deg(state[p + BODY] + direction)
    state[p + PAX] += accel * ux
    state[p + PAY] += accel * uy


@kernel
def turn(state, p, moment, rng, noise):
    """Turn by ``moment`` degrees, reduced by inertia at the current speed, with turn noise."""
    moment = min(max(moment, -MAX_MOMENT), MAX_MOMENT)
    factor = 1.0
    if noise > 0.0:
        factor += rng.uniform(-PLAYER_RAND * noise, PLAYER_RAND * noise)
    speed = norm(state[p + PVX], state[p + PVY])
    state[p + BODY] = normalize_deg(
        state[p + BODY] + factor * moment / (1.0 + INERTIA_MOMENT * speed)
    )


@kernel
def kick_power_rate(state, p):
    """Effective kick power rate for the ball where it is now; 0 when it is not kickable.

    rate = 0.027 (1 - 0.25 dir_diff/pi - 0.25 dist_diff/0.7), with dir_diff the ball's angle off
    the body and dist_diff the gap between ball and player surfaces.
    """
    dx = state[BX] - state[p + PX]
    dy = state[BY] - state[p + PY]
    d = norm(dx, dy)
    if d > KICKABLE_AREA:
        return 0.0
    return kick_rate_at(d, normalize_deg(direction_deg(dx, dy) - state[p + BODY]))


@kernel
def kick_rate_at(ball_distance, ball_angle):
    """Kick power rate for a ball ``ball_distance`` m from the player's centre and
    ``ball_angle`` degrees off its body."""
    dir_diff = math.radians(abs(ball_angle))
    dist_diff = max(0.0, ball_distance - PLAYER_SIZE - BALL_SIZE)
    return KICK_POWER_RATE * (1.0 - 0.25 * dir_diff / math.pi - 0.25 * dist_diff / KICKABLE_MARGIN)


@kernel
def kick(state, p, power, direction, rng, noise):
    """Kick with ``power`` in [0, 100] toward ``direction`` degrees relative to the body.

    Adds the effective acceleration plus rcssserver's kick noise (a vector of uniform length in
    [0, r] and uniform direction, r = kick_rand (power/100)(pos_rate + speed_rate)).
    Returns False, doing nothing, when the ball is not kickable.
    """
    rate = kick_power_rate(state, p)
    if rate <= 0.0:
        return False
    power = min(max(power, 0.0), MAX_POWER)
    direction = normalize_deg(direction)
    ux, uy = unit_deg(state[p + BODY] + direction)
    accel = power * rate
    ax = accel * ux
    ay = accel * uy
    if noise > 0.0:
        dx = state[BX] - state[p + PX]
        dy = state[BY] - state[p + PY]
        d = norm(dx, dy)
        dir_diff = math.radians(abs(normalize_deg(direction_deg(dx, dy) - state[p + BODY])))
        dist_diff = max(0.0, d - PLAYER_SIZE - BALL_SIZE)
        pos_rate = 0.5 + 0.25 * (dir_diff / math.pi + dist_diff / KICKABLE_MARGIN)
        speed_rate = 0.5 + 0.5 * norm(state[BVX], state[BVY]) / (BALL_SPEED_MAX * BALL_DECAY)
        nx, ny = polar_noise(rng, noise * KICK_RAND * power / MAX_POWER * (pos_rate + speed_rate))
        ax += nx
        ay += ny
    state[BAX] += ax
    state[BAY] += ay
    return True


@kernel
def catch(state, p, direction):
    """Goalie catch toward ``direction`` degrees relative to the body (model §1.3).

    Refused during the catch ban; every attempt starts a new ban. The ball, rotated into the
    catch direction, must lie in the catchable rectangle [0, 1.2] x [-0.5, 0.5]. On success
    (``Player::goalieCatch``, player.cpp:1466-1478) the goalie is moved by the ball's offset
    shortened by the two radii, stopped, and turned to the ball; then ``Stadium::ballCaught``
    runs the collision pass at once (stadium.cpp:1979-1990). In HFO mode nothing else happens
    to the ball (``CatchRef::ballCaught`` returns, referee.cpp:2334-2337): it keeps its
    velocity unless that pass finds it overlapping the goalie, which, the goalie having been
    put at exactly touching distance, rounding decides about half the time
    (:func:`catch_offset`). Returns whether the catch succeeded.
    """
    if state[p + CATCH_BAN] > 0.0:
        return False
    state[p + CATCH_BAN] = CATCH_BAN_CYCLE
    dx = state[BX] - state[p + PX]
    dy = state[BY] - state[p + PY]
    ux, uy = unit_deg(state[p + BODY] + direction)
    along = dx * ux + dy * uy
    across = -dx * uy + dy * ux
    if along < 0.0 or along > CATCHABLE_AREA_L or abs(across) > 0.5 * CATCHABLE_AREA_W:
        return False
    mx, my = catch_offset(dx, dy)
    state[p + PX] += mx
    state[p + PY] += my
    if mx != 0.0 or my != 0.0:
        state[p + BODY] = direction_deg(mx, my)
    state[p + PVX] = 0.0
    state[p + PVY] = 0.0
    resolve_collisions(state)
    return True


@kernel
def catch_offset(dx, dy):
    """The catching goalie's move for a ball at offset (dx, dy) from it, in rcssserver's own
    arithmetic (player.cpp:1468-1475, ``PVector::r`` and ``normalize``, object.h:128-144): the
    offset's length less ball_size + player_size. The goalie lands at 0.385 m from the ball up
    to the last bit, and the collision test that follows (``distance2 < pow(0.385, 2)``,
    stadium.cpp:1742-1745) falls either way by that bit: kept bit for bit here, so that the
    ball is stopped as often as on the server."""
    r = norm(dx, dy)
    scale = (r - (BALL_SIZE + PLAYER_SIZE)) / max(r, VECTOR_EPS)
    return dx * scale, dy * scale


@kernel
def tackle_success_probability(state, p):
    """1 - ((x / 2.0)^6 + (|y| / 1.25)^6) for the ball at (x, y) in the body frame; 0 behind."""
    dx = state[BX] - state[p + PX]
    dy = state[BY] - state[p + PY]
    ux, uy = unit_deg(state[p + BODY])
    x = dx * ux + dy * uy
    y = -dx * uy + dy * ux
    if x <= -TACKLE_BACK_DIST:
        return 0.0
    fail = (x / TACKLE_DIST) ** TACKLE_EXPONENT + (abs(y) / TACKLE_WIDTH) ** TACKLE_EXPONENT
    return max(0.0, 1.0 - fail)


# The failure term (x / 2)^6 + (|y| / 1.25)^6 of a ball d m away is at least d^6 / (4 x 2^6):
# with a = x^2 / 4 and b = y^2 / 1.25^2, a + b >= d^2 / 4 and a^3 + b^3 >= (a + b)^3 / 4.
TACKLE_FAIL_PER_D6 = 1.0 / (4.0 * max(TACKLE_DIST, TACKLE_WIDTH) ** 6)
if TACKLE_EXPONENT != 6.0:
    raise ValueError("TACKLE_FAIL_PER_D6's power means are for a tackle exponent of 6")


@kernel
def tackle_probability_at_least(state, p, probability):
    """Whether :func:`tackle_success_probability` is at least ``probability`` (> 0), without
    the body's direction and the two powers where the ball's distance decides: farther than
    the bound on the failure term allows (with a relative margin of 1e-9 over rounding)."""
    dx = state[BX] - state[p + PX]
    dy = state[BY] - state[p + PY]
    d2 = dx * dx + dy * dy
    if d2 * d2 * d2 * TACKLE_FAIL_PER_D6 > (1.0 - probability) * (1.0 + 1e-9):
        return False
    return tackle_success_probability(state, p) >= probability


@kernel
def tackle(state, p, direction, rng):
    """Tackle toward ``direction`` degrees relative to the body; the tackler freezes 10 cycles.

    On success (probability :func:`tackle_success_probability`) the ball is pushed with
    power 100 (1 - |direction|/180) x 0.027, reduced by half the ball's angle off the body.
    """
    probability = tackle_success_probability(state, p)
    state[p + FROZEN] = TACKLE_CYCLES
    if rng.random() >= probability:
        return False
    dx = state[BX] - state[p + PX]
    dy = state[BY] - state[p + PY]
    ball_angle = abs(normalize_deg(direction_deg(dx, dy) - state[p + BODY]))
    power = MAX_TACKLE_POWER * (1.0 - abs(normalize_deg(direction)) / 180.0) * TACKLE_POWER_RATE
    power *= 1.0 - 0.5 * ball_angle / 180.0
    ux, uy = unit_deg(state[p + BODY] + direction)
    state[BAX] += power * ux
    state[BAY] += power * uy
    return True


@kernel
def apply_command(state, p, command, rng, noise):
    """Execute one body command of player block ``p``; frozen players do nothing."""
    if state[p + FROZEN] > 0.0:
        return
    kind = int(command[0])
    if kind == cmd.DASH:
        dash(state, p, command[1], command[2])
    elif kind == cmd.TURN:
        turn(state, p, command[1], rng, noise)
    elif kind == cmd.KICK:
        kick(state, p, command[1], command[2], rng, noise)
    elif kind == cmd.CATCH:
        catch(state, p, command[1])
    elif kind == cmd.TACKLE:
        tackle(state, p, command[1], rng)


# --- movement -------------------------------------------------------------------------------
@kernel
def _post_contact(x, y, vx, vy, radius):
    """First contact of the path (x, y) -> (x + vx, y + vy) with a goal post inflated by
    ``radius``: returns (t, post x, post y) with t in [0, 1], or t = -1 when the path is clear.
    An object that starts inside a post has t = 0."""
    best_t = -1.0
    best_cx = 0.0
    best_cy = 0.0
    for side in range(2):  # the posts at -y and +y (a range: numba loops slower over a tuple)
        cx = GOAL_POST_X
        cy = (2.0 * side - 1.0) * GOAL_POST_Y
        fx = x - cx
        fy = y - cy
        c = fx * fx + fy * fy - radius * radius
        if c < 0.0:
            t = 0.0
        else:
            a = vx * vx + vy * vy
            if a <= 0.0:
                continue
            b = 2.0 * (fx * vx + fy * vy)
            disc = b * b - 4.0 * a * c
            if disc < 0.0:
                continue
            t = (-b - math.sqrt(disc)) / (2.0 * a)
            if t < 0.0 or t > 1.0:
                continue
        if best_t < 0.0 or t < best_t:
            best_t = t
            best_cx = cx
            best_cy = cy
    return best_t, best_cx, best_cy


@kernel
def _move(state, px, py, vx_i, vy_i, ax_i, ay_i, accel_max, speed_max, rand, decay, size,
          rng, noise):
    """rcssserver ``MPObject::_inc`` for the object whose fields are at the given indices."""
    vx = state[vx_i]
    vy = state[vy_i]
    ax = state[ax_i]
    ay = state[ay_i]
    if ax != 0.0 or ay != 0.0:
        a = norm(ax, ay)
        if a > accel_max:
            ax *= accel_max / a
            ay *= accel_max / a
        vx += ax
        vy += ay
        v = norm(vx, vy)
        if v > speed_max:
            vx *= speed_max / v
            vy *= speed_max / v
    if noise > 0.0:
        nx, ny = polar_noise(rng, noise * rand * norm(vx, vy))
        vx += nx
        vy += ny
    x = state[px]
    y = state[py]
    t, cx, cy = _post_contact(x, y, vx, vy, GOAL_POST_RADIUS + size)
    if t >= 0.0:
        # Reflect the velocity off the post's normal at the contact point; the object finishes
        # the cycle's remaining travel along the reflected velocity.
        hx = x + t * vx
        hy = y + t * vy
        nx = hx - cx
        ny = hy - cy
        n = norm(nx, ny)
        if n > 0.0:
            nx /= n
            ny /= n
            hx = cx + nx * (GOAL_POST_RADIUS + size)
            hy = cy + ny * (GOAL_POST_RADIUS + size)
            vn = vx * nx + vy * ny
            if vn < 0.0:
                vx -= 2.0 * vn * nx
                vy -= 2.0 * vn * ny
        x = hx + (1.0 - t) * vx
        y = hy + (1.0 - t) * vy
    else:
        x += vx
        y += vy
    state[px] = x
    state[py] = y
    state[vx_i] = vx * decay
    state[vy_i] = vy * decay
    state[ax_i] = 0.0
    state[ay_i] = 0.0


@kernel
def advance(state, rng, noise):
    """Move the ball, then the attacker, then the keeper by one cycle (``Stadium::step``)."""
    _move(state, BX, BY, BVX, BVY, BAX, BAY, BALL_ACCEL_MAX, BALL_SPEED_MAX, BALL_RAND,
          BALL_DECAY, BALL_SIZE, rng, noise)
    a, k = ATTACKER, KEEPER
    _move(state, a + PX, a + PY, a + PVX, a + PVY, a + PAX, a + PAY, PLAYER_ACCEL_MAX,
          PLAYER_SPEED_MAX, PLAYER_RAND, PLAYER_DECAY, PLAYER_SIZE, rng, noise)
    _move(state, k + PX, k + PY, k + PVX, k + PVY, k + PAX, k + PAY, PLAYER_ACCEL_MAX,
          PLAYER_SPEED_MAX, PLAYER_RAND, PLAYER_DECAY, PLAYER_SIZE, rng, noise)


@kernel
def _separate(state, ax_i, ay_i, bx_i, by_i, min_distance):
    """Push two overlapping objects apart symmetrically about their midpoint."""
    dx = state[ax_i] - state[bx_i]
    dy = state[ay_i] - state[by_i]
    # rcssserver's test, distance2 < pow(size + size, 2) (stadium.cpp:1742-1745, 1760-1763)
    if dx * dx + dy * dy >= min_distance * min_distance:
        return False
    d = norm(dx, dy)
    if d > 0.0:
        ux = dx / d
        uy = dy / d
    else:
        ux = 1.0
        uy = 0.0
    mx = 0.5 * (state[ax_i] + state[bx_i])
    my = 0.5 * (state[ay_i] + state[by_i])
    state[ax_i] = mx + 0.5 * min_distance * ux
    state[ay_i] = my + 0.5 * min_distance * uy
    state[bx_i] = mx - 0.5 * min_distance * ux
    state[by_i] = my - 0.5 * min_distance * uy
    return True


@kernel
def resolve_collisions(state):
    """Separate overlaps found at the end positions (up to 10 passes); every object that
    collided has its velocity multiplied by -0.1. Returns the number of objects that did."""
    ball_hit = False
    attacker_hit = False
    keeper_hit = False
    for _ in range(10):
        found = False
        if _separate(state, BX, BY, ATTACKER + PX, ATTACKER + PY, BALL_PLAYER_COLLIDE):
            ball_hit = attacker_hit = found = True
        if _separate(state, BX, BY, KEEPER + PX, KEEPER + PY, BALL_PLAYER_COLLIDE):
            ball_hit = keeper_hit = found = True
        if _separate(state, ATTACKER + PX, ATTACKER + PY, KEEPER + PX, KEEPER + PY,
                     PLAYER_PLAYER_COLLIDE):
            attacker_hit = keeper_hit = found = True
        if not found:
            break
    if ball_hit:
        state[BVX] *= COLLISION_VELOCITY_FACTOR
        state[BVY] *= COLLISION_VELOCITY_FACTOR
    if attacker_hit:
        state[ATTACKER + PVX] *= COLLISION_VELOCITY_FACTOR
        state[ATTACKER + PVY] *= COLLISION_VELOCITY_FACTOR
    if keeper_hit:
        state[KEEPER + PVX] *= COLLISION_VELOCITY_FACTOR
        state[KEEPER + PVY] *= COLLISION_VELOCITY_FACTOR
    return int(ball_hit) + int(attacker_hit) + int(keeper_hit)


# --- stamina and counters -------------------------------------------------------------------
@kernel
def recover_stamina(state, p):
    """End-of-cycle stamina model (model §1.4 step 5) and the catch-ban / tackle countdowns."""
    stamina = state[p + STAMINA]
    if stamina <= RECOVER_DEC_THR * STAMINA_MAX:
        state[p + RECOVERY] = max(RECOVER_MIN, state[p + RECOVERY] - RECOVER_DEC)
    if stamina <= EFFORT_DEC_THR * STAMINA_MAX:
        state[p + EFFORT] = max(EFFORT_MIN, state[p + EFFORT] - EFFORT_DEC)
    if stamina >= EFFORT_INC_THR * STAMINA_MAX:
        state[p + EFFORT] = min(EFFORT_MAX, state[p + EFFORT] + EFFORT_INC)
    gain = min(state[p + RECOVERY] * STAMINA_INC_MAX, STAMINA_MAX - stamina)
    gain = min(gain, state[p + CAPACITY])
    state[p + STAMINA] = stamina + gain
    state[p + CAPACITY] -= gain
    if state[p + CATCH_BAN] > 0.0:
        state[p + CATCH_BAN] -= 1.0
    if state[p + FROZEN] > 0.0:
        state[p + FROZEN] -= 1.0


@kernel
def place_player(state, p, x, y, body):
    """``Player::place`` + ``recoveryPlayers``: position, zero motion, full stamina."""
    state[p + PX] = x
    state[p + PY] = y
    state[p + PVX] = 0.0
    state[p + PVY] = 0.0
    state[p + PAX] = 0.0
    state[p + PAY] = 0.0
    state[p + BODY] = body
    state[p + STAMINA] = STAMINA_MAX
    state[p + EFFORT] = EFFORT_INIT
    state[p + RECOVERY] = RECOVER_INIT
    state[p + CAPACITY] = STAMINA_CAPACITY
    state[p + FROZEN] = 0.0
    state[p + CATCH_BAN] = 0.0
