"""The simulator against the real HFO server: outcome rates, trial lengths, behaviour in the
traces, one-step physics and decisions (``paper/validation.md``).

Every comparison reads the real server's reference data (:mod:`keeperlab.reference.data`)
and the simulator's trials in the same schema (:func:`keeperlab.simulator.trace`), and
applies one function to both, so that a difference is a difference of the systems, never of
the measurement.

- :func:`outcome_table`, :func:`rate_tests`: success with 95 % Wilson intervals, a two-sided
  Fisher exact test per keeper, outcome shares with a chi-square test, trial lengths with the
  two-sample Kolmogorov-Smirnov statistic.
- :func:`kicks`, :func:`behaviour_table`, :func:`capture_table`: what happens in a trial:
  shots (a kick after which the ball heads into the goal mouth at >= 1.5 m/cycle), their
  cycle, distance, speed and angle to the keeper, kicks per trial, the keeper's distance from
  its goal line when a shot leaves, where and how captures happen; :func:`catch_table`: the
  Agent2D goalie's catches and how many of them stop the ball.
- :func:`duels`, :func:`play_out`, :func:`duel_table`: the keeper's duel with the attacker,
  and the simulator playing out the real server's own duel states, which separates a gap in
  how a duel is reached from a gap in how it is played.
- :func:`one_step`: replay each recorded (state, commands) pair through keeperlab's physics
  with the noise off and compare with the next recorded state, in units of rcssserver's noise
  bound for that step.
- :func:`attacker_agreement`, :func:`keeper_agreement`: the command keeperlab's agents choose
  in the recorded (true) state against the command the real agent sent. The real agents
  decided on their own noisy world model, not on that state: agreement is bounded by how far
  their beliefs were from the truth.
"""

import math

import numpy as np
import pandas as pd
from scipy import stats

from .checks import check_int
from .constants import (
    BALL_DECAY,
    BALL_RAND,
    BALL_SIZE,
    BALL_SPEED_MAX,
    CATCH_BAN_CYCLE,
    CATCHABLE_AREA_L,
    CATCHABLE_AREA_W,
    GOAL_HALF_WIDTH,
    GOAL_POST_X,
    GOAL_POST_Y,
    INERTIA_MOMENT,
    KICK_RAND,
    KICKABLE_AREA,
    KICKABLE_MARGIN,
    PITCH_HALF_LENGTH,
    PLAYER_RAND,
    PLAYER_SIZE,
    PLAYER_SPEED_MAX,
    STAMINA_CAPACITY,
    TACKLE_CYCLES,
)
from .kernels import commands as cmd
from .kernels import state as layout

OUTCOMES = ("GOAL", "CAPTURED_BY_DEFENSE", "OUT_OF_BOUNDS", "OUT_OF_TIME")
SYSTEMS = ("real", "simulator")
SHOT_MIN_SPEED = 1.5  # m/cycle: the attacker's shoot generator never kicks slower (model §5.1)
SHOT_MOUTH_MARGIN = 0.5  # m beyond each post that still counts as aimed at the goal
COMMAND_CODES = {"": cmd.NONE, "dash": cmd.DASH, "turn": cmd.TURN, "kick": cmd.KICK,
                 "catch": cmd.CATCH, "tackle": cmd.TACKLE}
ROUNDING = 1.5e-4  # m: the game log's 4 decimals, twice, on both axes
MIN_TURN = 1.0  # deg: smaller turns are left out of the turn residuals
POST_MARGIN = 1.5  # m: a step starting or ending this close to a post may bounce off it


# --- rates ----------------------------------------------------------------------------------
def wilson(successes, n, z=1.959964):
    """The 95 % Wilson score interval of a proportion."""
    if n == 0:
        return math.nan, math.nan
    p = successes / n
    d = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / d
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return centre - half, centre + half


def outcome_table(trials):
    """Per system and keeper: trials, success with its 95 % interval, outcome shares (%),
    mean and median trial length. ``trials`` has columns system, keeper, outcome, cycles."""
    rows = []
    for (system, keeper), group in trials.groupby(["system", "keeper"], sort=False):
        n = len(group)
        saved = int((group.outcome != "GOAL").sum())
        low, high = wilson(saved, n)
        row = {"system": system, "keeper": keeper, "trials": n, "success %": 100 * saved / n,
               "95 % CI": f"[{100 * low:.1f}, {100 * high:.1f}]"}
        for outcome in OUTCOMES:
            row[f"{outcome} %"] = 100 * float((group.outcome == outcome).mean())
        row["mean length"] = float(group.cycles.mean())
        row["median length"] = float(group.cycles.median())
        rows.append(row)
    return pd.DataFrame(rows)


