"""Sarsa(lambda): one update computed by hand on a tiny chain for both trace kinds, learning
on a toy task, training and evaluation plumbing, and the keeper file."""

import numpy as np
import pytest

from keeperlab import Convergence, SarsaKeeper, SarsaParams, TileCoder, TrialRules, evaluate, train
from keeperlab.kernels import sarsa as ks


def learner(kind, alpha=0.5, gamma=0.9, lam=0.8):
    return SarsaParams(alpha=alpha, gamma=gamma, lam=lam,
                       traces="accumulating" if kind == ks.ACCUMULATING else "replacing"
                       ).to_array()


def run_chain(kind, visits):
    """A chain s0 -> s1 -> s0 -> terminal with one feature per state (s0: 0, s1: 1), always
    action 0, reward 1 at the end; returns the weights after the episode."""
    weights = np.zeros((2, 2))
    traces = ks.new_traces(weights.size)
    params = learner(kind)
    states = visits
    for k, s in enumerate(states):
        terminal = k == len(states) - 1
        active = np.array([s], dtype=np.int64)
        next_q = 0.0 if terminal else weights[0, states[k + 1]]
        ks.learn_step(weights, traces, 0, active, 1, 1.0 if terminal else 0.0, terminal, next_q,
                      params, 0.9)
    return weights


def test_one_episode_by_hand_accumulating():
    # steps: (s0, r0) (s1, r0) (s0, r1, terminal); alpha .5, gamma .9, lambda .8; w starts 0.
    # Step 1 and 2 have delta 0. Step 3: z(s0) = 0.72 * 0.72... computed below.
    w = run_chain(ks.ACCUMULATING, [0, 1, 0])
    # traces before step 3: z0 = 1 * (0.72)^2 + 1 = 1.5184, z1 = 1 * 0.72 = 0.72
    # delta = 1 - 0 = 1, w += 0.5 * delta * z
    assert w[0, 0] == pytest.approx(0.5 * 1.5184)
    assert w[0, 1] == pytest.approx(0.5 * 0.72)
    assert np.all(w[1] == 0.0)


def test_one_episode_by_hand_replacing():
    w = run_chain(ks.REPLACING, [0, 1, 0])
    # replacing resets z0 to 1 at the revisit: z0 = 1, z1 = 0.72
    assert w[0, 0] == pytest.approx(0.5)
    assert w[0, 1] == pytest.approx(0.5 * 0.72)


def test_step_size_is_divided_by_active_features():
    weights = np.zeros((2, 4))
    traces = ks.new_traces(weights.size)
    active = np.array([0, 3], dtype=np.int64)
    ks.learn_step(weights, traces, 1, active, 2, -1.0, True, 0.0, learner(ks.REPLACING), 0.9)
    assert weights[1].tolist() == [-0.25, 0.0, 0.0, -0.25]


def test_trace_cutoff_drops_small_traces():
    slot, pair, value, count = ks.new_traces(4)
    ks.mark_traces(slot, pair, value, count, 0, np.array([1], dtype=np.int64), 1, 2,
                   ks.REPLACING)
    ks.decay_traces(slot, pair, value, count, 0.5, 0.01)
    assert count[0] == 1 and value[0] == 0.5
    for _ in range(6):
        ks.decay_traces(slot, pair, value, count, 0.5, 0.01)
    assert count[0] == 0 and slot[1] == -1


def test_learns_the_better_action_on_a_toy_task():
    """One state, two actions: action 1 ends with +1, action 0 with -1."""
    rng = np.random.default_rng(0)
    weights = np.zeros((2, 1))
    traces = ks.new_traces(weights.size)
    params = SarsaParams(alpha=0.1, epsilon=0.2).to_array()
    active = np.zeros(1, dtype=np.int64)
    for _ in range(200):
        ks.clear_traces(traces[0], traces[1], traces[3])
        action = ks.epsilon_greedy(weights, active, 1, 0.2, rng)
        ks.learn_step(weights, traces, action, active, 1, 1.0 if action == 1 else -1.0, True,
                      0.0, params, 0.9)
    assert ks.epsilon_greedy(weights, active, 1, 0.0, rng) == 1
    assert weights[1, 0] > 0.5 > -0.5 > weights[0, 0]


def test_greedy_ties_are_broken_at_random():
    rng = np.random.default_rng(1)
    weights = np.zeros((2, 1))
    active = np.zeros(1, dtype=np.int64)
    picks = [ks.epsilon_greedy(weights, active, 1, 0.0, rng) for _ in range(200)]
    assert 60 < sum(picks) < 140


