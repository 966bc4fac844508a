"""The precompile step fills the cache with what the entry points call, as they call it."""

import subprocess
import sys

import pytest

from keeperlab.precompile import precompile

# In a fresh process: the precompile's calls, then the entry points as the notebooks and users
# call them; no kernel may be asked for an argument type the precompile did not ask for (such a
# call would compile on an empty cache however the precompile ran). What the cache already
# holds does not matter: a dispatcher lists the types it was called with, loaded or compiled.
ENTRY_POINTS = """
import importlib
import pkgutil

import numpy as np
from numba.core.registry import CPUDispatcher

import keeperlab.kernels
from keeperlab import precompile as P


def signatures():
    called = {}
    for info in pkgutil.iter_modules(keeperlab.kernels.__path__):
        module = importlib.import_module(f"keeperlab.kernels.{info.name}")
        for name, value in vars(module).items():
            if isinstance(value, CPUDispatcher) and value.py_func.__module__ == module.__name__:
                called[f"{info.name}.{name}"] = {str(s) for s in value.signatures}
    return called


P.precompile(1)
before = signatures()

# the kernels the second lane compiles out of the middle of a cycle and of Sarsa's kernel: the
# cache holds one type of each for this machine, so the lane asked for the types the cycle and
# Sarsa ask for (numba keys a cached overload by its types and the machine's CPU, and a cache
# folder may be shared with other machines)
from numba.core.registry import cpu_target

from keeperlab.kernels import attacker_view, perception, view
from keeperlab.kernels import sarsa as ks

machine = cpu_target.target_context.codegen().magic_tuple()
print([len({types for types, cpu, _ in d._cache._cache_file._load_index() if cpu == machine})
       for d in (attacker_view.look, view.choose_view, perception.perceive, ks.first_decision,
                 ks.next_decision, ks.keeper_observation, ks._scratch)])

from keeperlab import Convergence, KeeperAction, Trial, evaluate, simulate, train
from keeperlab import validation
from keeperlab.envs import GoalkeeperVectorEnv
from keeperlab.simulator import record_trial, trace

simulate("agent2d", episodes=3, seed=1)
record_trial(KeeperAction.INTERCEPT, seed=2)
Trial(seed=3).step(KeeperAction.MOVE)
keeper, _ = train(seed=4, convergence=Convergence(window=2, patience=1, min_episodes=2,
                                                  max_episodes=2))
evaluate(keeper, 2, 5)
frame, _, _ = trace("agent2d", episodes=3, seed=6)
validation.one_step(frame)
validation.attacker_agreement(frame)
validation.keeper_agreement(frame, "agent2d")
validation.play_out(frame.head(2), "agent2d", repeats=1)
env = GoalkeeperVectorEnv(num_envs=3)
env.reset(seed=7)
env.step(np.ones(3, dtype=np.int64))
after = signatures()
print(sorted(name for name, types in after.items() if types - before.get(name, set())))
print(len(before), sum(map(len, before.values())))
"""


def test_after_precompile_the_entry_points_compile_no_kernel():
    precompile(2)  # loads only, after the suite's own precompile (conftest) or a run before
    run = subprocess.run([sys.executable, "-c", ENTRY_POINTS], capture_output=True, text=True,
                         timeout=600)
    assert run.returncode == 0, run.stderr
    views, new, counts = run.stdout.strip().splitlines()[-3:]
    assert views == str([1] * 7)
    assert new == "[]"
    assert int(counts.split()[1]) >= 8  # the entry points the precompile calls


def test_bad_arguments_name_the_parameter():
    with pytest.raises(ValueError, match="processes"):
        precompile(0)
    with pytest.raises(ValueError, match="vector_env"):
        precompile(2, vector_env="no")
