"""librcsc's interception (SelfInterceptV13 candidates, Body_Intercept2009's choice)."""

import math

import numpy as np
from builders import make_state

from keeperlab.constants import PLAYER_REAL_SPEED_MAX
from keeperlab.kernels import commands as cmd
from keeperlab.kernels import intercept
from keeperlab.kernels import self_intercept as I
from keeperlab.kernels import state as S

K, A = S.KEEPER, S.ATTACKER


def candidates(state, p, goalie, toward):
    out = np.empty((I.MAX_CANDIDATES, I.N_FIELDS))
    n = I.self_intercept(state, p, goalie, toward, out)
    return out[:n]


def test_a_ball_at_rest_ahead_is_reached_with_the_dash_table():
    state = make_state(ball=(10.0, 0.0), attacker=(4.0, 0.0, 0.0))
    first = candidates(state, A, False, -52.5)[0]
    expected = intercept.cycles_to_reach_distance(6.0 - 1.085 + I.CONTROL_BUFFER)
    assert first[I.I_TURNS] == 0 and abs(first[I.I_CYCLE] - expected) <= 1
    assert I.self_reach_cycle(state, A, False, -52.5) == first[I.I_CYCLE]


def test_the_candidates_come_in_cycle_order_and_a_kickable_ball_is_cycle_0():
    state = make_state(ball=(10.0, 3.0), ball_vel=(-1.0, 0.5), attacker=(4.0, 0.0, 90.0))
    rows = candidates(state, A, False, -52.5)
    assert np.all(np.diff(rows[:, I.I_CYCLE]) >= 0)
    kickable = make_state(ball=(4.5, 0.0), attacker=(4.0, 0.0, 0.0))
    assert I.self_reach_cycle(kickable, A, False, -52.5) == 0


def test_the_goalie_backs_up_for_a_ball_behind_it_near_its_goal():
    # a ball rolling past the keeper toward its goal: a back dash, body still facing out
    state = make_state(ball=(47.0, 0.5), ball_vel=(0.9, 0.0), keeper=(48.0, 0.0, 180.0))
    rows = candidates(state, K, True, 52.5)
    assert (rows[:, I.I_POWER] < 0.0).any()
    far = make_state(ball=(17.0, 0.5), ball_vel=(0.9, 0.0), keeper=(18.0, 0.0, 180.0))
    assert not (candidates(far, K, True, 52.5)[:, I.I_POWER] < 0.0).any()  # 21 m rule


def test_intercept_turns_to_face_forward_when_the_ball_comes_to_it():
    state = make_state(ball=(44.0, 0.0), ball_vel=(0.5, 0.0), keeper=(45.5, 0.0, 90.0))
    command = np.zeros(3)
    I.intercept_command(state, K, True, 52.5, 50, command)
    assert command[0] == cmd.TURN


def test_intercept_dashes_at_a_far_loose_ball():
    state = make_state(ball=(30.0, 0.0), keeper=(45.0, 0.0, 180.0))
    command = np.zeros(3)
    I.intercept_command(state, K, True, 52.5, 50, command)
    assert command[0] == cmd.DASH and command[1] == 100.0


def test_the_long_step_runs_over_a_ball_off_the_dash_line():
    # a ball running away 8 deg off the body: no turn (within the 12.5 deg margin), and the
    # dash line passes 1.4 m from the ball, yet librcsc's long step counts a run past its
    # point as a reach, the lateral gap left out (self_intercept_v13.cpp:2398-2403)
    state = make_state(ball=(2.5, 0.0), ball_vel=(1.1, 0.15), attacker=(0.0, 0.0, 0.0),
                       attacker_vel=(0.3, 0.0))
    first = candidates(state, A, False, -52.5)[0]
    assert first[I.I_TURNS] == 0 and first[I.I_FINAL] == 0.0
    assert I.SHORT_STEPS < first[I.I_CYCLE] <= I.MAX_CYCLE
    ball_y = first[I.I_BY]
    assert ball_y > 1.085  # the ball's point is farther than the kickable area off the line


