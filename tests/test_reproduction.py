"""The committed results regenerate: Study I in full and the first Sarsa experiments, from
the committed parameters, equal the committed data; the committed tables follow from it."""

import json
from pathlib import Path

import pandas as pd
import pytest

from keeperlab import Convergence
from keeperlab.experiments import StudySettings, run_experiment, train_one
from keeperlab.paper import hypothesis_tables, summary_tables

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "data"
TABLES = ROOT / "paper" / "tables"


@pytest.fixture(scope="module")
def committed():
    study = pd.read_csv(DATA / "study.csv")
    parameters = json.loads((DATA / "study.json").read_text())["parameters"]
    settings = StudySettings(
        strategies=tuple(parameters["strategies"]), experiments=parameters["experiments"],
        episodes=parameters["episodes"], master_seed=parameters["master_seed"],
        convergence=Convergence(**parameters["convergence"]))
    return study, settings


def _rows(frame):
    return frame.drop(columns=["mean_cycles"]).to_dict("records")


def test_study1_regenerates(committed):
    study, settings = committed
    study1 = StudySettings(strategies=("agent2d", "random", "move", "intercept"),
                           experiments=settings.experiments, episodes=settings.episodes,
                           master_seed=settings.master_seed)
    rows = [r for i in range(study1.experiments) for r in run_experiment(study1, i)[0]]
    ours = pd.DataFrame(rows)
    theirs = study[study.strategy.isin(study1.strategies)].reset_index(drop=True)
    theirs = theirs.sort_values(["experiment", "strategy"]).reset_index(drop=True)
    ours = ours.sort_values(["experiment", "strategy"]).reset_index(drop=True)
    assert _rows(ours) == _rows(theirs)


@pytest.mark.parametrize("experiment", [0, 1])
def test_study2_experiments_regenerate(committed, experiment):
    study, settings = committed
    keeper, _ = train_one(settings, experiment)
    rows, _ = run_experiment(settings, experiment, keeper)
    ours = pd.DataFrame(rows).sort_values("strategy").reset_index(drop=True)
    theirs = study[study.experiment == experiment].sort_values("strategy").reset_index(drop=True)
    assert _rows(ours) == _rows(theirs)


def test_committed_tables_follow_from_the_committed_data(committed):
    study, _ = committed
    for table_id, stem in (("table4", "table4-base-team"), ("table5", "table5-random"),
                           ("table7", "table7-sarsa")):
        expected = pd.read_csv(TABLES / f"{stem}.csv")
        pd.testing.assert_frame_equal(summary_tables(study)[table_id], expected)
    for table_id, stem in (("table6", "table6-study1-test"), ("table8", "table8-study2-test")):
        expected = pd.read_csv(TABLES / f"{stem}.csv")
        frame, _ = hypothesis_tables(study)[table_id]
        assert frame["p-value"].iloc[0] == pytest.approx(expected["p-value"].iloc[0], rel=1e-9)
        assert frame["Difference"].iloc[0] == expected["Difference"].iloc[0]
