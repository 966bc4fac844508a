"""Where a simulated cycle's time goes, component by component.

    python benchmarks/profile_cycle.py [--episodes 300] [--repeats 3] [--json]
    python benchmarks/profile_cycle.py --baseline ../base [--rounds 3]   # before and after

Method (replay): the trials of each keeper are recorded cycle by cycle
(:func:`keeperlab.kernels.trial.record_trials`: the full state at the start of every cycle
and the commands sent), then every component kernel is called once per recorded cycle, in a
compiled loop, on a copy of that cycle's state and under the condition in which the cycle
calls it (the shoot search only with the ball kickable within 30 m of the goal, the chain
search only when no shot is taken, ...). A component's cost per cycle is its loop's time
divided by the number of recorded cycles, so conditional components are averaged over all
cycles, as in a trial; the best of ``--repeats`` loops is kept. Nested components (the
shoot search inside the attacker) are reported inclusive, indented under their parent; the
top-level rows add up to about the whole cycle (``step_cycle`` replayed on the same
states). A component that reads what an earlier one computed gets it computed outside the
timed loop: the keeper's view reads the reach cycles its decision left in the interception
table, so "view alone" times the view on a table holding them (and computing those the
decision did not need, as the cycle's view does). Randomness is a fixed
generator, so perception's draws differ from the recording but follow the same
distribution. With ``--baseline`` a previous checkout is profiled too,
the two alternating in subprocesses (each with its own numba cache) so that the machine's
load falls on both alike, and the least cost of each component over the rounds counts.
"""

import argparse
import hashlib
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numba
import numpy as np

from keeperlab import TrialRules
from keeperlab.kernels import attacker as ka
from keeperlab.kernels import trial as kt
from keeperlab.kernels.keeper_actions import keeper_reach_for_opponent
from keeperlab.kernels.physics import advance, apply_command, recover_stamina, resolve_collisions
from keeperlab.kernels.referee import analyse
from keeperlab.kernels.sarsa import features, keeper_observation
from keeperlab.kernels.self_intercept import intercept_command, self_reach_cycle
from keeperlab.kernels.skills import update_recover_mode
from keeperlab.kernels.state import ATTACKER, AWM_LOST, BX, BY, CYCLE, KEEPER, PX, PY, STATE_SIZE
from keeperlab.kernels.world_model import (
    attacker_believed_state,
    believed_state,
    update_attacker_belief,
    update_beliefs,
)

try:  # librcsc's kickable-opponent effect, part of the perception row since it exists
    from keeperlab.kernels.world_model import attacker_opponent_control, keeper_opponent_control
except ImportError:  # a baseline from before it
    @numba.njit
    def keeper_opponent_control(state):
        pass

    @numba.njit
    def attacker_opponent_control(state, librcsc):
        pass
try:  # the attacker's view, neck and belief of the keeper (perception "librcsc"), since they exist
    from keeperlab.kernels.attacker_view import (
        believed_keeper,
        look,
        next_body_after,
        own_kick,
        update_attacker_view,
    )
    from keeperlab.kernels.params import INTERCEPT_NECK, PERCEPTION, PERCEPTION_LIBRCSC
    from keeperlab.kernels.world_model import attacker_view_width
except ImportError:  # a baseline from before them
    PERCEPTION, PERCEPTION_LIBRCSC = 0, -1.0

    @numba.njit
    def update_attacker_view(state):
        pass

    @numba.njit
    def believed_keeper(state, out):
        pass

    @numba.njit
    def own_kick(state, command):
        pass

    @numba.njit
    def next_body_after(state, command):
        return 0.0

    @numba.njit
    def attacker_view_width(state):
        return 0

    @numba.njit
    def look(state, decision, next_body, tactical):
        pass
try:  # the keeper's View_Tactical after its decision, since it exists
    from keeperlab.kernels.state import WM_SAW, WM_SEE_MS
    from keeperlab.kernels.view import tactical_view
    HAS_VIEW = True
