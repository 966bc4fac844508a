"""keeperlab: goalkeeper reinforcement learning in RoboCup 2D Half Field Offense, without the
C++ server: a numba simulator of a 1 attacker vs 1 keeper HFO trial, the keepers, and the
studies of the paper it reproduces.

The names below are loaded on first use (PEP 562): ``import keeperlab`` and the command line
start without loading the numba kernels, which a simulation then loads from their cache."""

import importlib

__version__ = "0.1.0"

# name -> the submodule that defines it
_EXPORTS = {
    "Convergence": "convergence",
    "KEEPERS": "simulator",
    "KeeperAction": "simulator",
    "Outcome": "outcomes",
    "SarsaKeeper": "sarsa",
    "SarsaParams": "sarsa",
    "Simulation": "simulator",
    "TileCoder": "tilecoding",
    "Trial": "simulator",
    "TrialRules": "rules",
    "evaluate": "sarsa",
    "outcome_counts": "outcomes",
    "simulate": "simulator",
    "success_rate": "outcomes",
    "train": "sarsa",
}
__all__ = sorted(_EXPORTS)


def __getattr__(name):
    if name not in _EXPORTS:
        raise AttributeError(f"module 'keeperlab' has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_EXPORTS))
