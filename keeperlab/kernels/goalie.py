"""The Agent2D base goalkeeper (LARG/HFO ``role_goalie.cpp``, ``bhv_goalie_chase_ball.cpp``,
``bhv_goalie_basic_move.cpp``; model §4; paper Table II and Fig. 9).

Agent2D writes the goalie in its **own frame**, the global frame turned by 180 degrees:
(x', y') = (-x, -y), its goal at x' = -52.5, "forward" +x'. The predicates here take the
global state and convert with :func:`own`, so that every threshold reads as in the source.

The flowchart (:func:`chase_situation`) returns the *path* it took; each decision of the
paper's Table II is its own predicate (``decision_a`` ... ``decision_h``).
"""

import math

from ..constants import (
    DASH_POWER_RATE,
    GOAL_HALF_WIDTH,
    GOALIE_CATCH_DISTANCE,
    MAX_POWER,
    PENALTY_AREA_HALF_WIDTH,
    PITCH_HALF_LENGTH,
    PLAYER_DECAY,
    STAMINA_INC_MAX,
    STAMINA_MAX,
)
from . import commands as cmd
from .geometry import direction_deg, norm, normalize_deg
from .intercept import ball_position_after, ball_rest_position
from .intercept_table import opponent_reach, self_reach
from .jit import kernel
from .keeper_actions import attacker_can_kick, keeper_intercept
from .physics import tackle_probability_at_least
from .skills import (
    GO_TO_CYCLES,
    GO_TO_DIR_THRESHOLD,
    go_to_point,
    inertia_final_point,
    safety_dash_power,
    set_command,
    turn_to_angle,
)
from .state import (
    ATTACKER,
    BODY,
    BVX,
    BVY,
    BX,
    BY,
    CATCH_BAN,
    EFFORT,
    KEEPER,
    PVX,
    PVY,
    PX,
    PY,
    RECOVERY,
    STAMINA,
)

K = KEEPER

# --- flowchart paths (what chase_situation returns) -----------------------------------------
PATH_CATCH = 0  # RoleGoalie: catch before the flowchart
PATH_A_F = 1  # A yes, F yes (teammate can kick)      -> basic move
PATH_A_G = 2  # A yes, G yes (ball too close)         -> chase
PATH_A_H = 3  # A yes, H yes (opponent much faster)   -> basic move
PATH_A_CHASE = 4  # A yes, F G H no                   -> chase
PATH_SHOT = 5  # ball shot toward the goal, keeper faster -> chase
PATH_B = 6  # B yes (interception outside the box)    -> basic move
PATH_C = 7  # C yes (teammate controls, no opponent)  -> basic move
PATH_D = 8  # D yes (opponent arrives faster)         -> basic move
PATH_E = 9  # E yes (opponent closer to the point)    -> basic move
PATH_CHASE = 10  # B C D E no                         -> chase
N_PATHS = 11
PATH_NAMES = ("catch", "A-F", "A-G", "A-H", "A-chase", "shot", "B", "C", "D", "E", "chase")
CHASE_PATHS = (PATH_A_G, PATH_A_CHASE, PATH_SHOT, PATH_CHASE)

# --- thresholds, own frame (model §4.1-4.4) --------------------------------------------------
GOAL_X = -PITCH_HALF_LENGTH  # own-frame x of the goal line
CATCH_BOX_X = -37.0  # penalty box shrunk by 1 m: x' in [-52.5, -37.0]
CATCH_BOX_HALF_WIDTH = 19.16
DANGER_BOX_X = -44.5  # decision A: next ball x' < -44.5 ...
DANGER_BOX_HALF_WIDTH = GOAL_HALF_WIDTH + 3.0  # ... and |y'| < 10.01
PENALTY_LINE_X = -36.0
TOO_CLOSE_DISTANCE = 3.0  # decision G
TOO_CLOSE_CYCLES = 3
MUCH_FASTER_CYCLES = 3  # decision H: self_min > opp_min + 3 and opp_min < 7
MUCH_FASTER_OPP_MAX = 7
FASTER_CYCLES = 2  # decision D: opp_min <= self_min - 2
CLOSER_DISTANCE = 2.0  # decision E
SHOOT_MOVING_RANGE = 30.0  # is_ball_shoot_moving
TACKLE_MIN_PROBABILITY = 0.8
CHASE_BUFFER = 1.17  # m, catch-point mover's buffer angle atan2(1.17, distance)
BASIC_X = -49.8  # basic move stands 2.7 m in front of the line
BEHIND_GOAL_X = -59.5  # virtual point behind the goal centre
NEAR_POST_X = -51.5
NEAR_POST_Y = 7.011
SIDE_Y = 6.91
BASIC_Y_LIMIT = 6.51
LOOK_BALL_ANGLE = 85.0  # Bhv_GoToPointLookBall: go forward if within 85 deg of the ball