except ImportError:  # a baseline from before it
    WM_SAW = WM_SEE_MS = 0
    HAS_VIEW = False

    @numba.njit
    def tactical_view(seen, command, synch, see_ms):
        return 0
try:  # the keeper's interception table, read by its decision and its view, since it exists
    from keeperlab.kernels.intercept_table import (
        OPP_MIN,
        SELF_MIN,
        UNKNOWN,
        attacker_reach,
        keeper_self_min,
        new_table,
    )

    @numba.njit
    def keeper_decides(s, rules, behaviour, command, see, synch, see_ms):
        """The keeper's decision and, in a cycle with a see, its view, on one table."""
        table = new_table()
        path = kt.keeper_command(s, rules, behaviour, command, table)
        if see:
            path += tactical_view(s, command, synch, see_ms, table)
        return path

    @numba.njit
    def view_alone(s, command, synch, see_ms, table, self_min, opp_min):
        """The view on a table that holds the decision's reaches (computed outside the timed
        loop), as the cycle's view reads them."""
        table[0][:] = UNKNOWN
        table[0][SELF_MIN], table[0][OPP_MIN] = self_min, opp_min
        return tactical_view(s, command, synch, see_ms, table)

    @numba.njit
    def view_reaches(kee, rules, behaviours):
        """Each recorded cycle's keeper reach and attacker reach as its decision leaves them
        in the table (UNKNOWN where it needed none: the view then computes it, as in the
        cycle)."""
        out = np.empty((kee.shape[0], 2), np.int64)
        s = np.empty(kee.shape[1])
        command = np.zeros(3)
        for i in range(kee.shape[0]):
            s[:] = kee[i]
            table = new_table()
            kt.keeper_command(s, rules, behaviours[i], command, table)
            out[i, 0], out[i, 1] = table[0][SELF_MIN], table[0][OPP_MIN]
        return out
except ImportError:  # a baseline from before it: each computes its own reach
    from keeperlab.kernels.keeper_actions import attacker_reach, keeper_self_min

    @numba.njit
    def keeper_decides(s, rules, behaviour, command, see, synch, see_ms):
        path = kt.keeper_command(s, rules, behaviour, command)
        if see:
            path += tactical_view(s, command, synch, see_ms)
        return path

    @numba.njit
    def view_alone(s, command, synch, see_ms, table, self_min, opp_min):
        return tactical_view(s, command, synch, see_ms)

    @numba.njit
    def new_table():
        return np.zeros(4, np.int64), np.zeros((1, 1))

    @numba.njit
    def view_reaches(kee, rules, behaviours):
        return np.full((kee.shape[0], 2), -1, np.int64)
try:  # the cycle's work buffers, made once and passed in, since they exist
    from keeperlab.kernels.trial import new_scratch

    @numba.njit
    def step(s, rules, behaviour, rng, cmds, decisions, scratch):
        return kt.step_cycle(s, rules, behaviour, rng, cmds, decisions, scratch)

    @numba.njit
    def attacker_decides(s, command, scratch):
        return ka.attacker_command_with(s, command, scratch[2])
except ImportError:  # a baseline from before them: each cycle allocates its own
    @numba.njit
    def new_scratch():
        return np.zeros(1)

    @numba.njit
    def step(s, rules, behaviour, rng, cmds, decisions, scratch):
        return kt.step_cycle(s, rules, behaviour, rng, cmds, decisions)

    @numba.njit
    def attacker_decides(s, command, scratch):
        return ka.attacker_command(s, command)
try:  # the generators as the chain search runs them, pruned by its bounds, since it does
    from keeperlab.kernels.attacker import new_bounds, self_passes_within, short_dribbles_within

    @numba.njit
    def _bounds(s):  # the chain search's bounds before any course: the current state's value
        return new_bounds(ka.state_value(s, s[ATTACKER + PX], s[ATTACKER + PY]), ka.NOT_FOUND)

    @numba.njit
    def short_dribbles(s, cache, out):
        return short_dribbles_within(s, ATTACKER, cache, out, 0, _bounds(s), True)

    @numba.njit
    def self_passes(s, cache, out):
        return self_passes_within(s, ATTACKER, cache, out, 0, _bounds(s), True)
