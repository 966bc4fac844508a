"""The real-server side: log parsers on an excerpt of a real block (tests/data: the first 160
cycles of an intercept block, with the disabled Agent2D players' blocks removed from the game
log), agent/server alignment, the keeper agent's observation, keeperlab's learner driven from
outside the simulator, and the launcher's refusal of a folder that is not HFO."""

from pathlib import Path

import numpy as np
import pytest

from keeperlab.convergence import Convergence, convergence_point
from keeperlab.envs import hfo_defense_features
from keeperlab.kernels import observation as ko
from keeperlab.kernels import sarsa as ks
from keeperlab.kernels import state as S
from keeperlab.outcomes import Outcome
from keeperlab.reference import agent, logs, series
from keeperlab.reference.launcher import hfo_launcher, launcher_command, run_block
from keeperlab.sarsa import OnlineSarsa, SarsaKeeper, SarsaParams, evaluate, train
from keeperlab.simulator import KeeperAction, Trial

DATA = Path(__file__).parent / "data"


def test_trial_log_keeps_whole_rows_only():
    trials = logs.read_trial_log(DATA / "block.hfo")
    assert [t.trial for t in trials] == [1, 2, 3]  # the 4th row is half written
    assert trials[1] == logs.TrialRecord(2, 94, 137, 43, "CAPTURED_BY_DEFENSE",
                                         "CAPTURED_BY_DEFENSE-1")


def test_game_log_rows_hold_the_ball_and_both_players():
    game = logs.read_game_log(DATA / "block.rcg")
    assert game.cycle.iloc[0] == 1 and game.cycle.is_monotonic_increasing
    row = game[game.cycle == 5].iloc[0]
    assert (row.ball_x, row.ball_y) == (5.4222, 2.8582)
    assert (row.attacker_x, row.attacker_vy, row.attacker_body) == (0.6069, 0.3606, 72.511)
    assert (row.keeper_x, row.keeper_vx, row.keeper_stamina) == (51.0687, -0.333, 7890.0)
    assert row.keeper_view_width == 180 and row.attacker_n_dash == 3


def test_text_log_splits_body_commands_from_the_rest():
    text = logs.read_text_log(DATA / "block.rcl")
    dash = text[(text.cycle == 10) & (text.player == "attacker")].iloc[0]
    assert (dash.command, dash.arg1, dash.arg2, dash.turn_neck) == ("dash", 100.0, 0.0, 0.0)
    view = text[(text.cycle == 11) & (text.player == "keeper")].iloc[0]
    assert view.change_view == "normal high" and view.turn_neck == 120.0
    assert (text[text.cycle > 0].body_commands <= 1).all()  # cycle 0: the wait before play
    assert logs.split_commands('(kick 50 -12.5)(say "a(b")(done)')[0] == ("kick", ["50", "-12.5"])


def test_block_trace_puts_each_command_on_the_cycle_it_was_received():
    trials = logs.read_trial_log(DATA / "block.hfo")
    trace = logs.block_trace(logs.read_game_log(DATA / "block.rcg"),
                             logs.read_text_log(DATA / "block.rcl"), trials)
    first = trace[trace.trial == 1]
    assert first.t.iloc[0] == 1 and first.t.iloc[-1] == 93  # no show for cycle 0
    second = trace[trace.trial == 2]
    assert second.t.iloc[0] == 0 and second.cycle.iloc[0] == 94
    # a dash received at cycle c shows as the keeper's velocity at cycle c + 1
    dashes = trace[(trace.keeper_command == "dash") & (trace.keeper_arg1 == 100)]
    c = int(dashes.cycle.iloc[3])
    before, after = (trace[trace.cycle == c].iloc[0], trace[trace.cycle == c + 1].iloc[0])
    assert np.hypot(after.keeper_vx, after.keeper_vy) > np.hypot(before.keeper_vx,
                                                                 before.keeper_vy) * 0.4


def test_agent_trials_are_aligned_past_a_trial_it_missed():
    server = [logs.TrialRecord(1, 0, 60, 60, "GOAL", "GOAL-11"),
              logs.TrialRecord(2, 61, 62, 1, "OUT_OF_BOUNDS", "OUT_OF_BOUNDS"),
              logs.TrialRecord(3, 63, 120, 57, "CAPTURED_BY_DEFENSE", "CAPTURED_BY_DEFENSE-1")]
    agent_rows = [{"status": "Goal", "steps": "59"}, {"status": "CapturedByDefense",
                                                      "steps": "56"}]
    assert series.align_agent(server, agent_rows) == [(0, 0), (2, 1)]


def test_the_agent_sees_keeperlabs_six_variables_in_hfos_features():
    trial = Trial(seed=4)
    for _ in range(30):
        trial.step(KeeperAction.INTERCEPT)
    state = trial.state
    expected = np.zeros(6)
    ko.observe(state, expected)
    np.testing.assert_allclose(agent.observation(hfo_defense_features(state)), expected,
                               atol=1e-6)
    assert agent.metres(agent.INVALID, agent.X_LOW, agent.X_SPAN) is None
    x = agent.metres(hfo_defense_features(state)[agent.SELF_X], agent.X_LOW, agent.X_SPAN)
    assert x == pytest.approx(-state[S.KEEPER + S.PX], abs=1e-4)