def test_rewards():
    assert [ks.reward(o) for o in range(5)] == [0.0, -1.0, 1.0, 1.0, 1.0]


@pytest.mark.parametrize("representation", ["tiles", "table"])
def test_training_runs_and_reproduces(representation, tmp_path):
    params = SarsaParams(representation=representation)
    conv = Convergence(max_episodes=60, min_episodes=20, patience=2)
    keeper, training = train(seed=3, params=params, convergence=conv)
    again, training_again = train(seed=3, params=params, convergence=conv)
    np.testing.assert_array_equal(keeper.weights, again.weights)
    np.testing.assert_array_equal(training.curve, training_again.curve)
    assert 20 <= training.episodes <= 60 and training.curve.size == training.episodes // 10
    assert np.any(keeper.weights != 0.0)
    path = tmp_path / "keeper.npz"
    keeper.save(path)
    loaded = SarsaKeeper.load(path)
    np.testing.assert_array_equal(loaded.weights, keeper.weights)
    assert loaded.params == keeper.params
    before = loaded.weights.copy()
    a = evaluate(loaded, episodes=10, seed=5)
    b = evaluate(loaded, episodes=10, seed=5)
    np.testing.assert_array_equal(a.outcomes, b.outcomes)
    np.testing.assert_array_equal(loaded.weights, before)  # learning off by default
    evaluate(loaded, episodes=5, seed=5, learn=True)
    assert not np.array_equal(loaded.weights, before)


def test_training_reports_the_length_of_each_of_its_trials():
    params = SarsaParams()
    _, training = train(seed=3, params=params,
                        convergence=Convergence(max_episodes=40, min_episodes=40))
    # the same trials: a fresh keeper learning from the same seed with the training's epsilon
    replay = evaluate(SarsaKeeper(params=params), episodes=training.episodes, seed=3,
                      learn=True, epsilon=params.epsilon)
    np.testing.assert_array_equal(training.outcomes, replay.outcomes)
    np.testing.assert_array_equal(training.cycles, replay.cycles)
    assert training.cycles.size == 40 and training.cycles.min() >= 1
    summary = training.summary()
    assert summary["cycles"] == int(training.cycles.sum())
    assert summary["cycles_per_second"] == training.cycles.sum() / training.seconds


def test_unconverged_training_says_so():
    _, training = train(seed=0, convergence=Convergence(max_episodes=30, min_episodes=30))
    assert training.episodes == 30 and not training.converged


@pytest.mark.parametrize("bad", [dict(alpha=0.0), dict(alpha=2.0), dict(gamma=1.5),
                                 dict(lam=-0.1), dict(epsilon=1.1), dict(traces="dutch"),
                                 dict(decision_interval=0), dict(representation="net"),
                                 dict(discount="trial"), dict(trace_cut="peng"),
                                 dict(bias=1), dict(reward="shaped"), dict(cycle_cost=-0.1)])
def test_bad_params_name_the_parameter(bad):
    with pytest.raises(ValueError, match=next(iter(bad))):
        SarsaParams(**bad)


def test_unreadable_weights_file(tmp_path):
    path = tmp_path / "junk.npz"
    path.write_bytes(b"not a keeper")
    with pytest.raises(ValueError, match="junk.npz"):
        SarsaKeeper.load(path)


def test_weights_shape_is_checked():
    with pytest.raises(ValueError, match="weights"):
        SarsaKeeper(coder=TileCoder.paper(), weights=np.zeros((2, 3)))


@pytest.mark.parametrize("slots", [24, 100])
def test_features_are_exactly_the_active_tiles(slots):
    coder = TileCoder.paper()
    low, width, offsets, ranks, radix = coder.arrays()
    rng = np.random.default_rng(4)
    for _ in range(200):
        obs = rng.uniform(-1, 1, 6)
        out = np.full(slots, 7, dtype=np.int64)  # stale scratch must not leak in
        m = ks.features(obs, low, width, offsets, 1, ranks, radix, ks.TILES, out)
        assert sorted(out[:m].tolist()) == sorted(coder.active(obs).tolist())
        m = ks.features(obs, low, width, offsets, 1, ranks, radix, ks.TABLE, out)
        assert m == 1 and out[0] == coder.joint_index(obs)