def rate_tests(trials):
    """Per keeper, real against simulator: the success difference (points), the two-sided
    Fisher exact p-value, the chi-square p-value of the four outcome shares, the largest
    outcome-share gap (points), the relative gap in mean length and the two-sample KS
    statistic and p-value of the lengths."""
    rows = []
    for keeper in trials.keeper.unique():
        real = trials[(trials.keeper == keeper) & (trials.system == "real")]
        sim = trials[(trials.keeper == keeper) & (trials.system == "simulator")]
        if real.empty or sim.empty:
            continue
        table = [[int((real.outcome != "GOAL").sum()), int((real.outcome == "GOAL").sum())],
                 [int((sim.outcome != "GOAL").sum()), int((sim.outcome == "GOAL").sum())]]
        counts = np.array([[int((f.outcome == o).sum()) for o in OUTCOMES] for f in (real, sim)])
        kept = counts.sum(axis=0) > 0
        chi2 = stats.chi2_contingency(counts[:, kept])[1] if kept.sum() > 1 else math.nan
        shares = counts / counts.sum(axis=1, keepdims=True)
        ks = stats.ks_2samp(real.cycles, sim.cycles)
        rows.append({
            "keeper": keeper,
            "success gap (points)": 100 * (table[1][0] / len(sim) - table[0][0] / len(real)),
            "Fisher p": stats.fisher_exact(table)[1],
            "largest share gap (points)": 100 * float(np.abs(shares[1] - shares[0]).max()),
            "chi-square p": chi2,
            "length gap %": 100 * (sim.cycles.mean() / real.cycles.mean() - 1),
            "KS statistic": ks.statistic, "KS p": ks.pvalue})
    return pd.DataFrame(rows)


# --- behaviour ------------------------------------------------------------------------------
def _next_rows(trace):
    """The row after each row within the same trial (NaN at a trial's last row)."""
    keys = ["seed", "trial"] if "seed" in trace.columns else ["trial"]
    following = trace.groupby(keys, sort=False).shift(-1)
    return following


def kicks(trace):
    """The attacker's kicks: trial, t, where the ball was, the speed it left with (the next
    row's velocity / ball decay), its direction, whether it is a shot (heading between the
    posts, widened by 0.5 m, at >= 1.5 m/cycle), the distance from the ball to the goal
    centre, the keeper's distance from its goal line and the angle between the shot and the
    direction from the ball to the keeper (degrees)."""
    following = _next_rows(trace)
    mask = (trace.attacker_command == "kick") & following.ball_x.notna()
    k = trace[mask]
    after = following[mask]
    vx = after.ball_vx / BALL_DECAY
    vy = after.ball_vy / BALL_DECAY
    speed = np.hypot(vx, vy)
    with np.errstate(divide="ignore", invalid="ignore"):
        steps = (PITCH_HALF_LENGTH - after.ball_x) / vx
        cross_y = after.ball_y + vy * steps
    aimed = (vx > 0) & (np.abs(cross_y) <= GOAL_HALF_WIDTH + SHOT_MOUTH_MARGIN)
    to_keeper = np.degrees(np.arctan2(k.keeper_y - k.ball_y, k.keeper_x - k.ball_x))
    direction = np.degrees(np.arctan2(vy, vx))
    out = pd.DataFrame({
        "trial": k.trial.to_numpy(), "t": k.t.to_numpy(),
        "ball_x": k.ball_x.to_numpy(), "ball_y": k.ball_y.to_numpy(),
        "speed": speed.to_numpy(), "direction": direction.to_numpy(),
        "shot": (aimed & (speed >= SHOT_MIN_SPEED)).to_numpy(),
        "goal_distance": np.hypot(PITCH_HALF_LENGTH - k.ball_x, k.ball_y).to_numpy(),
        "keeper_from_line": (PITCH_HALF_LENGTH - k.keeper_x).to_numpy(),
        "angle_to_keeper": np.abs((direction - to_keeper + 180.0) % 360.0 - 180.0).to_numpy()})
    if "seed" in k.columns:
        out.insert(0, "seed", k.seed.to_numpy())
    return out


def _trial_keys(frame):
    return ["seed", "trial"] if "seed" in frame.columns else ["trial"]


def behaviour_table(traces):
    """Per system and keeper (``traces`` maps (system, keeper) to a trace): trials, share
    with a shot, kicks per trial, and over the first shot of each trial: its cycle, distance
    to goal, speed, angle to the keeper and the keeper's distance from its goal line
    (medians)."""
    rows = []
    for (system, keeper), trace in traces.items():
        k = kicks(trace)
        keys = _trial_keys(trace)
        n = trace.groupby(keys).ngroups
        first = k[k.shot].groupby(keys).head(1)
        rows.append({"system": system, "keeper": keeper, "trials": n,
                     "trials with a shot %": 100 * len(first) / n,
                     "kicks per trial": len(k) / n,
                     "first shot: cycle": first.t.median(),
                     "distance to goal (m)": first.goal_distance.median(),
                     "speed (m/cycle)": first.speed.median(),
                     "angle to keeper (deg)": first.angle_to_keeper.median(),
                     "keeper from its line (m)": first.keeper_from_line.median()})
    return pd.DataFrame(rows)


def _in_trials(rows, chosen, keys):
    """Whether each row's trial (``keys``) has a row in ``chosen``."""
    index = pd.MultiIndex.from_frame(rows[keys])
    return index.isin(pd.MultiIndex.from_frame(chosen[keys].drop_duplicates()))


