"""The committed reference data from the real HFO server: what the issue asked for is there,
it is consistent with itself, and keeperlab's physics reproduces its recorded steps within
rcssserver's noise."""

import pytest

from keeperlab import validation as v
from keeperlab.reference import data
from keeperlab.reference.logs import OUTCOMES

KEEPERS = ("move", "intercept", "random", "agent2d")


@pytest.fixture(scope="module")
def trials():
    return data.trials()


def test_every_keeper_has_1500_trials_in_blocks_of_50(trials):
    for keeper in KEEPERS:
        main = data.keeper_trials(keeper)
        assert len(main) >= 1500
        complete = main[main.complete_block].groupby("seed").size()
        assert len(complete) >= 30 and (complete == 50).all()
        assert set(main.outcome) <= set(OUTCOMES)
        assert main.cycles.between(1, 1001).all()


def test_recorded_traces_hold_200_trials_with_their_commands():
    for keeper in KEEPERS:
        trace = data.traces(f"{keeper}-recorded")
        recorded = data.keeper_trials(keeper, series=f"{keeper}-recorded")
        assert trace.groupby(["seed", "trial"]).ngroups == len(recorded) >= 200
        assert set(trace.attacker_command) <= {"", "dash", "turn", "kick", "tackle"}
        assert (trace.attacker_command != "").mean() > 0.9
        lengths = trace.groupby(["seed", "trial"]).t.max().reset_index()
        merged = lengths.merge(recorded, on=["seed", "trial"])
        assert (merged.t == merged.cycles).all()  # the last row is the trial's end
        actions = {"move": {"MOVE"}, "intercept": {"INTERCEPT"},
                   "random": {"MOVE", "INTERCEPT"}, "agent2d": set()}[keeper]
        assert set(trace.keeper_action) - {""} == actions
        if actions:
            assert (trace.keeper_action != "").mean() > 0.9


def test_provenance_names_the_pinned_commits_and_the_machine():
    provenance = data.provenance()
    assert provenance["hfo_commits"] == {"LARG/HFO": "b8b2a1d", "mhauskn/rcssserver": "82212ee",
                                         "mhauskn/librcsc": "d222758"}
    assert provenance["machine"]["cpus"] >= 1
    blocks = data.blocks()
    assert blocks.command.str.contains("--offense-npcs=1").all()


@pytest.mark.parametrize("keeper", KEEPERS)
def test_our_physics_reproduces_the_servers_steps_within_its_noise(keeper):
    steps = v.one_step(data.traces(f"{keeper}-recorded"))
    summary = v.residual_summary(steps).set_index("object")
    for name in ("ball", "attacker", "keeper"):
        assert summary.loc[name, "steps"] > 1000
        assert summary.loc[name, "within the bound %"] > 99.5
        assert 0.4 < summary.loc[name, "median residual / bound"] < 0.6


def test_unknown_series_and_folders_are_refused(tmp_path):
    with pytest.raises(ValueError, match="no trials of keeper 'move' in series 'nowhere'"):
        data.keeper_trials("move", series="nowhere")
    with pytest.raises(ValueError, match="has no trace"):
        data.traces("nowhere")
    with pytest.raises(ValueError, match="holds no reference data"):
        data.trials(tmp_path)
