"""The one place that configures numba for the array kernels.

Every kernel is compiled at its first call (nopython mode, no ``fastmath``: the kernels compute
what the numpy expressions they replaced did, in the same order, so results agree up to the
rounding of the transcendental functions) and cached on disk: in ``__pycache__`` next to the
module, or, where that is not writable, in ``NUMBA_CACHE_DIR`` or numba's user-wide cache
directory. A first run compiles every kernel once (about half a minute on one core); later runs
load them in well under a second. Without any writable cache directory the kernels still
compile, every run.

numba invalidates a cached function when its own file changes, not when a kernel it calls
from another file does. So the cache stamp here is the content hash of every park_env module
that defines kernels: editing any of them recompiles them all.
"""

from __future__ import annotations

import functools
import hashlib
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar, cast

import numba

F = TypeVar("F", bound=Callable[..., Any])

_PACKAGE = Path(__file__).resolve().parent.parent
_MARKER = b"from park_env.core.jit import kernel"


@functools.lru_cache(maxsize=1)
def kernel_sources_stamp() -> bytes:
    """SHA-256 over the park_env modules that define kernels (and this one)."""
    digest = hashlib.sha256()
    for path in sorted(_PACKAGE.rglob("*.py")):
        text = path.read_bytes()
        if _MARKER in text or path == Path(__file__).resolve():
            digest.update(str(path.relative_to(_PACKAGE)).encode() + b"\0" + text)
    return digest.digest()


def _kernel_cache_class() -> Any:
    """numba's function cache with the stamp above; None if numba's internals differ."""
    try:
        from numba.core import caching

        class Stamped:
            def get_source_stamp(self) -> bytes:
                return kernel_sources_stamp()

        locators = [
            type("UserProvided", (Stamped, caching.UserProvidedCacheLocator), {}),
            type("InTree", (Stamped, caching.InTreeCacheLocator), {}),
            type("UserWide", (Stamped, caching.UserWideCacheLocator), {}),
        ]
        impl = type(
            "KernelCacheImpl", (caching.CompileResultCacheImpl,), {"_locator_classes": locators}
        )
        return type("KernelCache", (caching.FunctionCache,), {"_impl_class": impl})
    except (ImportError, AttributeError, TypeError):
        return None


_KERNEL_CACHE = _kernel_cache_class()


def kernel(func: F) -> F:
    """Compile ``func`` with numba's nopython mode, cached on disk (see the module docstring)."""
    dispatcher: Any = numba.njit(nogil=True)(func)
    if not hasattr(dispatcher, "py_func"):
        return cast(F, dispatcher)  # NUMBA_DISABLE_JIT=1: the Python function itself
    try:
        if _KERNEL_CACHE is None:
            dispatcher.enable_caching()
        else:
            dispatcher._cache = _KERNEL_CACHE(dispatcher.py_func)
    except RuntimeError:
        pass  # no writable cache directory: compile in every process
    return cast(F, dispatcher)


def compiled_on_disk(func: Callable[..., Any]) -> bool:
    """Whether the disk cache holds a still valid compiled version of the kernel ``func``, so its
    first call loads it instead of compiling; False where that cannot be told (no writable
    cache, numba's internals differ). Progress bars use it to say why they sit at 0."""
    if not hasattr(func, "py_func"):
        return True  # NUMBA_DISABLE_JIT=1: nothing to compile
    try:
        return bool(func._cache._cache_file._load_index())  # type: ignore[attr-defined]
    except (AttributeError, OSError, EOFError, ValueError):
        return False
