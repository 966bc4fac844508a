"""Linear Sarsa(lambda) with binary features (Sutton & Barto 2018, §12.7, "Sarsa(lambda) with
binary features and linear function approximation"), playing the keeper's MOVE / INTERCEPT
choice on the simulator, episode after episode, entirely in numba.

Q(s, a) = sum of w[a, i] over the active features i of s: the tile features of the six
normalised variables, or one row of a table indexed by their joint tile code, and optionally a
bias feature active in every state. Per decision:

    z[F(S), A] += 1 (accumulating) or = 1 (replacing)
    delta = R - Q(S, A)
    terminal: w += (alpha / m) delta z, end of the episode
    A' = epsilon-greedy(S'), ties broken at random
    delta += g Q(S', A');  w += (alpha / m) delta z;  z *= g lambda
    Watkins cut (optional): z = 0 when A' is not greedy

with m the number of active features (HFO's example agents divide alpha by the tilings). A
decision holds its action for ``decision_interval`` cycles (fewer when the trial ends); its
discount g is gamma per decision, or gamma^k per cycle for a decision that lasted k cycles,
and its reward R sums the cycles' rewards (each discounted by gamma^j per cycle in the latter
case): the terminal reward of the trial's outcome and, optionally, a cost per cycle. Traces
are kept sparse: those under ``trace_cutoff`` are dropped, as HFO's agents do.

The learner's small kernels (the coder's, the values', the traces') are copied into their
callers (``kernel(inline=True)``): each takes several arrays, and a call that stays a call
counts a reference to every array argument on entry and drops it on exit, which was most of
the learner's time (``benchmarks/README.md``). The decisions, :func:`first_decision` and
:func:`next_decision`, stay kernels of their own, so that :func:`sarsa_play` links them
rather than typing their bodies again when it compiles.
"""

import numpy as np

from .goalie import N_PATHS
from .jit import kernel
from .observation import N_VARIABLES, observe, observe_positions
from .params import PERCEPTION, PERCEPTION_FULL, PERCEPTION_QUANTISED
from .perception import perceive
from .referee import GOAL, IN_GAME, OUT_OF_TIME, reset_field
from .state import CYCLE, KEEPER, PX, PY, WM_AX, WM_AY, WM_BX, WM_BY
from .tiles import active_tiles, joint_index
from .trial import BEHAVIOUR_NOOP, in_agent_start, new_scratch, new_state, step_cycle

# learner vector layout
(ALPHA, GAMMA, LAMBDA, EPSILON, TRACES, INTERVAL, CUTOFF, REPRESENTATION, DISCOUNT, CUT, BIAS,
 REWARD, CYCLE_COST) = range(13)
LEARNER_SIZE = 13
REPLACING, ACCUMULATING = 0, 1
TILES, TABLE = 0, 1
PER_DECISION, PER_CYCLE = 0, 1  # what gamma discounts
NO_CUT, WATKINS = 0, 1  # traces on an exploratory action: kept, or cleared
SAVE_GOAL, HFO_DEFENSE = 0, 1  # terminal rewards (see terminal_reward)
N_ACTIONS = 2
TIE_TOLERANCE = 1e-12


@kernel(inline=True)
def features(obs, low, width, offsets, tiles, ranks, radix, representation, out):
    """Active feature indices of an observation into ``out``; returns how many."""
    if representation == TABLE:
        out[0] = joint_index(obs, low, width, offsets, tiles, ranks, radix)
        return 1
    active_tiles(obs, low, width, offsets, tiles, out)
    count = 0
    for k in range(offsets.size):  # one slot per variable and tiling; the rest is scratch
        if out[k] >= 0:
            out[count] = out[k]
            count += 1
    return count


@kernel(inline=True)
def state_features(obs, coder_low, coder_width, coder_offsets, coder_tiles, ranks, radix,
                   learner, n_features, out):
    """The features of a state for the learner: :func:`features`, then the bias feature (the
    last of the ``n_features`` per action) when ``learner[BIAS]``; returns how many."""
    m = features(obs, coder_low, coder_width, coder_offsets, coder_tiles, ranks, radix,
                 int(learner[REPRESENTATION]), out)
    if learner[BIAS] > 0.0:
        out[m] = n_features - 1
        m += 1
    return m


@kernel
def keeper_observation(state, rules, obs):
    """The six state variables as the keeper perceives them (``TrialRules.perception``):
    its world model's beliefs, what it sees quantised, or the true state."""
    mode = rules[PERCEPTION]
    if mode == PERCEPTION_FULL:
        observe(state, obs)
        return
    if mode == PERCEPTION_QUANTISED:
        seen = np.empty_like(state)
        perceive(state, KEEPER, seen)
        observe(seen, obs)
        return
    # the world model's ball and attacker (what believed_state puts in), the keeper itself
    observe_positions(state[WM_BX], state[WM_BY], state[KEEPER + PX], state[KEEPER + PY],
                      state[WM_AX], state[WM_AY], obs)


