"""The keeper's interception table (keeperlab.kernels.intercept_table) and the interception
search cut where Body_Intercept2009 stops reading it: what they hold is what the separate,
full searches give, on the states of recorded trials."""

import numpy as np
import pytest

from keeperlab import TrialRules
from keeperlab.kernels import intercept_table as T
from keeperlab.kernels import self_intercept as I
from keeperlab.kernels import state as S
from keeperlab.kernels import trial as kt
from keeperlab.kernels.keeper_actions import keeper_reach_for_opponent
from keeperlab.simulator import KEEPERS, generators

K, A = S.KEEPER, S.ATTACKER


@pytest.fixture(scope="module")
def states():
    rows, _, _ = kt.record_trials(TrialRules().to_array(), KEEPERS["random"], 6, *generators(3))
    return rows[:, :S.STATE_SIZE]


def _search(state, p, goalie, toward, opp_min):
    out = np.empty((I.MAX_CANDIDATES, I.N_FIELDS))
    return out, I.self_intercept(state, p, goalie, toward, out, False, opp_min)


def _command(state, p, goalie, toward, opp_min, out, n):
    command = np.zeros(3)
    I.intercept_with(state, p, goalie, toward, opp_min, out, n, command)
    return command


@pytest.mark.parametrize("player", ["keeper", "attacker"])
def test_the_cut_search_gives_body_intercept2009_the_same_choice(states, player):
    p, goalie, toward = (K, True, 52.5) if player == "keeper" else (A, False, -52.5)
    shorter = 0
    for state in states:
        opp_min = T.attacker_reach(state) if goalie else keeper_reach_for_opponent(state)
        full, n_full = _search(state, p, goalie, toward, I.NO_OPPONENT)
        cut, n_cut = _search(state, p, goalie, toward, opp_min)
        assert 0 < n_cut <= n_full
        assert np.array_equal(cut[:n_cut], full[:n_cut])  # a prefix of the full search
        i_full = I.best_intercept(state, p, goalie, toward, opp_min, full, n_full)
        i_cut = I.best_intercept(state, p, goalie, toward, opp_min, cut, n_cut)
        assert np.array_equal(full[i_full], cut[i_cut])
        assert np.array_equal(_command(state, p, goalie, toward, opp_min, full, n_full),
                              _command(state, p, goalie, toward, opp_min, cut, n_cut))
        shorter += n_cut < n_full
    assert shorter > 0.2 * len(states)  # the cut does cut


@pytest.mark.parametrize("player", ["keeper", "attacker"])
def test_a_first_candidate_search_goes_on_as_the_whole_search(states, player):
    p, goalie, toward = (K, True, 52.5) if player == "keeper" else (A, False, -52.5)
    for state in states:
        out = np.empty((I.MAX_CANDIDATES, I.N_FIELDS))
        first = I.self_intercept(state, p, goalie, toward, out, True)
        n = I.resume_intercept(state, p, goalie, toward, out, first, 9)
        whole, n_whole = _search(state, p, goalie, toward, 9)
        assert n == n_whole and np.array_equal(out[:n], whole[:n])


def test_unused_from_follows_best_intercepts_rules():
    # 0.7 x opp_min for any player; a goalie's box candidates until opp_min - 1
    assert not I.unused_from(6, False, 10) and I.unused_from(7, False, 10)
    assert not I.unused_from(8, True, 10) and I.unused_from(9, True, 10)
    assert not I.unused_from(29, False, I.NO_OPPONENT)


def test_the_table_holds_what_the_separate_searches_give(states):
    for state in states:
        table = T.new_table()
        assert T.opponent_reach(state, table) == T.attacker_reach(state)
        assert T.self_reach(state, table) == T.keeper_self_min(state)
        assert table[0][T.N_ROWS] == T.UNKNOWN  # the reach alone searches no further
        out, n_cut = _search(state, K, True, 52.5, T.attacker_reach(state))
        n = T.candidates(state, table)  # goes on with the reach's search
        assert n == n_cut and np.array_equal(table[1][:n], out[:n])
        table = T.new_table()
        n = T.candidates(state, table)  # candidates first: the reach from their first row
        assert table[0][T.SELF_MIN] == T.keeper_self_min(state)
        assert n == n_cut and np.array_equal(table[1][:n], out[:n])
        assert T.candidates(state, table) == n  # computed once
