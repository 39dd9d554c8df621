"""Timed input for a simulated board, as a finger, a thumb on the stick and button presses would
give it: one action per line of JSON (a file given to ``python -m tinygl.hostsim --input``, or
lines sent to its ``--control`` socket), scheduled on the board's simulated clock.

    {"t": 500, "tap": [120, 80]}                      # t: ms after the script starts (default now)
    {"t": 900, "tap": [10, 10], "hold": 1200}         # a long press
    {"t": 1500, "drag": [20, 20, 200, 120], "ms": 400}
    {"t": 2000, "button": "A", "hold": 120}           # a click of the board's button A
    {"t": 2500, "stick": [1.0, 0.0]}                  # the stick pushed right (-1..1, right/down +)

Positions are screen pixels of what the panel shows now (hostsim.gestures). Unknown actions,
buttons the board lacks and malformed lines raise ScriptError naming the line.
"""
from __future__ import annotations

import json
from typing import Iterable

from tinygl.hostsim.board import SimBoard

ACTIONS = ("tap", "drag", "button", "stick")


class ScriptError(ValueError):
    pass


def parse(lines: Iterable[str]) -> list[dict]:
    """JSON lines -> action dicts (blank lines and lines starting with # are skipped)."""
    out = []
    for n, line in enumerate(lines, 1):
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        try:
            action = json.loads(line)
        except json.JSONDecodeError as e:
            raise ScriptError(f"line {n}: not JSON ({e.msg})") from None
        if not isinstance(action, dict) or sum(k in action for k in ACTIONS) != 1:
            raise ScriptError(f"line {n}: want one of {', '.join(ACTIONS)} per line, got {line!r}")
        action["line"] = n
        out.append(action)
    return out


def _numbers(action: dict, key: str, count: int) -> list[float]:
    v = action[key]
    if not isinstance(v, list) or len(v) != count or not all(isinstance(x, (int, float)) for x in v):
        raise ScriptError(f"line {action.get('line', '?')}: {key} wants {count} numbers, got {v!r}")
    return [float(x) for x in v]


def schedule(board: SimBoard, actions: Iterable[dict], start_ms: float | None = None) -> int:
    """Schedule every action at start_ms + t (default: now) on the board's clock; returns the
    simulated time in us when the last one has finished."""
    start = board.clock.now_us / 1000.0 if start_ms is None else start_ms
    end = board.clock.now_us
    with board.lock:
        for a in actions:
            t = start + float(a.get("t", 0))
            if "tap" in a:
                x, y = _numbers(a, "tap", 2)
                end = max(end, board.gestures.tap(x, y, at_ms=t, hold_ms=float(a.get("hold", 80))))
            elif "drag" in a:
                x0, y0, x1, y1 = _numbers(a, "drag", 4)
                end = max(end, board.gestures.drag(x0, y0, x1, y1, at_ms=t, duration_ms=float(a.get("ms", 300))))
            elif "button" in a:
                name = a["button"]
                if name not in board.buttons:
                    raise ScriptError(f"line {a.get('line', '?')}: board {board.name} has no button {name!r} "
                                      f"(it has {', '.join(board.buttons) or 'none'})")
                end = max(end, board.buttons[name].click(float(a.get("hold", 120)), at_us=int(t * 1000)))
            elif "stick" in a:
                if board.joystick is None:
                    raise ScriptError(f"line {a.get('line', '?')}: board {board.name} has no joystick")
                x, y = _numbers(a, "stick", 2)
                board.clock.call_at(int(t * 1000), lambda x=x, y=y: board.joystick.set(x, y))
                end = max(end, int(t * 1000))
            else:
                raise ScriptError(f"line {a.get('line', '?')}: want one of {', '.join(ACTIONS)}")
    return end