@kernel
def own(x, y):
    """Global -> the goalie's own frame (a 180 degree turn); the same map goes back."""
    return -x, -y


@kernel
def own_angle(angle):
    return normalize_deg(angle + 180.0)


@kernel
def ball_own(state):
    return own(state[BX], state[BY])


@kernel
def keeper_own(state):
    return own(state[K + PX], state[K + PY])


@kernel
def next_ball_own(state):
    """The ball's position next cycle (position + velocity), own frame."""
    return own(state[BX] + state[BVX], state[BY] + state[BVY])


@kernel
def ball_distance(state):
    return norm(state[BX] - state[K + PX], state[BY] - state[K + PY])


@kernel
def penalty_threshold(state):
    """pen_thr = max(1, 0.1 x ball distance + 1)."""
    return max(1.0, 0.1 * ball_distance(state) + 1.0)


@kernel
def intercept_point_own(state, self_min):
    """P: the ball's inertia position after self_min cycles, own frame."""
    x, y = ball_position_after(state, self_min)
    return own(x, y)


# --- RoleGoalie catch -----------------------------------------------------------------------
@kernel
def can_catch(state):
    """RoleGoalie's catch test: the ban has passed, the ball is within 1.25 m and inside the
    penalty box shrunk by 1 m (x' in [-52.5, -37], |y'| <= 19.16)."""
    if state[K + CATCH_BAN] > 0.0 or ball_distance(state) >= GOALIE_CATCH_DISTANCE:
        return False
    bx, by = ball_own(state)
    return GOAL_X <= bx <= CATCH_BOX_X and abs(by) <= CATCH_BOX_HALF_WIDTH


@kernel
def catch_direction(state):
    """librcsc doCatch: the ball's angle off the body plus atan2(0.5, 1.2), which puts the
    ball on the catchable rectangle's diagonal (reach 1.30 m)."""
    ball_dir = direction_deg(state[BX] - state[K + PX], state[BY] - state[K + PY])
    return normalize_deg(ball_dir - state[K + BODY] + math.degrees(math.atan2(0.5, 1.2)))


# --- the decisions of Table II --------------------------------------------------------------
@kernel
def decision_a(state):
    """A "Is the ball in the penalty area?": the next ball position is in the *danger box*,
    x' < -44.5 and |y'| < 10.01 (much smaller than the penalty area)."""
    x, y = next_ball_own(state)
    return x < DANGER_BOX_X and abs(y) < DANGER_BOX_HALF_WIDTH


@kernel
def decision_b(state, self_min):
    """B "Can the interception take place outside the penalty area?": P has
    |y'| > 20.16 - pen_thr or x' > -36 - pen_thr."""
    x, y = intercept_point_own(state, self_min)
    margin = penalty_threshold(state)
    return abs(y) > PENALTY_AREA_HALF_WIDTH - margin or x > PENALTY_LINE_X - margin


@kernel
def decision_c(state):
    """C "Is there a teammate close to the ball and there is no close opponent?": a teammate
    can kick and no opponent can. With a lone goalie there is no teammate: always False."""
    return False


@kernel
def decision_d(self_min, opp_min):
    """D "Can the opponent arrive faster than the agent?": opp_min <= self_min - 2."""
    return opp_min <= self_min - FASTER_CYCLES


