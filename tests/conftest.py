"""Shared fixtures, and the kernels compiled on two processes before the test workers start."""

import os
import subprocess

import numpy as np
import pytest

from keeperlab import TrialRules

# The tests' subprocesses (``python -m keeperlab``, ``python -c``) import the keeperlab the tests
# import. Python would put the working folder first on their path, and there, under tox, lies
# the checkout rather than the installed wheel: its kernels would compile again into a cache of
# their own (a cache is per source path). Python 3.11+ reads this; 3.10 compiles them again.
os.environ["PYTHONSAFEPATH"] = "1"

PRECOMPILED = pytest.StashKey[float]()  # the seconds the precompile took


def pytest_configure(config):
    """With two or more xdist workers (``pytest -n 2``, as ``tox -e test`` runs), the
    controller first fills the kernel cache on two processes (:mod:`keeperlab.precompile`):
    otherwise each worker compiles the same call tree at the same time, the first to need it
    waiting for its own. On a warm cache this only loads (about 2 s)."""
    workers = getattr(config.option, "numprocesses", None)
    if hasattr(config, "workerinput") or not isinstance(workers, int) or workers < 2:
        return
    from keeperlab.precompile import precompile

    config.stash[PRECOMPILED] = precompile(2)


def pytest_report_header(config):
    if PRECOMPILED in config.stash:
        return (f"keeperlab kernels compiled or loaded on two processes in "
                f"{config.stash[PRECOMPILED]:.1f} s")


@pytest.fixture
def rules():
    return TrialRules().to_array()


@pytest.fixture
def quiet_rules():
    """HFO --deterministic: no noise."""
    return TrialRules(noise=False).to_array()


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


@pytest.fixture
def keeperlab_cli(capsys):
    """Run ``keeperlab ARGS`` in this process: (exit status, stdout, stderr) as the
    interpreter would end ``python -m keeperlab ARGS`` (a ``SystemExit`` message goes to
    stderr with status 1). For the checks of the arguments, which end before any work:
    starting an interpreter for each cost about a second; ``tests/test_cli.py`` runs the
    real entry point too."""
    from keeperlab.cli import main

    def run(*args):
        capsys.readouterr()
        try:
            status = main(list(args))
        except SystemExit as exit_:
            status = exit_.code
        out, err = capsys.readouterr()
        if isinstance(status, str):
            err, status = err + status + "\n", 1
        return subprocess.CompletedProcess(("keeperlab", *args), status or 0, out, err)

    return run