def test_one_dash_takes_the_full_acceleration_when_the_ball_lies_beyond_it():
    # predictOneDashAdjust's case (2) (self_intercept_v13.cpp:600-615): a ball 1.3 m ahead
    # lies beyond one dash's 0.6 m, within control of its end: full power, not the least
    # power that reaches (the real keepers dash 100 there)
    state = make_state(ball=(1.3, 0.0), attacker=(0.0, 0.0, 0.0))
    first = candidates(state, A, False, -52.5)[0]
    assert first[I.I_CYCLE] == 1 and first[I.I_DASHES] == 1
    assert first[I.I_POWER] == 100.0 and first[I.I_DIR] == 0.0
    assert abs(first[I.I_GAP] - 0.7) < 1e-9


def test_the_trap_power_takes_the_dash_rate_at_the_global_angle():
    # getOneStepDashPower's dash rate is dashDirRate(dash_angle.degree()), the global angle:
    # facing its own goal (180 deg) a player asks for 1 / back_dash_rate of the power
    east = I._trap_power(0.5, 0.0, 0.0, 1.0, 0.0, 0.6, -0.6)
    west = I._trap_power(0.5, 0.0, 180.0, 1.0, 180.0, 0.6, -0.6)
    assert east > 0.0
    assert abs(west / east - 1.0 / 0.6) < 1e-9


def _far_cycles(state, px, py, start, goalie):
    """The cycles from ``start`` before the first the player may reach, by the search's own
    test, each ball position as the search computes it."""
    far = 0
    for cycle in range(start, I.MAX_CYCLE + 1):
        f = intercept.ball_travel_factor(cycle)
        bx = state[S.BX] + state[S.BVX] * f
        by = state[S.BY] + state[S.BVY] * f
        d = math.sqrt((bx - px) * (bx - px) + (by - py) * (by - py))
        if not d > I.control_radius(bx, by, goalie) + cycle * PLAYER_REAL_SPEED_MAX:
            break
        far += 1
    return far


def test_the_cycles_passed_over_are_each_too_far_to_reach():
    # the search passes over the cycles before first_within_reach: every one of them fails
    # its own test, and nearly all the cycles that do are passed over (balls of every
    # speed and direction, players anywhere, goalie or not, a few starts)
    rng = np.random.default_rng(5)
    far = skipped = 0
    for n in range(4000):
        goalie = n % 2 == 0
        state = make_state(ball=(rng.uniform(-50.0, 52.0), rng.uniform(-33.0, 33.0)),
                           ball_vel=tuple(rng.uniform(-2.0, 2.0, 2) * (n % 5 != 0)))
        px, py = rng.uniform(-52.0, 52.0), rng.uniform(-34.0, 34.0)
        if n % 7 == 0:  # near the ball's line
            px, py = state[S.BX] + 8.0 * state[S.BVX], state[S.BY] + 8.0 * state[S.BVY] + 0.5
        for start in (1, 2, 7):
            first = I.first_within_reach(state, px, py, start, goalie)
            assert first - start <= _far_cycles(state, px, py, start, goalie)
            far += _far_cycles(state, px, py, start, goalie)
            skipped += first - start
    assert skipped >= 0.9 * far


def test_the_turn_margin_takes_the_arc_sine_only_where_it_can_exceed_the_threshold():
    # predictTurnCycle's margin, written as the source has it: the shortcut below
    # TURN_MARGIN_SIN gives its bits, for distances around where asin reaches 12.5 deg
    rng = np.random.default_rng(6)
    shortcut = 0
    for control in (I.KICKABLE_AREA, I.CATCHABLE_REACH, 0.6):
        buffer = max(0.5, control - 0.25)
        edge = buffer / math.sin(math.radians(I.MIN_TURN_THRESHOLD))
        for d in np.concatenate([rng.uniform(control - 0.15, 40.0, 3000),
                                 edge * (1.0 + rng.uniform(-1e-11, 1e-11, 2000)),
                                 [edge, np.nextafter(edge, 0.0), np.nextafter(edge, 99.0)]]):
            expected = max(I.MIN_TURN_THRESHOLD, math.degrees(math.asin(min(1.0, buffer / d))))
            assert I.turn_margin(control, d) == expected, (control, d)
            shortcut += buffer / d <= I.TURN_MARGIN_SIN
    assert shortcut > 0.5 * 3 * 5003