@kernel
def decision_e(state, self_min):
    """E "Is the opponent closer to the ball than the agent?": the attacker is closer to P
    than the goalie's distance to P minus 2 m."""
    px, py = own(*ball_position_after(state, self_min))
    kx, ky = keeper_own(state)
    ax, ay = own(state[ATTACKER + PX], state[ATTACKER + PY])
    return norm(ax - px, ay - py) < norm(kx - px, ky - py) - CLOSER_DISTANCE


@kernel
def decision_f(state):
    """F "Is there a teammate closest to the ball who can reach it?": some teammate can
    already kick the ball. With a lone goalie: always False."""
    return False


@kernel
def decision_g(state, self_min):
    """G "Is the ball too close?": ball distance < 3 m and self_min <= 3."""
    return ball_distance(state) < TOO_CLOSE_DISTANCE and self_min <= TOO_CLOSE_CYCLES


@kernel
def decision_h(self_min, opp_min):
    """H "Can the opponent arrive faster than the agent?" (inside the danger box):
    self_min > opp_min + 3 and opp_min < 7."""
    return self_min > opp_min + MUCH_FASTER_CYCLES and opp_min < MUCH_FASTER_OPP_MAX


@kernel
def is_ball_shoot_moving(state):
    """The ball is a shot on the goal: within 30 m and x' <= -34.5, nobody can kick it, and
    either it is nearly still deep in the box (|v_x| < 0.1, x' < -46, |y'| < 9.01) or its
    velocity line reaches the goal line within |y'| < 9.01 while it is at x' < -40,
    |y'| < 15, faster than 0.5 and coming to rest at x' < -50.5."""
    bx, by = ball_own(state)
    if ball_distance(state) > SHOOT_MOVING_RANGE or bx > -34.5 or attacker_can_kick(state):
        return False
    vx, vy = -state[BVX], -state[BVY]
    if abs(vx) < 0.1:
        return bx < -46.0 and abs(by) < 9.01
    if vx >= 0.0:
        return False
    cross_y = by + vy * (GOAL_X - bx) / vx
    rx, _ = own(*ball_rest_position(state))
    return (abs(cross_y) < 9.01 and bx < -40.0 and abs(by) < 15.0
            and norm(vx, vy) > 0.5 and rx < -50.5)


@kernel
def chase_situation(state, self_min, opp_min):
    """``is_ball_chase_situation`` as the paper's flowchart: the path taken (PATH_*)."""
    if decision_a(state):
        if decision_f(state):
            return PATH_A_F
        if decision_g(state, self_min):
            return PATH_A_G
        if decision_h(self_min, opp_min):
            return PATH_A_H
        return PATH_A_CHASE
    if is_ball_shoot_moving(state) and self_min < opp_min:
        return PATH_SHOT
    if decision_b(state, self_min):
        return PATH_B
    if decision_c(state):
        return PATH_C
    if decision_d(self_min, opp_min):
        return PATH_D
    if decision_e(state, self_min):
        return PATH_E
    return PATH_CHASE


@kernel
def is_chase(path):
    return path == PATH_A_G or path == PATH_A_CHASE or path == PATH_SHOT or path == PATH_CHASE


# --- movement helpers -----------------------------------------------------------------------
@kernel
def go_to_own(state, tx, ty, tolerance, power, command):
    """GoToPoint to an own-frame target; False when already there."""
    gx, gy = own(tx, ty)
    return go_to_point(state, K, gx, gy, tolerance, power, GO_TO_DIR_THRESHOLD, GO_TO_CYCLES, command)


@kernel
def stop_dash(state, command):
    """Body_StopDash: the dash that cancels the velocity along the body."""
    ux = math.cos(math.radians(state[K + BODY]))
    uy = math.sin(math.radians(state[K + BODY]))
    along = state[K + PVX] * ux + state[K + PVY] * uy
    power = -along / (DASH_POWER_RATE * state[K + EFFORT])
    set_command(command, cmd.DASH, safety_dash_power(state, K, min(max(power, -MAX_POWER), MAX_POWER)), 0.0)


