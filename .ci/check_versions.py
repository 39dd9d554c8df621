"""Fail when the installed Python, numpy or numba is outside pyproject.toml's [tool.tinygl.tested] ranges.

The golden frames' CRCs are bit-exact and were checked only with those versions. Run it with the
interpreter under test: ``.venv/bin/python .ci/check_versions.py [pyproject.toml]``.
"""
from __future__ import annotations

import platform
import sys
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path


def as_tuple(text: str) -> tuple[int, ...]:
    """'2.4.6' -> (2, 4, 6); a pre-release or local suffix is cut at the first non-digit."""
    parts = []
    for piece in text.split("."):
        digits = "".join(c for c in piece if c.isdigit()) if piece[:1].isdigit() else ""
        if not digits:
            break
        parts.append(int(digits))
        if not piece.isdigit():
            break
    return tuple(parts)


def satisfies(installed: str, spec: str) -> bool:
    """Whether ``installed`` meets every clause of ``spec`` (comma-separated >=, >, <=, <, ==)."""
    have = as_tuple(installed)
    for clause in (c.strip() for c in spec.split(",") if c.strip()):
        for op in (">=", "<=", "==", ">", "<"):
            if clause.startswith(op):
                want = as_tuple(clause[len(op):].strip())
                break
        else:
            raise ValueError(f"unsupported version clause {clause!r}")
        n = max(len(have), len(want))
        a, b = have + (0,) * (n - len(have)), want + (0,) * (n - len(want))
        if not {">=": a >= b, "<=": a <= b, "==": a == b, ">": a > b, "<": a < b}[op]:
            return False
    return True


def main(pyproject: str = str(Path(__file__).resolve().parents[1] / "pyproject.toml")) -> int:
    import tomllib

    tested = tomllib.loads(Path(pyproject).read_text())["tool"]["tinygl"]["tested"]
    bad = []
    for name, spec in tested.items():
        try:
            installed = platform.python_version() if name == "python" else version(name)
        except PackageNotFoundError:
            installed = "not installed"
        ok = installed != "not installed" and satisfies(installed, spec)
        print(f"{name:8s} {installed:14s} tested {spec:16s} {'ok' if ok else 'OUTSIDE'}")
        bad += [] if ok else [name]
    if bad:
        print(f"untested versions of {', '.join(bad)}: golden-frame CRCs may differ", file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