@kernel(inline=True)
def q_value(weights, action, active, count):
    total = 0.0
    for k in range(count):
        total += weights[action, active[k]]
    return total


@kernel(inline=True)
def epsilon_greedy(weights, active, count, epsilon, rng):
    """A uniformly random action with probability epsilon, else a greedy one, ties broken
    uniformly at random."""
    if epsilon > 0.0 and rng.random() < epsilon:
        return int(rng.integers(0, N_ACTIONS))
    q0 = q_value(weights, 0, active, count)
    q1 = q_value(weights, 1, active, count)
    if abs(q0 - q1) <= TIE_TOLERANCE:
        return int(rng.integers(0, N_ACTIONS))
    return 0 if q0 > q1 else 1


@kernel(inline=True)
def is_greedy(weights, active, count, action):
    """Whether ``action`` has the highest value in the state (ties within TIE_TOLERANCE)."""
    return q_value(weights, action, active, count) >= q_value(
        weights, 1 - action, active, count) - TIE_TOLERANCE


@kernel
def reward(outcome):
    """+1 for a save (captured, out of bounds, out of time), -1 for a goal, 0 in play."""
    if outcome == IN_GAME:
        return 0.0
    return -1.0 if outcome == GOAL else 1.0


@kernel
def terminal_reward(outcome, kind):
    """The reward of a cycle's outcome: :func:`reward` (SAVE_GOAL), or HFO_DEFENSE, the reward
    of HFO's example defense agent (LARG/HFO example/sarsa_defense/
    high_level_sarsa_defense_agent.cpp, getReward): -1 for a goal, +1 for a capture or the
    ball out of bounds, 0 otherwise (out of time included)."""
    if kind == HFO_DEFENSE and outcome == OUT_OF_TIME:
        return 0.0
    return reward(outcome)


@kernel(inline=True)
def decision_discount(learner, cycles):
    """The discount g of a decision that lasted ``cycles`` cycles: gamma, or gamma^cycles."""
    if learner[DISCOUNT] == PER_CYCLE:
        return learner[GAMMA] ** cycles
    return learner[GAMMA]


@kernel
def new_traces(n_weights):
    """Sparse traces: ``slot`` (int64[actions x features], -1 where a pair has no trace),
    ``pair`` and ``value`` (the live traces, ``count[0]`` of them)."""
    slot = np.full(n_weights, -1, dtype=np.int64)
    pair = np.zeros(n_weights, dtype=np.int64)
    value = np.zeros(n_weights)
    count = np.zeros(1, dtype=np.int64)
    return slot, pair, value, count


@kernel(inline=True)
def clear_traces(slot, pair, count):
    for k in range(count[0]):
        slot[pair[k]] = -1
    count[0] = 0


@kernel(inline=True)
def mark_traces(slot, pair, value, count, action, active, n_active, n_features, kind):
    """z[F(S), A] += 1 (accumulating) or = 1 (replacing)."""
    for k in range(n_active):
        flat = action * n_features + active[k]
        s = slot[flat]
        if s < 0:
            s = count[0]
            slot[flat] = s
            pair[s] = flat
            value[s] = 0.0
            count[0] += 1
        value[s] = value[s] + 1.0 if kind == ACCUMULATING else 1.0


@kernel(inline=True)
def apply_traces(weights_flat, pair, value, count, step):
    for k in range(count[0]):
        weights_flat[pair[k]] += step * value[k]


@kernel(inline=True)
def decay_traces(slot, pair, value, count, factor, cutoff):
    """z *= factor, dropping traces under ``cutoff``."""
    k = 0
    while k < count[0]:
        value[k] *= factor
        if value[k] < cutoff:
            last = count[0] - 1
            slot[pair[k]] = -1
            if k != last:
                pair[k] = pair[last]
                value[k] = value[last]
                slot[pair[k]] = k
            count[0] = last
        else:
            k += 1


@kernel(inline=True)
def learn_step(weights, traces, action, active, m, r, terminal, next_q, learner, discount):
    """One Sarsa(lambda) update for the pair (S, A) with features ``active[:m]``, reward
    ``r`` and, unless ``terminal``, the next pair's value ``next_q`` = Q(S', A') discounted
    by ``discount`` (:func:`decision_discount`)."""
    slot, pair, value, count = traces
    n_features = weights.shape[1]
    mark_traces(slot, pair, value, count, action, active, m, n_features, int(learner[TRACES]))
    delta = r - q_value(weights, action, active, m)
    if not terminal:
        delta += discount * next_q
    # alpha / m, the step per active feature; a state no tiling covers (m = 0) still updates
    # the traces of the states before it, with the plain alpha
    apply_traces(weights.reshape(-1), pair, value, count, learner[ALPHA] / max(m, 1) * delta)
    if not terminal:
        decay_traces(slot, pair, value, count, discount * learner[LAMBDA], learner[CUTOFF])