def capture_table(traces, outcomes):
    """Where and how captures happen. ``outcomes`` maps (system, keeper) to a frame of
    (seed,) trial, outcome. Per system and keeper: captures, the median x of the ball at the
    capture, and the share (%) caught (the keeper sent a catch in the last two cycles), after
    a shot (a shot in the last 15 cycles), taken from the attacker (it was within 2 m of the
    ball), or of a loose ball."""
    rows = []
    for key, trace in traces.items():
        keys = _trial_keys(trace)
        captured = outcomes[key]
        captured = captured[captured.outcome == "CAPTURED_BY_DEFENSE"][keys]
        ends = trace.merge(captured, on=keys)
        from_end = ends.groupby(keys, sort=False).cumcount(ascending=False).to_numpy()
        last = ends[from_end == 0]
        caught = ends[(from_end >= 1) & (from_end <= 2) & (ends.keeper_command == "catch")]
        shots = kicks(trace)
        shots = shots[shots.shot][keys + ["t"]].merge(last[keys + ["t"]], on=keys,
                                                     suffixes=("", "_end"))
        after_shot = shots[shots.t >= shots.t_end - 15]
        near = np.hypot(last.attacker_x - last.ball_x, last.attacker_y - last.ball_y) < 2.0
        kinds = np.select(
            [_in_trials(last, caught, keys), _in_trials(last, after_shot, keys), near.to_numpy()],
            ["caught", "after a shot", "from the attacker"], "loose ball")
        xs = last.ball_x.to_numpy()
        kinds = pd.Series(kinds, dtype=object)
        row = {"system": key[0], "keeper": key[1], "captures": len(kinds),
               "ball x (median, m)": float(np.median(xs)) if len(xs) else math.nan}
        for kind in ("caught", "after a shot", "from the attacker", "loose ball"):
            row[f"{kind} %"] = 100 * float((kinds == kind).mean()) if len(kinds) else math.nan
        rows.append(row)
    return pd.DataFrame(rows)


def catch_table(traces, outcomes):
    """The goalie's catches (only the Agent2D goalie catches; HFO's keeper actions never do),
    per system and keeper (``outcomes`` as for :func:`capture_table`): catch commands sent
    before a trial's last cycle, per 100 trials; the share of them with the ball inside the
    catchable rectangle at that cycle (the true state, the commanded direction); of those,
    the share after which the trial ends captured the next cycle (the caught ball stopped
    beside the goalie, docs/modelling.md, *Server*)."""
    rows = []
    for key, trace in traces.items():
        keys = _trial_keys(trace)
        groups = trace.groupby(keys, sort=False)
        last_t = groups.t.transform("max").to_numpy()
        sent = (trace.keeper_command == "catch").to_numpy() & (trace.t.to_numpy() != last_t)
        now, after = trace[sent], _next_rows(trace)[sent]
        angle = np.radians(now.keeper_body + now.keeper_arg1.astype(float))
        dx, dy = now.ball_x - now.keeper_x, now.ball_y - now.keeper_y
        along = dx * np.cos(angle) + dy * np.sin(angle)
        across = -dx * np.sin(angle) + dy * np.cos(angle)
        inside = ((along >= 0.0) & (along <= CATCHABLE_AREA_L)
                  & (across.abs() <= 0.5 * CATCHABLE_AREA_W)).to_numpy()
        ends = now[keys].merge(outcomes[key], on=keys, how="left").outcome.to_numpy()
        next_last = after.t.to_numpy() == last_t[sent]
        captured = next_last & (ends == "CAPTURED_BY_DEFENSE")
        n = groups.ngroups
        rows.append({"system": key[0], "keeper": key[1], "trials": n,
                     "catches per 100 trials": 100 * int(sent.sum()) / n,
                     "ball in the rectangle %": 100 * float(inside.mean()) if sent.any()
                     else math.nan,
                     "of those, captured next cycle %": 100 * float(captured[inside].mean())
                     if inside.any() else math.nan})
    return pd.DataFrame(rows)


DUEL_DISTANCE = 3.0  # m: the keeper this close to a ball the attacker can kick starts a duel
DUEL_REPEATS = 40  # times the simulator plays out each real duel state


def duels(trace):
    """Each trial's first duel row: the ball kickable for the attacker with the keeper within
    ``DUEL_DISTANCE`` of it, and the attacker sending a command (the trial goes on)."""
    attacker = np.hypot(trace.ball_x - trace.attacker_x, trace.ball_y - trace.attacker_y)
    keeper = np.hypot(trace.ball_x - trace.keeper_x, trace.ball_y - trace.keeper_y)
    rows = trace[(attacker <= KICKABLE_AREA) & (keeper < DUEL_DISTANCE)
                 & (trace.attacker_command != "")]
    return rows.groupby(_trial_keys(trace)).head(1).reset_index(drop=True)


def play_out(rows, keeper, rules=None, repeats=DUEL_REPEATS, seed=0):
    """The simulator's outcome shares from recorded rows: each row's state (the attacker
    holding the ball) played to the trial's end ``repeats`` times with ``keeper``. A trace
    holds no beliefs: both players start from having seen the cycle before the row exactly,
    the attacker's belief of the keeper included (:func:`.kernels.replay.believe_recorded`).
    Returns a Series of shares (%) by outcome name."""
    from .kernels.referee import OUTCOME_NAMES
    from .kernels.replay import play_out as play
    from .rules import TrialRules
    from .simulator import KEEPERS as POLICIES
    from .simulator import generators

    states = trace_states(rows)
    states[:, layout.PREV_BX], states[:, layout.PREV_BY] = states[:, layout.BX], states[:, layout.BY]
    states[:, layout.HOLDER] = layout.HOLDER_ATTACKER
    _, world, policy = generators(seed)
    counts = play(states, (rules or TrialRules()).to_array(), POLICIES[keeper], repeats,
                  world, policy).sum(axis=0)
    return pd.Series(100 * counts[1:] / counts.sum(), index=list(OUTCOME_NAMES[1:]))


