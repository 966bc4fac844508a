"""The comparison machinery of paper/validation.md, checked where the answer is known: the
simulator's own traces against its own physics, textbook intervals, and hand-made traces."""

import math

import numpy as np
import pandas as pd
import pytest

from keeperlab import validation as v
from keeperlab.reference.study import compare_blocks, compare_trials
from keeperlab.rules import TrialRules


@pytest.fixture(scope="module")
def noisy_trace():
    return v.simulated("random", 40, 11)[0]


def test_the_simulators_own_steps_stay_inside_the_noise_bound(noisy_trace):
    steps = v.one_step(noisy_trace)
    ordinary = steps[~steps.special]
    assert len(ordinary) > 2000
    for name in ("ball", "attacker", "keeper"):
        moving = ordinary[ordinary[f"{name}_bound"] > 1e-3]
        assert (moving[f"{name}_ratio"] <= 1.0 + 1e-9).all()
        # the noise radius is uniform on [0, bound]: its median is near 0.5
        assert 0.4 < moving[f"{name}_ratio"].median() < 0.6
    turns = ordinary.keeper_turn_ratio.dropna()
    assert len(turns) > 50 and (turns <= 1.0 + 1e-6).all()


def test_without_noise_the_replay_is_exact():
    trace = v.simulated("agent2d", 10, 3, TrialRules(noise=False))[0]
    steps = v.one_step(trace)
    ordinary = steps[~steps.special]
    for name in ("ball", "attacker", "keeper"):
        assert ordinary[f"{name}_residual"].max() < 1e-9


def test_the_tackle_freeze_counts_down_within_a_trial_and_does_not_restart():
    # trial 1: tackles at t 2 (starts 10 cycles), 5 (frozen: refused), 13 (runs out at 12:
    # starts again); trial 2 starts clear although trial 1's last freeze still ran
    t = [0, 1, 2, 3, 4, 5, 6, 12, 13, 14, 0, 1]
    command = ["", "", "tackle", "", "", "tackle", "", "", "tackle", "", "", ""]
    trace = pd.DataFrame({"trial": [1] * 10 + [2] * 2, "t": t, "keeper_command": command})
    left = v._countdown(trace, "keeper", "tackle", 10)
    assert left.tolist() == [0, 0, 0, 9, 8, 7, 6, 0, 0, 9, 0, 0]


def test_a_recorded_row_replays_as_the_whole_state_vector_it_stands_for(noisy_trace):
    from keeperlab.kernels import replay
    from keeperlab.kernels import state as layout

    rows = noisy_trace.head(300).reset_index(drop=True)
    states = v.trace_states(rows)
    assert states.shape == (300, layout.RECORDED_FIELDS)
    whole = np.zeros((300, layout.STATE_SIZE))
    whole[:, :layout.RECORDED_FIELDS] = states
    commands = np.stack([v.trace_commands(rows, "attacker"), v.trace_commands(rows, "keeper")],
                        axis=1)
    short = replay.physics_steps(states, commands, np.random.default_rng(0), 0.0)
    full = replay.physics_steps(whole, commands, np.random.default_rng(0), 0.0)
    for a, b in zip(short[:2], full[:2], strict=True):
        assert np.array_equal(a, b[:, :layout.RECORDED_FIELDS])
    assert np.array_equal(short[2], full[2])
    for a, b in zip(replay.attacker_commands(states), replay.attacker_commands(whole),
                    strict=True):
        assert np.array_equal(a, b)
    with pytest.raises(ValueError, match="more columns"):
        replay.attacker_commands(np.zeros((1, layout.STATE_SIZE + 1)))


def test_wilson_and_newcombe_intervals_match_the_textbook():
    low, high = v.wilson(5, 10)
    assert (round(low, 4), round(high, 4)) == (0.2366, 0.7634)
    # Newcombe (1998), method 10: 56/70 against 48/80
    outcomes = lambda saves, n: np.array(["CAPTURED_BY_DEFENSE"] * saves + ["GOAL"] * (n - saves))  # noqa: E731
    r = compare_trials(outcomes(56, 70), outcomes(48, 80), "a", "b")
    assert (round(r.ci_low, 4), round(r.ci_high, 4)) == (0.0524, 0.3339)
    assert r.difference == pytest.approx(0.2) and r.p_value < 0.01


def test_block_comparison_is_one_sided_and_reproducible():
    better = np.array([12, 14, 11, 13, 15, 12, 14, 13])
    worse = np.array([8, 9, 10, 7, 9, 8, 10, 9])
    a = compare_blocks(better, worse, "x", "y", seed=1)
    assert a == compare_blocks(better, worse, "x", "y", seed=1)
    assert a.p_value < 0.01 and a.difference == pytest.approx(4.25)
    assert compare_blocks(worse, better, "y", "x", seed=1).p_value > 0.9


def _trials(system, keeper, outcomes):
    return pd.DataFrame({"system": system, "keeper": keeper, "outcome": outcomes,
                         "cycles": np.arange(len(outcomes)) + 50})


