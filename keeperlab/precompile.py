"""Compile every kernel that keeperlab's entry points call into the disk cache
(:mod:`keeperlab.kernels.jit`) on two processes, before anything calls them.

numba compiles one kernel at a time, depth first from the kernel called: a cycle
(:func:`keeperlab.kernels.trial.step_cycle`) types the world models, then the attacker's
decision (the largest part), then the keeper's decision and the physics. Each kernel is
compiled once per cache, by whichever process gets to it first; a process that finds a callee
in the cache loads it instead. So two processes share the work when they enter the tree from
opposite ends:

- the first lane compiles a cycle from the top (the attacker's decision first), then, with the
  cycle in the cache, the trials and the recording (one kernel) and the vector env;
- the second compiles what the first reaches last: the keeper's decisions (the Agent2D
  goalkeeper and the HFO actions), the physics, the attacker's neck, the keeper's
  View_Tactical and the perception of the quantised mode, then the attacker's replay (its
  decision being cached by then) and Sarsa's decisions and updates (the tile coder, the
  traces: all that Sarsa's kernel calls but the cycle); it waits until the cycle is in the
  cache, then compiles Sarsa's training and evaluation (one kernel) on top of it and the
  play-out of recorded states.

On an empty cache, 2 cores (``benchmarks/README.md``, 2026-12-25): the cycle is in the cache
after 39-51 s (the machine's spell), the second lane has reached its wait by then or a second
after, and the lanes end 8-10 s after the cycle, within 2 s of each other, with or without
the vector env. With Sarsa's decisions compiled after the wait, as until then, the second
lane idled 4-6 s, and the last lane ended 14-16 s after the cycle with the vector env (three
rounds) and 11.4 s without (one).

The compiled code is the same as when the entry points compile themselves (same kernels,
argument types and cache), so nothing a kernel computes depends on this; only the wall time
of an empty cache does (measured in ``benchmarks/README.md``). On a warm cache each lane only
loads, in about a second.
"""

import multiprocessing
import threading
import time

import numpy as np

from .checks import check_int

CYCLE_WAIT_S = 600.0  # the second lane goes on without the cycle after this long


def _cycle():
    from .simulator import KeeperAction, Trial

    Trial(seed=0).step(KeeperAction.AGENT2D)


def _replay_states():
    from .kernels import referee
    from .kernels import trial as kt
    from .rules import TrialRules

    rules = TrialRules().to_array()
    rng = np.random.default_rng(0)
    state = kt.new_state()
    referee.reset_field(state, rules, rng)
    return state[None, :].copy(), rules, rng


def _trials():
    from . import simulator

    simulator.warm_up()
    simulator.trace("agent2d", episodes=1)


def _play_out():
    from .kernels import replay

    states, rules, rng = _replay_states()
    replay.play_out(states, rules, 0, 1, rng, rng)


def _keeper_and_physics():
    from .kernels import replay
    from .kernels import trial as kt

    states, _, rng = _replay_states()
    replay.keeper_commands(states, np.array([kt.BEHAVIOUR_AGENT2D]), False)
    replay.physics_steps(states, np.zeros((1, 2, 3)), rng, 1.0)


def _views():
    from .kernels import attacker_view, perception, view
    from .kernels import trial as kt

    state = _replay_states()[0][0]
    seen, table, _ = kt.new_scratch()
    # the argument types of decide's calls (the precompile test checks they are the same)
    attacker_view.look(state, 0, 0.0, 0, False)
    view.choose_view(state, state.copy(), np.zeros((2, 3))[1], True, table)
    perception.perceive(state, int(kt.ATTACKER), seen)


def _attacker_replay():
    from .kernels import replay

    replay.attacker_commands(_replay_states()[0])


def _sarsa_decisions():
    from . import sarsa
    from .kernels import sarsa as ks
    from .kernels.observation import N_VARIABLES

    keeper = sarsa.SarsaKeeper()
    # the decisions (with the updates and traces copied into them) and the observation as
    # sarsa_play calls them (the precompile test checks that the cache then holds one type
    # of each)
    learner = sarsa.OnlineSarsa(keeper, rng=np.random.default_rng(0))
    obs = np.zeros(N_VARIABLES)
    learner.start(obs)
    learner.step(0.0, obs)
    learner.step(1.0, None)
    states, rules, _ = _replay_states()
    ks.keeper_observation(states[0], rules, obs)
    ks._scratch(keeper.weights, keeper.kernel_args()[2])


def _sarsa():
    from . import sarsa

    sarsa.warm_up(training=True, evaluating=True)


def _vector_env():
    try:
        from .envs import GoalkeeperVectorEnv
    except ImportError:  # the vector env needs the gym extra
        return
    env = GoalkeeperVectorEnv(num_envs=2)
    env.reset(seed=0)
    env.step(np.zeros(2, dtype=np.int64))


def _first_lane(cycle_ready, vector_env):
    try:
        _cycle()
    finally:  # the second lane never waits on a lane that failed
        cycle_ready.set()
    _trials()
    if vector_env:
        _vector_env()


def _second_lane(cycle_ready):
    _keeper_and_physics()
    _views()
    _attacker_replay()
    _sarsa_decisions()
    cycle_ready.wait(CYCLE_WAIT_S)
    _sarsa()
    _play_out()


def precompile(processes=2, vector_env=True):
    """Load or compile every kernel of the trials, the recording, the replay, Sarsa and (with
    ``vector_env``, when the gym extra is installed) the native vector env: on two processes
    (the two lanes above), or in this one with ``processes=1``. More than two gain nothing,
    as there are two lanes. Returns the wall time in seconds; raises ``RuntimeError`` if a
    lane failed (its traceback is printed by the process)."""
    processes = check_int("processes", processes, 1)
    if not isinstance(vector_env, bool):
        raise ValueError(f"vector_env must be True or False, got {vector_env!r}")
    start = time.perf_counter()
    if processes == 1:  # the lanes one after the other: the cycle is cached when the second waits
        cycle_ready = threading.Event()
        _first_lane(cycle_ready, vector_env)
        _second_lane(cycle_ready)
        return time.perf_counter() - start
    context = multiprocessing.get_context()
    cycle_ready = context.Event()
    lanes = [context.Process(target=_first_lane, args=(cycle_ready, vector_env),
                             name="first lane"),
             context.Process(target=_second_lane, args=(cycle_ready,), name="second lane")]
    for lane in lanes:
        lane.start()
    for lane in lanes:
        lane.join()
    failed = [f"{lane.name} (exit code {lane.exitcode})" for lane in lanes if lane.exitcode != 0]
    if failed:
        raise RuntimeError(f"precompile: {', '.join(failed)} failed")
    return time.perf_counter() - start
