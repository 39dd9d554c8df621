"""numba's on-disk cache made safe for processes that compile at the same time (xdist workers, two programs started
together on a fresh install).

numba saves a compiled function by reading its cache index, picking the first free data file number and writing the
index, then the data, with no lock. Two processes compiling two entries of one index (the closures of one factory,
as tinygl.shaders.libm's, or two signatures of one function) both read the same index, pick the same number and
overwrite each other: a later process then loads one function's machine code for another (seen here: libm's exp2
returning log). ``install()`` replaces that save with one that holds an exclusive lock on a file beside the index,
re-reads the index under it and writes the data before the index, so an entry in the index always names its own data.
``install_when_numba_loads()`` (importing tinygl calls it) does that as soon as numba's caching module exists, so
``import tinygl`` itself does not load numba (about half a second at every CLI start).
"""
from __future__ import annotations

import contextlib
import importlib.abc
import importlib.util
import itertools
import sys
from typing import Any, Iterator

try:
    import fcntl
except ImportError:  # Windows
    fcntl = None


@contextlib.contextmanager
def _locked(path: str) -> Iterator[None]:
    """An exclusive lock on ``path`` (created if missing) for the block: flock on POSIX, msvcrt on Windows."""
    with open(path, "a+b") as f:
        if fcntl is not None:
            fcntl.flock(f.fileno(), fcntl.LOCK_EX)
        else:
            import msvcrt
            f.seek(0)  # the same byte the unlock below releases
            msvcrt.locking(f.fileno(), msvcrt.LK_LOCK, 1)
        try:
            yield
        finally:
            if fcntl is not None:
                fcntl.flock(f.fileno(), fcntl.LOCK_UN)
            else:
                f.seek(0)
                msvcrt.locking(f.fileno(), msvcrt.LK_UNLCK, 1)


def _save(self: Any, key: Any, data: Any) -> None:
    """IndexDataCacheFile.save under the index's lock: the index re-read, a number no other entry holds, the data
    written before the index names it."""
    with _locked(self._index_path + ".lock"):
        overloads = self._load_index()
        data_name = overloads.get(key)
        if data_name is None:
            taken = set(overloads.values())
            data_name = next(name for name in map(self._data_name, itertools.count(1)) if name not in taken)
            overloads[key] = data_name
        self._save_data(data_name, data)
        self._save_index(overloads)


CACHING = "numba.core.caching"
UNLOCKED_SAVE = None  # numba's own save, kept by install()


def install() -> None:
    """Use the locked save for every numba cache of this process (idempotent)."""
    global UNLOCKED_SAVE
    from numba.core import caching
    if caching.IndexDataCacheFile.save is not _save:
        UNLOCKED_SAVE = caching.IndexDataCacheFile.save
        caching.IndexDataCacheFile.save = _save


class _InstallAfterLoad(importlib.abc.Loader):
    """numba.core.caching's own loader, then install(): nothing can save to a cache before the module exists."""

    def __init__(self, loader: importlib.abc.Loader) -> None:
        self.loader = loader

    def create_module(self, spec: Any) -> Any:
        return self.loader.create_module(spec)

    def exec_module(self, module: Any) -> None:
        self.loader.exec_module(module)
        install()


class _CachingFinder(importlib.abc.MetaPathFinder):
    """Finds numba.core.caching the usual way (once) and hands it to _InstallAfterLoad."""

    def find_spec(self, name: str, path: Any, target: Any = None) -> Any:
        if name != CACHING:
            return None
        sys.meta_path.remove(self)
        spec = importlib.util.find_spec(name)
        spec.loader = _InstallAfterLoad(spec.loader)
        return spec


def install_when_numba_loads() -> None:
    """install() now if numba's caching module is loaded, else the moment it loads (importing tinygl calls this)."""
    if CACHING in sys.modules:
        install()
    elif not any(isinstance(f, _CachingFinder) for f in sys.meta_path):
        sys.meta_path.insert(0, _CachingFinder())
