"""The paper's stopping criterion for a Sarsa training, made precise (:class:`Convergence`),
and the episode at which it stops a training played elsewhere (:func:`convergence_point`).
Plain Python: the command line reads its defaults without loading the kernels."""

import math
from dataclasses import dataclass

import numpy as np

from .checks import check_int


@dataclass(frozen=True)
class Convergence:
    """The paper's stopping criterion made precise: the curve is the success rate of each
    window of ``window`` episodes; training stops once the cumulative mean of the curve moved
    by less than ``tolerance`` at each of the last ``patience`` windows, after at least
    ``min_episodes``, or after ``max_episodes`` (then ``converged`` is False)."""

    window: int = 10
    tolerance: float = 0.002
    patience: int = 20
    min_episodes: int = 200
    max_episodes: int = 5000

    def __post_init__(self):
        for name in ("window", "patience", "min_episodes", "max_episodes"):
            check_int(name, getattr(self, name), 1)
        if self.max_episodes < self.window:
            raise ValueError(
                f"max_episodes must be at least window ({self.window}), got {self.max_episodes}"
            )
        if not isinstance(self.tolerance, (int, float)) or not (
            math.isfinite(self.tolerance) and self.tolerance > 0
        ):
            raise ValueError(f"tolerance must be a positive number, got {self.tolerance!r}")


def convergence_point(successes, convergence=Convergence()):
    """The number of episodes after which :class:`Convergence` stops a training whose
    episodes ended in ``successes`` (booleans, in order), or None if it does not within
    them. The same rule as the training kernel (``kernels.sarsa.sarsa_play``), for
    trainings played elsewhere (keeperlab's learner on the real HFO server)."""
    c = convergence
    successes = np.asarray(successes, dtype=bool)
    cumulative, calm = 0.0, 0
    for k in range(successes.size // c.window):
        rate = successes[k * c.window:(k + 1) * c.window].sum() / c.window
        previous = cumulative
        cumulative = (cumulative * k + rate) / (k + 1)
        calm = calm + 1 if k > 0 and abs(cumulative - previous) < c.tolerance else 0
        if calm >= c.patience and (k + 1) * c.window >= c.min_episodes:
            return (k + 1) * c.window
    return None
