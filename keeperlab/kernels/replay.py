"""Recorded states replayed through the simulator's kernels, many at once (the real server's
traces in :mod:`keeperlab.validation`): one step of physics with given commands, and the
commands keeperlab's agents choose in given states. Every row of ``states`` holds the first
fields of a state vector (:mod:`keeperlab.kernels.state`), all of them or fewer: a trace's
rows hold the ball, player and referee blocks (``RECORDED_FIELDS``), and the fields a row
leaves out are zero in the state it stands for."""

import numpy as np

from ..constants import PLAYER_DECAY
from .attacker import attacker_command
from .attacker_view import reset_view
from .goalie import agent2d_goalie_command
from .intercept_table import new_table
from .jit import kernel
from .keeper_actions import keeper_action_command
from .perception import copy_state
from .physics import advance, apply_command, resolve_collisions
from .referee import IN_GAME, N_OUTCOMES
from .state import (
    AK_SEEN_X,
    AK_SEEN_Y,
    AK_X,
    AK_Y,
    ATTACKER,
    AWM_BVX,
    AWM_BVY,
    AWM_BX,
    AWM_BY,
    BVX,
    BVY,
    BX,
    BY,
    KEEPER,
    PVX,
    PVY,
    PX,
    PY,
    STATE_SIZE,
    WM_AVX,
    WM_AVY,
    WM_AX,
    WM_AY,
    WM_BVX,
    WM_BVY,
    WM_BX,
    WM_BY,
)
from .trial import BEHAVIOUR_AGENT2D, N_PATHS, new_scratch, policy_behaviour, step_cycle
from .world_model import (
    BALL_DECAY_BELIEF,
    believed_state,
    keeper_opponent_control,
    reset_attacker_belief,
    reset_beliefs,
)


@kernel
def load_row(states, i, state):
    """``state`` (a whole state vector) set to row ``i`` of ``states``, zero past the row."""
    state[:] = 0.0
    state[:states.shape[1]] = states[i]


@kernel
def check_width(states):
    if states.shape[1] > STATE_SIZE:
        raise ValueError("states have more columns than a state vector has fields")


@kernel
def physics_steps(states, commands, rng, noise):
    """Each state advanced one cycle by the attacker's (``commands[i, 0]``) and the keeper's
    (``commands[i, 1]``) command: commands applied, objects moved, collisions resolved.
    Returns the next states, the states right after the commands (velocities and
    accelerations before the move), both with the fields ``states`` has, and whether each
    step had a collision."""
    check_width(states)
    n, m = states.shape
    after = np.empty((n, m))
    commanded = np.empty((n, m))
    collided = np.zeros(n, dtype=np.bool_)
    state = np.empty(STATE_SIZE)
    for i in range(n):
        load_row(states, i, state)
        apply_command(state, ATTACKER, commands[i, 0], rng, noise)
        apply_command(state, KEEPER, commands[i, 1], rng, noise)
        commanded[i] = state[:m]
        advance(state, rng, noise)
        collided[i] = resolve_collisions(state) > 0
        after[i] = state[:m]
    return after, commanded, collided


@kernel
def attacker_commands(states):
    """The attacker's command and decision code in each state."""
    check_width(states)
    n = states.shape[0]
    commands = np.zeros((n, 3))
    decisions = np.zeros(n, dtype=np.int64)
    state = np.empty(STATE_SIZE)
    for i in range(n):
        load_row(states, i, state)
        decisions[i] = attacker_command(state, commands[i])
    return commands, decisions


@kernel
def keeper_commands(states, behaviours, opponent_control):
    """The keeper's command in each state for its behaviour (an HFO action code, or
    BEHAVIOUR_AGENT2D for the Agent2D goalkeeper). With ``opponent_control`` the keeper
    decides on the state as its world model holds it, librcsc's kickable-opponent effect
    included: the ball at rest while it believes the attacker can kick it
    (:func:`.world_model.keeper_opponent_control`)."""
    check_width(states)
    n = states.shape[0]
    commands = np.zeros((n, 3))
    seen = np.empty(STATE_SIZE)
    state = np.empty(STATE_SIZE)
    for i in range(n):
        load_row(states, i, state)
        if opponent_control:
            reset_beliefs(state, True)
            keeper_opponent_control(state)
            believed_state(state, seen)
            copy_state(seen, state)
        if behaviours[i] == BEHAVIOUR_AGENT2D:
            agent2d_goalie_command(state, commands[i], new_table())
        else:
            keeper_action_command(state, behaviours[i], commands[i], new_table())
    return commands


@kernel
def believe_recorded(state):
    """Both players' beliefs for a recorded ``state`` (a trace's row, whose cycle has not been
    perceived yet): what they would hold had they seen the cycle before it exactly. Each
    belief is set one cycle back through its own prediction (a ball by ``x - v / decay``,
    ``v / decay``; a player by ``x - v``), so that this cycle's prediction, or a velocity
    taken from the change of a seen position, lands on the recorded state; a belief set to
    the state itself would be predicted a cycle ahead of it, and a velocity from the change
    of position would come out near zero. The attacker's belief of the keeper starts as seen
    (:func:`.attacker_view.reset_view`)."""
    reset_beliefs(state, True)
    reset_attacker_belief(state, True)
    reset_view(state)
    vx, vy = state[BVX] / BALL_DECAY_BELIEF, state[BVY] / BALL_DECAY_BELIEF
    state[WM_BX], state[WM_BY] = state[BX] - vx, state[BY] - vy
    state[WM_BVX], state[WM_BVY] = vx, vy
    state[AWM_BX], state[AWM_BY] = state[BX] - vx, state[BY] - vy
    state[AWM_BVX], state[AWM_BVY] = vx, vy
    a, k = ATTACKER, KEEPER
    state[WM_AX] = state[a + PX] - state[WM_AVX]
    state[WM_AY] = state[a + PY] - state[WM_AVY]
    state[AK_X] = state[k + PX] - state[k + PVX]
    state[AK_Y] = state[k + PY] - state[k + PVY]
    state[AK_SEEN_X] = state[k + PX] - state[k + PVX] / PLAYER_DECAY
    state[AK_SEEN_Y] = state[k + PY] - state[k + PVY] / PLAYER_DECAY


@kernel
def play_out(states, rules, policy, repeats, world_rng, policy_rng):
    """Each state played to the trial's end ``repeats`` times by keeperlab's agents (keeper
    ``policy`` as in :func:`keeperlab.kernels.trial.run_trials`), both players starting
    from the beliefs of :func:`believe_recorded`. Returns the count of each outcome code per state,
    shape (n, N_OUTCOMES)."""
    check_width(states)
    n = states.shape[0]
    counts = np.zeros((n, N_OUTCOMES), dtype=np.int64)
    commands = np.zeros((2, 3))
    decisions = np.zeros(N_PATHS, dtype=np.int64)
    scratch = new_scratch()
    state = np.empty(STATE_SIZE)
    for i in range(n):
        for _ in range(repeats):
            load_row(states, i, state)
            believe_recorded(state)
            outcome = IN_GAME
            while outcome == IN_GAME:
                outcome = step_cycle(state, rules, policy_behaviour(policy, policy_rng),
                                     world_rng, commands, decisions, scratch)
            counts[i, outcome] += 1
    return counts
