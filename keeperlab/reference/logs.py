"""What the real server records, as tables: HFO's trial log, rcssserver's game log (.rcg,
text format 4 or 5) and its text log (.rcl).

- The **trial log** (``incomplete.hfo``, written by ``HFORef::logEpisode``) has one
  tab-separated row per trial: number, start cycle, end cycle, duration, result (``GOAL-11``,
  ``CAPTURED_BY_DEFENSE-1``, ``OUT_OF_BOUNDS``, ``OUT_OF_TIME``).
- The **game log** has one ``(show CYCLE ((b) x y vx vy) ((l 11) type state x y vx vy body
  neck [px py] (v q width) (s stamina effort recovery capacity) [(f ...)] (c counts)) ...)``
  line per cycle: the state after the cycle's step, global frame (offense attacks +x), metres,
  metres per cycle, degrees.
- The **text log** has the messages the server received: ``CYCLE,SUB\\tRecv
  base_left_11: (dash 100)(turn_neck 41)(done)``. Commands received at cycle t were sent on
  what the player sensed of the state at t and take effect in the step t -> t + 1.

In HFO's 1v1 the attacker is ``l11`` (left team, unum 11) and the keeper ``r1``.
"""

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

ATTACKER, KEEPER = ("l", 11), ("r", 1)
PLAYERS = {"attacker": ATTACKER, "keeper": KEEPER}
BODY_COMMANDS = ("dash", "turn", "kick", "catch", "tackle", "move")
OUTCOMES = ("GOAL", "CAPTURED_BY_DEFENSE", "OUT_OF_BOUNDS", "OUT_OF_TIME")
# (c ...) of a show line: cumulative counts of kick, dash, turn, catch, move, turn_neck,
# change_view, say, tackle, pointto, attentionto (rcssserver's dispinfo, v4/v5)
COUNT_NAMES = ("kick", "dash", "turn", "catch", "move", "turn_neck", "change_view", "say",
               "tackle", "pointto", "attentionto")

_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_SHOW = re.compile(r"^\(show (\d+) ")
_BALL = re.compile(rf"\(\(b\) ({_NUMBER}) ({_NUMBER}) ({_NUMBER}) ({_NUMBER})\)")
_VIEW = re.compile(r"\(v ([hl]) (\d+)\)")
_STAMINA = re.compile(rf"\(s ({_NUMBER}) ({_NUMBER}) ({_NUMBER}) ({_NUMBER})\)")
_COUNTS = re.compile(r"\(c ([\d ]+)\)")
_RECV = re.compile(r"^(\d+),(\d+)\tRecv (\S+?)_(\d+): (.*)$")
_COMMAND = re.compile(r"\(([a-z_]+)((?:[^()]|\([^()]*\))*)\)")


@dataclass(frozen=True)
class TrialRecord:
    trial: int
    start: int  # cycle
    end: int  # cycle
    cycles: int  # end - start
    outcome: str  # GOAL, CAPTURED_BY_DEFENSE, OUT_OF_BOUNDS or OUT_OF_TIME
    result: str  # as logged, e.g. GOAL-11


def read_trial_log(path):
    """HFO's trial log as a list of :class:`TrialRecord`; a last, partly written line is
    left out."""
    records = []
    for line in Path(path).read_text(errors="replace").splitlines():
        if not line.strip() or line.startswith("#"):
            continue
        parts = line.split("\t")
        if len(parts) < 5 or not all(p.strip().lstrip("-").isdigit() for p in parts[:4]):
            continue
        outcome = parts[4].strip().split("-")[0]
        if outcome not in OUTCOMES:
            continue
        records.append(TrialRecord(int(parts[0]), int(parts[1]), int(parts[2]), int(parts[3]),
                                   outcome, parts[4].strip()))
    return records


def _player_block(line, side, unum):
    """The text of one player's block in a show line, or None."""
    start = line.find(f"(({side} {unum}) ")
    if start < 0:
        return None
    depth = 0
    for i in range(start, len(line)):
        if line[i] == "(":
            depth += 1
        elif line[i] == ")":
            depth -= 1
            if depth == 0:
                return line[start:i + 1]
    return None


def parse_player(block):
    """One player's block of a show line as a dict (None for a disabled player)."""
    head = block[block.index(")") + 1:].split("(")[0].split()
    state = int(head[1], 16) if head[1].lower().startswith("0x") else int(head[1])
    if state == 0:
        return None
    x, y, vx, vy, body, neck = (float(v) for v in head[2:8])
    row = {"x": x, "y": y, "vx": vx, "vy": vy, "body": body, "neck": neck, "state": state}
    view = _VIEW.search(block)
    if view:
        row["view_quality"] = view.group(1)
        row["view_width"] = int(view.group(2))
    stamina = _STAMINA.search(block)
    if stamina:
        row.update(zip(("stamina", "effort", "recovery", "capacity"),
                       (float(v) for v in stamina.groups()), strict=True))
    counts = _COUNTS.search(block)
    if counts:
        values = (int(v) for v in counts.group(1).split())
        row.update(zip((f"n_{n}" for n in COUNT_NAMES), values, strict=False))
    return row