def duel_table(traces, outcomes, rules=None):
    """Where the INTERCEPT gap comes from, per keeper: the share of trials with a duel, the
    goal share after it on each system, and the simulator playing out the real server's own
    duel states (``outcomes`` as for :func:`capture_table`)."""
    rows = []
    for keeper in dict.fromkeys(k for _, k in traces):
        row = {"keeper": keeper}
        real_duels = None
        for system in SYSTEMS:
            trace = traces[(system, keeper)]
            keys = _trial_keys(trace)
            first = duels(trace).merge(outcomes[(system, keeper)], on=keys)
            n = trace.groupby(keys).ngroups
            row[f"{system}: trials with a duel %"] = 100 * len(first) / n
            row[f"{system}: GOAL after it %"] = 100 * float((first.outcome == "GOAL").mean())
            if system == "real":
                real_duels = first
        played = play_out(real_duels, keeper, rules) if len(real_duels) else None
        row["simulator from the real duels: GOAL %"] = (
            played["GOAL"] if played is not None else math.nan)
        row["real duels"] = len(real_duels)
        rows.append(row)
    return pd.DataFrame(rows)


# --- one-step physics -----------------------------------------------------------------------
_FIELDS = (("x", layout.PX), ("y", layout.PY), ("vx", layout.PVX), ("vy", layout.PVY),
           ("body", layout.BODY), ("stamina", layout.STAMINA), ("effort", layout.EFFORT),
           ("recovery", layout.RECOVERY))
_BLOCKS = (("attacker", layout.ATTACKER), ("keeper", layout.KEEPER))


def _countdown(trace, prefix, command, cycles):
    """Cycles left of the freeze (after a tackle) or ban (after a catch) a player's last such
    command left at each row: ``cycles`` - cycles since it, down to 0, within a trial. A
    command sent while the freeze or ban still runs does not restart it: the server refuses
    a frozen player's commands (``M_command_done``, player.cpp:1863, 2546-2560) and a catch in
    the ban (player.cpp:1339)."""
    keys = _trial_keys(trace)
    starts = (trace[keys] != trace[keys].shift()).any(axis=1).to_numpy()
    trial = np.cumsum(starts)
    t = trace.t.to_numpy(float)
    # the commands that start a countdown: the first of a trial, then each sent once the
    # last one has run out (few rows: tackles and catches are rare)
    effective, last, last_trial = [], -math.inf, -1
    for i in np.flatnonzero((trace[f"{prefix}_command"] == command).to_numpy()).tolist():
        if trial[i] != last_trial:
            last, last_trial = -math.inf, trial[i]
        if t[i] - last >= cycles:
            effective.append(i)
            last = t[i]
    # at each row, the cycle of the last countdown started before it in its trial
    since = np.full(len(trace), np.nan)
    after = np.asarray(effective, dtype=np.int64) + 1
    after = after[after < len(trace)]
    since[after] = t[after - 1]
    since[starts] = -math.inf
    since = pd.Series(since).ffill().to_numpy()
    return np.maximum(0.0, cycles - (t - since))


def trace_states(trace):
    """keeperlab's state vectors (:mod:`keeperlab.kernels.state`) of a trace's rows, as far
    as a row records them: the ball, player and referee blocks (``RECORDED_FIELDS``); the
    replay kernels start the rest at zero. The tackle freeze and the catch ban are counted
    from the commands before each row."""
    states = np.zeros((len(trace), layout.RECORDED_FIELDS))
    for name, index in (("x", layout.BX), ("y", layout.BY), ("vx", layout.BVX),
                        ("vy", layout.BVY)):
        states[:, index] = trace[f"ball_{name}"].to_numpy(float)
    for prefix, block in _BLOCKS:
        for name, field in _FIELDS:
            states[:, block + field] = trace[f"{prefix}_{name}"].to_numpy(float)
        states[:, block + layout.CAPACITY] = STAMINA_CAPACITY
        states[:, block + layout.FROZEN] = _countdown(trace, prefix, "tackle", TACKLE_CYCLES)
        states[:, block + layout.CATCH_BAN] = _countdown(trace, prefix, "catch", CATCH_BAN_CYCLE)
    states[:, layout.CYCLE] = trace.t.to_numpy(float)
    return states


def trace_commands(trace, prefix):
    """The body commands of one player in a trace as float64[n, 3] (kernels.commands)."""
    # a command missing from the trace, or one the replay does not model, is NONE
    kinds = trace[f"{prefix}_command"].map(COMMAND_CODES).fillna(cmd.NONE)
    commands = np.zeros((len(trace), 3))
    commands[:, 0] = kinds.to_numpy(float)
    commands[:, 1] = trace[f"{prefix}_arg1"].fillna(0.0).to_numpy(float)
    commands[:, 2] = trace[f"{prefix}_arg2"].fillna(0.0).to_numpy(float)
    return commands


def _angle_gap(a, b):
    return np.abs((np.asarray(a) - np.asarray(b) + 180.0) % 360.0 - 180.0)


def kick_noise_bound(trace):
    """rcssserver's kick noise radius (m/cycle) of the attacker's kick in each row (0 for
    rows without a kick): kick_rand (power/100)(pos_rate + speed_rate)."""
    dx = trace.ball_x - trace.attacker_x
    dy = trace.ball_y - trace.attacker_y
    dir_diff = np.radians(_angle_gap(np.degrees(np.arctan2(dy, dx)), trace.attacker_body))
    dist_diff = np.maximum(0.0, np.hypot(dx, dy) - PLAYER_SIZE - BALL_SIZE)
    pos_rate = 0.5 + 0.25 * (dir_diff / math.pi + dist_diff / KICKABLE_MARGIN)
    speed_rate = 0.5 + 0.5 * np.hypot(trace.ball_vx, trace.ball_vy) / (BALL_SPEED_MAX * BALL_DECAY)
    power = np.clip(trace.attacker_arg1.fillna(0.0).abs(), 0.0, 100.0)
    bound = KICK_RAND * power / 100.0 * (pos_rate + speed_rate)
    return np.where(trace.attacker_command == "kick", bound, 0.0)