def _online_run(seed, episodes, params):
    """keeperlab's learner driven cycle by cycle through Trial, as the real-server agent
    drives it: its first decision after HFO's NOOP steps, each on what the keeper perceives,
    each action held for the learner's interval with its reward summed cycle by cycle."""
    keeper = SarsaKeeper(params=params)
    trial = Trial(seed=seed)
    learner = OnlineSarsa(keeper, learn=True, rng=trial._policy)
    obs = np.zeros(6)
    outcomes = []
    for e in range(episodes):
        if e:
            trial.reset()
        while trial.cycle < trial.rules.agent_start_noops:  # HFO's NOOP steps
            trial.step(KeeperAction.NOOP)
        ks.keeper_observation(trial._state, trial._rules, obs)
        action = learner.start(obs)
        while action is not None:
            reward = learner.reward()
            for _ in range(learner.interval):
                outcome = trial.step(KeeperAction(action))
                reward.add(int(outcome))
                if outcome is not Outcome.IN_GAME:
                    break
            if outcome is not Outcome.IN_GAME:
                outcomes.append(int(outcome))
                action = learner.step(reward.total, None, cycles=reward.cycles)
            else:
                ks.keeper_observation(trial._state, trial._rules, obs)
                action = learner.step(reward.total, obs, cycles=reward.cycles)
    return keeper, outcomes


@pytest.mark.parametrize("params", [
    SarsaParams(),
    SarsaParams(decision_interval=5, discount="cycle", reward="hfo_defense", cycle_cost=0.001),
    SarsaParams(decision_interval=20)], ids=["paper", "interval-5-per-cycle-cost", "interval-20"])
def test_the_online_learner_is_the_simulators_learner(params):
    keeper, outcomes = _online_run(seed=5, episodes=12, params=params)
    reference = SarsaKeeper(params=params)
    result = evaluate(reference, 12, seed=5, learn=True, epsilon=reference.params.epsilon)
    assert outcomes == result.outcomes.tolist()
    np.testing.assert_array_equal(keeper.weights, reference.weights)


def test_a_decisions_reward_refuses_an_unknown_outcome():
    reward = OnlineSarsa(SarsaKeeper(), rng=np.random.default_rng(0)).reward()
    with pytest.raises(ValueError, match="outcome must be"):
        reward.add(7)


def test_settings_name_their_real_server_series():
    assert series.sarsa_folders(2) == ("sarsa-train-2", "sarsa-eval-2")
    assert series.sarsa_folders(1, {"discount": "cycle", "decision_interval": 5}) == (
        "sarsa-decision_interval-5_discount-cycle-train-1",
        "sarsa-decision_interval-5_discount-cycle-eval-1")
    with pytest.raises(ValueError, match="folder name"):
        series.settings_slug({"reward": "a/b"})


def test_the_agent_refuses_bad_params():
    with pytest.raises(SystemExit, match="--params"):
        agent._params('{"decision_interval": 0}')
    assert agent._params('{"decision_interval": 5}') == SarsaParams(decision_interval=5)


def test_online_learner_checks_its_input():
    learner = OnlineSarsa(SarsaKeeper(), rng=np.random.default_rng(0))
    with pytest.raises(RuntimeError, match="start"):
        learner.step(0.0, np.zeros(6))
    with pytest.raises(ValueError, match="obs must be 6 finite numbers"):
        learner.start(np.zeros(5))


def test_convergence_point_is_the_training_kernels_rule():
    convergence = Convergence(min_episodes=100, max_episodes=1500)
    keeper, training = train(seed=2, convergence=convergence)
    point = convergence_point(training.outcomes != int(Outcome.GOAL), convergence)
    assert point == (training.episodes if training.converged else None)
    assert convergence_point(np.ones(50, dtype=bool), Convergence()) is None


def test_a_folder_that_is_not_hfo_is_refused(tmp_path):
    with pytest.raises(ValueError, match="hfo_home .* is not an HFO installation"):
        hfo_launcher(tmp_path)
    with pytest.raises(ValueError, match="keeper must be one of"):
        run_block(tmp_path, "goalie", 1, 50, tmp_path / "out")
    with pytest.raises(ValueError, match="trials must be a positive integer"):
        run_block(tmp_path, "move", 1, 0, tmp_path / "out")


def test_launcher_command_is_hfos_defaults_with_the_keeper_and_logging():
    command = launcher_command("python3", "bin/HFO", "agent2d", 7, 50, "/o", 6000, False)
    assert command[3:] == ["--offense-npcs=1", "--defense-npcs=1", "--headless", "--no-logging",
                           "--hfo-logging", "--log-dir=/o", "--trials=50", "--seed=7",
                           "--port=6000"]
    recorded = launcher_command("python3", "bin/HFO", "random", 7, 50, "/o", 6000, True)
    assert "--no-logging" not in recorded and "--agent-play-goalie" in recorded
