"""One simulation cycle and whole trials, entirely in numba (model §1.4, §2, §8).

A cycle: the attacker and the keeper choose a body command from the start-of-cycle state; the
commands are applied (attacker first; both read start-of-cycle positions); every object moves;
collisions are resolved from the end positions; HFO's referee analyses the new state; stamina
recovers. Three generators keep the streams apart so that strategies can be compared on common
random numbers: ``placement`` (trial start states, HFORef's placement RNG), ``world`` (server
noise) and ``policy`` (the keeper's own random choices).
"""

import numpy as np

from . import commands as cmd
from . import params as rp
from .attacker import attacker_command_with
from .attacker_view import (
    believed_keeper,
    look,
    next_body_after,
    own_kick,
    update_attacker_view,
)
from .geometry import direction_deg, normalize_deg
from .goalie import N_PATHS, agent2d_goalie_command
from .intercept_table import new_table, reset_table
from .jit import kernel
from .keeper_actions import INTERCEPT, MOVE, keeper_action_command
from .perception import perceive
from .physics import advance, apply_command, recover_stamina, resolve_collisions
from .referee import IN_GAME, analyse, reset_field
from .self_intercept import MAX_CANDIDATES as INTERCEPT_CANDIDATES
from .self_intercept import N_FIELDS
from .skills import turn_to_angle, update_recover_mode
from .state import (
    ATTACKER,
    AV_OPP_MIN,
    AV_SELF_MIN,
    AWM_BX,
    AWM_BY,
    AWM_LOST,
    BODY,
    CYCLE,
    INTENTION,
    KEEPER,
    N_INTENTION,
    PX,
    PY,
    STATE_SIZE,
)
from .view import choose_view
from .world_model import (
    attacker_believed_state,
    attacker_opponent_control,
    attacker_view_width,
    believed_state,
    keeper_opponent_control,
    update_attacker_belief,
    update_beliefs,
)

# keeper behaviours a cycle understands: the two HFO actions, standing still, and the
# Agent2D goalkeeper
BEHAVIOUR_MOVE, BEHAVIOUR_INTERCEPT, BEHAVIOUR_NOOP, BEHAVIOUR_AGENT2D = MOVE, INTERCEPT, 2, 3
# keeper policies over a trial: always one behaviour (its code), or a uniform random action
POLICY_RANDOM = 100


@kernel
def new_state():
    return np.zeros(STATE_SIZE)


@kernel
def new_scratch():
    """The buffers a cycle's decisions work in, made once for a run of cycles rather than in
    every cycle: the state as an agent believes it, the keeper's interception table
    (:mod:`.intercept_table`) and the attacker's interception candidates
    (:mod:`.self_intercept`). Nothing is carried in them from one cycle to the next."""
    return np.empty(STATE_SIZE), new_table(), np.empty((INTERCEPT_CANDIDATES, N_FIELDS))


@kernel
def in_agent_start(state, rules):
    """The first cycles of a trial, in which a keeper behind HFO's agent interface is still
    taking HFO's NOOP steps (``TrialRules.agent_start_noops``)."""
    return state[CYCLE] < rules[rp.AGENT_NOOPS]


@kernel(inline=True)
def keeper_command(state, rules, behaviour, command, table):
    """Body command of the keeper for a behaviour code, reading the interception table
    ``table`` of this decision; returns the Agent2D flowchart path taken, or -1 for the
    other behaviours. An HFO action (MOVE, INTERCEPT) sends nothing in the agent's start
    cycles."""
    if behaviour == BEHAVIOUR_AGENT2D:
        return agent2d_goalie_command(state, command, table)
    if behaviour == BEHAVIOUR_NOOP or in_agent_start(state, rules):
        command[0] = cmd.NONE
    else:
        keeper_action_command(state, behaviour, command, table)
    return -1


@kernel(inline=True)
def decide(state, rules, behaviour, commands, scratch):
    """Both agents' body commands for this cycle, each decided on what it perceives
    (``TrialRules.perception``): with "world" the keeper on its world model and the attacker
    on its belief of the ball (searching for it while it is lost), with "quantised" both on
    what they see this cycle, with "full" both on the true state. The attacker's queued
    intention is carried back into the true state. The keeper's decision and its view read
    one interception table (:mod:`.intercept_table`). ``scratch``: :func:`new_scratch`'s
    buffers. Returns the keeper's flowchart path."""
    mode = rules[rp.PERCEPTION]
    seen, table, reach = scratch
    reset_table(table)
    if mode == rp.PERCEPTION_FULL:
        attacker_command_with(state, commands[0], reach)
        return keeper_command(state, rules, behaviour, commands[1], table)
    if mode == rp.PERCEPTION_QUANTISED:
        perceive(state, ATTACKER, seen)
        attacker_command_with(seen, commands[0], reach)
        state[INTENTION:INTENTION + N_INTENTION] = seen[INTENTION:INTENTION + N_INTENTION]
        perceive(state, KEEPER, seen)
    else:
        decision = 0
        if state[AWM_LOST] > 0.0:
            search_ball(state, ATTACKER, commands[0])
        else:
            attacker_believed_state(state, seen)
            if mode == rp.PERCEPTION_LIBRCSC:
                believed_keeper(state, seen)
            decision = attacker_command_with(seen, commands[0], reach)
            state[INTENTION:INTENTION + N_INTENTION] = seen[INTENTION:INTENTION + N_INTENTION]
            state[AV_SELF_MIN], state[AV_OPP_MIN] = seen[AV_SELF_MIN], seen[AV_OPP_MIN]
        if mode == rp.PERCEPTION_LIBRCSC:
            own_kick(state, commands[0])
            look(state, decision, next_body_after(state, commands[0]),
                 attacker_view_width(state), rules[rp.INTERCEPT_NECK] > 0.0)
        believed_state(state, seen)
        path = keeper_command(seen, rules, behaviour, commands[1], table)
        choose_view(state, seen, commands[1], behaviour == BEHAVIOUR_AGENT2D, table)
        return path
    return keeper_command(seen, rules, behaviour, commands[1], table)


