"""The decision fingerprint: what every keeper's trials come to, bit for bit.

Speed work must not change a single decision (issue 11). This module plays a fixed set of
trials — every fixed-policy keeper under each perception mode, a Sarsa training and its
greedy evaluation — and reduces them to per-trial outcomes and lengths, the Agent2D
flowchart counts, and a SHA-256 of every cycle's full state vector and both commands
(:func:`keeperlab.kernels.trial.record_trials`, the rows behind
:func:`keeperlab.simulator.trace`). ``tests/data/golden_decisions.json`` holds the
fingerprint of the current model (recorded first before the speed-up, at c23282f; re-recorded
on purpose only when a fidelity change alters decisions or the state's layout: last for
Body_HoldBall's keep-point terms, then the attacker-view slots, whose trace hashes changed and
nothing else, then librcsc's kickable-opponent effect, the keeper's View_Tactical with
librcsc's see synchronisation and its existKickableOpponent test, each of which changed the
"world" perception's trials and the Sarsa runs and left the "quantised" and "full" ones as
they were but for the trace hashes of the new world-model slots; then rcssserver's catch
arithmetic, which changed the Agent2D goalie's trials, when the "librcsc" perception joined
the fingerprint as the new default; then KickTable's score by the last kick's power, its
kick-miss mark and the last kick aimed from its sub-target, which changed every keeper's
trials; then SelfPassGenerator's goalie check from its last seen position with its range
widened by the position count, doTurnToForward's stale-goalie margin and three new
attacker-view slots, which changed the "librcsc" perception's trials and the Sarsa runs and
left the others as they were but for their trace hashes; then every vector length computed
as rcssserver and librcsc compute it, sqrt(x * x + y * y) instead of the C library's hypot,
whose last bits differ: every trial's state from the first such difference on; then the
attacker's direction counts as librcsc bins, marks and scans them, which changed the
"librcsc" perception's trials and the Sarsa runs);
``tests/test_golden.py``
compares the current code against it.

    python tests/golden.py    # rewrite tests/data/golden_decisions.json (only on purpose)
"""

import hashlib
import json
from pathlib import Path

import numpy as np

from keeperlab import Convergence, TrialRules, evaluate, simulate, train
from keeperlab.kernels import trial as kt
from keeperlab.sarsa import SarsaKeeper, SarsaParams
from keeperlab.simulator import KEEPERS, generators

PATH = Path(__file__).parent / "data" / "golden_decisions.json"
PERCEPTIONS = ("librcsc", "world", "quantised", "full")
SEEDS = (0, 1)
EPISODES = 25
TRACE_EPISODES = 4


def _digest(array):
    return hashlib.sha256(np.ascontiguousarray(array).tobytes()).hexdigest()


def _trials(result):
    return {"outcomes": result.outcomes.tolist(), "cycles": result.cycles.tolist()}


def fingerprint():
    """The fingerprint as a JSON-ready dict."""
    out = {}
    for perception in PERCEPTIONS:
        rules = TrialRules(perception=perception)
        for keeper in sorted(KEEPERS):
            for seed in SEEDS:
                result = simulate(keeper, episodes=EPISODES, seed=seed, rules=rules)
                entry = _trials(result)
                entry["decisions"] = result.decisions.tolist()
                rows, _, _ = kt.record_trials(rules.to_array(), KEEPERS[keeper], TRACE_EPISODES,
                                              *generators(seed))
                entry["trace_sha256"] = _digest(rows)
                out[f"{perception}/{keeper}/{seed}"] = entry
    for representation in ("tiles", "table"):
        params = SarsaParams(representation=representation)
        keeper, training = train(seed=3, params=params,
                                 convergence=Convergence(max_episodes=120, min_episodes=10))
        out[f"sarsa-{representation}/train"] = {
            "outcomes": training.outcomes.tolist(), "episodes": training.episodes,
            "weights_sha256": _digest(keeper.weights)}
        out[f"sarsa-{representation}/greedy"] = _trials(evaluate(keeper, EPISODES, seed=4))
        learner = SarsaKeeper(params=params)
        out[f"sarsa-{representation}/learn"] = dict(
            _trials(evaluate(learner, EPISODES, seed=5, learn=True, epsilon=0.1)),
            weights_sha256=_digest(learner.weights))
    return out


if __name__ == "__main__":
    entries = fingerprint()
    lines = (f"{json.dumps(key)}: {json.dumps(entries[key], sort_keys=True)}" for key in sorted(entries))
    PATH.write_text("{\n" + ",\n".join(lines) + "\n}\n")
    print(f"wrote {PATH}")
