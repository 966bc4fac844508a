"""Property tests of the simulator over random start states (hypothesis)."""

import math

import numpy as np
from builders import make_state
from hypothesis import given, settings
from hypothesis import strategies as st

from keeperlab import TrialRules
from keeperlab import constants as C
from keeperlab.kernels import state as S
from keeperlab.kernels import trial as kt

coordinate_x = st.floats(0.0, 52.0)
coordinate_y = st.floats(-33.0, 33.0)
angle = st.floats(-180.0, 180.0)
velocity = st.floats(-2.0, 2.0)

BALL_SPEED_BOUND = C.BALL_SPEED_MAX * (1 + C.BALL_RAND) * C.BALL_DECAY + 1e-9
PLAYER_SPEED_BOUND = C.PLAYER_SPEED_MAX * (1 + C.PLAYER_RAND) * C.PLAYER_DECAY + 1e-9


@settings(max_examples=60, deadline=None)
@given(bx=coordinate_x, by=coordinate_y, bvx=velocity, bvy=velocity, ax=coordinate_x,
       ay=coordinate_y, a_body=angle, kx=coordinate_x, ky=coordinate_y, k_body=angle,
       seed=st.integers(0, 2**32 - 1), policy=st.sampled_from([0, 1, kt.BEHAVIOUR_AGENT2D, kt.POLICY_RANDOM]))
def test_speeds_capped_positions_finite_and_trials_end(bx, by, bvx, bvy, ax, ay, a_body, kx, ky,
                                                       k_body, seed, policy):
    rules = TrialRules(trial_time=300).to_array()
    state = make_state(ball=(bx, by), ball_vel=(bvx, bvy), attacker=(ax, ay, a_body),
                       keeper=(kx, ky, k_body))
    world = np.random.default_rng(seed)
    policy_rng = np.random.default_rng(seed + 1)
    commands = np.zeros((2, 3))
    decisions = np.zeros(16, dtype=np.int64)
    scratch = kt.new_scratch()
    outcome = kt.IN_GAME
    cycles = 0
    while outcome == kt.IN_GAME:
        outcome = kt.step_cycle(state, rules, kt.policy_behaviour(policy, policy_rng), world,
                                commands, decisions, scratch)
        cycles += 1
        assert np.all(np.isfinite(state))
        assert math.hypot(state[S.BVX], state[S.BVY]) <= BALL_SPEED_BOUND
        for p in (S.ATTACKER, S.KEEPER):
            assert math.hypot(state[p + S.PVX], state[p + S.PVY]) <= PLAYER_SPEED_BOUND
            assert 0.0 <= state[p + S.STAMINA] <= C.STAMINA_MAX
        assert cycles <= 301
    assert outcome in (1, 2, 3, 4)


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), trial_time=st.integers(1, 200),
       untouched=st.integers(1, 100))
def test_whole_trials_end_within_the_frame_limit(seed, trial_time, untouched):
    rules = TrialRules(trial_time=trial_time, untouched_time=untouched).to_array()
    generators = [np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(3)]
    outcomes, cycles, _ = kt.run_trials(rules, kt.POLICY_RANDOM, 5, *generators)
    assert np.all((outcomes >= 1) & (outcomes <= 4))
    assert np.all((cycles >= 1) & (cycles <= trial_time + 1))


@settings(max_examples=200, deadline=None)
@given(bx=coordinate_x, by=coordinate_y, bvx=velocity, bvy=velocity, ax=coordinate_x,
       ay=coordinate_y, a_body=angle, kx=coordinate_x, ky=coordinate_y, k_body=angle)
def test_attacker_never_kicks_an_unkickable_ball_and_catches_stay_in_reach(
        bx, by, bvx, bvy, ax, ay, a_body, kx, ky, k_body):
    from keeperlab.kernels import attacker, goalie, physics
    from keeperlab.kernels import commands as cmd
    from keeperlab.kernels.intercept_table import new_table

    state = make_state(ball=(bx, by), ball_vel=(bvx, bvy), attacker=(ax, ay, a_body),
                       keeper=(kx, ky, k_body))
    command = np.zeros(3)
    attacker.attacker_command(state.copy(), command)
    ball_distance = math.hypot(bx - ax, by - ay)
    if command[0] == cmd.KICK:
        assert ball_distance <= C.KICKABLE_AREA
    keeper_distance = math.hypot(bx - kx, by - ky)
    goalie.agent2d_goalie_command(state.copy(), command, new_table())
    if command[0] == cmd.CATCH:
        assert keeper_distance < C.GOALIE_CATCH_DISTANCE
    for direction in (-60.0, -22.6, 0.0, 22.6, 60.0):
        trial = state.copy()
        if physics.catch(trial, S.KEEPER, direction):
            assert keeper_distance <= C.CATCHABLE_REACH + 1e-9


@settings(max_examples=200, deadline=None)
@given(x=st.floats(-60, 60), y=st.floats(-40, 40), px=st.floats(-60, 60), py=st.floats(-40, 40),
       keeper_near=st.booleans(), turnover=st.integers(0, 3), untouched=st.integers(0, 150))
def test_referee_returns_exactly_one_outcome(x, y, px, py, keeper_near, turnover, untouched):
    from keeperlab.kernels import referee

    rules = TrialRules().to_array()
    state = make_state(ball=(x, y), attacker=(px, py, 0.0),
                       keeper=(x + 0.5, y, 0.0) if keeper_near else (52.5, 0.0, 180.0))
    state[S.PREV_BX], state[S.PREV_BY] = px, py
    state[S.TURNOVER] = turnover
    state[S.UNTOUCHED] = untouched
    outcome = referee.analyse(state, rules)
    assert outcome in (0, 1, 2, 3, 4)
    assert state[S.OUTCOME] == outcome
    # the outcome is the first condition that holds, in HFO's order
    conditions = [referee.is_goal(px, py, x, y), not referee.in_hfo_area(px, py),
                  turnover >= 2, untouched > 100]
    if any(conditions):
        assert outcome == [1, 3, 2, 4][conditions.index(True)]
