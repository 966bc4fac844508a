"""The Agent2D attacker: shooting, dribbling, and what shots do against a passive keeper."""

import math

import numpy as np
from builders import make_state

from keeperlab import Outcome, TrialRules, simulate
from keeperlab.kernels import attacker as att
from keeperlab.kernels import commands as cmd
from keeperlab.kernels import state as S

A = S.ATTACKER


def command_for(state):
    command = np.zeros(3)
    att.attacker_command(state, command)
    return command


def test_shoots_at_an_empty_ish_goal_from_15_m():
    state = make_state(ball=(38.2, 0.0), attacker=(37.5, 0.0, 0.0), keeper=(50.5, -6.0, 180.0))
    score, tx, ty, speed, _ = att.best_shot(state, A)
    assert score > att.NOT_FOUND
    assert tx == 52.5 and abs(ty) < 7.01 and speed >= 1.5
    assert ty > 0.0  # away from the keeper standing at the left post
    command = command_for(state)
    assert command[0] == cmd.KICK and command[1] > 50.0


def test_no_shot_beyond_30_m_dribbles_instead():
    state = make_state(ball=(5.6, 0.0), attacker=(5.0, 0.0, 0.0))
    command = command_for(state)
    assert command[0] == cmd.KICK
    assert state[S.INTENTION] == S.INTENTION_RUN
    assert state[S.INT_DASHES] >= 2


def test_dribble_goes_forward_when_unopposed():
    state = make_state(ball=(10.6, 0.0), attacker=(10.0, 0.0, 0.0))
    value, vx, vy, angle, turns, dashes, _ = att.best_dribble(state, A)
    assert value > att.NOT_FOUND
    assert abs(angle) < 45.0 and vx > 0.0


def test_dribble_avoids_a_keeper_in_the_way():
    state = make_state(ball=(30.6, 0.0), attacker=(30.0, 0.0, 0.0), keeper=(33.0, 0.0, 180.0))
    value, vx, vy, angle, turns, dashes, _ = att.best_dribble(state, A)
    if value > att.NOT_FOUND:
        assert not (abs(angle) < 10.0 and dashes >= 3)


def test_holds_the_ball_when_the_keeper_is_on_it():
    state = make_state(ball=(30.6, 0.0), attacker=(30.0, 0.0, 0.0), keeper=(31.5, 0.0, 180.0))
    command = command_for(state)
    assert command[0] == cmd.KICK


def test_chases_the_ball_without_it():
    state = make_state(ball=(10.0, 0.0), attacker=(0.0, 0.0, 0.0))
    command = command_for(state)
    assert command[0] == cmd.DASH and command[1] > 0.0


def test_can_shoot_from_needs_an_open_angle():
    open_goal = make_state(keeper=(52.5, -6.0, 180.0))
    blocked = make_state(keeper=(44.0, 0.0, 180.0))
    assert att.can_shoot_from(open_goal, 40.0, 0.0)
    assert not att.can_shoot_from(blocked, 42.0, 0.0)
    assert not att.can_shoot_from(open_goal, 30.0, 0.0)  # beyond 17 m


def test_standing_keeper_concedes_most_shots_from_inside_20_m():
    rules = TrialRules(ball_x_min=0.66, ball_x_max=0.72, ball_y_min=-0.15, ball_y_max=0.15,
                       offense_on_ball=1)
    result = simulate("noop", episodes=200, seed=4, rules=rules)
    assert result.counts[Outcome.GOAL.name] / result.episodes > 0.6


def test_shot_speed_search_is_bounded():
    state = make_state(ball=(45.0, 5.0), attacker=(44.4, 5.0, 0.0), keeper=(52.0, 0.0, 180.0))
    score, tx, ty, speed, one = att.best_shot(state, A)
    assert score == att.NOT_FOUND or speed <= 3.0
    assert 0.0 <= one <= 3.0


def test_max_speed_along_geometry():
    # at rest: the accel itself; moving along: accel + speed; perpendicular: Pythagoras
    assert att.max_speed_along(0.0, 0.0, 2.0, 1.0, 0.0) == 2.0
    assert att.max_speed_along(0.5, 0.0, 2.0, 1.0, 0.0) == 2.5
    assert math.isclose(att.max_speed_along(0.0, 1.0, 2.0, 1.0, 0.0), math.sqrt(3.0))
    assert att.max_speed_along(0.0, 3.0, 2.0, 1.0, 0.0) == 0.0
