"""Physical constants of rcssserver and the HFO trial, each with its source and unit.

All values are the defaults of the server that HFO builds (mhauskn/rcssserver, based on
rcssserver 15.2.2, ``src/serverparam.cpp``) unless a comment names another source. Lengths
are metres, speeds metres per cycle, angles degrees, one cycle is 100 ms. Section numbers
refer to ``docs/model.md``.

The numba kernels read these as module globals, which numba freezes at compile time: they are
constants of the model, not run-time parameters (those live in :mod:`keeperlab.rules`).
"""

import math

# --- Geometry (model §1.1, serverparam.cpp) -------------------------------------------------
PITCH_HALF_LENGTH = 52.5  # m, pitch_length / 2
PITCH_HALF_WIDTH = 34.0  # m, pitch_width / 2
GOAL_HALF_WIDTH = 7.01  # m, goal_width / 2
GOAL_POST_RADIUS = 0.06  # m, hard-coded in serverparam.h
GOAL_POST_X = PITCH_HALF_LENGTH - GOAL_POST_RADIUS  # m, post centre x (object.cpp nearestPost)
GOAL_POST_Y = GOAL_HALF_WIDTH + GOAL_POST_RADIUS  # m, post centre |y|
PENALTY_AREA_LENGTH = 16.5  # m
PENALTY_AREA_HALF_WIDTH = 20.16  # m
PENALTY_AREA_X = PITCH_HALF_LENGTH - PENALTY_AREA_LENGTH  # m, global x of the defended box edge

# --- Object parameters (model §1.2) ----------------------------------------------------------
BALL_SIZE = 0.085  # m, ball_size
BALL_DECAY = 0.94  # ball_decay, per cycle
BALL_RAND = 0.05  # ball_rand, velocity noise fraction
BALL_SPEED_MAX = 3.0  # m/cycle, ball_speed_max
BALL_ACCEL_MAX = 2.7  # m/cycle^2, ball_accel_max

PLAYER_SIZE = 0.3  # m, player_size
PLAYER_DECAY = 0.4  # player_decay, per cycle
PLAYER_RAND = 0.1  # player_rand, velocity and turn noise fraction
PLAYER_SPEED_MAX = 1.05  # m/cycle, player_speed_max
PLAYER_ACCEL_MAX = 1.0  # m/cycle^2, player_accel_max
INERTIA_MOMENT = 5.0  # inertia_moment

KICK_POWER_RATE = 0.027  # kick_power_rate
KICKABLE_MARGIN = 0.7  # m, kickable_margin
KICK_RAND = 0.1  # kick_rand
DASH_POWER_RATE = 0.006  # dash_power_rate
MAX_POWER = 100.0  # maxpower
MIN_POWER = -100.0  # minpower
MAX_MOMENT = 180.0  # deg, maxmoment
DASH_ANGLE_STEP = 45.0  # deg, dash_angle_step
SIDE_DASH_RATE = 0.4  # side_dash_rate
BACK_DASH_RATE = 0.6  # back_dash_rate

STAMINA_MAX = 8000.0  # stamina_max
STAMINA_INC_MAX = 45.0  # stamina_inc_max, per cycle
EXTRA_STAMINA = 50.0  # extra_stamina
STAMINA_CAPACITY = 130600.0  # stamina_capacity
EFFORT_INIT = 1.0  # effort_init
EFFORT_MIN = 0.6  # effort_min
EFFORT_MAX = 1.0  # effort_max
EFFORT_DEC_THR = 0.3  # effort_dec_thr, fraction of stamina_max
EFFORT_DEC = 0.005  # effort_dec
EFFORT_INC_THR = 0.6  # effort_inc_thr, fraction of stamina_max
EFFORT_INC = 0.01  # effort_inc
RECOVER_DEC_THR = 0.3  # recover_dec_thr, fraction of stamina_max
RECOVER_DEC = 0.002  # recover_dec
RECOVER_MIN = 0.5  # recover_min
RECOVER_INIT = 1.0  # recover_init

