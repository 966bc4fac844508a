"""Sweeps: a grid of strategies, learner settings and seeds, run through any
``concurrent.futures.Executor`` (serial by default, a process pool, or a Dask cluster's
``distributed.Client(...).get_executor()``), resumable from a results store.

Every grid point is one experiment of ``episodes`` trials whose seeds derive from the master
seed and the point's ``seed`` index alone (as in :mod:`keeperlab.experiments`), so results are
bit-identical whichever executor runs them, with however many workers, in any order.

The store keeps one JSON file per finished point, named by a hash of the point, the sweep's
settings and the code (:func:`code_fingerprint`), written atomically as soon as the point
finishes. A rerun skips the points already there, so a changed simulator or learner recomputes
every point; a file that cannot be read, or whose recorded key does not match its name, is
reported and never reused.

With an executor, the points go out in jobs worth about :data:`JOB_EPISODES` simulated
episodes each (a Sarsa point, whose training alone is hundreds of episodes, is a job of its
own): an executor's task has a cost of its own, and on a local Dask cluster of two workers
400 points of 50 episodes took 5.1 s a point a task against 4.1 s in jobs
(``benchmarks/README.md``). A job's rows are stored as it returns, so a run killed mid-way
loses at most the jobs in flight. Fewer episodes a job spread a small sweep over more workers;
more leave less to the executor.
"""

import hashlib
import itertools
import json
from concurrent.futures import Executor, as_completed
from dataclasses import asdict, dataclass, field, fields
from pathlib import Path

import numpy as np
import pandas as pd

from . import __version__
from .checks import check_int
from .convergence import Convergence
from .experiments import (
    SARSA,
    StudySettings,
    evaluation_seed,
    experiment_row,
    training_seed,
)
from .kernels.jit import source_fingerprint
from .rules import TrialRules
from .sarsa import SarsaKeeper, SarsaParams, evaluate, train
from .simulator import KEEPERS, simulate
from .store import write_text
from .tilecoding import TileCoder, paper_offsets

LEARNER_AXES = tuple(f.name for f in fields(SarsaParams))
CODER_AXES = ("width", "tilings", "offsets")
SCORINGS = ("greedy", "epsilon", "learning")
AXES = LEARNER_AXES + CODER_AXES + ("scoring",)
HELD_RANDOM_AXES = ("decision_interval",)  # the random keeper holding its choice
# the Python modules between a point's settings and its numbers (the kernels and constants
# are in source_fingerprint)
CODE_MODULES = ("sarsa.py", "tilecoding.py", "simulator.py", "rules.py", "experiments.py",
                "sweep.py")
# simulated episodes a job of the executor holds (about 70 ms of one core at the simulator's
# speed of 2026-12): the executor's cost per task is then a few % of the job's
JOB_EPISODES = 200


def code_fingerprint():
    """Hash of the kernels, the constants, numba's version (``source_fingerprint``) and
    :data:`CODE_MODULES`: what decides a point's numbers besides its settings."""
    digest = hashlib.sha256(source_fingerprint().encode())
    package = Path(__file__).resolve().parent
    for name in CODE_MODULES:
        digest.update(name.encode())
        digest.update((package / name).read_bytes())
    return digest.hexdigest()[:16]


CODE_FINGERPRINT = code_fingerprint()  # of the code this process runs, read once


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
    code: str = ""  # what identifies the code in the store keys; "" for CODE_FINGERPRINT

    def __post_init__(self):
        StudySettings(strategies=("random",), episodes=self.episodes,
                      master_seed=self.master_seed)  # validates episodes and master_seed
        if not isinstance(self.code, str):
            raise ValueError(f"code must be a string, got {self.code!r}")

    def key(self, point):
        """The store key of a point: its fields, the sweep's settings, the code's version and
        fingerprint (``code`` where given: a caller that identifies the code by what it
        decides, as the ablation does)."""
        return {"point": point.as_dict(), "episodes": self.episodes,
                "master_seed": self.master_seed, "rules": self.rules.to_dict(),
                "convergence": asdict(self.convergence), "keeperlab": __version__,
                "code": self.code or CODE_FINGERPRINT}


def grid(strategies, seeds, **axes):
    """All combinations of ``strategies``, seed indices ``seeds`` (an int n for 0..n-1, or an
    iterable) and learner axes (:data:`AXES`: lists of values). Learner axes only multiply
    the ``sarsa`` points."""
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
            check_settings(strategy, dict(settings))  # validates the values up front
            points.extend(Point(strategy, s, settings) for s in seeds)
    return points


def offsets_seed(master_seed, training):
    """The seed of the random tile offsets of Sarsa keeper number ``training``."""
    return np.random.SeedSequence(master_seed, spawn_key=(training, 2))