@kernel(inline=True)
def play_decision(state, rules, action, learner, world_rng, commands, decisions, scratch):
    """Play ``action`` for up to ``learner[INTERVAL]`` cycles; returns (outcome, cycles played,
    the decision's reward R)."""
    outcome = IN_GAME
    total = 0.0
    weight = 1.0
    played = 0
    for _ in range(int(learner[INTERVAL])):
        outcome = step_cycle(state, rules, action, world_rng, commands, decisions, scratch)
        played += 1
        total, weight = add_cycle_reward(total, weight, outcome, learner)
        if outcome != IN_GAME:
            break
    return outcome, played, total


@kernel(inline=True)
def add_cycle_reward(total, weight, outcome, learner):
    """A decision's reward so far ``total`` with the cycle that ended in ``outcome`` added,
    weighted by ``weight`` (gamma^j for the decision's j-th cycle with a per-cycle discount,
    else 1; start at 1). Returns (total, the next cycle's weight). Both the simulator and
    keeperlab's learner on the real server (:class:`keeperlab.sarsa.DecisionReward`) sum a
    held decision's reward with it."""
    total += weight * (terminal_reward(outcome, int(learner[REWARD])) - learner[CYCLE_COST])
    if learner[DISCOUNT] == PER_CYCLE:
        weight *= learner[GAMMA]
    return total, weight


@kernel
def first_decision(obs, coder_low, coder_width, coder_offsets, coder_tiles, ranks, radix,
                   weights, learner, policy_rng, active):
    """The first decision of an episode from observation ``obs``: its features go into
    ``active``; returns (action, number of active features)."""
    m = state_features(obs, coder_low, coder_width, coder_offsets, coder_tiles, ranks, radix,
                       learner, weights.shape[1], active)
    return epsilon_greedy(weights, active, m, learner[EPSILON], policy_rng), m


@kernel
def next_decision(obs, r, cycles, terminal, coder_low, coder_width, coder_offsets, coder_tiles,
                  ranks, radix, weights, learner, learn, policy_rng, traces, action, active, m,
                  next_active):
    """The decision (S, A), features ``active[:m]``, lasted ``cycles`` cycles, earned ``r``
    and led to S' (observed as ``obs`` unless ``terminal``): choose A' epsilon-greedily,
    update (when ``learn``), and move the features of S' into ``active``. Returns (A', m');
    both 0 at a terminal state.

    Both the simulator's episodes and keeperlab's learner on the real HFO server
    (:mod:`keeperlab.reference.agent`) take their decisions through this kernel."""
    m_next = 0
    next_action = 0
    if not terminal:
        m_next = state_features(obs, coder_low, coder_width, coder_offsets, coder_tiles, ranks,
                                radix, learner, weights.shape[1], next_active)
        next_action = epsilon_greedy(weights, next_active, m_next, learner[EPSILON], policy_rng)
    explored = (learner[CUT] == WATKINS and not terminal
                and not is_greedy(weights, next_active, m_next, next_action))
    if learn:
        next_q = 0.0 if terminal else q_value(weights, next_action, next_active, m_next)
        learn_step(weights, traces, action, active, m, r, terminal, next_q, learner,
                   decision_discount(learner, cycles))
        if explored:
            clear_traces(traces[0], traces[1], traces[3])
    for k in range(m_next):
        active[k] = next_active[k]
    return next_action, m_next


@kernel(inline=True)
def sarsa_episode(state, rules, coder_low, coder_width, coder_offsets, coder_tiles, ranks,
                  radix, weights, learner, learn, placement_rng, world_rng, policy_rng,
                  commands, decisions, scratch, traces, obs, active, next_active, actions):
    """One trial with the Sarsa keeper (learning when ``learn``), counting its decisions per
    action into ``actions``; returns (outcome, cycles)."""
    clear_traces(traces[0], traces[1], traces[3])
    reset_field(state, rules, placement_rng)
    outcome = IN_GAME
    # HFO's NOOP steps: the agent's first decision comes after the start cycles
    while outcome == IN_GAME and in_agent_start(state, rules):
        outcome = step_cycle(state, rules, BEHAVIOUR_NOOP, world_rng, commands, decisions,
                             scratch)
    if outcome != IN_GAME:
        return outcome, int(state[CYCLE])
    keeper_observation(state, rules, obs)
    action, m = first_decision(obs, coder_low, coder_width, coder_offsets, coder_tiles, ranks,
                               radix, weights, learner, policy_rng, active)
    while outcome == IN_GAME:
        actions[action] += 1
        outcome, played, r = play_decision(state, rules, action, learner, world_rng, commands,
                                           decisions, scratch)
        terminal = outcome != IN_GAME
        if not terminal:
            keeper_observation(state, rules, obs)
        action, m = next_decision(obs, r, played, terminal, coder_low, coder_width,
                                  coder_offsets, coder_tiles, ranks, radix, weights, learner,
                                  learn, policy_rng, traces, action, active, m, next_active)
    return outcome, int(state[CYCLE])


