"""tinygl.numba_cache: entries that processes (here threads, each with its own lock file handle) save into one numba
cache index at the same time each load back their own data; numba's unlocked save loses or swaps them."""
import subprocess
import sys
import threading
import time

import pytest
from numba.core import caching

import tinygl  # noqa: F401 - importing tinygl installs the locked save
from tinygl import numba_cache


def _save_at_once(tmp_path, save, monkeypatch, writers=6):
    """``writers`` threads save key i -> data "code of i" into one index at once, each reading the index slowly
    (as a process that is busy when another compiles); returns what each key loads back afterwards."""
    load_index = caching.IndexDataCacheFile._load_index

    def slow_load_index(self):
        overloads = load_index(self)
        time.sleep(0.1)
        return overloads
    monkeypatch.setattr(caching.IndexDataCacheFile, "_load_index", slow_load_index)
    barrier = threading.Barrier(writers)

    def writer(i):
        cache_file = caching.IndexDataCacheFile(str(tmp_path), "kernel-12.py311", ("stamp", 1))
        barrier.wait()
        save(cache_file, ("sig", i), f"code of {i}")
    threads = [threading.Thread(target=writer, args=(i,)) for i in range(writers)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    reader = caching.IndexDataCacheFile(str(tmp_path), "kernel-12.py311", ("stamp", 1))
    return [reader.load(("sig", i)) for i in range(writers)]


def test_importing_tinygl_installs_the_locked_save():
    assert caching.IndexDataCacheFile.save is numba_cache._save


def test_concurrent_saves_each_load_their_own_data(tmp_path, monkeypatch):
    got = _save_at_once(tmp_path, numba_cache._save, monkeypatch)
    assert got == [f"code of {i}" for i in range(6)]


def test_numbas_own_save_loses_entries_when_saves_overlap(tmp_path, monkeypatch):
    """Why the lock exists (if a numba release fixes this, this test says so and the lock can go)."""
    got = _save_at_once(tmp_path, numba_cache.UNLOCKED_SAVE, monkeypatch)
    assert got != [f"code of {i}" for i in range(6)]


@pytest.mark.parametrize("missing", [True, False])
def test_a_key_saved_again_keeps_its_data_file(tmp_path, missing):
    cache_file = caching.IndexDataCacheFile(str(tmp_path), "k-1.py311", ("stamp", 1))
    numba_cache._save(cache_file, "a", "one")
    numba_cache._save(cache_file, "b", "two")
    if missing:
        (tmp_path / "k-1.py311.nbi").unlink()          # an index lost: entries are numbered afresh
    numba_cache._save(cache_file, "a", "three")
    assert cache_file.load("a") == "three" and cache_file.load("b") == (None if missing else "two")


def test_import_tinygl_leaves_numba_unloaded_until_a_kernel_module_loads_it():
    """``import tinygl`` (every CLI start) does not load numba; the lock is in place as soon as numba's cache is."""
    code = ("import sys, tinygl\nprint('numba' in sys.modules)\nimport tinygl.pipeline.raster\n"
            "from numba.core import caching\nfrom tinygl import numba_cache\n"
            "print(caching.IndexDataCacheFile.save is numba_cache._save)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.split() == ["False", "True"]


_PROBE_RUN = """
import sys
sys.path.insert(0, sys.argv[1])
from tinygl import numba_cache
numba_cache.PACKAGE = "probe"   # the stamp's rule, applied to this throwaway package
from probe.kern import k
print(k(1), sum(k.stats.cache_hits.values()))
"""


def _probe_package(tmp_path):
    """probe/kern.py's kernel k calls probe/helper.py's h; probe/other.py is unrelated."""
    pkg = tmp_path / "probe"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "helper.py").write_text("from numba import njit\n\n@njit(cache=True)\ndef h(x):\n    return x + 1\n")
    (pkg / "kern.py").write_text("from numba import njit\nfrom probe.helper import h\n\n"
                                 "@njit(cache=True)\ndef k(x):\n    return h(x) * 2\n")
    (pkg / "other.py").write_text("A = 1\n")
    return pkg


def _run_probe(tmp_path, stamp=True):
    """(k(1), cache hits) in a fresh process; ``stamp=False``: with numba's own stamp."""
    code = _PROBE_RUN if stamp else _PROBE_RUN.replace('numba_cache.PACKAGE = "probe"', 'numba_cache.PACKAGE = "-"')
    out = subprocess.run([sys.executable, "-c", code, str(tmp_path)], capture_output=True, text=True, check=True)
    return tuple(int(v) for v in out.stdout.split())


def test_a_kernel_is_recompiled_when_a_file_it_calls_into_changes(tmp_path):
    pkg = _probe_package(tmp_path)
    assert _run_probe(tmp_path) == (4, 0)                 # compiled and saved
    assert _run_probe(tmp_path) == (4, 1)                 # loaded from the cache
    (pkg / "other.py").write_text("A = 2\n")
    assert _run_probe(tmp_path) == (4, 1)                 # a file k cannot reach: still loaded
    (pkg / "helper.py").write_text((pkg / "helper.py").read_text().replace("x + 1", "x + 2"))
    assert _run_probe(tmp_path) == (6, 0)                 # the helper changed: compiled again
    assert _run_probe(tmp_path) == (6, 1)


def test_numbas_own_stamp_keeps_a_kernel_whose_callee_changed(tmp_path):
    """Why the digest exists (if a numba release notices callees' files, this test says so)."""
    pkg = _probe_package(tmp_path)
    assert _run_probe(tmp_path, stamp=False) == (4, 0)
    (pkg / "helper.py").write_text((pkg / "helper.py").read_text().replace("x + 1", "x + 2"))
    assert _run_probe(tmp_path, stamp=False) == (4, 1)    # the old machine code of h, inside k