@kernel
def search_ball(state, p, command):
    """``Bhv_ScanField::findBall`` for a player that lost the ball: face the ball's last
    believed position, or the other way once it faces it (its WIDE cone covers the rest)."""
    target = direction_deg(state[AWM_BX] - state[p + PX], state[AWM_BY] - state[p + PY])
    if abs(normalize_deg(target - state[p + BODY])) < 90.0:
        target += 180.0
    turn_to_angle(state, p, target, command)


@kernel
def step_cycle(state, rules, behaviour, world_rng, commands, decisions, scratch):
    """Advance the trial one cycle with the keeper playing ``behaviour``; returns the outcome.

    ``commands`` is a float64[2, 3] scratch buffer that receives the attacker's (row 0) and the
    keeper's (row 1) body command of this cycle; ``decisions`` (int64[N_PATHS]) counts the
    Agent2D flowchart paths taken; ``scratch`` holds the decisions' work buffers
    (:func:`new_scratch`).
    """
    noise = rules[rp.NOISE]
    update_recover_mode(state, ATTACKER)
    update_recover_mode(state, KEEPER)
    mode = rules[rp.PERCEPTION]
    if mode == rp.PERCEPTION_WORLD or mode == rp.PERCEPTION_LIBRCSC:
        update_beliefs(state, state[CYCLE], behaviour == BEHAVIOUR_AGENT2D, world_rng)
        if mode == rp.PERCEPTION_LIBRCSC:
            update_attacker_view(state)
        else:
            update_attacker_belief(state, state[CYCLE])
        if rules[rp.OPPONENT_CONTROL] > 0.0:
            keeper_opponent_control(state)
            attacker_opponent_control(state, mode == rp.PERCEPTION_LIBRCSC)
    path = decide(state, rules, behaviour, commands, scratch)
    if path >= 0:
        decisions[path] += 1
    apply_command(state, ATTACKER, commands[0], world_rng, noise)
    apply_command(state, KEEPER, commands[1], world_rng, noise)
    advance(state, world_rng, noise)
    resolve_collisions(state)
    outcome = analyse(state, rules)
    recover_stamina(state, ATTACKER)
    recover_stamina(state, KEEPER)
    return outcome


@kernel
def policy_behaviour(policy, policy_rng):
    """The keeper behaviour a fixed or random policy plays this cycle."""
    if policy == POLICY_RANDOM:
        return MOVE if policy_rng.random() < 0.5 else INTERCEPT
    return policy


@kernel
def _grow(rows, size):
    bigger = np.zeros((2 * rows.shape[0], size))
    bigger[: rows.shape[0]] = rows
    return bigger


@kernel
def play_trials(rules, policy, episodes, record, placement_rng, world_rng, policy_rng):
    """Play ``episodes`` consecutive trials (body angles carry over as in HFO), recording
    every cycle when ``record``. One kernel for both: each kernel that calls the cycle is
    compiled with the whole of it (``benchmarks/README.md``).

    Returns int64 arrays of outcomes and trial lengths in cycles, the counts of the Agent2D
    flowchart paths taken (zeros for other keepers), and ``rows`` (float64[n, STATE_SIZE +
    8]; no rows unless ``record``): for each cycle of each trial, from its start state (t =
    0) to its terminal state, the state at the start of the cycle, then the attacker's and
    the keeper's body commands of that cycle (kind, first, second; zeros at the terminal
    state), the keeper behaviour played and the trial's index."""
    width = STATE_SIZE + 8
    rows = np.zeros((max(64, 128 * episodes) if record else 0, width))
    n = 0
    state = new_state()
    commands = np.zeros((2, 3))
    decisions = np.zeros(N_PATHS, dtype=np.int64)
    outcomes = np.zeros(episodes, dtype=np.int64)
    cycles = np.zeros(episodes, dtype=np.int64)
    scratch = new_scratch()
    for e in range(episodes):
        reset_field(state, rules, placement_rng)
        outcome = IN_GAME
        while True:
            if record:
                if n == rows.shape[0]:
                    rows = _grow(rows, width)
                rows[n, :STATE_SIZE] = state
                rows[n, STATE_SIZE + 7] = e
            if outcome != IN_GAME:
                if record:
                    n += 1
                break
            behaviour = policy_behaviour(policy, policy_rng)
            outcome = step_cycle(state, rules, behaviour, world_rng, commands, decisions, scratch)
            if record:
                rows[n, STATE_SIZE:STATE_SIZE + 3] = commands[0]
                rows[n, STATE_SIZE + 3:STATE_SIZE + 6] = commands[1]
                rows[n, STATE_SIZE + 6] = behaviour
                n += 1
        outcomes[e] = outcome
        cycles[e] = int(state[CYCLE])
    return outcomes, cycles, decisions, rows[:n]


def run_trials(rules, policy, episodes, placement_rng, world_rng, policy_rng):
    """:func:`play_trials` without recording: (outcomes, cycles, decisions)."""
    outcomes, cycles, decisions, _ = play_trials(rules, policy, episodes, False, placement_rng,
                                                 world_rng, policy_rng)
    return outcomes, cycles, decisions


def record_trials(rules, policy, episodes, placement_rng, world_rng, policy_rng):
    """:func:`play_trials` recording every cycle: (rows, outcomes, cycles)."""
    outcomes, cycles, _, rows = play_trials(rules, policy, episodes, True, placement_rng,
                                            world_rng, policy_rng)
    return rows, outcomes, cycles