def test_rate_tables_and_target_verdicts():
    trials = pd.concat([_trials("real", "k", ["GOAL"] * 60 + ["CAPTURED_BY_DEFENSE"] * 40),
                        _trials("simulator", "k", ["GOAL"] * 62 + ["CAPTURED_BY_DEFENSE"] * 36
                                + ["OUT_OF_BOUNDS"] * 2)])
    table = v.outcome_table(trials)
    real = table[table.system == "real"].iloc[0]
    assert real["success %"] == 40 and real["CAPTURED_BY_DEFENSE %"] == 40
    tests = v.rate_tests(trials)
    assert tests["success gap (points)"].iloc[0] == pytest.approx(-2.0)
    assert tests["largest share gap (points)"].iloc[0] == pytest.approx(4.0)
    verdict = v.verdicts(table, tests).iloc[0]
    assert verdict["inside the targets"] == "yes"
    worse = pd.concat([trials[trials.system == "real"],
                       _trials("simulator", "k", ["GOAL"] * 50 + ["CAPTURED_BY_DEFENSE"] * 50)])
    assert v.verdicts(v.outcome_table(worse), v.rate_tests(worse)).iloc[0][
        "inside the targets"] == "no (success, share)"


def _row(**values):
    base = {"trial": 1, "t": 0, "ball_x": 40.0, "ball_y": 0.0, "ball_vx": 0.0, "ball_vy": 0.0,
            "attacker_x": 39.6, "attacker_y": 0.0, "keeper_x": 50.0, "keeper_y": 1.0,
            "attacker_command": "kick", "keeper_command": "dash"}
    base.update(values)
    return base


def test_a_shot_is_a_fast_kick_toward_the_mouth():
    trace = pd.DataFrame([
        _row(t=0), _row(t=1, ball_x=42.8, ball_vx=2.8 * 0.94, attacker_command="dash"),
        _row(t=2, ball_x=45.0, ball_vx=2.0, attacker_command="kick"),
        _row(t=3, ball_x=45.9, ball_vx=0.9 * 0.94, ball_vy=0.9 * 0.94, attacker_command="")])
    kicks = v.kicks(trace)
    assert kicks.shot.tolist() == [True, False]
    assert kicks.speed.iloc[0] == pytest.approx(2.8)
    assert kicks.keeper_from_line.iloc[0] == pytest.approx(2.5)
    assert kicks.angle_to_keeper.iloc[0] == pytest.approx(math.degrees(math.atan2(1, 10)))


def test_catches_count_those_before_the_last_cycle_and_those_that_stop_the_ball():
    # keeper at (50, 0) facing -x; the ball 1.1 m in front: inside the rectangle for a catch
    # straight ahead, outside for one 90 deg off
    ahead = dict(keeper_x=50.0, keeper_y=0.0, keeper_body=180.0, ball_x=48.9, ball_y=0.0,
                 keeper_command="catch", keeper_arg1=0.0)
    trace = pd.DataFrame([
        _row(trial=1, t=0, **ahead), _row(trial=1, t=1, ball_x=49.4, keeper_x=49.6),
        _row(trial=2, t=0, **{**ahead, "keeper_arg1": 90.0}), _row(trial=2, t=1, ball_x=51.0),
        _row(trial=2, t=2, ball_x=53.0, keeper_command=""),
        _row(trial=3, t=0, **ahead)])  # a catch in the last cycle: not counted
    outcomes = pd.DataFrame({"trial": [1, 2, 3],
                             "outcome": ["CAPTURED_BY_DEFENSE", "GOAL", "CAPTURED_BY_DEFENSE"]})
    row = v.catch_table({("real", "agent2d"): trace}, {("real", "agent2d"): outcomes}).iloc[0]
    assert row["catches per 100 trials"] == pytest.approx(200 / 3)
    assert row["ball in the rectangle %"] == pytest.approx(50.0)
    assert row["of those, captured next cycle %"] == pytest.approx(100.0)


@pytest.mark.parametrize("perception", ["librcsc", "world"])
def test_duel_states_played_out_give_the_simulators_own_rates(perception):
    # a duel state rebuilt from a trace's row and played on must behave as the trial did.
    # Missing state once showed as 7 % goals against 29 % (the attacker's belief, the holder);
    # beliefs set to the row itself rather than to the cycle before it (believe_recorded) as
    # 44.6 % against 56.3 % under "librcsc": the attacker took the moving ball for one at rest
    rules = TrialRules(perception=perception)
    trace, trials = v.simulated("intercept", 300, 5, rules)
    first = v.duels(trace).merge(trials[["trial", "outcome"]], on="trial")
    assert len(first) > 200
    attacker = np.hypot(first.ball_x - first.attacker_x, first.ball_y - first.attacker_y)
    keeper = np.hypot(first.ball_x - first.keeper_x, first.ball_y - first.keeper_y)
    assert (attacker <= 1.085).all() and (keeper < v.DUEL_DISTANCE).all()
    played = v.play_out(first, "intercept", rules, repeats=4, seed=1)
    assert played.sum() == pytest.approx(100.0)
    own = 100.0 * float((first.outcome == "GOAL").mean())
    assert abs(played["GOAL"] - own) < 6.0
    assert played.equals(v.play_out(first, "intercept", rules, repeats=4, seed=1))


def test_a_smoke_run_reads_the_first_recorded_trials_and_refuses_a_bad_count():
    frame = pd.DataFrame({"seed": [102, 101, 101, 103, 101], "trial": [1, 2, 2, 1, 1],
                          "t": [0, 0, 1, 0, 0]})
    first = v._first_trials(frame, ["seed", "trial"], 2)
    assert sorted(set(zip(first.seed, first.trial, strict=True))) == [(101, 1), (101, 2)]
    assert len(first) == 3  # both rows of (101, 2)
    with pytest.raises(ValueError, match="recorded"):
        v.run(trials=1, recorded=0)
