"""Sweeps: a grid of strategies, learner settings and seeds, run through any
``concurrent.futures.Executor`` (serial by default, a process pool, or a Dask cluster's
``distributed.Client(...).get_executor()``), resumable from a results store.

Every grid point is one experiment of ``episodes`` trials whose seeds derive from the master
seed and the point's ``seed`` index alone (as in :mod:`keeperlab.experiments`), so results are
bit-identical whichever executor runs them, with however many workers, in any order.

The store keeps one JSON file per finished point, named by a hash of the point, the sweep's
settings and the code version, written atomically as soon as the point finishes. A rerun
skips the points already there; a file that cannot be read, or whose recorded key does not
match its name (another version's or another sweep's), is reported and never reused.
"""

import hashlib
import itertools
import json
from concurrent.futures import Executor, as_completed
from dataclasses import asdict, dataclass, field
from pathlib import Path

import pandas as pd

from . import __version__
from .experiments import (
    SARSA,
    StudySettings,
    evaluation_seed,
    experiment_row,
    training_seed,
)
from .kernels.jit import source_fingerprint
from .rules import TrialRules
from .sarsa import Convergence, SarsaParams, evaluate, train
from .simulator import KEEPERS, simulate
from .store import write_text
from .tilecoding import TileCoder

LEARNER_AXES = ("alpha", "gamma", "lam", "epsilon")
CODER_AXES = ("width", "tilings")
AXES = LEARNER_AXES + CODER_AXES


class StoreError(ValueError):
    """Files in a results store that cannot be trusted (corrupt or foreign)."""


@dataclass(frozen=True)
class Point:
    """One experiment of a sweep: a strategy, a seed index and learner settings (these only
    matter for ``sarsa``)."""

    strategy: str
    seed: int
    settings: tuple = ()  # sorted (axis, value) pairs

    def as_dict(self):
        return {"strategy": self.strategy, "seed": self.seed, **dict(self.settings)}


@dataclass(frozen=True)
class Sweep:
    """What every point of a sweep shares."""

    episodes: int = 50
    master_seed: int = 0
    rules: TrialRules = field(default_factory=TrialRules)
    convergence: Convergence = field(default_factory=Convergence)

    def __post_init__(self):
        StudySettings(strategies=("random",), episodes=self.episodes,
                      master_seed=self.master_seed)  # validates episodes and master_seed

    def key(self, point):
        """The store key of a point: its fields, the sweep's settings, the code version."""
        return {"point": point.as_dict(), "episodes": self.episodes,
                "master_seed": self.master_seed, "rules": self.rules.to_dict(),
                "convergence": asdict(self.convergence), "keeperlab": __version__,
                "kernels": source_fingerprint()}


def grid(strategies, seeds, **axes):
    """All combinations of ``strategies``, seed indices ``seeds`` (an int n for 0..n-1, or an
    iterable) and learner axes (alpha, gamma, lam, epsilon, width, tilings: lists of values).
    Learner axes only multiply the ``sarsa`` points."""
    strategies = list(strategies)
    known = set(KEEPERS) | {SARSA}
    bad = [s for s in strategies if s not in known]
    if not strategies or bad:
        raise ValueError(f"strategies must be names from {sorted(known)}, got {strategies}")
    seeds = list(range(seeds)) if isinstance(seeds, int) else [int(s) for s in seeds]
    if not seeds or min(seeds) < 0:
        raise ValueError(f"seeds must be a positive count or non-negative indices, got {seeds}")
    unknown = sorted(set(axes) - set(AXES))
    if unknown:
        raise ValueError(f"unknown sweep axes {unknown}; the axes are {list(AXES)}")
    for name, values in axes.items():
        if not isinstance(values, (list, tuple)) or not values:
            raise ValueError(f"{name} must be a non-empty list of values, got {values!r}")
    names = sorted(axes)
    combos = [tuple(zip(names, values, strict=True))
              for values in itertools.product(*(axes[n] for n in names))]
    points = []
    for strategy in strategies:
        for settings in (combos if strategy == SARSA else [()]):
            _learner(dict(settings))  # validates the values up front
            points.extend(Point(strategy, s, settings) for s in seeds)
    return points


def _learner(settings):
    params = SarsaParams(**{k: v for k, v in settings.items() if k in LEARNER_AXES})
    coder = TileCoder.paper(width=settings.get("width", 0.7), tilings=settings.get("tilings", 4))
    return params, coder