@kernel
def _scratch(weights, coder_offsets):
    """Buffers of a run: state, commands, flowchart counts, the cycle's work buffers
    (:func:`.trial.new_scratch`), traces, observation, the active features of S and S' (one
    slot per variable and tiling, and one for the bias), and the decisions per action."""
    slots = coder_offsets.size + 1
    return (new_state(), np.zeros((2, 3)), np.zeros(N_PATHS, dtype=np.int64), new_scratch(),
            new_traces(weights.size), np.zeros(N_VARIABLES), np.zeros(slots, dtype=np.int64),
            np.zeros(slots, dtype=np.int64), np.zeros(N_ACTIONS, dtype=np.int64))


@kernel
def sarsa_play(rules, coder_low, coder_width, coder_offsets, coder_tiles, ranks, radix,
               weights, learner, max_episodes, learn, window, tolerance, patience,
               min_episodes, placement_rng, world_rng, policy_rng):
    """Up to ``max_episodes`` consecutive trials of the Sarsa keeper, ``weights`` updated in
    place when ``learn``. After every ``window`` episodes the window's success rate is
    appended to the curve; the run stops once the cumulative mean of the curve moved by less
    than ``tolerance`` at each of the last ``patience`` windows and at least ``min_episodes``
    were played (never with ``tolerance`` 0). One kernel for training and evaluation: each
    kernel that calls the cycle is compiled with the whole of it (``benchmarks/README.md``).
    Returns (outcomes, cycles, curve, episodes, converged, decisions per action (MOVE,
    INTERCEPT))."""
    state, commands, decisions, scratch, traces, obs, active, next_active, actions = _scratch(
        weights, coder_offsets)
    outcomes = np.zeros(max_episodes, dtype=np.int64)
    cycles = np.zeros(max_episodes, dtype=np.int64)
    curve = np.zeros(max_episodes // window)
    saves = 0
    cumulative = 0.0
    calm = 0
    converged = False
    played = 0
    for e in range(max_episodes):
        outcomes[e], cycles[e] = sarsa_episode(
            state, rules, coder_low, coder_width, coder_offsets, coder_tiles, ranks, radix,
            weights, learner, learn, placement_rng, world_rng, policy_rng, commands, decisions,
            scratch, traces, obs, active, next_active, actions)
        played = e + 1
        if outcomes[e] != GOAL:
            saves += 1
        if played % window == 0:
            k = played // window - 1
            curve[k] = saves / window
            saves = 0
            previous = cumulative
            cumulative = (cumulative * k + curve[k]) / (k + 1)
            calm = calm + 1 if k > 0 and abs(cumulative - previous) < tolerance else 0
            if calm >= patience and played >= min_episodes:
                converged = True
                break
    return (outcomes[:played], cycles[:played], curve[: played // window], played, converged,
            actions)


def sarsa_run(rules, coder_low, coder_width, coder_offsets, coder_tiles, ranks, radix, weights,
              learner, episodes, learn, placement_rng, world_rng, policy_rng):
    """``episodes`` trials of :func:`sarsa_play`, learning when ``learn``: (outcomes, cycles,
    decisions per action)."""
    outcomes, cycles, _, _, _, actions = sarsa_play(
        rules, coder_low, coder_width, coder_offsets, coder_tiles, ranks, radix, weights,
        learner, episodes, learn, episodes, 0.0, 1, episodes, placement_rng, world_rng,
        policy_rng)
    return outcomes, cycles, actions


def sarsa_train(rules, coder_low, coder_width, coder_offsets, coder_tiles, ranks, radix,
                weights, learner, max_episodes, window, tolerance, patience, min_episodes,
                placement_rng, world_rng, policy_rng):
    """:func:`sarsa_play` learning until convergence: (outcomes, cycles, curve, episodes,
    converged)."""
    outcomes, cycles, curve, played, converged, _ = sarsa_play(
        rules, coder_low, coder_width, coder_offsets, coder_tiles, ranks, radix, weights,
        learner, max_episodes, True, window, tolerance, patience, min_episodes, placement_rng,
        world_rng, policy_rng)
    return outcomes, cycles, curve, played, converged