except ImportError:  # a baseline from before it: every course in full
    @numba.njit
    def short_dribbles(s, cache, out):
        return ka.short_dribbles(s, ATTACKER, cache, out, 0)

    @numba.njit
    def self_passes(s, cache, out):
        return ka.self_passes(s, ATTACKER, cache, out, 0)
from keeperlab.simulator import KEEPERS, generators
from keeperlab.tilecoding import TileCoder

A = ATTACKER
KICKABLE = 1.085

# component codes
(STEP, PERCEIVE, ATTACKER_ALL, SHOOT, SHOOT_SEARCH, CHAIN, SHORT_DRIBBLES, SELF_PASSES,
 HOLD, ATT_SELF_REACH, ATT_OPP_REACH, ATT_INTERCEPT, KEEPER_ALL, KEEPER_SELF_REACH,
 KEEPER_OPP_REACH, KEEPER_VIEW, PHYSICS, REFEREE, SARSA_FEATURES, ATTACKER_LOOK) = range(20)
ROWS = (
    (STEP, 0, "whole cycle (step_cycle)"),
    (PERCEIVE, 0, "perception: both world models"),
    (ATTACKER_LOOK, 0, "attacker's view and neck after its decision (librcsc)"),
    (ATTACKER_ALL, 0, "attacker decision (attacker_command)"),
    (SHOOT, 1, "shoot: do_shoot (ball kickable, within 30 m)"),
    (SHOOT_SEARCH, 2, "shoot generator (best_shot)"),
    (CHAIN, 1, "chain search (no shot taken)"),
    (SHORT_DRIBBLES, 2, "short dribble generator (pruned)"),
    (SELF_PASSES, 2, "self-pass generator (pruned)"),
    (HOLD, 1, "hold ball (chain keeps the ball)"),
    (ATT_SELF_REACH, 1, "own reach, SelfInterceptV13 (ball not kickable)"),
    (ATT_OPP_REACH, 1, "keeper's reach, PlayerIntercept (ball not kickable)"),
    (ATT_INTERCEPT, 1, "Body_Intercept2009 (when it intercepts)"),
    (KEEPER_ALL, 0, "keeper decision and view"),
    (KEEPER_SELF_REACH, 1, "own reach, SelfInterceptV13"),
    (KEEPER_OPP_REACH, 1, "attacker's reach, PlayerIntercept"),
    (KEEPER_VIEW, 1, "view alone (View_Tactical, in cycles with a see)"),
    (PHYSICS, 0, "physics: commands, movement, collisions, stamina"),
    (REFEREE, 0, "referee (analyse)"),
    (SARSA_FEATURES, 0, "Sarsa's feature coding (observation + tiles)"),
)
N_COMPONENTS = len(ROWS)


@numba.njit
def _kickable(s):
    return np.hypot(s[BX] - s[A + PX], s[BY] - s[A + PY]) <= KICKABLE


# what a cycle calls, per recorded cycle (the flags of _perceived)
F_DECIDES, F_KICKABLE, F_IN_RANGE, F_SHOOTS, F_HOLDS, F_INTERCEPTS = range(6)


