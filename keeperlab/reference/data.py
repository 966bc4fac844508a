"""The reference data measured on the real HFO server, as committed under
``data/reference/`` (written by ``keeperlab reference collect``):

- ``trials.csv``: every trial the server logged: ``keeper``, ``series`` (the run it belongs
  to: ``agent2d``, ``random-recorded``, ``sarsa-eval-1``, ...), ``seed`` (the block's HFO
  ``--seed``), ``trial`` (its number in the block), ``outcome``, ``cycles`` (HFO's duration,
  end cycle - start cycle) and ``complete_block``;
- ``blocks.csv``: one row per block (HFO launch): the command lines, timings, what the
  watchdog did;
- ``traces/<series>.csv.gz`` for the recorded series: one row per cycle of every trial
  (``seed``, ``trial``, ``t`` cycles since its start, ``cycle``): the ball, the attacker
  (``attacker_*``, the Agent2D offense player l11) and the keeper (``keeper_*``, r1) as
  the game log shows them after the step into that cycle (global frame: the offense attacks
  +x, the keeper defends x = +52.5; metres, metres per cycle, degrees), their stamina, the
  body command each sent at that cycle (``*_command``, ``*_arg1``, ``*_arg2``, which act in
  the step to the next cycle), neck turns, view widths; for the Python keepers, the HFO action
  it chose (``keeper_action``) and where its world model put itself, the ball and the
  attacker (``*_seen_x``, ``*_seen_y``);
- ``provenance.json``: the HFO commits, the series, the date and the machine.
"""

import json
import re
from functools import lru_cache
from pathlib import Path

import pandas as pd

from ..registry import REFERENCE as DEFAULT_FOLDER

KEEPERS = ("move", "intercept", "random", "agent2d")


def _folder(folder):
    folder = Path(folder) if folder is not None else DEFAULT_FOLDER
    if not (folder / "trials.csv").exists():
        raise ValueError(f"folder {str(folder)!r} holds no reference data (trials.csv); the "
                         "committed data is in data/reference/ of the keeperlab checkout")
    return folder


@lru_cache(maxsize=4)
def _trials(folder):
    return pd.read_csv(folder / "trials.csv")


def trials(folder=None):
    """Every trial the real server logged (a copy)."""
    return _trials(_folder(folder)).copy()


def keeper_trials(keeper, folder=None, series=None):
    """The trials of one keeper's main series (``series`` defaults to the keeper's name:
    the unrecorded blocks; ``<keeper>-recorded`` are the recorded ones)."""
    frame = trials(folder)
    name = series or keeper
    chosen = frame[(frame.keeper == keeper) & (frame.series == name)]
    if chosen.empty:
        raise ValueError(f"no trials of keeper {keeper!r} in series {name!r}; series there: "
                         f"{sorted(frame.series.unique())}")
    return chosen.reset_index(drop=True)


def blocks(folder=None):
    return pd.read_csv(_folder(folder) / "blocks.csv")


def traces(series, folder=None):
    """The per-cycle trace of a recorded series (e.g. ``"agent2d-recorded"``)."""
    path = _folder(folder) / "traces" / f"{series}.csv.gz"
    if not path.exists():
        raise ValueError(f"series {series!r} has no trace ({path.name} is missing)")
    text = ("attacker_command", "keeper_command", "keeper_action")
    frame = pd.read_csv(path, dtype={c: "object" for c in text})
    for column in text:
        frame[column] = frame[column].fillna("")
    return frame


def recorded_series(keeper, folder=None):
    """The recorded series of a keeper, in order: ``<keeper>-recorded``, then any later ones
    (``<keeper>-recorded-2``, ...)."""
    names = [n for n in _trials(_folder(folder)).series.unique()
             if re.fullmatch(rf"{re.escape(keeper)}-recorded(-\d+)?", n)]
    return sorted(names, key=lambda n: (len(n), n))


def recorded_traces(keeper, folder=None):
    """Every recorded cycle of a keeper: the traces of all its recorded series (their block
    seeds differ, so ``seed`` and ``trial`` still name one trial)."""
    return pd.concat([traces(n, folder) for n in recorded_series(keeper, folder)],
                     ignore_index=True)


def recorded_trials(keeper, folder=None):
    """The trials of all of a keeper's recorded series."""
    return pd.concat([keeper_trials(keeper, folder, series=n)
                      for n in recorded_series(keeper, folder)], ignore_index=True)


def provenance(folder=None):
    return json.loads((_folder(folder) / "provenance.json").read_text())
