"""HFO's referee: each end condition from a constructed state, and the trial reset (§2)."""

import numpy as np
import pytest
from builders import make_state

from keeperlab import TrialRules
from keeperlab.kernels import referee as R
from keeperlab.kernels import state as S
from keeperlab.kernels.trial import new_state


def analyse_at(state, rules, ball, prev=None):
    state[S.BX], state[S.BY] = ball
    if prev is not None:
        state[S.PREV_BX], state[S.PREV_BY] = prev
    return R.analyse(state, rules)


def test_goal_when_the_path_crosses_the_line_between_the_posts(rules):
    state = make_state(ball=(52.0, 0.0), keeper=(45.0, 10.0, 180.0))
    assert analyse_at(state, rules, (52.7, 3.0), prev=(52.4, 2.0)) == R.GOAL


def test_wide_shot_is_out_of_bounds_one_cycle_late(rules):
    state = make_state(ball=(52.0, 10.0))
    assert analyse_at(state, rules, (53.0, 10.0), prev=(52.4, 10.0)) == R.IN_GAME
    assert analyse_at(state, rules, (54.0, 10.0)) == R.OUT_OF_BOUNDS


def test_leaving_across_the_midline_is_out_of_bounds_one_cycle_late(rules):
    state = make_state(ball=(0.2, 0.0))
    assert analyse_at(state, rules, (-0.3, 0.0)) == R.IN_GAME
    assert analyse_at(state, rules, (-0.5, 0.0)) == R.OUT_OF_BOUNDS


def test_ball_stopping_inside_the_goal_mouth_is_out_of_bounds(rules):
    state = make_state(ball=(52.4, 0.0), keeper=(45.0, 10.0, 180.0))
    assert analyse_at(state, rules, (52.55, 0.0)) == R.IN_GAME  # not past 52.585
    assert analyse_at(state, rules, (52.55, 0.0)) == R.OUT_OF_BOUNDS


def test_keeper_within_kickable_distance_captures_at_once(rules):
    state = make_state(ball=(50.0, 0.0), keeper=(51.0, 0.0, 180.0))
    assert R.analyse(state, rules) == R.CAPTURED_BY_DEFENSE


def test_capture_needs_strictly_less_than_kickable_distance(rules):
    state = make_state(ball=(50.0, 0.0), keeper=(51.09, 0.0, 180.0))
    assert R.analyse(state, rules) == R.IN_GAME


def test_attacker_touch_resets_untouched_counter(rules):
    state = make_state(ball=(10.0, 0.0), attacker=(9.5, 0.0, 0.0))
    state[S.UNTOUCHED] = 50
    assert R.analyse(state, rules) == R.IN_GAME
    assert state[S.UNTOUCHED] == 0
    assert state[S.HOLDER] == S.HOLDER_ATTACKER


def test_out_of_time_after_100_untouched_cycles(rules):
    state = make_state(ball=(10.0, 0.0), attacker=(0.0, 20.0, 0.0))
    outcomes = [R.analyse(state, rules) for _ in range(102)]
    assert outcomes[:101] == [R.IN_GAME] * 101
    assert outcomes[101] == R.OUT_OF_TIME


def test_out_of_time_after_the_trial_time(rules):
    short = TrialRules(trial_time=5).to_array()
    state = make_state(ball=(10.0, 0.0), attacker=(9.5, 0.0, 0.0))
    outcomes = [R.analyse(state, short) for _ in range(6)]
    assert outcomes == [R.IN_GAME] * 5 + [R.OUT_OF_TIME]


def test_goal_is_checked_before_capture(rules):
    state = make_state(ball=(52.4, 0.0), keeper=(52.8, 0.0, 180.0))
    assert analyse_at(state, rules, (52.7, 0.0), prev=(52.4, 0.0)) == R.GOAL


def test_reset_distributions(rules):
    rng = np.random.default_rng(3)
    state = new_state()
    balls, attackers = [], []
    for _ in range(3000):
        R.reset_field(state, rules, rng)
        balls.append((state[S.BX], state[S.BY]))
        attackers.append((state[S.ATTACKER + S.PX], state[S.ATTACKER + S.PY]))
        assert (state[S.KEEPER + S.PX], state[S.KEEPER + S.PY]) == (52.5, 0.0)
        assert state[S.KEEPER + S.STAMINA] == 8000.0
    balls, attackers = np.array(balls), np.array(attackers)
    assert balls[:, 0].min() >= 0.0 and balls[:, 0].max() <= 10.5
    assert balls[:, 1].min() >= -27.2 and balls[:, 1].max() <= 27.2
    assert balls[:, 0].mean() == pytest.approx(5.25, abs=0.2)
    assert attackers[:, 0].min() >= -0.1 and attackers[:, 0].max() <= 52.5
    assert np.abs(attackers[:, 1]).max() <= 27.2
    gap = np.hypot(*(attackers - balls).T)
    assert gap.min() < 3.0 and gap.max() > 20.0


def test_offense_on_ball_places_the_attacker_behind_the_ball():
    rules = TrialRules(offense_on_ball=1).to_array()
    state = new_state()
    R.reset_field(state, rules, np.random.default_rng(0))
    assert state[S.ATTACKER + S.PX] == pytest.approx(state[S.BX] - 0.1)
    assert state[S.ATTACKER + S.PY] == state[S.BY]


def test_body_angles_carry_over_between_trials(rules):
    state = new_state()
    rng = np.random.default_rng(0)
    R.reset_field(state, rules, rng)
    assert state[S.KEEPER + S.BODY] == 180.0
    state[S.KEEPER + S.BODY] = 33.0
    state[S.CYCLE] = 10
    R.reset_field(state, rules, rng)
    assert state[S.KEEPER + S.BODY] == 33.0
    fresh = TrialRules(carry_body_angle=False).to_array()
    state[S.CYCLE] = 10
    R.reset_field(state, fresh, rng)
    assert state[S.KEEPER + S.BODY] == 180.0