@numba.njit
def _perceived(states, rules, behaviours, rng):
    """The states as each agent decides on them (true state after this cycle's perception,
    attacker's view, keeper's view) and the flags saying which attacker components the cycle
    calls."""
    n = states.shape[0]
    true = states.copy()
    att = np.empty_like(states)
    kee = np.empty_like(states)
    flags = np.zeros((n, 6), dtype=np.bool_)
    s = np.empty(states.shape[1])
    command = np.zeros(3)
    out = np.empty((ka.MAX_CANDIDATES, 9))
    decisions = np.zeros(n, dtype=np.int64)
    for i in range(n):
        t = true[i]
        _perceive(t, rules, behaviours[i], rng, att[i], kee[i])
        if t[AWM_LOST] > 0.0:
            continue
        flags[i, F_DECIDES] = True
        s[:] = att[i]
        decisions[i] = ka.attacker_command(s, command)
        s[:] = att[i]
        if _kickable(s):
            flags[i, F_KICKABLE] = True
            flags[i, F_IN_RANGE] = np.hypot(52.5 - s[A + PX], s[A + PY]) <= ka.SHOOT_RANGE
            flags[i, F_SHOOTS] = ka.do_shoot(s, A, command)
            if not flags[i, F_SHOOTS]:
                s[:] = att[i]
                flags[i, F_HOLDS] = ka.chain_search(s, A, False, 0.0, 0.0, out) == -1
        else:
            self_min = self_reach_cycle(s, A, False, -52.5)
            opp_min = keeper_reach_for_opponent(s)
            flags[i, F_INTERCEPTS] = self_min <= 3 or self_min < opp_min + 3
    return true, att, kee, flags, decisions


@numba.njit
def _perceive(t, rules, behaviour, rng, att, kee):
    """This cycle's perception of both agents on ``t`` (as step_cycle has it under the rules'
    perception) and the states they decide on, into ``att`` and ``kee``."""
    librcsc = rules[PERCEPTION] == PERCEPTION_LIBRCSC
    update_recover_mode(t, ATTACKER)
    update_recover_mode(t, KEEPER)
    update_beliefs(t, t[CYCLE], behaviour == kt.BEHAVIOUR_AGENT2D, rng)
    if librcsc:
        update_attacker_view(t)
    else:
        update_attacker_belief(t, t[CYCLE])
    keeper_opponent_control(t)
    attacker_opponent_control(t, librcsc)
    attacker_believed_state(t, att)
    if librcsc:
        believed_keeper(t, att)
    believed_state(t, kee)


