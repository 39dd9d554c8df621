"""numba's on-disk cache made safe for processes that compile at the same time (xdist workers, two programs started
together on a fresh install), and aware of the other files a kernel's machine code comes from.

numba saves a compiled function by reading its cache index, picking the first free data file number and writing the
index, then the data, with no lock. Two processes compiling two entries of one index (the closures of one factory,
as tinygl.shaders.libm's, or two signatures of one function) both read the same index, pick the same number and
overwrite each other: a later process then loads one function's machine code for another (seen here: libm's exp2
returning log). ``install()`` replaces that save with one that holds an exclusive lock on a file beside the index,
re-reads the index under it and writes the data before the index, so an entry in the index always names its own data.
It also adds to each tinygl kernel's cache stamp a digest of the tinygl sources its module reaches (below).
``install_when_numba_loads()`` (importing tinygl calls it) does that as soon as numba's caching module exists, so
``import tinygl`` itself does not load numba (about half a second at every CLI start).
"""
from __future__ import annotations

import contextlib
import functools
import hashlib
import importlib.abc
import importlib.util
import itertools
import os
import sys
import types
from pathlib import Path
from typing import Any, Callable, Iterator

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


# -- kernels whose callees' files changed ------------------------------------------------------------------------------
# numba stamps a cache index with its own source file's mtime and size only, but a kernel holds the machine code of
# every function it calls or inlines from other files (and the constants it reads from them): after such a file
# changed, the cache would load the old code. The stamp of a tinygl kernel's index also gets a digest of the sources
# of the tinygl modules its module reaches through its globals (imports, imported functions), transitively, so an
# edit reaches the kernels that can use the edited file and no others.
PACKAGE = "tinygl"


def _is_ours(name: Any) -> bool:
    """Whether ``name`` is the name of PACKAGE or of one of its modules."""
    return isinstance(name, str) and (name == PACKAGE or name.startswith(PACKAGE + "."))


def _owner(value: Any) -> str | None:
    """The module a global names: itself if a module, else where a function, class or kernel was defined; None for
    other objects (what they hold can change at run time)."""
    if isinstance(value, types.ModuleType):
        return value.__name__
    if isinstance(value, (types.FunctionType, type)) or hasattr(value, "py_func"):
        return getattr(value, "__module__", None)
    return None


@functools.lru_cache(maxsize=None)
def dependencies(module: str) -> frozenset[str]:
    """``module`` and the tinygl modules reachable from its globals (modules, and where its functions, classes and
    kernels come from), transitively. Packages are not followed: their submodule attributes depend on what was
    imported before, and the stamp must be the same in every process."""
    seen: set[str] = set()
    todo = [module]
    while todo:
        name = todo.pop()
        if name in seen or name not in sys.modules or (name != module and hasattr(sys.modules[name], "__path__")):
            continue
        seen.add(name)
        for value in vars(sys.modules[name]).values():
            owner = _owner(value)
            if _is_ours(owner) and owner not in seen:
                todo.append(owner)
    return frozenset(seen)


@functools.lru_cache(maxsize=None)
def sources_digest(module: str) -> str:
    """SHA-256 of the source files of ``dependencies(module)``, by module name."""
    h = hashlib.sha256()
    for name in sorted(dependencies(module)):
        path = getattr(sys.modules[name], "__file__", None)
        if path and os.path.isfile(path):
            h.update(name.encode() + b"\0" + Path(path).read_bytes() + b"\0")
    return h.hexdigest()


def _stamped(method: Callable) -> Callable:
    """A Cache method that first adds the sources digest to the index's stamp (once, at the first load or save: the
    module is imported by then)."""
    @functools.wraps(method)
    def with_dependencies(self: Any, *args: Any) -> Any:
        module = getattr(self._py_func, "__module__", None)
        if _is_ours(module) and not getattr(self, "_tinygl_stamped", False):
            self._tinygl_stamped = True
            cache_file = self._cache_file
            cache_file._source_stamp = (cache_file._source_stamp, sources_digest(module))
        return method(self, *args)
    with_dependencies.tinygl_stamped = True
    return with_dependencies


CACHING = "numba.core.caching"
UNLOCKED_SAVE = None  # numba's own save, kept by install()


def install() -> None:
    """Use the locked save and the stamp with the sources digest for every numba cache of this process
    (idempotent)."""
    global UNLOCKED_SAVE
    from numba.core import caching
    if caching.IndexDataCacheFile.save is not _save:
        UNLOCKED_SAVE = caching.IndexDataCacheFile.save
        caching.IndexDataCacheFile.save = _save
    for name in ("load_overload", "save_overload"):
        method = getattr(caching.Cache, name)
        if not getattr(method, "tinygl_stamped", False):
            setattr(caching.Cache, name, _stamped(method))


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