def one_step(trace):
    """Replay every recorded (state, commands) -> next state step through keeperlab's
    physics with the noise off (:func:`keeperlab.kernels.replay.physics_steps`).

    Per step: the position residual of the ball and of each player (m), the body-angle
    residual of a turning player (deg), and each residual divided by rcssserver's noise bound
    for that step: the velocity noise radius (ball_rand or player_rand times the speed after
    the acceleration, plus the kick noise radius for a kicked ball) and, for a turn of at least
    ``MIN_TURN``, 10 % of the turn. Steps where a catch, a tackle, a collision (predicted or
    recorded), a goal post (the ball or a player within ``POST_MARGIN`` of one) or the trial's end
    intervenes are flagged ``special`` and reported apart:
    their outcome is not a matter of the noise bound."""
    from .kernels.replay import physics_steps

    following = _next_rows(trace)
    keep = following.ball_x.notna().to_numpy()
    now, after = trace[keep].reset_index(drop=True), following[keep].reset_index(drop=True)
    commands = np.stack([trace_commands(now, "attacker"), trace_commands(now, "keeper")], axis=1)
    predicted, commanded, collided = physics_steps(trace_states(now), commands,
                                                   np.random.default_rng(0), 0.0)
    out = pd.DataFrame({"trial": now.trial, "t": now.t})
    if "seed" in now.columns:
        out.insert(0, "seed", now.seed)
    touching = PLAYER_SIZE + BALL_SIZE + 0.01
    overlap = ((np.hypot(after.ball_x - after.attacker_x, after.ball_y - after.attacker_y)
                < touching) | (np.hypot(after.ball_x - after.keeper_x,
                                        after.ball_y - after.keeper_y) < touching))
    special = (now.attacker_command.isin(["catch", "tackle"])
               | now.keeper_command.isin(["catch", "tackle"]))
    near_post = np.zeros(len(now), dtype=bool)
    for side in (-1.0, 1.0):
        for frame in (now, after):
            for name in ("ball", "attacker", "keeper"):
                near_post |= (np.hypot(frame[f"{name}_x"] - GOAL_POST_X,
                                       frame[f"{name}_y"] - side * GOAL_POST_Y)
                              < POST_MARGIN).to_numpy()
    out["special"] = (special | collided | overlap | near_post).to_numpy()
    objects = (("ball", layout.BX, layout.BVX, layout.BAX, BALL_RAND, BALL_SPEED_MAX),
               ("attacker", layout.ATTACKER + layout.PX, layout.ATTACKER + layout.PVX,
                layout.ATTACKER + layout.PAX, PLAYER_RAND, PLAYER_SPEED_MAX),
               ("keeper", layout.KEEPER + layout.PX, layout.KEEPER + layout.PVX,
                layout.KEEPER + layout.PAX, PLAYER_RAND, PLAYER_SPEED_MAX))
    for name, ix, iv, ia, rand, cap in objects:
        speed = np.hypot(commanded[:, iv] + commanded[:, ia],
                         commanded[:, iv + 1] + commanded[:, ia + 1])
        if name == "ball":
            # the kick's noise is part of the velocity the movement noise scales with
            kicked = kick_noise_bound(now)
            bound = rand * np.minimum(speed + kicked, cap) + kicked
        else:
            bound = rand * np.minimum(speed, cap)
        residual = np.hypot(after[f"{name}_x"] - predicted[:, ix],
                            after[f"{name}_y"] - predicted[:, ix + 1]).to_numpy()
        out[f"{name}_residual"] = residual
        out[f"{name}_bound"] = bound
        out[f"{name}_ratio"] = residual / (bound + ROUNDING)
    for prefix, block in _BLOCKS:
        turned = np.minimum(np.abs(now[f"{prefix}_arg1"].fillna(0.0)) / (
            1.0 + INERTIA_MOMENT * np.hypot(now[f"{prefix}_vx"], now[f"{prefix}_vy"])), 180.0)
        # a turn of under a degree (HFO's NOOP is a turn 0) has a noise bound under the
        # log's rounding of angles
        turning = ((now[f"{prefix}_command"] == "turn") & (turned >= MIN_TURN)).to_numpy()
        error = _angle_gap(after[f"{prefix}_body"], predicted[:, block + layout.BODY])
        out[f"{prefix}_turn_residual"] = np.where(turning, error, np.nan)
        out[f"{prefix}_turn_ratio"] = np.where(turning, error / (PLAYER_RAND * turned + 1e-3),
                                               np.nan)
    return out


def residual_summary(steps):
    """Per object: steps compared (ordinary, moving), median residual (m), share within the
    noise bound, and the residual in units of the bound (rcssserver draws the noise radius
    uniformly from [0, bound], so that ratio has median 0.5 and never exceeds 1)."""
    ordinary = steps[~steps.special]
    rows = []
    for name in ("ball", "attacker", "keeper"):
        moving = ordinary[ordinary[f"{name}_bound"] > 1e-3]
        ratio = moving[f"{name}_ratio"]
        rows.append({"object": name, "steps": len(moving),
                     "median residual (m)": float(moving[f"{name}_residual"].median()),
                     "within the bound %": 100 * float((ratio <= 1.0).mean()),
                     "median residual / bound": float(ratio.median()),
                     "99th percentile / bound": float(ratio.quantile(0.99))})
    for name in ("attacker", "keeper"):
        turns = ordinary[f"{name}_turn_ratio"].dropna()
        rows.append({"object": f"{name} turn", "steps": len(turns),
                     "median residual (m)": math.nan,
                     "within the bound %": 100 * float((turns <= 1.0).mean()),
                     "median residual / bound": float(turns.median()),
                     "99th percentile / bound": float(turns.quantile(0.99))})
    return pd.DataFrame(rows)


