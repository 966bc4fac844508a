"""The studies: common random numbers, independent experiments, any executor."""

from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace

import numpy as np
import pytest

from keeperlab import Convergence
from keeperlab.experiments import StudySettings, high_power, run_experiment, run_study
from keeperlab.kernels import referee
from keeperlab.kernels import state as S
from keeperlab.kernels.trial import new_state
from keeperlab.simulator import generators

SMALL = StudySettings(strategies=("agent2d", "random", "sarsa"), experiments=3, episodes=5,
                      master_seed=9, convergence=Convergence(max_episodes=30, min_episodes=10))


def test_every_strategy_meets_the_same_start_states():
    seed = SMALL.evaluation_seed(1)
    starts = []
    for _ in range(2):
        placement, _, _ = generators(seed)
        state = new_state()
        balls = []
        for _ in range(5):
            referee.reset_field(state, SMALL.rules.to_array(), placement)
            balls.append((state[S.BX], state[S.BY], state[S.ATTACKER + S.PX]))
        starts.append(balls)
    assert starts[0] == starts[1]
    assert SMALL.evaluation_seed(1).generate_state(1) != SMALL.evaluation_seed(2).generate_state(1)


def test_experiments_are_independent_and_any_executor_gives_the_same_table():
    serial = run_study(SMALL)
    rows, _ = run_experiment(SMALL, 2, run_study(SMALL).settings and _keeper(SMALL, 2))
    again = serial.table[serial.table.experiment == 2].to_dict("records")
    assert rows == again
    with ProcessPoolExecutor(2) as pool:
        parallel = run_study(SMALL, pool)
    assert serial.table.equals(parallel.table)
    assert serial.curves.equals(parallel.curves)


def _keeper(settings, experiment):
    from keeperlab.experiments import train_one

    return train_one(settings, experiment)[0]


def test_table_shape_and_success_definition():
    result = run_study(SMALL)
    table = result.table
    assert len(table) == 3 * 3
    outcome_sum = table[["GOAL", "CAPTURED_BY_DEFENSE", "OUT_OF_BOUNDS", "OUT_OF_TIME"]].sum(axis=1)
    assert np.all(outcome_sum == 5)
    assert np.all(table.successes == 5 - table.GOAL)
    assert len(result.trainings) == 3
    assert result.decisions["count"].sum() > 0


def test_high_power_cycles_the_trained_keepers():
    big = high_power(SMALL, 7)
    assert big.experiments == 7 and big.n_trainings == 3


@pytest.mark.parametrize("trainings", [None, 2])
def test_a_study_reused_gives_what_computing_it_again_gives(trainings):
    """The high-power rerun takes the study's keepers and shared experiments: same tables."""
    study = run_study(replace(SMALL, trainings=trainings))
    big = high_power(SMALL, 7)
    fresh = run_study(big)
    reused = run_study(big, reuse=study)
    for name in ("table", "curves", "trainings", "decisions"):
        assert getattr(reused, name).equals(getattr(fresh, name)), name
    assert reused.table.to_csv() == fresh.table.to_csv()
    n = len(study.keepers)
    assert all(a is b for a, b in zip(reused.keepers[:n], study.keepers, strict=True))
    assert all(np.array_equal(a.weights, b.weights)
               for a, b in zip(reused.keepers, fresh.keepers, strict=True))
    with ProcessPoolExecutor(2) as pool:
        assert run_study(big, pool, reuse=study).table.equals(fresh.table)


def test_reuse_needs_the_same_study():
    study = run_study(replace(SMALL, strategies=("random",)))
    with pytest.raises(ValueError, match="reuse"):
        run_study(replace(SMALL, strategies=("random",), episodes=6), reuse=study)
    with pytest.raises(ValueError, match="reuse"):
        run_study(SMALL, reuse=study.table)
    again = run_study(replace(SMALL, strategies=("random",), experiments=5), reuse=study)
    assert again.table.head(3).equals(study.table)


@pytest.mark.parametrize("bad", [dict(strategies=("wall",)), dict(strategies=()),
                                 dict(experiments=0), dict(episodes=-1), dict(master_seed=-2),
                                 dict(trainings=0), dict(strategies=("random", "random"))])
def test_bad_settings_name_the_parameter(bad):
    with pytest.raises(ValueError, match=next(iter(bad))):
        StudySettings(**bad)


def test_study_needs_settings():
    with pytest.raises(ValueError, match="settings"):
        run_study({"experiments": 3})
    with pytest.raises(ValueError, match="executor"):
        run_study(SMALL, executor="threads")
