"""N independent trials stepped in one compiled call: the kernel behind
:class:`keeperlab.envs.GoalkeeperVectorEnv` (Gymnasium's next-step autoreset).

Trial ``i`` is ``states[i]`` with its own generator ``rngs[i]`` (placement and server noise
from one stream, as :class:`keeperlab.envs.GoalkeeperEnv` draws them from its
``np_random``), so trial ``i`` plays exactly what a single env seeded alike plays.
"""

import numpy as np

from .goalie import N_PATHS
from .jit import kernel
from .referee import IN_GAME, reset_field
from .sarsa import keeper_observation, reward
from .trial import BEHAVIOUR_NOOP, in_agent_start, new_scratch, step_cycle


@kernel(inline=True)
def reset_trial(state, rules, rng, commands, decisions, scratch):
    """``GoalkeeperEnv.reset``'s loop: HFO's resetField, then the agent's NOOP start cycles;
    a trial that ends during them is replaced by the next one (HFO's agent never sees it)."""
    while True:
        reset_field(state, rules, rng)
        outcome = IN_GAME
        while outcome == IN_GAME and in_agent_start(state, rules):
            outcome = step_cycle(state, rules, BEHAVIOUR_NOOP, rng, commands, decisions, scratch)
        if outcome == IN_GAME:
            return


@kernel
def _observe(state, rules, buffer, obs, i):
    keeper_observation(state, rules, buffer)
    for k in range(buffer.size):
        obs[i, k] = buffer[k]


@kernel
def step_all(states, rules, rngs, actions, interval, pending, obs, rewards, terminated,
             outcomes):
    """One step of every trial: a trial whose last step ended it (``pending[i]``) is reset
    instead (its action ignored, reward 0, not terminated: next-step autoreset); the others
    play ``actions[i]`` for up to ``interval`` cycles. Writes the observations, rewards,
    terminations and outcome codes (-1 for a reset trial), and sets ``pending`` for the next
    step. With every trial pending it is the reset of them all: one kernel for both, as each
    kernel that calls the cycle is compiled with the whole of it (``benchmarks/README.md``)."""
    commands = np.zeros((2, 3))
    decisions = np.zeros(N_PATHS, dtype=np.int64)
    scratch = new_scratch()
    buffer = np.zeros(obs.shape[1])
    for i in range(states.shape[0]):
        state = states[i]
        if pending[i]:
            reset_trial(state, rules, rngs[i], commands, decisions, scratch)
            pending[i] = False
            rewards[i] = 0.0
            terminated[i] = False
            outcomes[i] = -1
        else:
            outcome = IN_GAME
            for _ in range(interval):
                outcome = step_cycle(state, rules, actions[i], rngs[i], commands, decisions, scratch)
                if outcome != IN_GAME:
                    break
            rewards[i] = reward(outcome)
            terminated[i] = outcome != IN_GAME
            pending[i] = terminated[i]
            outcomes[i] = outcome
        _observe(state, rules, buffer, obs, i)