# --- decisions ------------------------------------------------------------------------------
KIND_NAMES = ("", "dash", "turn", "kick", "catch", "tackle")


def _kick_velocities(states, commands):
    """Ball velocity right after each kick command (no noise), m/cycle."""
    from .kernels.replay import physics_steps

    idle = np.zeros_like(commands)
    _, commanded, _ = physics_steps(states, np.stack([commands, idle], axis=1),
                                    np.random.default_rng(0), 0.0)
    return (commanded[:, layout.BVX] + commanded[:, layout.BAX],
            commanded[:, layout.BVY] + commanded[:, layout.BAY])


def attacker_agreement(trace):
    """Our attacker in each recorded state (no queued intention) against the real
    attacker's command: per row, whether the ball was kickable, the real and our command
    kind, our decision, and for two kicks the angle between the ball velocities they give
    (deg) and our speed minus the real one (m/cycle)."""
    from .kernels.attacker import DECISION_NAMES
    from .kernels.replay import attacker_commands

    rows = trace[trace.attacker_command != ""].reset_index(drop=True)
    states = trace_states(rows)
    ours, decisions = attacker_commands(states)
    real = trace_commands(rows, "attacker")
    out = pd.DataFrame({
        "trial": rows.trial, "t": rows.t,
        "kickable": np.hypot(rows.ball_x - rows.attacker_x, rows.ball_y - rows.attacker_y)
        <= KICKABLE_AREA,
        "real": rows.attacker_command, "ours": [KIND_NAMES[int(k)] for k in ours[:, 0]],
        "our decision": [DECISION_NAMES[int(d)] for d in decisions]})
    both = ((out.real == "kick") & (out.ours == "kick")).to_numpy()
    rvx, rvy = _kick_velocities(states, real)
    ovx, ovy = _kick_velocities(states, ours)
    out["direction gap (deg)"] = np.where(
        both, _angle_gap(np.degrees(np.arctan2(rvy, rvx)), np.degrees(np.arctan2(ovy, ovx))),
        np.nan)
    out["speed gap (m/cycle)"] = np.where(both, np.hypot(ovx, ovy) - np.hypot(rvx, rvy), np.nan)
    return out


def keeper_agreement(trace, keeper, rules=None):
    """Our keeper in each recorded state against the real keeper's command. ``keeper`` is
    "agent2d" (our flowchart) or an HFO keeper, whose recorded ``keeper_action`` (MOVE or
    INTERCEPT) says which of our actions to play. The state is taken as the keeper's belief,
    with the kickable-opponent effect when ``rules.opponent_control`` (the default rules'
    setting when None). Per row: the real and our command kind, for two dashes our power
    minus the real, for two turns the difference of the moments (deg)."""
    from .kernels.keeper_actions import INTERCEPT, MOVE
    from .kernels.replay import keeper_commands
    from .kernels.trial import BEHAVIOUR_AGENT2D
    from .rules import TrialRules

    rows = trace[trace.keeper_command != ""]
    if keeper != "agent2d":
        rows = rows[rows.keeper_action.isin(["MOVE", "INTERCEPT"])]
        behaviours = np.where(rows.keeper_action == "MOVE", MOVE, INTERCEPT)
    else:
        behaviours = np.full(len(rows), BEHAVIOUR_AGENT2D)
    rows = rows.reset_index(drop=True)
    ours = keeper_commands(trace_states(rows), behaviours.astype(np.int64),
                           (rules or TrialRules()).opponent_control)
    out = pd.DataFrame({"trial": rows.trial, "t": rows.t, "real": rows.keeper_command,
                        "ours": [KIND_NAMES[int(k)] for k in ours[:, 0]],
                        "action": rows.keeper_action if keeper != "agent2d" else "agent2d"})
    out["power gap"] = np.where((out.real == "dash") & (out.ours == "dash"),
                                ours[:, 1] - rows.keeper_arg1, np.nan)
    out["turn gap (deg)"] = np.where((out.real == "turn") & (out.ours == "turn"),
                                     _angle_gap(ours[:, 1], rows.keeper_arg1), np.nan)
    return out


def agreement_summary(frame, group=None):
    """Share of rows where our command kind is the real one, overall or per ``group``."""
    if frame.empty:
        return pd.DataFrame()
    same = frame.real == frame.ours
    if group is None:
        return pd.DataFrame([{"rows": len(frame), "same command %": 100 * float(same.mean())}])
    return (frame.assign(same=same).groupby(group).same.agg(["size", "mean"])
            .rename(columns={"size": "rows", "mean": "same command %"})
            .assign(**{"same command %": lambda f: 100 * f["same command %"]}).reset_index())


# --- the whole comparison -------------------------------------------------------------------
KEEPERS = ("move", "intercept", "random", "agent2d")
TARGETS = {"success": 3.0, "share": 4.0, "length": 10.0}  # points, points, % (the fidelity issue)


