"""No decision changes: the current code's decision fingerprint (:mod:`tests.golden`)
against the one recorded before the speed-up, trial by trial and cycle by cycle."""

import json

import pytest
from golden import PATH, fingerprint


@pytest.fixture(scope="module")
def current():
    return fingerprint()


@pytest.fixture(scope="module")
def recorded():
    return json.loads(PATH.read_text())


def test_the_same_runs_are_fingerprinted(current, recorded):
    assert sorted(current) == sorted(recorded)


@pytest.mark.parametrize("key", sorted(json.loads(PATH.read_text())))
def test_decisions_are_unchanged(current, recorded, key):
    assert current[key] == recorded[key]
