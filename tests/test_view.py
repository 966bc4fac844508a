"""The keeper's view width: View_Tactical's request after each decision and librcsc's see
synchronisation (keeperlab.kernels.view)."""

import numpy as np
from builders import make_state

from keeperlab.kernels import state as S
from keeperlab.kernels import view as V
from keeperlab.kernels import world_model as W
from keeperlab.kernels.intercept_table import new_table

NOOP = np.zeros(3)


def _fresh(ball=(45.0, 0.0), keeper=(50.0, 0.0, 180.0), ball_vel=(0.0, 0.0)):
    state = make_state(ball=ball, keeper=keeper, ball_vel=ball_vel, attacker=(44.0, 0.0, 0.0))
    W.reset_beliefs(state, True)
    return state


def _widths(state, synch, cycles):
    """The view width each see arrives with, and whether each cycle has one."""
    seen = np.empty_like(state)
    widths, sees = [], []
    for t in range(cycles):
        W.update_beliefs(state, t, synch, np.random.default_rng(t))
        sees.append(state[S.WM_SAW] > 0.0)
        if state[S.WM_SAW] > 0.0:
            widths.append(int(state[S.WM_VIEW]))
        W.believed_state(state, seen)
        V.choose_view(state, seen, NOOP, synch, new_table())
    return widths, sees


def test_the_agent_sees_every_cycle_its_view_normal_one_see_in_three():
    # the real INTERCEPT keeper's recorded widths cycle 90, 45, 45 degrees with a near ball
    widths, sees = _widths(_fresh(), False, 12)
    assert all(sees)
    assert widths[3:12] == [W.NORMAL, W.NARROW, W.NARROW] * 3 or \
        widths[3:12] == [W.NARROW, W.NORMAL, W.NARROW] * 3 or \
        widths[3:12] == [W.NARROW, W.NARROW, W.NORMAL] * 3


def test_the_npc_goalie_stays_narrow_with_a_near_ball():
    widths, sees = _widths(_fresh(), True, 6)
    assert all(sees) and set(widths) == {W.NARROW}


def test_a_far_ball_asks_for_a_wider_view():
    seen = _fresh(ball=(25.0, 0.0))
    assert V.tactical_view(seen, NOOP, False, 50.0, new_table()) == W.NORMAL  # beyond 20 m
    seen = _fresh(ball=(5.0, 0.0))
    assert V.tactical_view(seen, NOOP, False, 50.0, new_table()) == W.WIDE  # beyond 40 m


def test_the_goalie_widens_for_a_ball_beyond_its_necks_reach():
    # ball 15 m away, behind the keeper (which faces the ball's opposite side)
    behind = _fresh(ball=(35.0, 0.0), keeper=(50.0, 0.0, 0.0))
    assert V.tactical_view(behind, NOOP, False, 50.0, new_table()) == W.WIDE
    # 115 deg off the body: past maxneckang + 45 / 2 - 3, short of + 90 / 2 - 3: NORMAL
    side = _fresh(ball=(50.0 - 15.0 * np.cos(np.radians(65.0)), -15.0 * np.sin(np.radians(65.0))),
                  keeper=(50.0, 0.0, 0.0))
    assert V.tactical_view(side, NOOP, False, 50.0, new_table()) == W.NORMAL
    assert V.tactical_view(side, NOOP, True, 50.0, new_table()) == W.NARROW  # 60 / 120 deg cones


def test_a_change_is_granted_only_with_a_see_and_in_synch():
    assert not V.may_change_view(W.NARROW, False, 0.0)  # would see after the decision
    assert V.may_change_view(W.NARROW, False, 25.0) and V.may_change_view(W.NARROW, False, 50.0)
    assert not V.may_change_view(W.NORMAL, False, 25.0)
    assert V.may_change_view(W.NORMAL, False, 0.0) and V.may_change_view(W.WIDE, False, 0.0)
    assert V.may_change_view(W.NARROW, True, 0.0)
    state = _fresh(ball=(25.0, 0.0))
    seen = state.copy()
    state[S.WM_SAW] = 0.0  # no see this cycle: the view stays
    V.choose_view(state, seen, NOOP, False, new_table())
    assert state[S.WM_VIEW] == W.NARROW


def test_the_queued_next_self_follows_the_command():
    state = _fresh(keeper=(50.0, 0.0, 180.0))
    x, y, body = V.queued_next_self(state, np.array([1.0, 100.0, 0.0]))  # dash 100
    assert np.isclose(x, 50.0 - 0.6) and np.isclose(y, 0.0) and body == 180.0
    x, y, body = V.queued_next_self(state, np.array([2.0, 30.0, 0.0]))  # turn 30 at rest
    assert (x, y) == (50.0, 0.0) and np.isclose(body, -150.0)
