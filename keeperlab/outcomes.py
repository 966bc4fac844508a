"""HFO trial outcomes and the paper's success measure."""

from enum import IntEnum

import numpy as np

from .kernels import referee


class Outcome(IntEnum):
    """HFO's ``status_t`` codes for the end of a trial."""

    IN_GAME = referee.IN_GAME
    GOAL = referee.GOAL
    CAPTURED_BY_DEFENSE = referee.CAPTURED_BY_DEFENSE
    OUT_OF_BOUNDS = referee.OUT_OF_BOUNDS
    OUT_OF_TIME = referee.OUT_OF_TIME


TERMINAL_OUTCOMES = (
    Outcome.GOAL,
    Outcome.CAPTURED_BY_DEFENSE,
    Outcome.OUT_OF_BOUNDS,
    Outcome.OUT_OF_TIME,
)
SAVES = (Outcome.CAPTURED_BY_DEFENSE, Outcome.OUT_OF_BOUNDS, Outcome.OUT_OF_TIME)


def outcome_counts(outcomes):
    """Counts of the four terminal outcomes, keyed by HFO's names."""
    outcomes = np.asarray(outcomes)
    return {o.name: int(np.count_nonzero(outcomes == o)) for o in TERMINAL_OUTCOMES}


def success_rate(outcomes):
    """The paper's success: (captured + out of bounds + out of time) / trials."""
    outcomes = np.asarray(outcomes)
    if outcomes.size == 0:
        raise ValueError("outcomes must hold at least one trial")
    return float(np.isin(outcomes, [int(o) for o in SAVES]).mean())