@kernel
def look_ball_go_to(state, tx, ty, tolerance, power, command):
    """Bhv_GoToPointLookBall (own-frame target): stay when the inertia end point is within
    tolerance; walk forward when the target is within 85 degrees of the ball's direction;
    otherwise back-pedal, the back turned to the target, dashing at -power."""
    gx, gy = own(tx, ty)
    ix, iy = inertia_final_point(state, K)
    d = norm(gx - ix, gy - iy)
    if d < tolerance:
        set_command(command, cmd.TURN, 0.0, 0.0)
        return
    target_dir = direction_deg(gx - state[K + PX], gy - state[K + PY])
    ball_dir = direction_deg(state[BX] - state[K + PX], state[BY] - state[K + PY])
    if abs(normalize_deg(target_dir - ball_dir)) < LOOK_BALL_ANGLE:
        if not go_to_point(state, K, gx, gy, tolerance, power, GO_TO_DIR_THRESHOLD, GO_TO_CYCLES, command):
            set_command(command, cmd.TURN, 0.0, 0.0)
        return
    back_dir = normalize_deg(target_dir + 180.0)
    margin = max(6.0, math.degrees(math.atan2(1.3, d)))
    if abs(normalize_deg(back_dir - state[K + BODY])) > margin:
        turn_to_angle(state, K, back_dir, command)
        return
    set_command(command, cmd.DASH, safety_dash_power(state, K, -power), 0.0)


@kernel
def catch_point_move(state, tx, ty, command):
    """Bhv_GoalieChaseBall's mover to an own-frame point: dash forward when facing within
    atan2(1.17, distance), backward when the back faces it, else turn front or back to it."""
    gx, gy = own(tx, ty)
    d = norm(gx - state[K + PX], gy - state[K + PY])
    buffer = math.degrees(math.atan2(CHASE_BUFFER, d))
    target_dir = direction_deg(gx - state[K + PX], gy - state[K + PY])
    rel = normalize_deg(target_dir - state[K + BODY])
    if abs(rel) < buffer:
        set_command(command, cmd.DASH, safety_dash_power(state, K, MAX_POWER), 0.0)
    elif abs(rel) > 180.0 - buffer:
        set_command(command, cmd.DASH, safety_dash_power(state, K, -MAX_POWER), 0.0)
    elif abs(rel) < 90.0:
        turn_to_angle(state, K, target_dir, command)
    else:
        turn_to_angle(state, K, target_dir + 180.0, command)


@kernel
def goalie_tackle(state, command):
    """Bhv_BasicTackle(0.8): tackle forward when it succeeds with probability >= 0.8 and the
    attacker can kick the ball or the ball is heading into the goal."""
    if not tackle_probability_at_least(state, K, TACKLE_MIN_PROBABILITY):
        return False
    heading_in = False
    if state[BVX] > 0.0:
        cross_y = state[BY] + state[BVY] * (PITCH_HALF_LENGTH - state[BX]) / state[BVX]
        heading_in = abs(cross_y) < GOAL_HALF_WIDTH
    if attacker_can_kick(state) or heading_in:
        set_command(command, cmd.TACKLE, 0.0, 0.0)
        return True
    return False


# --- Bhv_GoalieChaseBall --------------------------------------------------------------------
@kernel
def chase_ball(state, self_min, opp_min, table, command):
    """``Bhv_GoalieChaseBall::execute`` (model §4.3); ``table`` the interception table the
    reach cycles come from."""
    if goalie_tackle(state, command):
        return
    margin = penalty_threshold(state)
    px, py = intercept_point_own(state, self_min)
    if -53.5 < px < PENALTY_LINE_X - margin and abs(py) < PENALTY_AREA_HALF_WIDTH - margin:
        keeper_intercept(state, table, command)
        return
    kx, ky = keeper_own(state)
    bx, by = ball_own(state)
    vx, vy = -state[BVX], -state[BVY]
    valid = abs(vx) > 1e-6
    iy = 0.0
    line_distance = 0.0
    if valid:
        iy = by + vy * (kx - bx) / vx
        speed = norm(vx, vy)
        line_distance = abs((kx - bx) * vy - (ky - by) * vx) / speed
    opponent_kicks = attacker_can_kick(state)
    if (not valid or line_distance < 1.04 or abs(iy) > DANGER_BOX_HALF_WIDTH) and not opponent_kicks:
        if self_min <= opp_min + 2 and px > -54.5:
            keeper_intercept(state, table, command)
        else:
            catch_point_move(state, bx, by, command)
        return
    if not valid or abs(kx) > 53.8 or kx > -37.3 or abs(iy) > 18.86:
        keeper_intercept(state, table, command)
        return
    ix, iy_inertia = own(*inertia_final_point(state, K))
    if norm(ix - kx, iy_inertia - iy) < max(0.5, 0.2 + 0.1 * ball_distance(state)):
        stop_dash(state, command)
        return
    if bx > -35.0:
        iy = 0.0 if by * iy < 0.0 else 0.5 * iy
    catch_point_move(state, kx, iy, command)