def simulated(keeper, trials, seed, rules=None):
    """The simulator's trials of a keeper as a trace, and its per-trial outcomes."""
    from .kernels.referee import OUTCOME_NAMES
    from .rules import TrialRules
    from .simulator import trace

    frame, outcomes, cycles = trace(keeper, trials, seed, rules or TrialRules())
    per_trial = pd.DataFrame({"trial": np.arange(1, trials + 1),
                              "outcome": [OUTCOME_NAMES[o] for o in outcomes],
                              "cycles": cycles})
    return frame, per_trial


def _first_trials(frame, keys, count):
    """The rows of the first ``count`` trials of ``frame`` in (seed, trial) order."""
    chosen = frame[keys].drop_duplicates().sort_values(keys).head(count)
    return frame.merge(chosen, on=keys)


def run(reference=None, trials=1500, seed=0, rules=None, keepers=KEEPERS, recorded=None):
    """Every comparison of the validation report: the real server's reference data
    (``reference``: its folder, default ``data/reference``) against ``trials`` simulated
    trials per keeper (master seed ``seed``); the traces of at most ``recorded`` recorded
    real trials per keeper, the first by seed and trial (None: all of them; a smoke run
    reads fewer). Returns a dict of tables."""
    from .reference import data

    if recorded is not None:
        recorded = check_int("recorded", recorded, 1)

    all_trials, traces, outcomes = [], {}, {}
    steps, attacker, keeper_rows = [], [], []
    for k, keeper in enumerate(keepers):
        real = data.keeper_trials(keeper, reference)
        all_trials.append(real.assign(system="real")[["system", "keeper", "outcome", "cycles"]])
        sim_trace, sim_trials = simulated(keeper, trials,
                                          np.random.SeedSequence(seed, spawn_key=(k,)), rules)
        all_trials.append(sim_trials.assign(system="simulator", keeper=keeper)[
            ["system", "keeper", "outcome", "cycles"]])
        real_trace = data.recorded_traces(keeper, reference)
        real_recorded = data.recorded_trials(keeper, reference)
        if recorded is not None:
            real_trace = _first_trials(real_trace, ["seed", "trial"], recorded)
            real_recorded = _first_trials(real_recorded, ["seed", "trial"], recorded)
        traces[("real", keeper)] = real_trace
        traces[("simulator", keeper)] = sim_trace
        outcomes[("real", keeper)] = real_recorded[["seed", "trial", "outcome"]]
        outcomes[("simulator", keeper)] = sim_trials[["trial", "outcome"]]
        steps.append(one_step(real_trace).assign(keeper=keeper, system="real"))
        steps.append(one_step(sim_trace).assign(keeper=keeper, system="simulator"))
        attacker.append(attacker_agreement(real_trace).assign(keeper=keeper))
        keeper_rows.append(keeper_agreement(real_trace, keeper, rules).assign(keeper=keeper))
    trials_frame = pd.concat(all_trials, ignore_index=True)
    steps = pd.concat(steps, ignore_index=True)
    attacker = pd.concat(attacker, ignore_index=True)
    keeper_rows = pd.concat(keeper_rows, ignore_index=True)
    residuals = pd.concat([residual_summary(steps[steps.system == s]).assign(system=s)
                           for s in SYSTEMS], ignore_index=True)
    return {"trials": trials_frame, "outcomes": outcome_table(trials_frame),
            "tests": rate_tests(trials_frame), "behaviour": behaviour_table(traces),
            "captures": capture_table(traces, outcomes),
            "catches": catch_table({k: v for k, v in traces.items() if k[1] == "agent2d"},
                                   outcomes),
            "duels": duel_table(traces, outcomes, rules), "steps": steps,
            "residuals": residuals, "attacker": attacker, "keeper": keeper_rows,
            "attacker_summary": agreement_summary(attacker, ["kickable"]),
            "attacker_crosstab": pd.crosstab(attacker.real, attacker.ours),
            "keeper_summary": agreement_summary(keeper_rows, ["keeper", "action"])}


def verdicts(outcomes, tests):
    """Per keeper: whether the simulator is inside the fidelity targets (success within 3
    points, each outcome share within 4, mean length within 10 %)."""
    rows = []
    for keeper in tests.keeper:
        real = outcomes[(outcomes.keeper == keeper) & (outcomes.system == "real")].iloc[0]
        sim = outcomes[(outcomes.keeper == keeper) & (outcomes.system == "simulator")].iloc[0]
        gaps = {"success": abs(sim["success %"] - real["success %"]),
                "share": max(abs(sim[f"{o} %"] - real[f"{o} %"]) for o in OUTCOMES),
                "length": 100 * abs(sim["mean length"] / real["mean length"] - 1)}
        inside = {k: gaps[k] <= TARGETS[k] for k in gaps}
        rows.append({"keeper": keeper, **{f"{k} gap": round(v, 1) for k, v in gaps.items()},
                     "inside the targets": "yes" if all(inside.values()) else
                     "no (" + ", ".join(k for k, ok in inside.items() if not ok) + ")"})
    return pd.DataFrame(rows)


def _table(frame, digits=1):
    from .tables import to_markdown

    return to_markdown(frame.round(digits))


FIGURES = {
    "validation-rates": "Success with 95 % intervals, real server and simulator",
    "validation-lengths": "Trial lengths, real server and simulator",
    "validation-residuals": "One-step residuals on the real server's traces, in units of "
                            "rcssserver's noise bound",
}


