"""docs/webgl1.md against the context: all 136 WebGL 1 calls listed once, "implemented" and "accepted" calls
exist, "not yet" calls do not, and no implemented call is a body that does nothing."""
from __future__ import annotations

import dis
import pathlib
import re

import tinygl

TABLE = pathlib.Path(__file__).resolve().parents[1] / "docs" / "webgl1.md"
ROW = re.compile(r"^\| `(\w+)` \| (implemented|accepted|not yet) \|")


def rows() -> dict[str, str]:
    found = [ROW.match(line) for line in TABLE.read_text().splitlines()]
    pairs = [(m.group(1), m.group(2)) for m in found if m]
    assert len(pairs) == len(dict(pairs)), "a call is listed twice"
    return dict(pairs)


def does_nothing(fn) -> bool:
    """The function's body is a docstring and/or `return None` / `pass` only."""
    ops = {i.opname for i in dis.get_instructions(fn)} - {"RESUME", "NOP"}
    return ops <= {"LOAD_CONST", "RETURN_VALUE", "RETURN_CONST"}


def test_table_lists_the_136_calls():
    assert len(rows()) == 136


def test_table_matches_the_context():
    gl = tinygl.create_context(2, 2)
    for name, status in rows().items():
        if status == "not yet":
            assert not hasattr(gl, name), f"{name} exists: update docs/webgl1.md"
            continue
        assert callable(getattr(gl, name, None)), f"{name} is listed as {status} but missing"
        if status == "implemented":
            assert not does_nothing(getattr(type(gl), name)), f"{name} is listed as implemented but does nothing"


def test_the_stub_detector_detects_stubs():
    assert does_nothing(type(tinygl.create_context(2, 2)).finish)
    assert not does_nothing(type(tinygl.create_context(2, 2)).clear)