# --- Bhv_GoalieBasicMove --------------------------------------------------------------------
@kernel
def basic_target(state, opp_min):
    """The basic move's own-frame target point T (model §4.4)."""
    opponent_kicks = attacker_can_kick(state)
    if opponent_kicks:
        bx, by = ball_own(state)
    else:
        bx, by = own(*ball_position_after(state, opp_min))
    if by > 10.01:
        angle = direction_deg(GOAL_X - bx, GOAL_HALF_WIDTH - by)
        if -140.0 <= angle <= -90.0:
            return NEAR_POST_X, NEAR_POST_Y
    elif by < -10.01:
        angle = direction_deg(GOAL_X - bx, -GOAL_HALF_WIDTH - by)
        if 90.0 <= angle <= 140.0:
            return NEAR_POST_X, -NEAR_POST_Y
    if bx < DANGER_BOX_X and abs(by) > 9.01:
        return BASIC_X, SIDE_Y if by > 0.0 else -SIDE_Y
    if opponent_kicks:
        qx, qy = bx, by
    else:
        qx, qy = own(*ball_position_after(state, opp_min + min(5, opp_min)))
    qx = max(qx, -59.4)
    y = qy * (BASIC_X - BEHIND_GOAL_X) / (qx - BEHIND_GOAL_X)
    return BASIC_X, min(max(y, -BASIC_Y_LIMIT), BASIC_Y_LIMIT)


@kernel
def basic_dash_power(state, tx, opp_min):
    """The basic move's dash power (model §4.4)."""
    kx, ky = keeper_own(state)
    bx, by = ball_own(state)
    recovery = STAMINA_INC_MAX * state[K + RECOVERY]
    stamina = state[K + STAMINA]
    if abs(tx - kx) > 3.0:
        return MAX_POWER
    if bx > -30.0:
        return recovery * 0.5 if stamina < 0.9 * STAMINA_MAX else recovery
    if bx > PENALTY_LINE_X:
        if abs(by) > 20.0:
            return recovery
        if -state[BVX] > 1.0:
            return recovery * 0.5
        if opp_min <= 3:
            return MAX_POWER
        if stamina < 0.7 * STAMINA_MAX:
            return 0.7 * recovery
        return 60.0
    if abs(by) < 15.0 or by * ky < 0.0:
        return MAX_POWER
    return recovery


@kernel
def side_body_angle(state):
    """±90 degrees in the own frame toward the side of the next ball position, as a global
    body angle."""
    _, ny = next_ball_own(state)
    return own_angle(90.0 if ny >= 0.0 else -90.0)


@kernel
def ball_angle_from_goal(state):
    """Angle of the ball seen from the goal centre, off the field axis (degrees, >= 0)."""
    bx, by = ball_own(state)
    return abs(direction_deg(bx - GOAL_X, by))