def check_settings(strategy, settings):
    """Raise a ValueError naming what is wrong with a point's ``settings``: Sarsa points take
    :data:`AXES`, the random keeper :data:`HELD_RANDOM_AXES`, the other keepers none."""
    allowed = AXES if strategy == SARSA else HELD_RANDOM_AXES if strategy == "random" else ()
    unknown = sorted(set(settings) - set(allowed))
    if unknown:
        raise ValueError(f"settings {unknown} do not apply to strategy {strategy!r}; it takes "
                         f"{list(allowed)}")
    if settings.get("scoring", "greedy") not in SCORINGS:
        raise ValueError(f"scoring must be one of {list(SCORINGS)}, got {settings['scoring']!r}")
    _learner(settings, np.random.default_rng(0))


def _learner(settings, offsets_rng):
    params = SarsaParams(**{k: v for k, v in settings.items() if k in LEARNER_AXES})
    width, tilings = settings.get("width", 0.7), settings.get("tilings", 4)
    offsets = paper_offsets(settings.get("offsets", "even"), tilings, width, offsets_rng)
    return params, TileCoder.paper(width=width, tilings=tilings, offsets=offsets)


def _move_share(result):
    return float(result.actions[0] / result.actions.sum()) if result.actions.sum() else 0.0


def run_point(sweep, point):
    """One grid point's result row (the same row wherever and whenever it runs).

    A Sarsa point trains keeper ``point.seed`` to convergence and scores it on the
    experiment's episodes by ``scoring``: "greedy" (learning off, epsilon 0), "epsilon"
    (learning off, the training epsilon) or "learning" (still learning, the training
    epsilon); its row adds the training's episodes and whether it converged. A random point
    with a ``decision_interval`` holds each random choice that many cycles. Sarsa and held
    random rows add ``move_share``, the share of decisions that chose MOVE."""
    settings = dict(point.settings)
    seed = evaluation_seed(sweep.master_seed, point.seed)
    row = {}
    if point.strategy == SARSA:
        params, coder = _learner(settings,
                                 np.random.default_rng(offsets_seed(sweep.master_seed, point.seed)))
        keeper, training = train(seed=training_seed(sweep.master_seed, point.seed), params=params,
                                 coder=coder, convergence=sweep.convergence, rules=sweep.rules)
        scoring = settings.get("scoring", "greedy")
        epsilon = 0.0 if scoring == "greedy" else params.epsilon
        result = evaluate(keeper, sweep.episodes, seed, sweep.rules, learn=scoring == "learning",
                          epsilon=epsilon)
        row = {"training_episodes": training.episodes, "converged": training.converged,
               "move_share": _move_share(result)}
    elif settings:
        held = SarsaKeeper(params=SarsaParams(decision_interval=settings["decision_interval"]))
        result = evaluate(held, sweep.episodes, seed, sweep.rules, epsilon=1.0)
        row = {"move_share": _move_share(result)}
    else:
        result = simulate(point.strategy, sweep.episodes, seed, sweep.rules)
    out = experiment_row(point.seed, point.strategy, result)
    out.pop("experiment")
    return {**point.as_dict(), **out, **row}


def _job(args):
    sweep, points = args
    return [(point, run_point(sweep, point)) for point in points]


def jobs(points, episodes, job_episodes=JOB_EPISODES):
    """The jobs (tuples of points) that run ``points``: each Sarsa point alone, the others in
    their order, ``episodes`` each, in jobs of at least ``job_episodes`` episodes (the last
    perhaps fewer)."""
    episodes = check_int("episodes", episodes, 1)
    job_episodes = check_int("job_episodes", job_episodes, 1)
    cut, job, size = [], [], 0
    for point in points:
        if point.strategy == SARSA:
            cut.append((point,))
            continue
        job.append(point)
        size += episodes
        if size >= job_episodes:
            cut.append(tuple(job))
            job, size = [], 0
    if job:
        cut.append(tuple(job))
    return cut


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

    def prune(self, keys):
        """Delete the files of the folder that hold none of ``keys`` (results of other code
        or settings); returns how many went."""
        keep = {self.path(key).name for key in keys}
        stale = [p for p in sorted(self.folder.glob("*.json")) if p.name not in keep]
        for path in stale:
            path.unlink()
        return len(stale)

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


def run_sweep(points, sweep=Sweep(), store=None, executor=None, progress=False,
              job_episodes=JOB_EPISODES):
    """Run the points not yet in ``store`` (a folder or ResultStore; None keeps nothing),
    saving each as it finishes (with an executor, as its job returns: :func:`jobs` of
    ``job_episodes``); returns all rows in the order of ``points``."""
    if not isinstance(sweep, Sweep):
        raise ValueError(f"sweep must be a Sweep, got {type(sweep).__name__}")
    if executor is not None and not isinstance(executor, Executor):
        raise ValueError(f"executor must be a concurrent.futures.Executor or None, "
                         f"got {type(executor).__name__}")
    job_episodes = check_int("job_episodes", job_episodes, 1)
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
        finished = ((p, run_point(sweep, p)) for p in todo)
    else:
        futures = [executor.submit(_job, (sweep, job))
                   for job in jobs(todo, sweep.episodes, job_episodes)]
        finished = (row for f in as_completed(futures) for row in f.result())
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