def test_a_decision_is_discounted_per_decision_or_per_cycle():
    per_decision = SarsaParams(gamma=0.9).to_array()
    per_cycle = SarsaParams(gamma=0.9, discount="cycle").to_array()
    assert ks.decision_discount(per_decision, 3) == 0.9
    assert ks.decision_discount(per_cycle, 3) == pytest.approx(0.729)
    assert ks.decision_discount(per_cycle, 1) == 0.9


def test_hfo_defense_reward_gives_nothing_for_out_of_time():
    assert [ks.terminal_reward(o, ks.HFO_DEFENSE) for o in range(5)] == [0.0, -1.0, 1.0, 1.0,
                                                                          0.0]
    assert [ks.terminal_reward(o, ks.SAVE_GOAL) for o in range(5)] == [ks.reward(o)
                                                                       for o in range(5)]


def _next_decision(cut, weights, rng):
    """One learning decision from a state with feature 0 after (S, A=1), epsilon 1."""
    coder = TileCoder(variables=1, tilings=1, tiles=1, width=2.0)
    low, width, offsets, ranks, radix = coder.arrays()
    learner = SarsaParams(epsilon=1.0, trace_cut=cut).to_array()
    traces = ks.new_traces(weights.size)
    active = np.zeros(2, dtype=np.int64)
    next_active = np.zeros(2, dtype=np.int64)
    action, _ = ks.next_decision(np.zeros(6), 0.0, 1, False, low, width, offsets, 1, ranks,
                                 radix, weights, learner, True, rng, traces, 1, active, 1,
                                 next_active)
    return action, traces[3][0]


@pytest.mark.parametrize("seed", range(6))
def test_watkins_cut_clears_traces_after_an_exploratory_action(seed):
    weights = np.array([[1.0], [0.0]])  # MOVE (0) greedy
    action, live = _next_decision("watkins", weights.copy(), np.random.default_rng(seed))
    assert live == (1 if action == 0 else 0)
    action_kept, live_kept = _next_decision("none", weights.copy(), np.random.default_rng(seed))
    assert action_kept == action and live_kept == 1


def test_bias_feature_is_the_last_weight_and_always_active():
    keeper = SarsaKeeper(params=SarsaParams(bias=True))
    assert keeper.weights.shape == (2, TileCoder.paper().n_features + 1)
    low, width, offsets, ranks, radix = keeper.coder.arrays()
    out = np.zeros(offsets.size + 1, dtype=np.int64)
    obs = np.full(6, 0.1)
    m = ks.state_features(obs, low, width, offsets, 1, ranks, radix,
                          keeper.params.to_array(), keeper.weights.shape[1], out)
    assert m == keeper.coder.active(obs).size + 1 and out[m - 1] == keeper.weights.shape[1] - 1
    trained, _ = train(seed=2, params=keeper.params,
                       convergence=Convergence(max_episodes=30, min_episodes=30))
    assert trained.weights[:, -1].any()


def test_one_cycle_decisions_are_the_same_for_both_discounts():
    conv = Convergence(max_episodes=40, min_episodes=40)
    a, _ = train(seed=4, params=SarsaParams(), convergence=conv)
    b, _ = train(seed=4, params=SarsaParams(discount="cycle"), convergence=conv)
    np.testing.assert_array_equal(a.weights, b.weights)


def test_held_actions_take_fewer_decisions_and_are_counted():
    keeper = SarsaKeeper(params=SarsaParams(decision_interval=10))
    result = evaluate(keeper, 20, seed=3, epsilon=1.0)
    decisions = result.actions.sum()
    played = (result.cycles - TrialRules().agent_start_noops).sum()  # less HFO NOOP steps
    assert played / 10 <= decisions < played / 10 + result.episodes
    assert 0.3 < result.actions[0] / decisions < 0.7


def test_a_cycle_cost_changes_learning():
    # exploring every decision, both trainings play the same trials (the actions do not depend
    # on the weights), so the weights differ by what the cost alone teaches: lower values
    conv = Convergence(max_episodes=30, min_episodes=30)
    a, run_a = train(seed=4, params=SarsaParams(epsilon=1.0), convergence=conv)
    b, run_b = train(seed=4, params=SarsaParams(epsilon=1.0, cycle_cost=0.01), convergence=conv)
    np.testing.assert_array_equal(run_a.outcomes, run_b.outcomes)
    assert not np.array_equal(a.weights, b.weights)
    assert b.weights.sum() < a.weights.sum()
