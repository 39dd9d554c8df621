"""bench/perf_map.py: the perf map names a compiled function at the address numba itself reports for it."""
from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "bench"))
import perf_map  # noqa: E402 - from bench/

_SOURCE = '''
from numba import njit

@njit(cache=True)
def triple_plus_one(x):
    return 3 * x + 1
'''


def _fresh_module(tmp_path: Path):
    """A module with one cache=True function, compiled now (its cache directory is new)."""
    path = tmp_path / "perf_map_subject.py"
    path.write_text(_SOURCE)
    spec = importlib.util.spec_from_file_location("perf_map_subject", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module   # numba's cache refers to a function's module by name
    spec.loader.exec_module(module)
    return module


def test_map_names_a_fresh_compile_at_numba_s_address(tmp_path):
    fn = _fresh_module(tmp_path).triple_plus_one
    assert fn(4) == 13
    result = next(iter(fn.overloads.values()))
    expected = result.library.get_pointer_to_function(result.fndesc.llvm_func_name)
    out = tmp_path / "perf.map"
    assert perf_map.write_map(str(out)) > 0
    rows = [line.split(" ", 2) for line in out.read_text().splitlines()]
    named = [(int(a, 16), int(s, 16)) for a, s, name in rows if name == result.fndesc.llvm_func_name]
    assert len(named) == 1
    address, size = named[0]
    assert address == expected
    assert 0 < size < 4096


def test_elf_functions_lists_the_compiled_function(tmp_path):
    fn = _fresh_module(tmp_path).triple_plus_one
    fn(1)
    result = next(iter(fn.overloads.values()))
    names = [name for name, _ in perf_map.elf_functions(bytes(result.library._compiled_object))]
    assert result.fndesc.llvm_func_name in names


_SCRIPT = '''
import os, sys
sys.path.insert(0, sys.argv[1])
import perf_map_subject as m
m.triple_plus_one(2)
r = next(iter(m.triple_plus_one.overloads.values()))
print(os.getpid(), r.fndesc.llvm_func_name, r.library.get_pointer_to_function(r.fndesc.llvm_func_name))
'''


def test_main_names_a_function_loaded_from_numba_s_cache(tmp_path):
    _fresh_module(tmp_path).triple_plus_one(1)   # compiled and saved to the cache here
    script = tmp_path / "run_subject.py"
    script.write_text(_SCRIPT)
    bench = Path(__file__).resolve().parent.parent / "bench" / "perf_map.py"
    out = subprocess.run([sys.executable, str(bench), str(script), str(tmp_path)], capture_output=True, text=True,
                         check=True).stdout.split()
    pid, name, address = out[0], out[1], int(out[2])
    map_path = Path(f"/tmp/perf-{pid}.map")
    try:
        rows = [line.split(" ", 2) for line in map_path.read_text().splitlines()]
    finally:
        map_path.unlink()
    assert [int(a, 16) for a, _, n in rows if n == name] == [address]