@kernel
def basic_move(state, opp_min, command):
    """``Bhv_GoalieBasicMove::execute`` (model §4.4)."""
    if goalie_tackle(state, command):
        return
    tx, ty = basic_target(state, opp_min)
    kx, ky = keeper_own(state)
    ball_d = ball_distance(state)
    power = basic_dash_power(state, tx, opp_min)
    opponent_kicks = attacker_can_kick(state)
    ix, iy = own(*inertia_final_point(state, K))
    near = max(0.5, 0.1 * ball_d)
    # deep cross
    if abs(ty) >= 6.21 and ball_angle_from_goal(state) >= 60.0:
        if norm(ix - tx, iy - ty) > near:
            look_ball_go_to(state, tx, ty, near, power, command)
        else:
            _, by = ball_own(state)
            turn_to_angle(state, K, own_angle(10.0 if by >= 0.0 else -10.0), command)
        return
    # stop
    if norm(kx - tx, ky - ty) < near and norm(ix - tx, iy - ty) >= near:
        stop_dash(state, command)
        return
    # danger block
    nx, ny = next_ball_own(state)
    attacker_to_ball = norm(state[ATTACKER + PX] - state[BX], state[ATTACKER + PY] - state[BY])
    if abs(tx - kx) > 0.5 and nx < -41.5 and abs(ny) < 8.01 and attacker_to_ball < 2.0:
        ax, _ = own(state[ATTACKER + PX], state[ATTACKER + PY])
        block_x = min(ax - 2.5, kx)
        if not go_to_own(state, block_x, ty, 0.5, MAX_POWER, command):
            look_ball_go_to(state, tx, ty, 0.5, MAX_POWER, command)
        return
    # correct x
    if abs(tx - kx) >= 0.5 and ((not opponent_kicks and opp_min >= 4) or ball_d > 18.0):
        if ball_d > 30.0 and not opponent_kicks:
            if not go_to_own(state, tx, ty, 0.5, power, command):
                turn_to_angle(state, K, side_body_angle(state), command)
        else:
            look_ball_go_to(state, tx, ty, 0.5, power, command)
        return
    side = side_body_angle(state)
    body_error = abs(normalize_deg(side - state[K + BODY]))
    ball_on_axis = ball_angle_from_goal(state) < 60.0
    # correct body, when the attacker leaves time for it
    if body_error >= 5.0 and ball_on_axis and (
        attacker_to_ball > 7.0 or ball_d > 20.0 or (abs(ty - ky) < 1.0 and not opponent_kicks)
    ):
        turn_to_angle(state, K, side, command)
        return
    # go to point: the y adjustment
    if abs(ty - ky) >= max(0.5, 0.08 * ball_d):
        if body_error < 7.0 or abs(normalize_deg(side + 180.0 - state[K + BODY])) < 7.0:
            # dash along the body (which points along y) toward the target
            gy = -ty
            uy = math.sin(math.radians(state[K + BODY]))
            needed = abs(gy - state[K + PY]) * (1.0 - PLAYER_DECAY) / (DASH_POWER_RATE * state[K + EFFORT])
            dash = min(power, needed)
            if (gy - state[K + PY]) * uy < 0.0:
                dash = -dash
            set_command(command, cmd.DASH, safety_dash_power(state, K, dash), 0.0)
        else:
            look_ball_go_to(state, tx, ty, max(0.5, 0.08 * ball_d), power, command)
        return
    if body_error >= 5.0 and ball_on_axis:
        turn_to_angle(state, K, side, command)
        return
    set_command(command, cmd.TURN, 0.0, 0.0)


# --- RoleGoalie -----------------------------------------------------------------------------
@kernel
def agent2d_goalie_command(state, command, table):
    """``RoleGoalie::execute``: catch when allowed, else chase or basic move by the
    flowchart, reading the interception table ``table`` of this decision
    (:func:`.intercept_table.new_table`). Returns the flowchart path taken (PATH_*)."""
    set_command(command, cmd.NONE, 0.0, 0.0)
    if can_catch(state):
        set_command(command, cmd.CATCH, catch_direction(state), 0.0)
        return PATH_CATCH
    self_min = self_reach(state, table)
    opp_min = opponent_reach(state, table)
    path = chase_situation(state, self_min, opp_min)
    if is_chase(path):
        chase_ball(state, self_min, opp_min, table, command)
    else:
        basic_move(state, opp_min, command)
    return path

