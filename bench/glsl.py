"""GLSL helper benchmark: ms per call of tinygl.shaders.glsl's transcendental helpers over 65,536 values, beside numpy.

    python bench/glsl.py [--n 65536] [--repeat 20]

One JSON line per function: tinygl's median ms, numpy's (np.sin etc., whose last bit depends on the CPU, so
tinygl does not use them) in the same run, and the ratio.
"""
from __future__ import annotations

import argparse
import json
import statistics
import sys
from pathlib import Path
from time import perf_counter

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from tinygl.shaders import glsl  # noqa: E402

CASES = {
    "sin": (lambda x: glsl.sin(x), lambda x: np.sin(x)),
    "cos": (lambda x: glsl.cos(x), lambda x: np.cos(x)),
    "atan2": (lambda x: glsl.atan(x, 1.0 - x), lambda x: np.arctan2(x, 1.0 - x)),
    "exp": (lambda x: glsl.exp(x), lambda x: np.exp(x)),
    "log": (lambda x: glsl.log(x), lambda x: np.log(x)),
    "pow_fractional": (lambda x: glsl.pow(x, 2.5), lambda x: np.power(x, 2.5)),
}


def _median_ms(fn, x, repeat: int) -> float:
    fn(x)  # compile / warm up
    times = []
    for _ in range(repeat):
        start = perf_counter()
        fn(x)
        times.append(perf_counter() - start)
    return round(statistics.median(times) * 1000.0, 3)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=65536)
    parser.add_argument("--repeat", type=int, default=20)
    args = parser.parse_args(argv)
    x = np.random.default_rng(0).uniform(0.01, 4.0, args.n)
    for name, (ours, numpy_fn) in CASES.items():
        t, ref = _median_ms(ours, x, args.repeat), _median_ms(numpy_fn, x, args.repeat)
        print(json.dumps({"case": name, "n": args.n, "tinygl_ms": t, "numpy_ms": ref, "ratio": round(t / ref, 2)}),
              flush=True)


if __name__ == "__main__":
    main()
