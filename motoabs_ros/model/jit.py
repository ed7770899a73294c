"""The plant's compiled kernel: the sub-step equations compiled by numba from their one source.

The tyre, load, pitch, modulator and lever equations are plain functions over floats and tuples
(no objects), so numba compiles the very source the rest of the package reads: one copy of each
equation, interpreted or compiled. :func:`kernel` wraps such a function, by assignment
(``f = kernel(f)``) rather than as a decorator: mutmut leaves decorated functions out of mutation
testing. It is compiled on first use and cached beside the source (``__pycache__``, or under
``NUMBA_CACHE_DIR``), so a process after the first loads it in a fraction of a second.

The cache is keyed to the package's whole source, not to one file: numba on its own invalidates a
cached function only when the file that defines it changes, while a kernel function inlines
callees and constants from other modules (the sub-step in ``plant.py`` calls ``bike.py``,
``tyre.py`` and ``hydraulics.py``). Here every cached function carries one stamp, a SHA-256 over
the contents of every ``.py`` file of the package (:func:`source_stamp`); an edit anywhere, or its
undoing, makes every cached entry stale, and the next run compiles the source as it now is. A user
who edits the physics needs to know nothing: the first run after the edit compiles again.

Compiled and interpreted runs give the same numbers (IEEE doubles either way, no fast-math, the
same C library for ``sin`` and friends; the suite checks it stop by stop with
:func:`interpreted`). The kernel runs interpreted when numba is not installed, when
``MOTOABS_JIT=0`` is set, or under numba's own ``NUMBA_DISABLE_JIT=1``: slower (the campaign
figures in the README are compiled), never different.
"""

from __future__ import annotations

import functools
import hashlib
import os
import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any, TypeVar, cast

import numpy as np

F = TypeVar("F", bound=Callable[..., Any])

numba: Any
try:  # numba is a dependency; without it (or switched off) the same source runs interpreted
    import numba
except ImportError:  # pragma: no cover - the venv and CI install it
    numba = None

#: True when kernel functions are compiled in this process.
ENABLED = numba is not None and os.environ.get("MOTOABS_JIT", "1") != "0"


#: The package's source folder, whose ``.py`` files the cache stamp covers.
PACKAGE_DIR = Path(__file__).resolve().parent.parent


@functools.lru_cache(maxsize=1)
def source_stamp() -> str:
    """SHA-256 over the package's ``.py`` files (relative path and contents, in path order): the
    freshness stamp of every cached kernel function, computed once a process."""
    digest = hashlib.sha256()
    for path in sorted(PACKAGE_DIR.rglob("*.py")):
        digest.update(path.relative_to(PACKAGE_DIR).as_posix().encode() + b"\0")
        digest.update(path.read_bytes() + b"\0")
    return digest.hexdigest()


def _keyed_cache_class() -> Any:
    """numba's function cache with each of its locators stamped by :func:`source_stamp` instead
    of the defining file's own hash (numba compares the stamp stored in a cache index with the
    locator's and drops the index's entries when they differ)."""
    caching = numba.core.caching

    class PackageStamp:
        def get_source_stamp(self) -> str:
            return source_stamp()

    locators = [
        type(f"Package{cls.__name__}", (PackageStamp, cls), {})
        for cls in caching.CompileResultCacheImpl._locator_classes
    ]
    impl = type(
        "PackageCacheImpl", (caching.CompileResultCacheImpl,), {"_locator_classes": locators}
    )
    return type("PackageFunctionCache", (caching.FunctionCache,), {"_impl_class": impl})


_CACHE: Any = _keyed_cache_class() if ENABLED else None


def kernel(fn: F) -> F:
    """Compile ``fn`` with numba (nopython; Python's error model, so a division by zero raises as
    it does interpreted; cached under the package's source stamp), or leave it as it is when the
    kernel is off."""
    if not ENABLED:
        return fn
    dispatcher = numba.njit(fn)
    if isinstance(dispatcher, numba.core.registry.CPUDispatcher):  # not under NUMBA_DISABLE_JIT
        dispatcher._cache = _CACHE(fn)  # what cache=True sets, with the package-wide stamp
    return cast(F, dispatcher)


def state(n: int) -> Any:
    """A zeroed state vector the kernel steps in place: an array when compiled, a list of floats
    when interpreted (the interpreter reads and writes a list's floats several times faster than
    an array's elements; the numbers are the same IEEE doubles either way)."""
    return np.zeros(n) if ENABLED else [0.0] * n


def values(x: Any) -> list[float]:
    """The entries of a state vector as Python floats."""
    return x.tolist() if isinstance(x, np.ndarray) else list(x)


class Slot:
    """One entry of a state vector its owner holds as attribute ``vector``, read and written as a
    float attribute (the kernel steps the vector; the owner's callers see names)."""

    def __init__(self, vector: str, index: int) -> None:
        self.vector, self.index = vector, index

    def __get__(self, obj: Any, owner: object = None) -> float:
        return float(getattr(obj, self.vector)[self.index])

    def __set__(self, obj: Any, value: float) -> None:
        getattr(obj, self.vector)[self.index] = value


def python_of(fn: F) -> F:
    """The interpreted function behind a kernel function (itself when not compiled)."""
    return cast(F, getattr(fn, "py_func", fn))


@contextmanager
def interpreted() -> Iterator[None]:
    """Run every kernel function interpreted inside the block (for checking compiled against
    interpreted results, and for line coverage of the kernel's source).

    Each module of the package that holds a compiled function under a name gets its interpreted
    one under that name for the block; an interpreted function calls the others by their module
    names, so the whole sub-step runs as Python."""
    swapped: list[tuple[Any, str, Any]] = []
    if ENABLED:
        dispatcher = numba.core.registry.CPUDispatcher
        for name, mod in list(sys.modules.items()):
            if mod is None or not name.startswith("motoabs_ros."):
                continue
            for attr, value in list(vars(mod).items()):
                if isinstance(value, dispatcher):
                    swapped.append((mod, attr, value))
                    setattr(mod, attr, value.py_func)
    try:
        yield
    finally:
        for mod, attr, value in swapped:
            setattr(mod, attr, value)