def report_markdown(result, provenance, blocks, figures="figures"):
    """``paper/validation.md``: the simulator against the real server, from :func:`run`."""
    outcomes, tests = result["outcomes"], result["tests"]
    wall = blocks.groupby("series").wall_s.sum()
    real_trials = int((result["trials"].system == "real").sum())
    sim_trials = int((result["trials"].system == "simulator").sum())
    commits = ", ".join(f"{k} {v}" for k, v in provenance["hfo_commits"].items())
    lines = [
        "# The simulator against the real HFO server", "",
        "Generated by `notebooks/validation.ipynb` from the reference data in "
        "`data/reference/` (`tox -e reproduce`); do not edit.", "",
        f"Real server: {commits}, built from source and run headless in synchronous mode with "
        "HFO's defaults (one Agent2D attacker against the keeper, 1000 frames per trial, 100 "
        f"untouched cycles). {real_trials:,} trials in the main series, in blocks of 50 (one "
        f"HFO launch each, `--seed` = the block's number), {len(blocks)} launches in all, "
        f"{wall.sum() / 60:.0f} minutes of wall time; collected "
        f"{provenance['collected'][:10]} on {provenance['machine']['cpus']} "
        f"× {provenance['machine']['cpu']}. Regenerate with `HFO_HOME=... keeperlab "
        "reference run`, `... sarsa`, `... collect`. "
        f"Simulator: {sim_trials:,} trials, the current kernels.", "",
        "## Outcomes", "",
        _table(outcomes.drop(columns=["median length"])),
        "Real against simulator (a Fisher p below 0.05 says the success rates differ; the "
        "targets are success within 3 points, every outcome share within 4 points, mean "
        "length within 10 %):", "",
        _table(tests, 3),
        _table(verdicts(outcomes, tests)),
        "What is known of the gaps that remain: `docs/modelling.md`, *What still differs* "
        "([here](../docs/modelling.md#what-still-differs)).", "",
        f"![{FIGURES['validation-rates']}]({figures}/validation-rates.png)", "",
        f"![{FIGURES['validation-lengths']}]({figures}/validation-lengths.png)", "",
        "## Behaviour in the traces", "",
        "From the recorded series (real trials per keeper: "
        + ", ".join(f"{r.keeper} {r.trials:,}" for r in result["behaviour"][
            result["behaviour"].system == "real"].itertuples())
        + "; every simulated trial). A "
        "*shot* is an attacker kick after which the ball heads between the posts (0.5 m "
        "margin) at 1.5 m/cycle or more; the medians are over each trial's first shot.", "",
        _table(result["behaviour"]),
        "Captures: *caught* = the keeper sent a catch in the last two cycles; *after a shot* "
        "= a shot in the last 15 cycles; *from the attacker* = the attacker within 2 m of the "
        "ball; otherwise a *loose ball*.", "",
        _table(result["captures"]),
        "The Agent2D goalie's catches, sent before a trial's last cycle: how often, how many "
        "had the ball in the catchable rectangle (the true state, the commanded direction), "
        "and how many of those ended the trial captured the next cycle. A caught ball keeps "
        "its velocity in HFO unless the collision pass the catch runs finds it overlapping "
        "the goalie, which the server's rounding decides (docs/modelling.md, *Server*).", "",
        _table(result["catches"]),
        f"The duel: a trial's first cycle with the ball kickable for the attacker and the "
        f"keeper within {DUEL_DISTANCE:g} m of it. The last column plays each of the real "
        f"server's duel states to the trial's end {DUEL_REPEATS} times in the simulator (both "
        "players starting from having seen the cycle before exactly; docs/modelling.md, "
        "*Reference data and validation*): against the simulator's own duels, it separates a "
        "gap in how the duel is reached from a gap in how it is played.",
        "",
        _table(result["duels"]),
        "## One-step physics", "",
        "Each recorded step (state, both commands) -> next state replayed through keeperlab's "
        "physics with the noise off. rcssserver adds to every velocity a vector of uniform "
        "direction and a radius drawn uniformly from [0, bound] (bound = ball_rand 0.05 or "
        "player_rand 0.1 times the speed, plus the kick noise for a kicked ball), so a "
        "faithful physics leaves residual / bound uniform on [0, 1]: median 0.5, never above 1 "
        "(up to the log's rounding to 0.1 mm). Steps with a catch, a tackle, a collision or "
        "the ball or a player near a post are left out. The simulator's own traces (noise "
        "on) are the "
        "check of the method.", "",
        _table(result["residuals"], 3),
        f"![{FIGURES['validation-residuals']}]({figures}/validation-residuals.png)", "",
        "## Decisions", "",
        "keeperlab's agents in each recorded (true) state, against the command the real "
        "agent sent; the keeper with the ball at rest where it believes the attacker can "
        "kick it (librcsc's kickable-opponent effect, as the model's world model holds it). "
        "The real agents decided on their own world model — quantised, partial "
        "vision, estimates between sightings — not on the true state, and the attacker "
        "carries intentions (queued dribbles) the trace does not show: agreement is bounded "
        "by those, not only by our model.", "",
        "Attacker, with the ball kickable or not (command kinds):", "",
        _table(result["attacker_summary"]),
        "Rows: the real attacker's command; columns: ours in the same state.", "",
        _table(result["attacker_crosstab"].reset_index()),
        "For kicks both chose: the ball's direction differs by a median "
        f"{result['attacker']['direction gap (deg)'].median():.1f} deg and our speed by a "
        f"median {result['attacker']['speed gap (m/cycle)'].median():+.2f} m/cycle.", "",
        "Keeper (for the HFO keepers, the action the real keeper chose that cycle):", "",
        _table(result["keeper_summary"]), ""]
    return "\n".join(lines)
