"""The ablation: its readings change one choice each, the combination rule, the summary's
statistics, a small run resumed from its store, and the baseline being the study's keeper."""

import json
import shutil

import numpy as np
import pandas as pd
import pytest

from keeperlab import ablation
from keeperlab import sweep as sweep_module
from keeperlab.experiments import StudySettings, run_experiment, train_one
from keeperlab.sweep import Point, ResultStore, run_point

TINY = ablation.AblationSettings(experiments=2, episodes=3, max_episodes=20, min_episodes=10)
FACTOR_AXES = {"decision interval": {"decision_interval", "discount"}, "lambda": {"lam"},
               "epsilon": {"epsilon"}, "gamma": {"gamma"}, "alpha": {"alpha"},
               "traces": {"traces", "trace_cut"},
               "representation": {"representation", "offsets", "bias"},
               "reward": {"reward", "cycle_cost"}, "scoring": {"scoring"}}


def test_each_reading_changes_one_factor_of_the_baseline():
    readings = ablation.factor_readings()
    assert readings[0].settings == () and readings[0].factor == "baseline"
    assert len({r.name for r in readings}) == len(readings)
    assert set(ablation.COMBINABLE) == set(FACTOR_AXES)
    for r in readings[1:]:
        assert r.settings and set(dict(r.settings)) <= FACTOR_AXES[r.factor], r.name


def test_every_held_interval_has_its_random_control():
    held = {dict(r.settings)["decision_interval"] for r in ablation.control_readings()
            if r.series == "random, held"}
    assert set(ablation.INTERVALS) <= held
    assert ablation.HFO_DEFENSE_AGENT["decision_interval"] in held


def _summary(rates):
    rows = [{"factor": "baseline", "label": "b", "settings": (), "success_rate": 0.30}]
    for (factor, label, setting), rate in rates.items():
        rows.append({"factor": factor, "label": label, "settings": setting,
                     "success_rate": rate})
    return pd.DataFrame(rows)


def test_combinations_join_the_best_settings_of_the_factors_that_gained_most():
    summary = _summary({
        ("lambda", "0.5", (("lam", 0.5),)): 0.35, ("lambda", "0.0", (("lam", 0.0),)): 0.31,
        ("epsilon", "0.01", (("epsilon", 0.01),)): 0.33,
        ("gamma", "1.0", (("gamma", 1.0),)): 0.32,
        ("alpha", "0.2", (("alpha", 0.2),)): 0.29,  # below the baseline: never combined
        ("decision interval", "5", (("decision_interval", 5),)): 0.40})
    readings = ablation.combinations(summary, n_factors=3)
    settings = [dict(r.settings) for r in readings]
    assert settings[:4] == [{"decision_interval": 5, "lam": 0.5},
                            {"decision_interval": 5, "epsilon": 0.01},
                            {"lam": 0.5, "epsilon": 0.01},
                            {"decision_interval": 5, "lam": 0.5, "epsilon": 0.01}]
    assert settings[-1] == ablation.HFO_DEFENSE_AGENT and len(readings) == 5
    assert readings[0].label == "decision interval 5 + lambda 0.5"


def test_mean_ci_is_the_t_interval():
    rates = np.array([0.2, 0.3, 0.4, 0.5])
    mean, low, high = ablation.mean_ci(rates)
    assert mean == pytest.approx(0.35)
    assert high - mean == pytest.approx(3.182446 * rates.std(ddof=1) / 2, rel=1e-6)
    assert ablation.mean_ci([0.4, 0.4]) == (0.4, 0.4, 0.4)


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    store = tmp_path_factory.mktemp("store")
    return store, ablation.run_ablation(TINY, store)


def test_a_rerun_reuses_the_store_and_prunes_foreign_files(tiny_run):
    store, first = tiny_run
    stray = ResultStore(store)
    stray.save({"point": "from another ablation"}, {"x": 1})
    again = ablation.run_ablation(TINY, store)
    assert again.computed == 0 and again.reused == len(first.rows)
    pd.testing.assert_frame_equal(again.rows, first.rows)
    assert not stray.path({"point": "from another ablation"}).exists()
    assert len(list(store.glob("*.json"))) == len(first.rows)


def test_the_store_is_keyed_by_decisions_not_by_source(tiny_run, monkeypatch, tmp_path):
    original, first = tiny_run
    store = shutil.copytree(original, tmp_path / "store")
    monkeypatch.setattr("keeperlab.sweep.CODE_FINGERPRINT", "edited-but-same-decisions")
    same = ablation.run_ablation(TINY, store)
    assert same.computed == 0
    monkeypatch.setattr(ablation, "decision_fingerprint", lambda readings: "decisions:other")
    changed = ablation.run_ablation(TINY, store)
    assert changed.reused == 0 and changed.computed == len(first.rows)


