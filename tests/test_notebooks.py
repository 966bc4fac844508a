"""A smoke run of every notebook through papermill, with the registry's smoke parameters,
into a temporary folder; and the registry's parameter checks."""

import json

import pandas as pd
import pytest

from keeperlab import registry


@pytest.fixture(scope="module")
def smoke_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce")
    written = registry.run(smoke=True, output_dir=out)
    return out, written


def test_every_output_exists(smoke_run):
    out, written = smoke_run
    for artefact in registry.ARTEFACTS:
        for path in artefact.outputs:
            assert (out / path).exists(), path
            assert (out / path).stat().st_size > 0
        assert (out / "paper" / "notebooks" / artefact.notebook).exists()
    assert len(written) == sum(len(a.outputs) for a in registry.ARTEFACTS)


def test_outputs_hold_sane_numbers(smoke_run):
    out, _ = smoke_run
    study = pd.read_csv(out / "data" / "study.csv")
    assert set(study.strategy) == {"agent2d", "random", "sarsa", "move", "intercept"}
    assert study.success_rate.between(0, 1).all()
    assert (study.episodes == 10).all()
    provenance = json.loads((out / "data" / "study.json").read_text())
    assert provenance["parameters"]["experiments"] == 4
    assert provenance["rows"] == len(study)
    for key in ("keeperlab", "packages", "date", "seconds", "git_commit"):
        assert key in provenance
    test = pd.read_csv(out / "paper" / "tables" / "table6-study1-test.csv")
    assert 0.0 <= test["p-value"].iloc[0] <= 1.0
    report = (out / "paper" / "README.md").read_text()
    assert "Reproduction report" in report and "verdict" in report


def test_misspelt_parameter_is_an_error():
    with pytest.raises(ValueError, match="experimnets"):
        registry.check_parameters(registry.BY_ID["experiments"], {"experimnets": 3})


def test_unknown_artefact_is_an_error():
    with pytest.raises(ValueError, match="only"):
        registry.run(only=["table99"])


def test_registry_parameters_match_the_notebooks():
    for artefact in registry.ARTEFACTS:
        declared = registry.notebook_parameters(artefact)
        assert set(artefact.full) | {"output_dir"} == declared
        assert set(artefact.smoke) <= declared


def test_missing_notebooks_folder_is_an_error(monkeypatch, tmp_path):
    monkeypatch.setattr(registry, "NOTEBOOKS", tmp_path / "nowhere")
    with pytest.raises(ValueError, match="not found"):
        registry.run(only=["report"], output_dir=tmp_path)
