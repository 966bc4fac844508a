"""The Agent2D goalkeeper: each decision of the paper's Table II true and false, and a
situation for every path through the flowchart (model §4)."""

import numpy as np
import pytest
from builders import make_state

from keeperlab import simulate
from keeperlab.kernels import commands as cmd
from keeperlab.kernels import goalie as G
from keeperlab.kernels import state as S
from keeperlab.kernels.intercept_table import new_table


def test_a_danger_box_uses_the_next_ball_position():
    assert G.decision_a(make_state(ball=(48.0, 0.0)))
    assert not G.decision_a(make_state(ball=(40.0, 0.0)))
    assert not G.decision_a(make_state(ball=(48.0, 12.0)))
    assert G.decision_a(make_state(ball=(43.5, 0.0), ball_vel=(2.0, 0.0)))  # next x 45.5


def test_b_interception_outside_the_box():
    assert G.decision_b(make_state(ball=(20.0, 0.0)), 10)
    assert not G.decision_b(make_state(ball=(45.0, 0.0)), 3)
    assert G.decision_b(make_state(ball=(45.0, 25.0)), 3)


@pytest.mark.parametrize("seed", range(5))
def test_c_and_f_are_false_without_teammates(seed):
    rng = np.random.default_rng(seed)
    for _ in range(50):
        state = make_state(ball=tuple(rng.uniform([0, -30], [52, 30])),
                           attacker=(*rng.uniform([0, -30], [52, 30]), 0.0))
        assert not G.decision_c(state)
        assert not G.decision_f(state)


def test_d_opponent_arrives_faster():
    assert G.decision_d(5, 3)
    assert not G.decision_d(5, 4)


def test_e_opponent_closer_to_the_interception_point():
    near = make_state(ball=(40.0, 0.0), attacker=(40.5, 0.0, 0.0))
    far = make_state(ball=(40.0, 0.0), attacker=(20.0, 0.0, 0.0))
    assert G.decision_e(near, 5)
    assert not G.decision_e(far, 5)


def test_g_ball_too_close():
    close = make_state(ball=(50.5, 0.0))
    assert G.decision_g(close, 3)
    assert not G.decision_g(close, 4)
    assert not G.decision_g(make_state(ball=(48.0, 0.0)), 2)


def test_h_opponent_much_faster():
    assert G.decision_h(10, 2)
    assert not G.decision_h(5, 2)
    assert not G.decision_h(12, 7)


SITUATIONS = {
    G.PATH_A_G: (dict(ball=(50.5, 0.0)), 2, 10),
    G.PATH_A_H: (dict(ball=(46.0, 0.0)), 10, 2),
    G.PATH_A_CHASE: (dict(ball=(46.0, 0.0)), 3, 5),
    G.PATH_SHOT: (dict(ball=(41.0, 0.0), ball_vel=(2.0, 0.0), attacker=(10.0, 0.0, 0.0)), 2, 10),
    G.PATH_B: (dict(ball=(20.0, 0.0)), 20, 2),
    G.PATH_D: (dict(ball=(40.0, 0.0)), 8, 2),
    G.PATH_E: (dict(ball=(40.0, 0.0), attacker=(40.5, 0.0, 0.0)), 5, 4),
    G.PATH_CHASE: (dict(ball=(40.0, 0.0), attacker=(0.0, 0.0, 0.0)), 3, 10),
}


@pytest.mark.parametrize("path", sorted(SITUATIONS))
def test_every_flowchart_path(path):
    kwargs, self_min, opp_min = SITUATIONS[path]
    assert G.chase_situation(make_state(**kwargs), self_min, opp_min) == path
    assert G.is_chase(path) == (path in G.CHASE_PATHS)


def test_paths_with_a_teammate_are_never_taken():
    # decisions C and F ask for a teammate: a lone goalie's flowchart never takes them
    result = simulate("agent2d", episodes=60, seed=5)
    assert result.decisions[G.PATH_A_F] == 0 and result.decisions[G.PATH_C] == 0
    assert result.decisions.sum() > 1000


def test_catch_when_the_ball_is_within_1_25_m_in_the_box():
    state = make_state(ball=(51.4, 0.3), keeper=(52.5, 0.0, 180.0))
    command = np.zeros(3)
    assert G.agent2d_goalie_command(state, command, new_table()) == G.PATH_CATCH
    assert command[0] == cmd.CATCH
    state[S.KEEPER + S.CATCH_BAN] = 2
    assert G.agent2d_goalie_command(state, command, new_table()) != G.PATH_CATCH


def test_no_catch_outside_the_shrunken_box():
    state = make_state(ball=(36.5, 0.0), keeper=(37.5, 0.0, 180.0))
    assert not G.can_catch(state)


def test_catch_direction_puts_the_ball_on_the_diagonal():
    state = make_state(ball=(51.3, 0.0), keeper=(52.5, 0.0, 180.0))
    assert G.catch_direction(state) == pytest.approx(np.degrees(np.arctan2(0.5, 1.2)))


def test_basic_move_stands_on_the_ball_line_in_front_of_the_goal():
    centre = make_state(ball=(10.0, 0.0), attacker=(9.5, 0.0, 0.0))
    assert G.basic_target(centre, 0) == pytest.approx((-49.8, 0.0))
    wide = make_state(ball=(30.0, 20.0), attacker=(29.5, 20.0, 0.0))
    tx, ty = G.basic_target(wide, 0)
    assert tx == -49.8 and -6.51 <= ty < 0.0  # own frame: the ball's side is -y'


def test_own_frame_is_a_half_turn():
    assert G.own(10.0, -3.0) == (-10.0, 3.0)
    assert G.own_angle(0.0) == 180.0