@numba.njit
def _run(code, states, true, att, kee, flags, decisions, commands, behaviours, rules, rng, low,
         width, offsets, tiles, ranks, radix, decided_reaches):
    """One loop of component ``code`` over all recorded cycles."""
    n = states.shape[0]
    s = np.empty(states.shape[1])
    seen = np.empty(states.shape[1])
    command = np.zeros(3)
    cmds = np.zeros((2, 3))
    scratch = new_scratch()
    decisions = np.zeros(16, dtype=np.int64)
    out = np.empty((ka.MAX_CANDIDATES, 9))
    cache = np.empty((ka.SELF_PASS_MAX_DASH + ka.SELF_PASS_MAX_TURNS + 1, 2))
    obs = np.zeros(6)
    active = np.zeros(max(1, offsets.size), dtype=np.int64)
    table = new_table()
    sink = 0.0
    for i in range(n):
        decides = flags[i, F_DECIDES]
        kickable = decides and flags[i, F_KICKABLE]
        chains = kickable and not flags[i, F_SHOOTS]
        reaches = decides and not flags[i, F_KICKABLE]
        if code == STEP:
            s[:] = states[i]
            sink += step(s, rules, behaviours[i], rng, cmds, decisions, scratch)
            continue
        if code == PERCEIVE:
            s[:] = states[i]
            _perceive(s, rules, behaviours[i], rng, seen, seen)
            sink += seen[0]
            continue
        if code == ATTACKER_LOOK:
            if rules[PERCEPTION] == PERCEPTION_LIBRCSC:
                s[:] = true[i]
                own_kick(s, commands[i, 0])
                look(s, decisions[i], next_body_after(s, commands[i, 0]), attacker_view_width(s),
                     rules[INTERCEPT_NECK] > 0.0)
                sink += s[0]
            continue
        s[:] = att[i]
        if code == ATTACKER_ALL and decides:
            sink += attacker_decides(s, command, scratch)
        elif code == SHOOT and kickable:
            sink += ka.do_shoot(s, A, command)
        elif code == SHOOT_SEARCH and kickable and flags[i, F_IN_RANGE]:
            sink += ka.best_shot(s, A)[0]
        elif code == CHAIN and chains:
            sink += ka.chain_search(s, A, False, 0.0, 0.0, out)
        elif code == SHORT_DRIBBLES and chains:
            sink += short_dribbles(s, cache, out)
        elif code == SELF_PASSES and chains:
            sink += self_passes(s, cache, out)
        elif code == HOLD and chains and flags[i, F_HOLDS]:
            ka.hold_ball(s, A, command)
            sink += command[1]
        elif code == ATT_SELF_REACH and reaches:
            sink += self_reach_cycle(s, A, False, -52.5)
        elif code == ATT_OPP_REACH and reaches:
            sink += keeper_reach_for_opponent(s)
        elif code == ATT_INTERCEPT and reaches and flags[i, F_INTERCEPTS]:
            sink += intercept_command(s, A, False, -52.5, keeper_reach_for_opponent(s), command)
        elif code == KEEPER_ALL:
            s[:] = kee[i]
            sink += keeper_decides(s, rules, behaviours[i], command,
                                   HAS_VIEW and true[i, WM_SAW] > 0.0,
                                   behaviours[i] == kt.BEHAVIOUR_AGENT2D, true[i, WM_SEE_MS])
        elif code == KEEPER_SELF_REACH and behaviours[i] != kt.BEHAVIOUR_NOOP:
            s[:] = kee[i]
            sink += keeper_self_min(s)
        elif code == KEEPER_OPP_REACH and behaviours[i] != kt.BEHAVIOUR_NOOP:
            s[:] = kee[i]
            sink += attacker_reach(s)
        elif code == KEEPER_VIEW and HAS_VIEW and true[i, WM_SAW] > 0.0:
            sink += view_alone(kee[i], commands[i, 1], behaviours[i] == kt.BEHAVIOUR_AGENT2D,
                               true[i, WM_SEE_MS], table, decided_reaches[i, 0],
                               decided_reaches[i, 1])
        elif code == PHYSICS:
            s[:] = true[i]
            apply_command(s, ATTACKER, commands[i, 0], rng, 1.0)
            apply_command(s, KEEPER, commands[i, 1], rng, 1.0)
            advance(s, rng, 1.0)
            resolve_collisions(s)
            recover_stamina(s, ATTACKER)
            recover_stamina(s, KEEPER)
            sink += s[0]
        elif code == REFEREE:
            s[:] = states[i]
            sink += analyse(s, rules)
        elif code == SARSA_FEATURES:
            keeper_observation(true[i], rules, obs)
            sink += features(obs, low, width, offsets, tiles, ranks, radix, 0, active)
    return sink


def record(keeper, episodes, seed, rules):
    """States (start of each non-terminal cycle), commands and behaviours of ``keeper``'s
    trials."""
    rows, _, _ = kt.record_trials(rules, KEEPERS[keeper], episodes, *generators(seed))
    trial = rows[:, STATE_SIZE + 7]
    live = np.ones(len(rows), dtype=bool)
    live[-1] = False
    live[:-1] = trial[1:] == trial[:-1]  # the last row of a trial is its terminal state
    rows = rows[live]
    states = np.ascontiguousarray(rows[:, :STATE_SIZE])
    commands = np.ascontiguousarray(rows[:, STATE_SIZE:STATE_SIZE + 6].reshape(-1, 2, 3))
    behaviours = rows[:, STATE_SIZE + 6].astype(np.int64)
    return states, commands, behaviours


