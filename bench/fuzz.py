"""Long fuzz runs of the targets in tests/fuzz_targets.py, one JSON line per target and seed.

    python bench/fuzz.py                          # every target, 60 s each, seed 1
    python bench/fuzz.py --target firmware --seconds 600 --seed 7

Prints the inputs tried and every finding (a finding names the case seed that reproduces it:
``fuzz_targets.TARGETS[target](seed, ...)`` replays the same inputs in the same order).
CI runs the same targets for 2 s each (tests/test_fuzz.py).
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

_REPO = Path(__file__).resolve().parent.parent
sys.path[:0] = [str(_REPO / "tests")]

import fuzz_targets  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--target", action="append", choices=sorted(fuzz_targets.TARGETS))
    p.add_argument("--seconds", type=float, default=60.0, help="time per target")
    p.add_argument("--seed", type=int, action="append", help="seed(s); default 1")
    args = p.parse_args(argv)
    found = 0
    for target in args.target or sorted(fuzz_targets.TARGETS):
        for seed in args.seed or [1]:
            t0 = time.monotonic()
            r = fuzz_targets.TARGETS[target](seed, args.seconds)
            found += len(r["findings"])
            print(json.dumps({"target": target, "seed": seed, "seconds": round(time.monotonic() - t0, 1),
                              "inputs": r["inputs"], "findings_count": len(r["findings"]),
                              "findings": r["findings"][:50],
                              **{k: v for k, v in r.items() if k not in ("target", "inputs", "findings")}}),
                  flush=True)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
