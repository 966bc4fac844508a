"""The HFO trial rules a run is played under (``bin/HFO`` options; model §2).

Every field defaults to HFO's own default, so ``TrialRules()`` is the paper's setting.
"""

import math
from dataclasses import asdict, dataclass

import numpy as np

from .checks import check_int
from .kernels import params as rp

PERCEPTIONS = {"full": rp.PERCEPTION_FULL, "quantised": rp.PERCEPTION_QUANTISED,
               "world": rp.PERCEPTION_WORLD, "librcsc": rp.PERCEPTION_LIBRCSC}


@dataclass(frozen=True)
class TrialRules:
    """Rules of a 1 attacker vs 1 keeper HFO trial.

    Arguments:
        ball_x_min, ball_x_max: start range of the ball's x as a fraction of the half length
            (HFO ``--ball-x-min/max``, default 0 and 0.2: x ~ U(0, 10.5) m).
        ball_y_min, ball_y_max: start range of the ball's y as a fraction of the half width
            (``--ball-y-min/max``, default -0.8 and 0.8: y ~ U(-27.2, 27.2) m).
        offense_on_ball: ``--offense-on-ball``; 0 (default) places nobody on the ball, 1 or more
            puts the attacker 0.1 m behind it.
        untouched_time: cycles the ball may go untouched (``--untouched-time``, 100).
        trial_time: cycles a trial may last (``--frames-per-trial``, 1000).
        noise: rcssserver's actuator and movement noise; False is HFO ``--deterministic``.
        carry_body_angle: players keep their body angle across trials as the server's
            ``place()`` does (True); False resets them to their connection angles each trial.
        perception: what the agents decide on. "librcsc" (the default): each agent on its
            own world model, as the real ones decide (HFO runs its server without
            fullstate): the keeper on its belief of the ball and the attacker
            (:mod:`keeperlab.kernels.world_model`: rcssserver's see timing, view cone and
            neck, quantised sightings, prediction in between, ghosts), the attacker on its
            belief of the ball and of the keeper, through its view and neck as librcsc and
            Agent2D have them (:mod:`keeperlab.kernels.attacker_view`); "world": as
            "librcsc" but the attacker decides on the keeper's true state (cheaper; the
            default before 2026-12-19, docs/modelling.md); "quantised": both see the ball
            and the other player every cycle, quantised (:mod:`keeperlab.kernels.perception`);
            "full": both on the true state.
        agent_start_noops: cycles at the start of a trial in which a keeper played through
            HFO's agent interface (MOVE, INTERCEPT, random, Sarsa; not the Agent2D goalie)
            sends no command: ``HFOEnvironment::step`` takes three NOOP steps after every
            terminal status (LARG/HFO src/HFO.cpp:147-153), the first of which falls before
            the server's reset. 2, as measured on the real server's logs (the agent's first
            action is received two cycles after a trial starts).
        opponent_control: with the "world" or "librcsc" perception, librcsc's kickable-opponent
            effect (True, as the real agents have it): a player that believes the other can
            kick the ball, and cannot itself, believes the ball stands still and predicts it
            so until it sees its velocity again (rcsc/player/world_model.cpp:1724-1733).
        intercept_neck: with the "librcsc" perception, the intercepting attacker's neck and
            view as Neck_OffensiveInterceptNeck has them (True: its view rules, the shoot
            point, a field scan while the ball was seen within a cycle;
            :func:`keeperlab.kernels.attacker_view.intercept_look`) rather than its
            goalie-or-scan branch near the goal and ball-or-scan elsewhere (False, the
            default). With it the attacker's views and cones agree better with the real
            attacker's and the INTERCEPT keeper saves about 6 points more than on the real
            server (docs/modelling.md, *What still differs*).
    """

    ball_x_min: float = 0.0
    ball_x_max: float = 0.2
    ball_y_min: float = -0.8
    ball_y_max: float = 0.8
    offense_on_ball: int = 0
    untouched_time: int = 100
    trial_time: int = 1000
    noise: bool = True
    carry_body_angle: bool = True
    perception: str = "librcsc"
    agent_start_noops: int = 2
    opponent_control: bool = True
    intercept_neck: bool = False

    def __post_init__(self):
        for name in ("ball_x_min", "ball_x_max", "ball_y_min", "ball_y_max"):
            value = getattr(self, name)
            if not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f"{name} must be a finite number, got {value!r}")
        if not 0.0 <= self.ball_x_min <= self.ball_x_max <= 1.0:
            raise ValueError(
                "ball_x_min and ball_x_max must satisfy 0 <= ball_x_min <= ball_x_max <= 1, "
                f"got {self.ball_x_min!r} and {self.ball_x_max!r}"
            )
        if not -1.0 <= self.ball_y_min <= self.ball_y_max <= 1.0:
            raise ValueError(
                "ball_y_min and ball_y_max must satisfy -1 <= ball_y_min <= ball_y_max <= 1, "
                f"got {self.ball_y_min!r} and {self.ball_y_max!r}"
            )
        for name, low in (("offense_on_ball", 0), ("untouched_time", 1), ("trial_time", 1),
                          ("agent_start_noops", 0)):
            check_int(name, getattr(self, name), low)
        if self.perception not in PERCEPTIONS:
            raise ValueError(f"perception must be one of {sorted(PERCEPTIONS)}, "
                             f"got {self.perception!r}")
        for name in ("noise", "carry_body_angle", "opponent_control", "intercept_neck"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"{name} must be True or False, got {getattr(self, name)!r}")

    def to_array(self):
        """The ``float64`` vector the kernels read (layout in :mod:`keeperlab.kernels.params`)."""
        values = np.zeros(rp.PARAMS_SIZE)
        values[rp.BALL_X_MIN] = self.ball_x_min
        values[rp.BALL_X_MAX] = self.ball_x_max
        values[rp.BALL_Y_MIN] = self.ball_y_min
        values[rp.BALL_Y_MAX] = self.ball_y_max
        values[rp.OFFENSE_ON_BALL] = self.offense_on_ball
        values[rp.UNTOUCHED_TIME] = self.untouched_time
        values[rp.TRIAL_TIME] = self.trial_time
        values[rp.NOISE] = 1.0 if self.noise else 0.0
        values[rp.CARRY_BODY_ANGLE] = 1.0 if self.carry_body_angle else 0.0
        values[rp.PERCEPTION] = PERCEPTIONS[self.perception]
        values[rp.AGENT_NOOPS] = self.agent_start_noops
        values[rp.OPPONENT_CONTROL] = 1.0 if self.opponent_control else 0.0
        values[rp.INTERCEPT_NECK] = 1.0 if self.intercept_neck else 0.0
        return values

    def to_dict(self):
        return asdict(self)