CATCHABLE_AREA_L = 1.2  # m, catchable_area_l
CATCHABLE_AREA_W = 1.0  # m, catchable_area_w
CATCH_BAN_CYCLE = 5  # cycles, catch_ban_cycle

TACKLE_DIST = 2.0  # m, tackle_dist
TACKLE_BACK_DIST = 0.0  # m, tackle_back_dist
TACKLE_WIDTH = 1.25  # m, tackle_width
TACKLE_EXPONENT = 6.0  # tackle_exponent
TACKLE_CYCLES = 10  # cycles frozen after a tackle, tackle_cycles
TACKLE_POWER_RATE = 0.027  # tackle_power_rate
MAX_TACKLE_POWER = 100.0  # max_tackle_power

# --- Derived values (model §1.2) -------------------------------------------------------------
KICKABLE_AREA = PLAYER_SIZE + KICKABLE_MARGIN + BALL_SIZE  # 1.085 m
CATCHABLE_REACH = math.hypot(CATCHABLE_AREA_L, CATCHABLE_AREA_W / 2.0)  # 1.30 m, librcsc
BALL_PLAYER_COLLIDE = BALL_SIZE + PLAYER_SIZE  # 0.385 m, centre distance of contact
PLAYER_PLAYER_COLLIDE = 2.0 * PLAYER_SIZE  # 0.6 m
COLLISION_VELOCITY_FACTOR = -0.1  # v <- -0.1 v after a collision (stadium.cpp collisions)
MAX_DASH_ACCEL = MAX_POWER * DASH_POWER_RATE * EFFORT_MAX  # 0.6 m/cycle^2
PLAYER_REAL_SPEED_MAX = MAX_DASH_ACCEL / (1.0 - PLAYER_DECAY)  # 1.0 m/cycle

# --- HFO referee (model §2, HFORef::analyse; bin/HFO defaults) -------------------------------
HFO_GOAL_LINE_X = PITCH_HALF_LENGTH + BALL_SIZE  # 52.585 m, the ball must cross this x
HFO_GOAL_MOUTH_Y = GOAL_HALF_WIDTH + GOAL_POST_RADIUS  # 7.07 m
HFO_CAPTURE_DISTANCE = KICKABLE_AREA  # 1.085 m, server default kickable area
HFO_TURNOVER_CYCLES = 2  # turnover counter that ends the trial
KEEPER_START_X = PITCH_HALF_LENGTH  # m, goalie placed on the goal-line centre
KEEPER_START_Y = 0.0
ON_BALL_OFFSET_X = -0.1  # m, the on-ball attacker stands at (ball_x - 0.1, ball_y)
OFFENSE_PLACEMENT_SCALE = 0.2 * PITCH_HALF_LENGTH  # 10.5 m, scale of the shuffled offsets
OFFENSE_OFFSETS = (
    (-1, -1), (-1, 1), (1, 1), (1, -1), (0, 2), (0, -2), (-2, -2), (-2, 2), (2, 2), (2, -2),
)  # HFORef::resetField, shuffled per trial
PLACEMENT_X_MIN = -0.1  # m, clip of offense placement x
PLACEMENT_Y_LIMIT = 27.2  # m, clip of offense placement |y| (0.8 x half width)
ATTACKER_CONNECT_BODY = 0.0  # deg, left team connects facing +x (player.cpp)
KEEPER_CONNECT_BODY = 180.0  # deg, right team connects facing -x

# --- Agent2D / librcsc decision constants used by several behaviours ------------------------
FORMATION_GOALIE_HOME_X = 50.0  # m, global; formations-dt gives the goalie (-50, 0) own frame
FORMATION_GOALIE_HOME_Y = 0.0
GOALIE_CATCH_DISTANCE = CATCHABLE_REACH - 0.05  # 1.25 m, RoleGoalie catch test (model §4.1)
REACH_MAX_CYCLES = 50  # cycles searched by the reach estimate (model §4.5)
