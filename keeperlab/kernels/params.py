"""Layout of the ``float64`` rules vector built by :class:`keeperlab.rules.TrialRules`."""

BALL_X_MIN = 0  # fraction of the half length (HFO --ball-x-min)
BALL_X_MAX = 1
BALL_Y_MIN = 2  # fraction of the half width (HFO --ball-y-min)
BALL_Y_MAX = 3
OFFENSE_ON_BALL = 4  # HFO --offense-on-ball: 0 nobody, 1 the attacker, >1 a random attacker
UNTOUCHED_TIME = 5  # cycles, HFO --untouched-time
TRIAL_TIME = 6  # cycles, HFO --frames-per-trial
NOISE = 7  # 1.0 rcssserver noise, 0.0 HFO --deterministic
CARRY_BODY_ANGLE = 8  # 1.0: players keep their body angle across trials, as place() does
PERCEPTION = 9  # what the agents decide on: PERCEPTION_FULL, _QUANTISED, _WORLD or _LIBRCSC
AGENT_NOOPS = 10  # cycles at a trial's start in which an HFO agent keeper sends no command
OPPONENT_CONTROL = 11  # 1.0: a believed kickable opponent stops the believed ball (librcsc)
INTERCEPT_NECK = 12  # 1.0: the intercepting attacker's Neck_OffensiveInterceptNeck and view
PARAMS_SIZE = 13

PERCEPTION_FULL, PERCEPTION_QUANTISED, PERCEPTION_WORLD, PERCEPTION_LIBRCSC = 0, 1, 2, 3