def read_game_log(path, players=PLAYERS):
    """The game log's show lines as one row per cycle: ``cycle``, the ball (``ball_x``,
    ``ball_y``, ``ball_vx``, ``ball_vy``) and for each player of ``players`` (prefix ->
    (side, unum)) its fields prefixed (``attacker_x`` ...). A cycle logged twice keeps its
    last line."""
    rows = {}
    with open(path, errors="replace") as handle:
        header = handle.readline()
        if not header.startswith("ULG") or int(header.strip()[3:] or 0) < 4:
            raise ValueError(f"{path}: not a text game log of version 4 or 5 (header "
                             f"{header[:8]!r})")
        for line in handle:
            show = _SHOW.match(line)
            if not show:
                continue
            ball = _BALL.search(line)
            if ball is None:
                raise ValueError(f"{path}: show {show.group(1)} has no ball")
            row = {"cycle": int(show.group(1))}
            row.update(zip(("ball_x", "ball_y", "ball_vx", "ball_vy"),
                           (float(v) for v in ball.groups()), strict=True))
            for prefix, (side, unum) in players.items():
                block = _player_block(line, side, unum)
                fields = parse_player(block) if block else None
                for key, value in (fields or {}).items():
                    row[f"{prefix}_{key}"] = value
            rows[row["cycle"]] = row
    return pd.DataFrame([rows[c] for c in sorted(rows)])


def split_commands(text):
    """``(dash 100)(turn_neck 41)(done)`` -> [("dash", ["100"]), ("turn_neck", ["41"]),
    ("done", [])]."""
    commands = []
    for name, args in _COMMAND.findall(text):
        commands.append((name, args.split()))
    return commands


def read_text_log(path, players=PLAYERS):
    """The commands each player of ``players`` sent, one row per (cycle, player): its body
    command (``command``: dash, turn, kick, catch, tackle, move or empty) with its arguments
    (``arg1``, ``arg2``; a dash or kick without a direction has direction 0), the neck turn,
    the view change, and whether it sent more than one body command."""
    names = {f"{'base_left' if side == 'l' else 'base_right'}_{unum}": prefix
             for prefix, (side, unum) in players.items()}
    rows = {}
    with open(path, errors="replace") as handle:
        for line in handle:
            match = _RECV.match(line.rstrip("\n"))
            if not match:
                continue
            prefix = names.get(f"{match.group(3)}_{match.group(4)}")
            if prefix is None:
                continue
            cycle = int(match.group(1))
            row = rows.setdefault((cycle, prefix), {"cycle": cycle, "player": prefix,
                                                    "command": "", "arg1": np.nan,
                                                    "arg2": np.nan, "turn_neck": np.nan,
                                                    "change_view": "", "body_commands": 0})
            for name, args in split_commands(match.group(5)):
                if name in BODY_COMMANDS:
                    row["body_commands"] += 1
                    row["command"] = name
                    values = [float(a) for a in args if _is_number(a)]
                    row["arg1"] = values[0] if values else np.nan
                    row["arg2"] = values[1] if len(values) > 1 else (
                        0.0 if name in ("dash", "kick") else np.nan)
                elif name == "turn_neck" and args:
                    row["turn_neck"] = float(args[0])
                elif name == "change_view":
                    row["change_view"] = " ".join(args)
    return pd.DataFrame(sorted(rows.values(), key=lambda r: (r["cycle"], r["player"])))


def _is_number(text):
    try:
        float(text)
    except ValueError:
        return False
    return True


def trial_of_cycles(cycles, trials):
    """For each cycle, the trial it belongs to (start <= cycle <= end; 0 for none) and the
    cycle's index in that trial (cycle - start)."""
    cycles = np.asarray(cycles)
    starts = np.array([t.start for t in trials])
    ends = np.array([t.end for t in trials])
    numbers = np.array([t.trial for t in trials])
    index = np.searchsorted(starts, cycles, side="right") - 1
    inside = (index >= 0) & (cycles <= ends[np.clip(index, 0, None)])
    trial = np.where(inside, numbers[np.clip(index, 0, None)], 0)
    step = np.where(inside, cycles - starts[np.clip(index, 0, None)], -1)
    return trial, step


def block_trace(game, text, trials):
    """One row per cycle of every trial: the game log's state at that cycle and the commands
    received at that cycle (which act in the step to the next cycle), with ``trial`` and
    ``t`` (cycles since the trial's start). Cycles between trials are dropped."""
    frame = game.copy()
    frame["trial"], frame["t"] = trial_of_cycles(frame.cycle.to_numpy(), trials)
    frame = frame[frame.trial > 0]
    for prefix in PLAYERS:
        part = text[text.player == prefix].drop(columns="player")
        part = part.rename(columns={c: f"{prefix}_{c}" for c in part.columns if c != "cycle"})
        frame = frame.merge(part, on="cycle", how="left")
    return frame.reset_index(drop=True)