def profile(keeper, episodes=300, seed=1, repeats=3):
    """Cost per cycle of each component, in nanoseconds, for ``keeper``'s trials."""
    rules = TrialRules().to_array()
    states, commands, behaviours = record(keeper, episodes, seed, rules)
    coder = TileCoder.paper()
    low, width, offsets, ranks, radix = coder.arrays()
    args_rng = np.random.default_rng(0)
    true, att, kee, flags, decisions = _perceived(states, rules, behaviours, args_rng)
    reaches = view_reaches(kee, rules, behaviours)  # untimed: the view reads them
    share = flags.mean(axis=0)
    costs = {}
    for code, _, name in ROWS:
        best = float("inf")
        for _ in range(repeats + 1):  # the first loop compiles
            rng = np.random.default_rng(0)
            start = time.perf_counter()
            _run(code, states, true, att, kee, flags, decisions, commands, behaviours, rules, rng,
                 low, width, offsets, coder.tiles, ranks, radix, reaches)
            best = min(best, time.perf_counter() - start)
        costs[name] = 1e9 * best / len(states)
    calls = {"attacker kickable": share[F_KICKABLE], "shoots": share[F_SHOOTS],
             "chain search": share[F_KICKABLE] - share[F_SHOOTS], "holds": share[F_HOLDS],
             "attacker intercepts": share[F_INTERCEPTS]}
    return {"cycles": len(states), "ns_per_cycle": costs,
            "share_of_cycles": {k: float(v) for k, v in calls.items()}}


def _in_subprocess(root, cache, args):
    """The profile of the keeperlab checkout at ``root`` (its own numba cache)."""
    env = dict(os.environ, PYTHONPATH=str(root), NUMBA_CACHE_DIR=str(cache))
    command = [sys.executable, __file__, "--json", "--episodes", str(args.episodes),
               "--repeats", str(args.repeats), "--keepers", *args.keepers]
    return json.loads(subprocess.run(command, env=env, check=True, capture_output=True,
                                     text=True).stdout)


def compare(baseline, args):
    """This checkout and ``baseline`` profiled alternately, ``args.rounds`` times each; the
    least cost of each component over the rounds."""
    versions = {"before": Path(baseline).resolve(), "after": Path(__file__).resolve().parents[1]}
    caches = {name: Path(tempfile.gettempdir()) / "keeperlab-bench" / hashlib.sha256(
        str(root).encode()).hexdigest()[:12] for name, root in versions.items()}
    best = {}
    for _ in range(args.rounds):
        for name, root in versions.items():
            for keeper, result in _in_subprocess(root, caches[name], args).items():
                row = best.setdefault(f"{keeper} {name}", result)
                for component, cost in result["ns_per_cycle"].items():
                    row["ns_per_cycle"][component] = min(row["ns_per_cycle"][component], cost)
    return best


def print_report(report):
    for keeper, result in report.items():
        whole = result["ns_per_cycle"][ROWS[0][2]]
        print(f"{keeper}: {result['cycles']} cycles, {whole:,.0f} ns per cycle "
              f"({1e9 / whole:,.0f} cycles/s)")
        for _, depth, name in ROWS:
            cost = result["ns_per_cycle"][name]
            print(f"  {'  ' * depth}{name:<{56 - 2 * depth}} {cost:>8,.0f} ns  "
                  f"{100 * cost / whole:5.1f} %")
        print("  share of cycles: " + ", ".join(f"{k} {100 * v:.1f} %"
                                               for k, v in result["share_of_cycles"].items()))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=300)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--keepers", nargs="+", default=["agent2d", "random"])
    parser.add_argument("--baseline", help="checkout of a previous version to profile alongside")
    parser.add_argument("--rounds", type=int, default=3, help="alternating runs with --baseline")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    if args.baseline:
        report = compare(args.baseline, args)
    else:
        report = {k: profile(k, args.episodes, repeats=args.repeats) for k in args.keepers}
    if args.json:
        print(json.dumps(report, indent=2))
        return
    print_report(report)


if __name__ == "__main__":
    main()