def test_the_decision_fingerprint_sees_a_changed_decision(monkeypatch):
    readings = [ablation.factor_readings()[0]]
    before = ablation.decision_fingerprint(readings)
    assert ablation.decision_fingerprint(readings) == before
    real = sweep_module.evaluate

    def exploring(keeper, episodes, seed, rules, learn=False, epsilon=None):
        return real(keeper, episodes, seed, rules, learn=learn, epsilon=0.3)  # other decisions

    monkeypatch.setattr(sweep_module, "evaluate", exploring)
    assert ablation.decision_fingerprint(readings) != before


def test_summary_has_a_row_per_reading_with_its_tests(tiny_run):
    _, result = tiny_run
    summary = result.summary
    assert summary.reading.is_unique and (summary.experiments == TINY.experiments).all()
    assert (summary.ci_low <= summary.success_rate).all()
    assert (summary.success_rate <= summary.ci_high).all()
    sarsa = summary[summary.strategy == "sarsa"]
    assert sarsa.study2_claim.isin(["reproduced", "partly", "not reproduced"]).all()
    assert sarsa.move_share.between(0, 1).all()
    assert (summary.factor == "combination").sum() >= 1
    published = ablation.PUBLISHED_RATE
    assert summary.consistent.tolist() == [
        abs(50 * r - 50 * published) <= 2 * 3.81 / np.sqrt(30) for r in summary.success_rate]


def test_report_answers_and_names_the_real_server_points(tiny_run, tmp_path):
    _, result = tiny_run
    written = ablation.write_outputs(result, tmp_path, seconds=1.0)
    text = (tmp_path / "paper" / "ablation.md").read_text()
    assert text.startswith("# Which reading") and "## Closing table" in text
    assert ablation.answer(result.summary, result.rows) in text
    points = ablation.real_server_points(result.summary)
    assert len({name for name, _ in points}) == 3 and points[0][1] == {}
    table = pd.read_csv(tmp_path / "data" / "ablation.csv")
    assert len(table) == len(result.summary)
    assert json.loads(table.settings.iloc[0]) == {}
    assert all(path.exists() for path in written)


def test_the_baseline_is_the_studys_sarsa_keeper():
    sweep = ablation.AblationSettings(experiments=1, episodes=10, max_episodes=60,
                                      min_episodes=20).sweep
    row = run_point(sweep, Point("sarsa", 1))
    study = StudySettings(strategies=("sarsa",), experiments=2, episodes=10,
                          master_seed=sweep.master_seed, convergence=sweep.convergence)
    keeper, training = train_one(study, 1)
    rows, _ = run_experiment(study, 1, keeper)
    assert row["successes"] == rows[0]["successes"] and row["GOAL"] == rows[0]["GOAL"]
    assert row["training_episodes"] == training.episodes


def test_settings_that_do_not_apply_are_errors():
    with pytest.raises(ValueError, match="alpha"):
        ablation.reading("control", "x", strategy="random", alpha=0.2)
    with pytest.raises(ValueError, match="scoring"):
        ablation.reading("scoring", "x", scoring="sometimes")
    with pytest.raises(ValueError, match="offsets"):
        ablation.reading("representation", "x", offsets="spiral")
    with pytest.raises(ValueError, match="experiments"):
        ablation.AblationSettings(experiments=0)


def _blocks(series, keeper, successes):
    rows = []
    for seed, k in enumerate(successes, 1):
        rows += [{"keeper": keeper, "series": series, "seed": seed, "trial": t + 1,
                  "outcome": "CAPTURED_BY_DEFENSE" if t < k else "GOAL",
                  "complete_block": True} for t in range(50)]
    return rows


def test_real_server_points_are_read_from_their_series(tiny_run):
    from keeperlab.reference.series import sarsa_folders

    _, result = tiny_run
    points = ablation.real_server_points(result.summary)
    settings = {"decision_interval": 5, "discount": "cycle"}  # any reading the server can run
    name = result.summary.reading[result.summary.settings.map(dict) == settings].iloc[0]
    train, evaluation = sarsa_folders(1, settings)
    trials = pd.DataFrame(_blocks("random", "random", [8, 9, 10])
                          + _blocks(evaluation, "sarsa", [20, 30])
                          + _blocks(train, "sarsa", [5, 5, 5])
                          + _blocks("sarsa-eval-1", "sarsa", [1, 1])
                          + _blocks("random-held-10", "sarsa", [12, 14]))
    real = ablation.real_server(result.summary, trials)
    held = "control: random held 10 cycles"
    assert set(real) == {points[0][0], name, held}  # the baseline's, this point's, a control
    assert real[held]["success_rate"] == 0.26 and real[held]["trainings"] == 0
    assert real[name]["success_rate"] == 0.5 and real[name]["training_episodes"] == 150
    assert real[name]["trainings"] == 1 and real[name]["study2_claim"] != "not reproduced"
    assert real[points[0][0]]["success_rate"] == 0.02
    text = ablation.report_markdown(result, real)
    assert ablation.real_server_answer(result.summary, real) in text
    assert "No reading has been played" in ablation.real_server_answer(result.summary, {})
    pending = [point for point, _ in points if point not in real]
    assert "| " + name in text and "**Pending**: *" + pending[0] in text