def run_point(sweep, point):
    """One grid point's result row (the same row wherever and whenever it runs)."""
    seed = evaluation_seed(sweep.master_seed, point.seed)
    row = {}
    if point.strategy == SARSA:
        params, coder = _learner(dict(point.settings))
        keeper, training = train(seed=training_seed(sweep.master_seed, point.seed), params=params,
                                 coder=coder, convergence=sweep.convergence, rules=sweep.rules)
        result = evaluate(keeper, sweep.episodes, seed, sweep.rules)
        row = {"training_episodes": training.episodes, "converged": training.converged}
    else:
        result = simulate(point.strategy, sweep.episodes, seed, sweep.rules)
    out = experiment_row(point.seed, point.strategy, result)
    out.pop("experiment")
    return {**point.as_dict(), **out, **row}


def _job(args):
    sweep, point = args
    return point, run_point(sweep, point)


class ResultStore:
    """A folder of finished points, one ``<key hash>.json`` each."""

    def __init__(self, folder):
        self.folder = Path(folder)

    @staticmethod
    def digest(key):
        return hashlib.sha256(json.dumps(key, sort_keys=True).encode()).hexdigest()[:24]

    def path(self, key):
        return self.folder / f"{self.digest(key)}.json"

    def load(self, key):
        """The stored row for ``key``, None when absent; StoreError when the file there is
        corrupt or was written for another key."""
        path = self.path(key)
        if not path.exists():
            return None
        try:
            record = json.loads(path.read_text())
            stored_key, row = record["key"], record["row"]
        except (OSError, ValueError, KeyError, TypeError) as error:
            raise StoreError(f"{path}: unreadable result file ({error})") from None
        if stored_key != json.loads(json.dumps(key)):
            raise StoreError(f"{path}: written for another sweep or code version")
        return row

    def save(self, key, row):
        """Atomically; the row keeps its column order (floats round-trip exactly)."""
        write_text(self.path(key), json.dumps({"key": key, "row": row}) + "\n")

    def check(self):
        """Files in the folder that are not readable JSON records (corrupt or stray)."""
        bad = []
        for path in sorted(self.folder.glob("*.json")) if self.folder.exists() else []:
            try:
                record = json.loads(path.read_text())
                ok = path.stem == self.digest(record["key"]) and "row" in record
            except (OSError, ValueError, KeyError, TypeError):
                ok = False
            if not ok:
                bad.append(path)
        return bad


@dataclass(frozen=True)
class SweepResult:
    table: pd.DataFrame
    computed: int
    reused: int


def run_sweep(points, sweep=Sweep(), store=None, executor=None, progress=False):
    """Run the points not yet in ``store`` (a folder or ResultStore; None keeps nothing),
    saving each as it finishes; returns all rows in the order of ``points``."""
    if not isinstance(sweep, Sweep):
        raise ValueError(f"sweep must be a Sweep, got {type(sweep).__name__}")
    if executor is not None and not isinstance(executor, Executor):
        raise ValueError(f"executor must be a concurrent.futures.Executor or None, "
                         f"got {type(executor).__name__}")
    points = list(points)
    if store is not None and not isinstance(store, ResultStore):
        store = ResultStore(store)
    rows = {}
    if store is not None:
        bad = store.check()
        if bad:
            raise StoreError(f"{len(bad)} corrupt or foreign file(s) in {store.folder}: "
                             + ", ".join(p.name for p in bad[:5]))
        for point in points:
            row = store.load(sweep.key(point))
            if row is not None:
                rows[point] = row
    todo = [p for p in points if p not in rows]
    reused = len(rows)
    bar = _progress(len(todo), progress)
    if executor is None:
        finished = (_job((sweep, p)) for p in todo)
    else:
        futures = [executor.submit(_job, (sweep, p)) for p in todo]
        finished = (f.result() for f in as_completed(futures))
    for point, row in finished:
        if store is not None:
            store.save(sweep.key(point), row)
        rows[point] = row
        bar.update(1)
    bar.close()
    table = pd.DataFrame([rows[p] for p in points])
    return SweepResult(table, len(todo), reused)


def _progress(total, enabled):
    from tqdm import tqdm

    return tqdm(total=total, disable=not enabled, unit="experiment", desc="sweep")
